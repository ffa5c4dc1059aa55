# The CPU ray tracer of the mesh itself (`render --mode raytrace`): the ground truth of the effects.
# It reads the scene's types (camera, light) from scene/ and never links Vulkan.
add_library(boxcast_raytrace STATIC environment.cpp traced_scene.cpp ray_tracer.cpp)
target_link_libraries(boxcast_raytrace
  PUBLIC boxcast_core boxcast_scene boxcast_shader_headers embree glm::glm
  PRIVATE boxcast_warnings Threads::Threads)
