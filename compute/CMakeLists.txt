# btftile_compute: the Vulkan layer (context, buffers, pipelines from SPIR-V)
# and the host side of the GPU kernels. Shaders come embedded from
# btftile_shaders (shaders/CMakeLists.txt).
file(GLOB compute_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(btftile_compute STATIC ${compute_sources})
target_include_directories(btftile_compute PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(btftile_compute
  PUBLIC Vulkan::Vulkan btftile_engine btftile_shaders
  PRIVATE btftile_warnings btftile_options)
