// openBtf(): picks the reader from the content, not the extension.
#include "engine/btf/btf_source.h"

#include "engine/btf/bonn_btf.h"
#include "engine/btf/image_folder.h"
#include "engine/btf/raw_btf.h"
#include "engine/util/error.h"

namespace btf::engine {

void BtfSource::readRange(std::uint64_t, std::uint64_t, float*) const {
  fail("{}: reads whole rows only (no range reads)", description());
}

std::unique_ptr<BtfSource> openBtf(const std::filesystem::path& path, std::uint64_t memoryBudget) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("cannot open {}: no such file or folder", path.string());
  if (std::filesystem::is_directory(path, ec)) return ImageFolderSource::open(path, memoryBudget);
  if (looksLikeRawBtf(path)) return RawBtfSource::open(path);
  if (looksLikeBonnBtf(path)) return BonnBtfSource::open(path);
  fail("cannot open {}: not a BTF btftile knows (expected a .btfraw container, a Bonn FMF/DFMF .btf, "
       "or a folder of UBO2003-style images)",
       path.string());
}

}  // namespace btf::engine
