add_library(boxcast_core STATIC accuracy_bar.cpp image_codec.cpp thread_pool.cpp pack_index.cpp triangle_mesh.cpp surface_material.cpp mesh_writer.cpp pack.cpp pack_images.cpp pack_manifest.cpp layer_mips.cpp png_check.cpp coverage.cpp volume_sphere.cpp
  weld.cpp rig.cpp clip_playback.cpp frame_bounds.cpp)
target_include_directories(boxcast_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(boxcast_core
  PUBLIC glm::glm Threads::Threads
  PRIVATE boxcast_warnings nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# OpenImageIO lives in a module of its own, loaded when a program first reads or writes an image
# (core/image_codec.h says why); nothing else links it.
add_library(boxcast_image_codec MODULE image_codec_oiio.cpp)
target_include_directories(boxcast_image_codec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(boxcast_image_codec PRIVATE boxcast_warnings OpenImageIO::OpenImageIO)
target_compile_definitions(boxcast_core PRIVATE BOXCAST_IMAGE_CODEC_PATH="$<TARGET_FILE:boxcast_image_codec>")
add_dependencies(boxcast_core boxcast_image_codec)
