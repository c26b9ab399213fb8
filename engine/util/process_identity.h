#pragma once
// Who a process is, precisely enough for another process to tell later
// whether it still runs. A pid alone is not enough: pids are reused, every
// container numbers its processes from 1, and a shared folder is seen from
// many machines. So an identity is the host name, the kernel's boot id, the
// pid namespace, the pid and the process's start time (clock ticks since
// boot). A process can judge another one only when host, boot and pid
// namespace are its own; anywhere else the answer is "unknown", never "gone".
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace btf {

struct ProcessIdentity {
  std::string host;       // gethostname()
  std::string boot;       // /proc/sys/kernel/random/boot_id ("" when unavailable)
  std::string pidNamespace;  // readlink /proc/self/ns/pid ("" when unavailable)
  long pid = 0;
  long long startTicks = 0;  // field 22 of /proc/<pid>/stat (0 when unavailable)

  // "host:pid", the name people see.
  std::string name() const { return host + ":" + std::to_string(pid); }
  nlohmann::json toJson() const;
  // Throws btf::Error naming `source` when a field is missing or mistyped.
  static ProcessIdentity fromJson(const nlohmann::json& json, const std::string& source);

  // This process (read once per call; cheap).
  static ProcessIdentity self();
  bool operator==(const ProcessIdentity&) const = default;
};

// Whether `other` has certainly ended, seen from this process: true only when
// it ran on this host, in this boot and pid namespace, and /proc shows no
// process with its pid and start time (or only its zombie). nullopt when this
// process cannot tell (another host or container, no /proc).
std::optional<bool> processHasEnded(const ProcessIdentity& other);

}  // namespace btf
