# GLSL -> SPIR-V at build time, as C headers (glslangValidator --vn) that runtime/ compiles in, so
# the binary needs no shader files at run time. Rebuilt when a shader or a shared header changes.
# Variants that change which builtins a shader writes (gl_FragDepth turns off early depth testing
# even when a specialization constant skips the write) are compiled separately, with a define;
# everything else is a specialization constant.
file(GLOB shared_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shared/*.h)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})
set(generated_headers)

function(boxcast_shader src symbol)
  set(out ${generated_dir}/${symbol}_spv.h)
  set(defines)
  foreach(d ${ARGN})
    list(APPEND defines -D${d})
  endforeach()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --quiet ${defines}
            -I${CMAKE_CURRENT_SOURCE_DIR}/shared --vn ${symbol}_spv
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${shared_headers} ${CMAKE_CURRENT_SOURCE_DIR}/impostor_common.glsl
            ${CMAKE_CURRENT_SOURCE_DIR}/impostor_effects.glsl ${CMAKE_CURRENT_SOURCE_DIR}/impostor_optics.glsl
            ${CMAKE_CURRENT_SOURCE_DIR}/shadow_map.glsl
    COMMENT "glslang ${src} -> ${symbol}"
    VERBATIM)
  set(generated_headers ${generated_headers} ${out} PARENT_SCOPE)
endfunction()

boxcast_shader(impostor.vert impostor_vert)
boxcast_shader(impostor.frag impostor_frag BC_WRITE_DEPTH=1)
boxcast_shader(impostor.frag impostor_nodepth_frag BC_WRITE_DEPTH=0)
boxcast_shader(impostor.frag impostor_nearest_frag BC_WRITE_DEPTH=2)
boxcast_shader(impostor_small.comp impostor_small_comp)  # small instances, into the nearest-hit buffer
boxcast_shader(impostor_tiles.comp impostor_tiles_comp)  # the rest, in screen tiles, likewise
boxcast_shader(nearest_seed.comp nearest_seed_comp)
boxcast_shader(nearest_resolve.comp nearest_resolve_comp)
boxcast_shader(nearest_tiles.comp nearest_tiles_comp)  # each tile's farthest hit, for the small-instance pass
boxcast_shader(nearest_depth.frag nearest_depth_frag)  # the depth update between batches
boxcast_shader(mesh.vert mesh_vert)
boxcast_shader(mesh.frag mesh_frag)
boxcast_shader(mesh.frag mesh_shadowed_frag BC_MESH_SHADOWS=1)  # meshes receiving the shadow map
boxcast_shader(impostor_shadow.frag impostor_shadow_frag)  # casters of the `shadows` effect's map
boxcast_shader(mesh_shadow.frag mesh_shadow_frag)
boxcast_shader(mesh_instanced.vert mesh_instanced_vert)  # the polygon peer of `bench instances`
boxcast_shader(mesh.frag mesh_plain_frag BC_MESH_PLAIN=1)  # its fragments: no materials
boxcast_shader(mesh_instanced_count.frag mesh_instanced_count_frag)
boxcast_shader(fill_ceiling.vert fill_ceiling_vert)  # the trivial-shader ceiling of `bench fill`
boxcast_shader(fill_ceiling.frag fill_ceiling_frag)
boxcast_shader(minimal_march.frag minimal_march_frag)  # the march-only reference of `bench fill`

add_custom_target(boxcast_shaders DEPENDS ${generated_headers})
add_library(boxcast_shader_headers INTERFACE)
add_dependencies(boxcast_shader_headers boxcast_shaders)
target_include_directories(boxcast_shader_headers INTERFACE ${generated_dir} ${CMAKE_CURRENT_SOURCE_DIR}/shared)
target_link_libraries(boxcast_shader_headers INTERFACE glm::glm)
