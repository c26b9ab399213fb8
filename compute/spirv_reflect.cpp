#include "compute/spirv_reflect.h"

#include "engine/util/error.h"

#include <algorithm>
#include <map>
#include <optional>
#include <unordered_map>

namespace btf::compute {
namespace {

// Opcodes, decorations and enumerants used here (SPIR-V spec, section 3).
enum Op : std::uint32_t {
  kOpName = 5,
  kOpEntryPoint = 15,
  kOpExecutionMode = 16,
  kOpTypeBool = 20,
  kOpTypeInt = 21,
  kOpTypeFloat = 22,
  kOpTypeVector = 23,
  kOpTypeMatrix = 24,
  kOpTypeImage = 25,
  kOpTypeSampler = 26,
  kOpTypeSampledImage = 27,
  kOpTypeArray = 28,
  kOpTypeRuntimeArray = 29,
  kOpTypeStruct = 30,
  kOpTypePointer = 32,
  kOpConstant = 43,
  kOpSpecConstant = 50,
  kOpVariable = 59,
  kOpDecorate = 71,
  kOpMemberDecorate = 72,
  kOpExecutionModeId = 331,
  kOpTypeAccelerationStructure = 5341,
};
enum Decoration : std::uint32_t {
  kBlock = 2,
  kBufferBlock = 3,
  kArrayStride = 6,
  kMatrixStride = 7,
  kBinding = 33,
  kDescriptorSet = 34,
  kOffset = 35,
};
enum StorageClass : std::uint32_t {
  kUniformConstant = 0,
  kUniform = 2,
  kWorkgroup = 4,
  kPushConstant = 9,
  kStorageBuffer = 12,
};
constexpr std::uint32_t kMagic = 0x07230203;
constexpr std::uint32_t kLocalSize = 17;
constexpr std::uint32_t kLocalSizeId = 38;
constexpr std::uint32_t kDimBuffer = 5;

struct Instruction {
  std::uint32_t opcode;
  std::span<const std::uint32_t> operands;  // the words after the opcode word
};

struct Decorations {
  std::optional<std::uint32_t> set, binding, arrayStride;
  bool block = false, bufferBlock = false;
  std::map<std::uint32_t, std::uint32_t> memberOffsets, memberMatrixStrides;
};

std::string literalString(std::span<const std::uint32_t> words) {
  std::string text;
  for (std::uint32_t word : words) {
    for (int byte = 0; byte < 4; ++byte) {
      const char c = static_cast<char>((word >> (8 * byte)) & 0xffu);
      if (c == '\0') return text;
      text.push_back(c);
    }
  }
  return text;
}

class Module {
public:
  explicit Module(std::span<const std::uint32_t> words) {
    if (words.size() < 5 || words[0] != kMagic) fail("SPIR-V module: bad header (not SPIR-V, or wrong byte order)");
    for (std::size_t at = 5; at < words.size();) {
      const std::uint32_t count = words[at] >> 16;
      if (count == 0 || at + count > words.size()) fail("SPIR-V module: truncated instruction at word {}", at);
      const Instruction instruction{words[at] & 0xffffu, words.subspan(at + 1, count - 1)};
      read(instruction);
      at += count;
    }
  }

  ShaderReflection reflect() const {
    if (entryPoints_ != 1) fail("SPIR-V module: expected one entry point, found {}", entryPoints_);
    ShaderReflection result = reflection_;
    for (const auto& [id, variable] : variables_) {
      const auto [storage, pointee] = variable;
      if (storage == kPushConstant) {
        result.pushConstantSize = std::max(result.pushConstantSize, typeSize(pointee, std::nullopt));
      } else if (storage == kWorkgroup) {
        result.workgroupMemoryBytes += typeSize(pointee, std::nullopt, /*natural=*/true);
      } else if (storage == kUniform || storage == kStorageBuffer || storage == kUniformConstant) {
        const Decorations& d = decorationsOf(id);
        if (!d.set || !d.binding) continue;  // not a descriptor (cannot happen for valid Vulkan SPIR-V)
        ReflectedBinding binding;
        binding.set = *d.set;
        binding.binding = *d.binding;
        binding.name = nameOf(id).empty() ? nameOf(pointee) : nameOf(id);
        std::uint32_t type = pointee;
        if (opOf(type) == kOpTypeArray) {
          binding.count = constantValue(types_.at(type)[2]);
          type = types_.at(type)[1];
        } else if (opOf(type) == kOpTypeRuntimeArray) {
          fail("SPIR-V module: descriptor '{}' is an unsized array, which btftile does not support", binding.name);
        }
        binding.type = descriptorType(storage, type, binding.name);
        result.bindings.push_back(binding);
      }
    }
    std::sort(result.bindings.begin(), result.bindings.end(), [](const ReflectedBinding& a, const ReflectedBinding& b) {
      return a.set != b.set ? a.set < b.set : a.binding < b.binding;
    });
    return result;
  }

private:
  void read(const Instruction& in) {
    const auto& o = in.operands;
    auto need = [&](std::size_t n) {
      if (o.size() < n) fail("SPIR-V module: opcode {} has {} operands, expected at least {}", in.opcode, o.size(), n);
    };
    switch (in.opcode) {
      case kOpName:
        need(2);
        names_[o[0]] = literalString(o.subspan(1));
        break;
      case kOpEntryPoint:
        need(3);
        ++entryPoints_;
        reflection_.entryPoint = literalString(o.subspan(2));
        switch (o[0]) {
          case 0: reflection_.stage = VK_SHADER_STAGE_VERTEX_BIT; break;
          case 4: reflection_.stage = VK_SHADER_STAGE_FRAGMENT_BIT; break;
          case 5: reflection_.stage = VK_SHADER_STAGE_COMPUTE_BIT; break;
          default: fail("SPIR-V module: unsupported execution model {}", o[0]);
        }
        break;
      case kOpExecutionMode:
        need(2);
        if (o[1] == kLocalSize) {
          need(5);
          reflection_.localSize = {o[2], o[3], o[4]};
        }
        break;
      case kOpExecutionModeId:
        need(2);
        if (o[1] == kLocalSizeId) {
          need(5);
          localSizeIds_ = {o[2], o[3], o[4]};
        }
        break;
      case kOpTypeBool: case kOpTypeInt: case kOpTypeFloat: case kOpTypeVector: case kOpTypeMatrix:
      case kOpTypeImage: case kOpTypeSampler: case kOpTypeSampledImage: case kOpTypeArray:
      case kOpTypeRuntimeArray: case kOpTypeStruct: case kOpTypeAccelerationStructure:
        need(1);
        types_[o[0]] = std::vector<std::uint32_t>(o.begin(), o.end());
        typeOps_[o[0]] = in.opcode;
        break;
      case kOpTypePointer:
        need(3);
        pointers_[o[0]] = {o[1], o[2]};
        break;
      case kOpConstant:
      case kOpSpecConstant:  // its default value: what the pipeline gets without specialisation
        need(3);
        constants_[o[1]] = o[2];
        break;
      case kOpVariable: {
        need(3);
        const auto pointer = pointers_.find(o[0]);
        if (pointer == pointers_.end()) fail("SPIR-V module: variable %{} has no pointer type", o[1]);
        variables_[o[1]] = {o[2], pointer->second.second};
        break;
      }
      case kOpDecorate: {
        need(2);
        Decorations& d = decorations_[o[0]];
        if (o[1] == kDescriptorSet && o.size() > 2) d.set = o[2];
        if (o[1] == kBinding && o.size() > 2) d.binding = o[2];
        if (o[1] == kArrayStride && o.size() > 2) d.arrayStride = o[2];
        if (o[1] == kBlock) d.block = true;
        if (o[1] == kBufferBlock) d.bufferBlock = true;
        break;
      }
      case kOpMemberDecorate: {
        need(3);
        Decorations& d = decorations_[o[0]];
        if (o[2] == kOffset && o.size() > 3) d.memberOffsets[o[1]] = o[3];
        if (o[2] == kMatrixStride && o.size() > 3) d.memberMatrixStrides[o[1]] = o[3];
        break;
      }
      default:
        break;
    }
    // LocalSizeId refers to constants defined later in the module.
    if (localSizeIds_) {
      bool all = true;
      std::array<std::uint32_t, 3> size{};
      for (int axis = 0; axis < 3; ++axis) {
        const auto c = constants_.find((*localSizeIds_)[axis]);
        if (c == constants_.end()) all = false;
        else size[axis] = c->second;
      }
      if (all) {
        reflection_.localSize = size;
        localSizeIds_.reset();
      }
    }
  }

  std::uint32_t opOf(std::uint32_t type) const {
    const auto it = typeOps_.find(type);
    if (it == typeOps_.end()) fail("SPIR-V module: %{} is not a type", type);
    return it->second;
  }

  std::uint32_t constantValue(std::uint32_t id) const {
    const auto it = constants_.find(id);
    if (it == constants_.end()) fail("SPIR-V module: array length %{} is not a constant", id);
    return it->second;
  }

  const Decorations& decorationsOf(std::uint32_t id) const {
    static const Decorations kNone;
    const auto it = decorations_.find(id);
    return it == decorations_.end() ? kNone : it->second;
  }

  std::string nameOf(std::uint32_t id) const {
    const auto it = names_.find(id);
    return it == names_.end() ? std::string() : it->second;
  }

  // Bytes a value of `type` occupies: explicit layout (Offset, ArrayStride,
  // MatrixStride decorations) unless `natural`, which packs tightly (for
  // Workgroup variables, which carry no layout).
  std::uint32_t typeSize(std::uint32_t type, std::optional<std::uint32_t> matrixStride, bool natural = false) const {
    const std::vector<std::uint32_t>& t = types_.at(type);
    switch (opOf(type)) {
      case kOpTypeBool: return 4;
      case kOpTypeInt:
      case kOpTypeFloat: return t.at(1) / 8;
      case kOpTypeVector: return t.at(2) * typeSize(t.at(1), std::nullopt, natural);
      case kOpTypeMatrix: {
        const std::uint32_t column = typeSize(t.at(1), std::nullopt, natural);
        return t.at(2) * (matrixStride && !natural ? *matrixStride : column);
      }
      case kOpTypeArray: {
        const std::uint32_t length = constantValue(t.at(2));
        const auto& stride = decorationsOf(type).arrayStride;
        return length * (stride && !natural ? *stride : typeSize(t.at(1), matrixStride, natural));
      }
      case kOpTypeRuntimeArray: return 0;
      case kOpTypeStruct: {
        const Decorations& d = decorationsOf(type);
        std::uint32_t end = 0, packed = 0;
        for (std::uint32_t member = 0; member + 1 < t.size(); ++member) {
          const auto stride = d.memberMatrixStrides.find(member);
          const std::uint32_t size = typeSize(
              t[member + 1], stride == d.memberMatrixStrides.end() ? std::nullopt : std::optional(stride->second), natural);
          const auto offset = d.memberOffsets.find(member);
          if (natural || offset == d.memberOffsets.end()) {
            packed += size;
            end = std::max(end, packed);
          } else {
            end = std::max(end, offset->second + size);
          }
        }
        return end;
      }
      default: fail("SPIR-V module: type %{} (opcode {}) has no size", type, opOf(type));
    }
  }

  VkDescriptorType descriptorType(std::uint32_t storage, std::uint32_t type, const std::string& name) const {
    if (storage == kStorageBuffer) return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (storage == kUniform)
      return decorationsOf(type).bufferBlock ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    const std::vector<std::uint32_t>& t = types_.at(type);
    switch (opOf(type)) {
      case kOpTypeSampler: return VK_DESCRIPTOR_TYPE_SAMPLER;
      case kOpTypeSampledImage: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      case kOpTypeAccelerationStructure: return VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
      case kOpTypeImage: {
        const bool buffer = t.at(2) == kDimBuffer;
        const bool storageImage = t.at(6) == 2;  // Sampled = 2: read/write without a sampler
        if (buffer) return storageImage ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        return storageImage ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
      }
      default: fail("SPIR-V module: descriptor '{}' has a type btftile cannot bind (opcode {})", name, opOf(type));
    }
  }

  ShaderReflection reflection_;
  int entryPoints_ = 0;
  std::optional<std::array<std::uint32_t, 3>> localSizeIds_;
  std::unordered_map<std::uint32_t, std::string> names_;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> types_;
  std::unordered_map<std::uint32_t, std::uint32_t> typeOps_;
  std::unordered_map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> pointers_;  // id -> (storage, pointee)
  std::unordered_map<std::uint32_t, std::uint32_t> constants_;
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> variables_;           // id -> (storage, pointee)
  std::unordered_map<std::uint32_t, Decorations> decorations_;
};

}  // namespace

ShaderReflection reflectSpirv(std::span<const std::uint32_t> words) { return Module(words).reflect(); }

}  // namespace btf::compute
