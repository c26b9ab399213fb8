#include "engine/util/process_identity.h"

#include "engine/util/error.h"

#include <unistd.h>

#include <array>
#include <fstream>
#include <sstream>

namespace btf {
namespace {

std::string firstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (in) std::getline(in, line);
  return line;
}

std::string linkTarget(const std::string& path) {
  std::array<char, 256> buffer{};
  const ssize_t n = ::readlink(path.c_str(), buffer.data(), buffer.size() - 1);
  return n > 0 ? std::string(buffer.data(), static_cast<std::size_t>(n)) : std::string();
}

// State letter and start time of /proc/<pid>/stat; nullopt when there is no
// such process. The command name (field 2) is in parentheses and may hold
// spaces and parentheses itself, so fields are counted from the last ')'.
struct ProcStat {
  char state = '?';
  long long startTicks = 0;
};
std::optional<ProcStat> readProcStat(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  const std::string stat = text.str();
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 1));
  ProcStat result;
  fields >> result.state;  // field 3
  std::string skip;
  for (int field = 4; field < 22; ++field) fields >> skip;
  fields >> result.startTicks;  // field 22
  if (!fields) return std::nullopt;
  return result;
}

}  // namespace

nlohmann::json ProcessIdentity::toJson() const {
  return {{"host", host}, {"boot", boot}, {"pid_namespace", pidNamespace}, {"pid", pid}, {"start_ticks", startTicks}};
}

ProcessIdentity ProcessIdentity::fromJson(const nlohmann::json& json, const std::string& source) {
  auto field = [&](const char* key) -> const nlohmann::json& {
    if (!json.is_object() || !json.contains(key)) fail("{}: the holder has no \"{}\"", source, key);
    return json.at(key);
  };
  ProcessIdentity id;
  try {
    id.host = field("host").get<std::string>();
    id.boot = field("boot").get<std::string>();
    id.pidNamespace = field("pid_namespace").get<std::string>();
    id.pid = field("pid").get<long>();
    id.startTicks = field("start_ticks").get<long long>();
  } catch (const nlohmann::json::exception& e) {
    fail("{}: holder: {}", source, e.what());
  }
  return id;
}

ProcessIdentity ProcessIdentity::self() {
  ProcessIdentity id;
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) == 0) id.host = host.data();
  if (id.host.empty()) id.host = "unknown-host";
  id.boot = firstLine("/proc/sys/kernel/random/boot_id");
  id.pidNamespace = linkTarget("/proc/self/ns/pid");
  id.pid = static_cast<long>(::getpid());
  if (const auto stat = readProcStat(id.pid)) id.startTicks = stat->startTicks;
  return id;
}

std::optional<bool> processHasEnded(const ProcessIdentity& other) {
  const ProcessIdentity me = ProcessIdentity::self();
  if (other.host != me.host || other.boot.empty() || other.boot != me.boot || other.pidNamespace.empty() ||
      other.pidNamespace != me.pidNamespace || me.startTicks == 0)
    return std::nullopt;
  const std::optional<ProcStat> stat = readProcStat(other.pid);
  if (!stat) return true;
  if (stat->state == 'Z' || stat->state == 'X') return true;  // killed, not yet reaped
  return stat->startTicks != other.startTicks;                 // the pid was reused
}

}  // namespace btf
