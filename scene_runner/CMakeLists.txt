# The frame loop as a library (DESIGN.md, "Simulations"): load a Scene's packs and meshes, advance
# its simulations, cull and sort, render headless or in a window. tools/ only parses flags into a
# SceneRunOptions, so a program embedding boxcast runs a scene with the same call.
file(GLOB runner_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(boxcast_scene_runner STATIC ${runner_sources})
target_link_libraries(boxcast_scene_runner
  PUBLIC boxcast_runtime boxcast_demo_scenes boxcast_raytrace
  PRIVATE boxcast_baker boxcast_warnings nlohmann_json::nlohmann_json)
