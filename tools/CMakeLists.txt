# The command line: its commands, benches and demo set-ups are a library (boxcast_cli) that the
# executable and the tests link; the executable adds only main() and the version.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/version.cpp)
# meshoptimizer: the simplified LODs of the polygon peers in `bench instances` and `bench animation`
# (Debian libmeshoptimizer-dev).
find_package(meshoptimizer REQUIRED)
add_library(boxcast_cli STATIC ${cli_sources})
target_link_libraries(boxcast_cli
  PUBLIC boxcast_baker boxcast_runtime boxcast_demo_scenes boxcast_scene_runner CLI11::CLI11
  nlohmann_json::nlohmann_json
  PRIVATE boxcast_warnings meshoptimizer::meshoptimizer)
add_executable(boxcast main.cpp version.cpp)
target_link_libraries(boxcast PRIVATE boxcast_cli boxcast_warnings)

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
