add_library(boxcast_core STATIC accuracy_bar.cpp thread_pool.cpp pack_index.cpp triangle_mesh.cpp mesh_writer.cpp pack.cpp pack_images.cpp pack_manifest.cpp layer_mips.cpp png_check.cpp coverage.cpp)
target_include_directories(boxcast_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boxcast_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE boxcast_warnings OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
