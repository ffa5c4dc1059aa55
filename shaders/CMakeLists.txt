# GLSL -> SPIR-V at build time, as C headers (glslangValidator --vn) that runtime/ compiles in, so
# the binary needs no shader files at run time. Rebuilt when a shader or a shared header changes.
set(shader_sources impostor.vert impostor.frag mesh.vert mesh.frag)
file(GLOB shared_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shared/*.h)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})

set(generated_headers)
foreach(src ${shader_sources})
  string(REPLACE "." "_" symbol ${src})
  set(out ${generated_dir}/${symbol}_spv.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --quiet
            -I${CMAKE_CURRENT_SOURCE_DIR}/shared --vn ${symbol}_spv
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${shared_headers}
    COMMENT "glslang ${src}"
    VERBATIM)
  list(APPEND generated_headers ${out})
endforeach()

add_custom_target(boxcast_shaders DEPENDS ${generated_headers})
add_library(boxcast_shader_headers INTERFACE)
add_dependencies(boxcast_shader_headers boxcast_shaders)
target_include_directories(boxcast_shader_headers INTERFACE ${generated_dir} ${CMAKE_CURRENT_SOURCE_DIR}/shared)
target_link_libraries(boxcast_shader_headers INTERFACE glm::glm)
