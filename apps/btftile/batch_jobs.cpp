// Parsing and validation of the `btftile batch` job file.
#include "apps/btftile/batch_jobs.h"

#include "engine/util/error.h"
#include "engine/util/json_read.h"

#include <fstream>
#include <set>
#include <sstream>

namespace btf::app {

const nlohmann::json& batchSettingDefaults() {
  static const nlohmann::json defaults = {
      // gen (presets only)
      {"size", 128},
      {"dirs", "ubo2003"},
      {"seed", 1},
      {"samples", "u8"},
      {"params", nlohmann::json::object()},
      // compress
      {"light_bands", 5},
      {"view_bands", 5},
      {"fit", "cls"},
      {"bits", 8},
      // synth
      {"set", "surface96"},
      {"method", "four-step"},
      {"tile_size", 64},
      {"edge_height", 16},
      {"colours", 2},
      {"synth_seed", 1},
      {"rank", 32},
  };
  return defaults;
}

int BatchJob::integer(const char* key) const { return settings.at(key).get<int>(); }
std::string BatchJob::text(const char* key) const { return settings.at(key).get<std::string>(); }

namespace {

void mergeSettings(const std::filesystem::path& file, const std::string& where, const nlohmann::json& from,
                   nlohmann::json& into) {
  for (auto it = from.begin(); it != from.end(); ++it) {
    if (it.key() == "name" || it.key() == "preset" || it.key() == "input") continue;
    const auto known = batchSettingDefaults().find(it.key());
    if (known == batchSettingDefaults().end()) {
      std::string keys;
      for (auto k = batchSettingDefaults().begin(); k != batchSettingDefaults().end(); ++k)
        keys += (keys.empty() ? "" : ", ") + k.key();
      fail("{}: {}: unknown key \"{}\" (known: name, preset, input, {})", file.string(), where, it.key(), keys);
    }
    const bool sameType = (known->is_number_integer() && it->is_number_integer()) ||
                          (known->is_string() && it->is_string()) || (known->is_object() && it->is_object());
    if (!sameType)
      fail("{}: {}: \"{}\" must be {}, got {}", file.string(), where, it.key(),
           known->is_number_integer() ? "an integer" : known->is_string() ? "a string" : "an object", it->dump());
    into[it.key()] = *it;
  }
}

bool safeName(const std::string& name) {
  if (name.empty() || name.size() > 100 || name.front() == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace

BatchFile loadBatchFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open the job file", path.string());
  std::stringstream text;
  text << in.rdbuf();
  // People write job files by hand: comments are allowed, and syntax errors
  // name the line and column.
  const nlohmann::json root = parseJson(text.str(), path.string(), JsonReadOptions{.allowComments = true});
  if (!root.is_object())
    fail("{}: not a JSON object (expected {{\"library\": ..., \"jobs\": [...]}})", path.string());
  for (auto it = root.begin(); it != root.end(); ++it)
    if (it.key() != "library" && it.key() != "defaults" && it.key() != "jobs")
      fail("{}: unknown top-level key \"{}\" (known: library, defaults, jobs)", path.string(), it.key());
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();

  BatchFile batch;
  const nlohmann::json library = root.value("library", nlohmann::json("library"));
  if (!library.is_string() || library.get<std::string>().empty())
    fail("{}: \"library\" must be a folder name", path.string());
  batch.library = (base / library.get<std::string>()).lexically_normal();

  nlohmann::json defaults = batchSettingDefaults();
  if (root.contains("defaults")) {
    if (!root.at("defaults").is_object()) fail("{}: \"defaults\" must be an object", path.string());
    mergeSettings(path, "defaults", root.at("defaults"), defaults);
  }
  if (!root.contains("jobs") || !root.at("jobs").is_array() || root.at("jobs").empty())
    fail("{}: \"jobs\" must be a non-empty array", path.string());

  std::set<std::string> names;
  int index = 0;
  for (const nlohmann::json& j : root.at("jobs")) {
    const std::string where = fmt::format("job {}", index++);
    if (!j.is_object()) fail("{}: {} is not an object", path.string(), where);
    BatchJob job;
    if (!j.contains("name") || !j["name"].is_string() || !safeName(j["name"].get<std::string>()))
      fail("{}: {}: \"name\" must be a file-name-safe string (letters, digits, _ - .)", path.string(), where);
    job.name = j["name"].get<std::string>();
    const std::string named = fmt::format("job \"{}\"", job.name);
    if (!names.insert(job.name).second) fail("{}: {}: the name is used twice", path.string(), named);
    const bool hasPreset = j.contains("preset"), hasInput = j.contains("input");
    if (hasPreset == hasInput) fail("{}: {}: give exactly one of \"preset\" or \"input\"", path.string(), named);
    if (hasPreset) {
      if (!j["preset"].is_string()) fail("{}: {}: \"preset\" must be a string", path.string(), named);
      job.preset = j["preset"].get<std::string>();
    } else {
      if (!j["input"].is_string()) fail("{}: {}: \"input\" must be a path", path.string(), named);
      job.input = (base / j["input"].get<std::string>()).lexically_normal();
      if (!std::filesystem::exists(job.input))
        fail("{}: {}: input {} does not exist", path.string(), named, job.input.string());
    }
    job.settings = defaults;
    mergeSettings(path, named, j, job.settings);
    // A direction file, like an input, is relative to the job file: workers
    // on a cluster start in other folders.
    const std::string dirs = job.settings["dirs"].get<std::string>();
    if (dirs != "ubo2003" && dirs != "ubo2014") {
      const std::filesystem::path file = (base / dirs).lexically_normal();
      if (!std::filesystem::is_regular_file(file))
        fail("{}: {}: \"dirs\": {} is neither ubo2003, ubo2014 nor a direction file", path.string(), named,
             file.string());
      job.settings["dirs"] = file.string();
    }
    job.spec = job.settings;
    job.spec["preset"] = job.preset;
    job.spec["input"] = job.input.string();
    batch.jobs.push_back(std::move(job));
  }
  return batch;
}

}  // namespace btf::app
