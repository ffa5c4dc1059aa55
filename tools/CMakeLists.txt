file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(boxcast ${tool_sources})
target_link_libraries(boxcast PRIVATE
  boxcast_baker boxcast_runtime boxcast_demo_scenes boxcast_scene_runner boxcast_warnings
  CLI11::CLI11 nlohmann_json::nlohmann_json)
# meshoptimizer: the simplified LODs of the polygon peer in `bench instances` (Debian libmeshoptimizer-dev).
find_package(meshoptimizer REQUIRED)
target_link_libraries(boxcast PRIVATE meshoptimizer::meshoptimizer)

# `--version` names the source revision: revision.h is regenerated on every build (the target always
# runs) but rewritten only when the revision changes.
set(revision_header ${CMAKE_CURRENT_BINARY_DIR}/generated/revision.h)
add_custom_target(boxcast_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${revision_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${revision_header}
  COMMENT "source revision")
add_dependencies(boxcast boxcast_revision)
target_include_directories(boxcast PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(boxcast PRIVATE BOXCAST_VERSION="${PROJECT_VERSION}")
