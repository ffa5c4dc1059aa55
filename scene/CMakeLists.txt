# What a scene is, apart from how it is drawn: the camera, the scene file and its types (lights,
# packs, instance sets, effects, the march), and the simulations' settings as a scene names them.
# Neither the GPU runtime nor the CPU ray tracer owns it; both read it (docs/DESIGN.md, "Layers and
# targets").
add_library(boxcast_scene STATIC scene.cpp camera.cpp)
target_link_libraries(boxcast_scene
  PUBLIC boxcast_core boxcast_shader_headers glm::glm
  PRIVATE boxcast_warnings nlohmann_json::nlohmann_json)
