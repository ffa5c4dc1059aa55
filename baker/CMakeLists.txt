add_library(boxcast_baker STATIC
  mesh_loader.cpp asset_formats.cpp asset_import.cpp format_checks.cpp obj_check.cpp off_check.cpp ply_check.cpp stl_check.cpp
  obj_materials.cpp ray_scene.cpp layer_grid_bake.cpp planar_bake.cpp cube_bake.cpp
  rig_import.cpp gltf_document.cpp gltf_animation.cpp gltf_skin_check.cpp md2_frames.cpp
  deform.cpp mesh_sequence.cpp animation_atlas.cpp rig_frames.cpp bake_report.cpp bake_pack.cpp mesh_corpus.cpp winding_number.cpp)
target_link_libraries(boxcast_baker
  PUBLIC boxcast_core
  PRIVATE boxcast_warnings OpenMeshCore embree assimp::assimp nlohmann_json::nlohmann_json Threads::Threads)
# The winding number's exact leaf sum vectorises only where sqrt need not set errno (nothing reads it).
set_source_files_properties(winding_number.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
