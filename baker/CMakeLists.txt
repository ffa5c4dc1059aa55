add_library(boxcast_baker STATIC mesh_loader.cpp planar_bake.cpp bake_pack.cpp)
target_link_libraries(boxcast_baker
  PUBLIC boxcast_core
  PRIVATE boxcast_warnings OpenMeshCore embree Threads::Threads)
