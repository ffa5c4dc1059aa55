# libFuzzer targets (clang only), added by the root CMakeLists.txt when BOXCAST_FUZZ=ON. The
# libraries that parse user input (core, baker) are instrumented too, so coverage guides the
# fuzzer through them. The scene fuzzer links the scene layer (scene/), instrumented the same way,
# and nothing of the Vulkan runtime.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BOXCAST_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()

set(boxcast_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
foreach(lib boxcast_core boxcast_scene boxcast_baker)
  target_compile_options(${lib} PRIVATE ${boxcast_fuzz_flags})
endforeach()

foreach(name mesh_loader asset_import pack_manifest pack_images scene)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE boxcast_baker boxcast_shader_headers boxcast_warnings)
endforeach()
target_link_libraries(fuzz_scene PRIVATE boxcast_scene)
