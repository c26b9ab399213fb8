# The CPU library, no Vulkan. One static library per concept folder so a folder
# builds and tests on its own; btftile_engine links them all.
function(btftile_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(sources)
    add_library(btftile_${name} STATIC ${sources})
    set(scope PUBLIC)
    target_link_libraries(btftile_${name} PRIVATE btftile_warnings)
  else()  # a folder with headers only (so far)
    add_library(btftile_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(btftile_${name} ${scope} ${PROJECT_SOURCE_DIR})
  target_link_libraries(btftile_${name} ${scope}
    Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Threads::Threads btftile_options
    ${ARGN})
  set_property(GLOBAL APPEND PROPERTY BTFTILE_MODULES btftile_${name})
endfunction()

btftile_module(util)
btftile_module(sh btftile_util)
btftile_module(btf btftile_util btftile_sh OpenImageIO::OpenImageIO)
btftile_module(image btftile_util OpenImageIO::OpenImageIO)
btftile_module(light btftile_util btftile_sh btftile_image OpenImageIO::OpenImageIO)
btftile_module(codec btftile_util btftile_sh btftile_btf btftile_image)
btftile_module(mesh btftile_util TinyGLTF::TinyGLTF)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
# s-t min cuts (Boykov–Kolmogorov max-flow from Boost.Graph) for param, synth and edit.
btftile_module(graph btftile_util Boost::graph)
btftile_module(param btftile_util btftile_mesh btftile_graph)
btftile_module(tiling btftile_util btftile_sh btftile_mesh btftile_param)
# Graph-cut synthesis (its seam cuts: engine/graph).
btftile_module(synth btftile_util btftile_sh btftile_codec btftile_tiling btftile_graph)
# Feature extraction and colour tuning of an SH exemplar (issue #7, paper §3.3).
btftile_module(edit btftile_util btftile_sh btftile_codec btftile_synth btftile_image btftile_graph)
# Numerical hard cases shared by the tests and the benchmark report.
btftile_module(stability btftile_util btftile_sh btftile_codec btftile_tiling btftile_mesh)
# Dressing previews: CPU primary rays through Embree 3.
find_package(embree 3 REQUIRED)
btftile_module(render btftile_util btftile_mesh btftile_image btftile_light btftile_tiling btftile_synth embree)

get_property(modules GLOBAL PROPERTY BTFTILE_MODULES)
add_library(btftile_engine INTERFACE)
target_link_libraries(btftile_engine INTERFACE ${modules})
