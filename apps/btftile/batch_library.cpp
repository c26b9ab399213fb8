#include "apps/btftile/batch_library.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"
#include "engine/util/json_read.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace btf::app {
namespace {

// "<prefix><digits><suffix>" exactly.
bool matchesNumbered(const std::string& name, const std::string& prefix, const std::string& suffix) {
  if (!name.starts_with(prefix) || !name.ends_with(suffix) || name.size() <= prefix.size() + suffix.size())
    return false;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

double number(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : 0.0;
}
std::string text(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::filesystem::path manifestPath(const std::filesystem::path& library, const std::string& job) {
  return library / (job + ".job.json");
}

std::filesystem::path leaseFolder(const std::filesystem::path& library) { return library / ".leases"; }

std::filesystem::path leasePath(const std::filesystem::path& library, const std::string& job, const std::string& step) {
  return leaseFolder(library) / (job + "@" + step + ".lease");
}

std::filesystem::path stagingPath(const std::filesystem::path& output, const std::string& job, const std::string& step,
                                  const std::string& token) {
  return output.parent_path() / ("." + job + "@" + step + "@" + token + ".staging" + output.extension().string());
}

std::vector<std::string> removeLeftovers(const std::filesystem::path& library, const std::string& job,
                                         const std::string& step) {
  const std::string staging = "." + job + "@" + step + "@";  // and "." + that: its atomic-write temporaries
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(library, ec)) {
    const std::string name = entry.path().filename().string();
    const bool leftover = name.starts_with(staging) || name.starts_with("." + staging) ||
                          matchesNumbered(name, "." + job + ".job.tmp-", ".json");
    if (leftover && std::filesystem::remove(entry.path(), ec)) removed.push_back(name);
  }
  return removed;
}

JobManifest JobManifest::read(const std::filesystem::path& path, std::string* problem) {
  JobManifest manifest;
  std::ifstream in(path, std::ios::binary);
  if (!in) return manifest;
  std::stringstream bytes;
  bytes << in.rdbuf();
  nlohmann::json root;
  try {
    root = parseJson(bytes.str(), path.string());
    if (!root.is_object() || !root.contains("spec") || !root.contains("done") || !root["done"].is_array())
      fail("{}: not a job manifest (expected \"spec\" and \"done\")", path.string());
    for (const auto& step : root["done"]) {
      if (!step.is_string()) fail("{}: \"done\" must list step names", path.string());
      manifest.done.push_back(step.get<std::string>());
    }
  } catch (const Error& e) {
    if (problem) *problem = e.what();
    return JobManifest{};
  }
  manifest.spec = root["spec"];
  if (root.contains("steps") && root["steps"].is_object())
    for (auto it = root["steps"].begin(); it != root["steps"].end(); ++it)
      if (it->is_object())
        manifest.steps[it.key()] = {number(*it, "finished"), number(*it, "seconds"), text(*it, "by"),
                                    text(*it, "took_over_from")};
  if (root.contains("failed") && root["failed"].is_object()) {
    const nlohmann::json& f = root["failed"];
    manifest.failure = StepFailure{text(f, "step"), text(f, "error"), text(f, "by"), number(f, "at")};
  }
  return manifest;
}

void JobManifest::write(const std::filesystem::path& path) const {
  nlohmann::json root = {{"spec", spec}, {"done", done}, {"steps", nlohmann::json::object()}};
  for (const auto& [name, s] : steps)
    root["steps"][name] = {{"finished", s.finished}, {"seconds", s.seconds}, {"by", s.by},
                           {"took_over_from", s.tookOverFrom}};
  if (failure)
    root["failed"] = {{"step", failure->step}, {"error", failure->error}, {"by", failure->by}, {"at", failure->at}};
  writeFileAtomically(path, root.dump(2) + "\n");
}

bool JobManifest::lists(const std::string& step) const {
  return std::find(done.begin(), done.end(), step) != done.end();
}

void JobManifest::prepareFor(const std::string& step, const nlohmann::json& jobSpec) {
  if (spec != jobSpec) {
    *this = JobManifest{};
    spec = jobSpec;
    return;
  }
  const auto at = std::find(done.begin(), done.end(), step);
  for (auto it = at; it != done.end(); ++it) steps.erase(*it);
  done.erase(at, done.end());
}

void JobManifest::recordDone(const std::string& step, const StepRecord& record) {
  if (!lists(step)) done.push_back(step);
  steps[step] = record;
  if (failure && failure->step == step) failure.reset();
}

void JobManifest::recordFailure(const StepFailure& f) { failure = f; }

}  // namespace btf::app
