#pragma once
// A lease file as a worker on another host would leave it (shared by the
// lease tests and the batch tests).
#include "engine/util/file_lease.h"

#include <filesystem>
#include <fstream>

namespace btf::test {

// Holder "elsewhere:4242", last renewed `age` seconds ago, lifetime `ttl`:
// stale when age > ttl, live otherwise (its pid means nothing on this host).
inline void writeForeignLease(const std::filesystem::path& path, double age, double ttl) {
  std::filesystem::create_directories(path.parent_path());
  LeaseRecord record;
  record.holder = {.host = "elsewhere", .boot = "b", .pidNamespace = "p", .pid = 4242, .startTicks = 7};
  record.token = "feedfacefeedface";
  record.since = record.renewed = wallClockSeconds() - age;
  record.expires = record.renewed + ttl;
  record.ttlSeconds = ttl;
  std::ofstream(path) << record.toJson().dump();
}

}  // namespace btf::test
