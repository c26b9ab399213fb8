cmake_minimum_required(VERSION 3.25)
project(btftile VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ccache where the machine has it: a rebuild of unchanged sources (another
# checkout, the sanitizer tree after a clean) costs a cache lookup.
option(BTFTILE_CCACHE "Compile through ccache when it is installed" ON)
find_program(CCACHE_PROGRAM ccache)
if(BTFTILE_CCACHE AND CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(BTFTILE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BTFTILE_WERROR "Treat warnings as errors" ON)
option(BTFTILE_GPU "Build the Vulkan compute layer and GPU tests" ON)
set(BTFTILE_ARCH "x86-64-v3" CACHE STRING "-march value for the CPU kernels (empty: compiler default)")

# Warnings live on an INTERFACE target linked PRIVATE, so they never leak into
# third-party headers' users.
add_library(btftile_warnings INTERFACE)
target_compile_options(btftile_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(BTFTILE_WERROR)
  target_compile_options(btftile_warnings INTERFACE -Werror)
endif()

add_library(btftile_options INTERFACE)
if(BTFTILE_ARCH)
  target_compile_options(btftile_options INTERFACE -march=${BTFTILE_ARCH})
endif()
if(BTFTILE_SANITIZE)
  target_compile_options(btftile_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(btftile_options INTERFACE -fsanitize=address,undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++
  # (std::regex, std::function) once the sanitizers instrument the code.
  target_compile_options(btftile_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 although OpenCV is
# not needed to use it; drop include paths that do not exist.
foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${property})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${dirs}")
  endif()
endforeach()
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)
if(BTFTILE_GPU)
  find_package(Vulkan REQUIRED)
  find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
  find_program(SPIRV_VAL spirv-val REQUIRED)
endif()

enable_testing()
add_subdirectory(engine)
if(BTFTILE_GPU)
  add_subdirectory(shaders)
  add_subdirectory(compute)
endif()
add_subdirectory(apps)
add_subdirectory(tests)
