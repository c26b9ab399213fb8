#pragma once
// The SPIR-V of every shaders/<name>.<stage>.glsl, compiled and validated at
// build time (shaders/CMakeLists.txt) and embedded in the binary.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace btf::shaders {

struct ShaderModule {
  std::string_view name;   // file name without ".<stage>.glsl", e.g. "sh_fit_project"
  std::string_view stage;  // "comp", "vert" or "frag"
  std::span<const std::uint32_t> words;
};

// Every embedded module, in file-name order.
std::span<const ShaderModule> shaderModules();

// The words of shader `name`: either "<name>" (when exactly one stage has that
// name, e.g. "sh_fit_project") or "<name>.<stage>" (e.g. "mesh.vert").
// Throws btf::Error naming the known shaders when there is no such module.
std::span<const std::uint32_t> spirv(std::string_view name);

}  // namespace btf::shaders
