#include "shaders/spirv_registry.h"

#include "engine/util/error.h"

#include <string>

namespace btf::shaders {

// Defined in the generated spirv_registry_data.cpp (build tree).
extern const ShaderModule kShaderModules[];
extern const std::size_t kShaderModuleCount;

std::span<const ShaderModule> shaderModules() { return {kShaderModules, kShaderModuleCount}; }

std::span<const std::uint32_t> spirv(std::string_view name) {
  const ShaderModule* found = nullptr;
  int matches = 0;
  for (const ShaderModule& module : shaderModules()) {
    const bool qualified = name.size() == module.name.size() + 1 + module.stage.size() &&
                           name.substr(0, module.name.size()) == module.name &&
                           name[module.name.size()] == '.' &&
                           name.substr(module.name.size() + 1) == module.stage;
    if (qualified) return module.words;
    if (name == module.name) {
      found = &module;
      ++matches;
    }
  }
  if (matches == 1) return found->words;
  std::string known;
  for (const ShaderModule& module : shaderModules())
    known += fmt::format("{}{}.{}", known.empty() ? "" : ", ", module.name, module.stage);
  if (matches > 1) fail("shader '{}' exists for several stages; name one of: {}", name, known);
  fail("no shader '{}' was built into btftile (known: {})", name, known);
}

}  // namespace btf::shaders
