file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(boxcast ${tool_sources})
target_link_libraries(boxcast PRIVATE
  boxcast_baker boxcast_runtime boxcast_demo_scenes boxcast_warnings
  CLI11::CLI11 nlohmann_json::nlohmann_json)
# meshoptimizer: the simplified LODs of the polygon peer in `bench instances` (Debian libmeshoptimizer-dev).
find_package(meshoptimizer REQUIRED)
target_link_libraries(boxcast PRIVATE meshoptimizer::meshoptimizer)
