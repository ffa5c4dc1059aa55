cmake_minimum_required(VERSION 3.25)
project(boxcast VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BOXCAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BOXCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# OFF: the CPU's cull and sort (runtime/visibility.cpp) uses no SSE intrinsics, the path every
# non-x86 machine (arm64) takes. ctest checks that path in every build anyway
# (boxcast_visibility_portable_tests).
option(BOXCAST_SIMD "Use the SSE path of the CPU cull on x86-64" ON)
if(NOT BOXCAST_SIMD)
  add_compile_definitions(BOXCAST_NO_SIMD)
endif()

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(glfw3 REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# Debian's OpenImageIO config names /usr/include/opencv4 even when OpenCV is not installed, which
# fails at generate time; boxcast does not use OpenCV, so drop that directory.
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()

# Warnings for the project's own targets only.
add_library(boxcast_warnings INTERFACE)
# -Wno-missing-field-initializers: `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` (zero the rest) is the
# Vulkan idiom, and -Wextra would flag every one.
target_compile_options(boxcast_warnings INTERFACE -Wall -Wextra -Wshadow -Wno-missing-field-initializers)

enable_testing()

add_subdirectory(shaders)
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(baker)
add_subdirectory(runtime)
add_subdirectory(demo_scenes)
add_subdirectory(raytrace)
add_subdirectory(scene_runner)
add_subdirectory(tools)
add_subdirectory(tests)

option(BOXCAST_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(BOXCAST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
