file(GLOB runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(boxcast_runtime STATIC ${runtime_sources})
target_link_libraries(boxcast_runtime
  PUBLIC boxcast_core boxcast_scene boxcast_shader_headers Vulkan::Vulkan glm::glm
  PRIVATE boxcast_warnings glfw nlohmann_json::nlohmann_json Threads::Threads)
