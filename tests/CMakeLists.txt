find_package(GTest REQUIRED)
include(GoogleTest)

# CPU tests: baker, pack, shared ray-cast reference, sorting, bad input through the CLI.
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# The command line's pieces (bench output, exit statuses, the demo's pack cache) come from its
# library, boxcast_cli.
add_executable(boxcast_unit_tests ${unit_sources})
target_link_libraries(boxcast_unit_tests PRIVATE
  boxcast_cli boxcast_baker boxcast_runtime boxcast_raytrace boxcast_demo_scenes boxcast_scene_runner boxcast_shader_headers boxcast_warnings
  CLI11::CLI11 OpenImageIO::OpenImageIO assimp::assimp GTest::gtest GTest::gtest_main)
target_compile_definitions(boxcast_unit_tests PRIVATE BOXCAST_EXE="$<TARGET_FILE:boxcast>")
add_dependencies(boxcast_unit_tests boxcast)
gtest_discover_tests(boxcast_unit_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "BOXCAST_VALIDATION=1")

# The cull and sort without its SSE path (what arm64 builds), against the same tests: a few files,
# so every build checks the portable path without a second build tree.
add_executable(boxcast_visibility_portable_tests ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_visibility.cpp
  ${PROJECT_SOURCE_DIR}/runtime/visibility.cpp ${PROJECT_SOURCE_DIR}/scene/camera.cpp
  ${PROJECT_SOURCE_DIR}/core/thread_pool.cpp)
target_include_directories(boxcast_visibility_portable_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(boxcast_visibility_portable_tests PRIVATE BOXCAST_NO_SIMD)
target_link_libraries(boxcast_visibility_portable_tests PRIVATE
  boxcast_shader_headers boxcast_warnings glm::glm Threads::Threads GTest::gtest GTest::gtest_main)
gtest_discover_tests(boxcast_visibility_portable_tests TEST_PREFIX "portable." DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 60)

# The project's own threading under ThreadSanitizer: the worker pool, the cull's spinning barrier
# and the flock's parallel step, through their tests. Not part of the default build (TSan cannot
# share a build with ASan, and is slow); .ci/extra_checks.sh builds and runs it.
add_executable(boxcast_tsan_tests EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_visibility.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_flock.cpp ${PROJECT_SOURCE_DIR}/runtime/visibility.cpp
  ${PROJECT_SOURCE_DIR}/scene/camera.cpp ${PROJECT_SOURCE_DIR}/core/thread_pool.cpp
  ${PROJECT_SOURCE_DIR}/demo_scenes/flock.cpp ${PROJECT_SOURCE_DIR}/demo_scenes/neighbour_grid.cpp)
target_include_directories(boxcast_tsan_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(boxcast_tsan_tests PRIVATE -fsanitize=thread -O1 -g)
target_link_options(boxcast_tsan_tests PRIVATE -fsanitize=thread)
target_link_libraries(boxcast_tsan_tests PRIVATE
  boxcast_shader_headers boxcast_warnings glm::glm Threads::Threads GTest::gtest GTest::gtest_main)

# GPU tests on lavapipe, validation layers on: bake, render both modes, compare.
file(GLOB gpu_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
if(gpu_sources)
  add_executable(boxcast_gpu_tests ${gpu_sources})
  target_link_libraries(boxcast_gpu_tests PRIVATE
    boxcast_cli boxcast_baker boxcast_runtime boxcast_demo_scenes boxcast_scene_runner boxcast_shader_headers boxcast_warnings
    OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  # The real-mesh corpus (baker/mesh_corpus.h) is extracted here at test time, never committed.
  target_compile_definitions(boxcast_gpu_tests PRIVATE BOXCAST_EXE="$<TARGET_FILE:boxcast>"
    BOXCAST_CORPUS_CACHE="${CMAKE_BINARY_DIR}/corpus")
  add_dependencies(boxcast_gpu_tests boxcast)
  gtest_discover_tests(boxcast_gpu_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "BOXCAST_VALIDATION=1")
endif()

# Benchmarks (Google Benchmark): each tests/bench/bench_*.cpp is its own executable. They print
# their figures; they are not tests (machines here are shared and noisy).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE
    boxcast_baker boxcast_runtime boxcast_demo_scenes boxcast_scene_runner boxcast_shader_headers boxcast_warnings
    benchmark::benchmark benchmark::benchmark_main)
endforeach()

# The documents: every link in README.md, docs/ and TESTING.md resolves inside the repository, and
# the README stays under 260 lines; the self-test holds the checker to a tree with each problem.
add_test(NAME docs.links COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DMAX_README_LINES=260
  -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.cmake)
add_test(NAME docs.links_selftest COMMAND ${CMAKE_COMMAND} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/docs_selftest
  -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs_selftest.cmake)

# The layers point one way: no source includes a header, and no layer links a library, from above.
add_test(NAME layers.point_down COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
