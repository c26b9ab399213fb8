file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/btftile/*.cpp)
# The viewer's and the editor's files are the btftile_window library below (tests/window links it).
list(FILTER cli_sources EXCLUDE REGEX "/(viewer|edit)_[^/]*\\.cpp$")
add_executable(btftile ${cli_sources})
target_link_libraries(btftile PRIVATE btftile_engine CLI11::CLI11 btftile_warnings)
# bench all records the revision of the source tree it was built from. Only the
# files that read it get the define, so the others compile to the same objects
# in every checkout (ccache hits across clones).
set_source_files_properties(btftile/bench_dress.cpp btftile/bench_report.cpp PROPERTIES
  COMPILE_DEFINITIONS BTFTILE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(BTFTILE_GPU)
  target_link_libraries(btftile PRIVATE btftile_compute)
  target_compile_definitions(btftile PRIVATE BTFTILE_HAS_GPU=1)
  # `btftile view`: GLFW window + Vulkan swapchain + Dear ImGui overlay.
  find_package(glfw3 3.3 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/btftile/viewer_*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/btftile/edit_*.cpp)
  add_library(btftile_window STATIC ${viewer_sources})
  target_link_libraries(btftile_window PUBLIC btftile_compute btftile_engine PRIVATE glfw PkgConfig::IMGUI btftile_warnings btftile_options)
  target_link_libraries(btftile PRIVATE btftile_window)
endif()
