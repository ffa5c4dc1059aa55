file(GLOB demo_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(boxcast_demo_scenes STATIC ${demo_sources})
# asteroid_ring.h hands out shader::InstanceData, so the shared GPU headers are public.
target_link_libraries(boxcast_demo_scenes
  PUBLIC boxcast_core boxcast_scene boxcast_shader_headers
  PRIVATE boxcast_warnings Threads::Threads)
# The boids' square roots as the one instruction: nothing here reads errno.
set_source_files_properties(flock.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
