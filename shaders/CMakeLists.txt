# GLSL -> SPIR-V at build time, embedded into the binary.
#
# Every shaders/<name>.<stage>.glsl (stage: comp, vert, frag) is compiled with
# glslangValidator for Vulkan 1.3, checked with spirv-val, and its words are
# embedded into a generated C++ source in the build tree, so btftile needs no
# shader files at run time and nothing generated is committed. Look a module
# up with btf::shaders::spirv("<name>") (shaders/spirv_registry.h).
#
# glslangValidator writes a depfile listing the files a shader #includes, so
# editing shared_layout.h or sh_basis.glsl rebuilds exactly the shaders that
# use them.

set(BTFTILE_SHADER_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(BTFTILE_SPIRV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv)

# btftile_add_shader_library(<target> <shader files...>): a static library
# holding the SPIR-V of the given shaders and the name -> words registry.
function(btftile_add_shader_library target)
  file(MAKE_DIRECTORY ${BTFTILE_SPIRV_DIR})
  set(includes "")
  set(entries "")
  set(generated "")
  foreach(source IN LISTS ARGN)
    get_filename_component(file_name ${source} NAME)
    if(NOT file_name MATCHES "^([a-z0-9_]+)\\.(comp|vert|frag)\\.glsl$")
      message(FATAL_ERROR "shader ${file_name}: expected <snake_case_name>.<comp|vert|frag>.glsl")
    endif()
    set(name ${CMAKE_MATCH_1})
    set(stage ${CMAKE_MATCH_2})
    set(spv ${BTFTILE_SPIRV_DIR}/${name}.${stage}.spv)
    set(inc ${BTFTILE_SPIRV_DIR}/${name}.${stage}.spv.inc)
    add_custom_command(
      OUTPUT ${spv} ${inc}
      COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.3 -V -S ${stage}
              -I${BTFTILE_SHADER_DIR} --depfile ${spv}.d -o ${spv} ${source}
      COMMAND ${SPIRV_VAL} --target-env vulkan1.3 ${spv}
      COMMAND ${CMAKE_COMMAND} -DINPUT=${spv} -DOUTPUT=${inc} -P ${BTFTILE_SHADER_DIR}/embed_spirv.cmake
      DEPENDS ${source} ${BTFTILE_SHADER_DIR}/embed_spirv.cmake
      DEPFILE ${spv}.d
      COMMENT "Compiling shader ${file_name}"
      VERBATIM)
    list(APPEND generated ${inc})
    string(APPEND includes "constexpr std::uint32_t k_${name}_${stage}[] = {\n#include \"${name}.${stage}.spv.inc\"\n};\n")
    string(APPEND entries "    {\"${name}\", \"${stage}\", k_${name}_${stage}},\n")
  endforeach()

  # The registry is generated at configure time (the list of shaders is known
  # then; CONFIGURE_DEPENDS re-runs CMake when a shader is added) and #includes
  # the word lists produced at build time.
  set(registry ${BTFTILE_SPIRV_DIR}/spirv_registry_data.cpp)
  configure_file(${BTFTILE_SHADER_DIR}/spirv_registry_data.cpp.in ${registry} @ONLY)

  add_library(${target} STATIC ${BTFTILE_SHADER_DIR}/spirv_registry.cpp ${registry} ${generated})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${BTFTILE_SPIRV_DIR})
  target_link_libraries(${target} PUBLIC btftile_util PRIVATE btftile_warnings btftile_options)
endfunction()

file(GLOB shader_sources CONFIGURE_DEPENDS
  ${BTFTILE_SHADER_DIR}/*.comp.glsl
  ${BTFTILE_SHADER_DIR}/*.vert.glsl
  ${BTFTILE_SHADER_DIR}/*.frag.glsl)
list(SORT shader_sources)
btftile_add_shader_library(btftile_shaders ${shader_sources})
