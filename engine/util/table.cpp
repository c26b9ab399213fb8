#include "engine/util/table.h"

#include "engine/util/atomic_file.h"
#include "engine/util/error.h"

#include <fmt/format.h>

#include <algorithm>

namespace btf {
namespace {

std::string shortText(const Table::Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) return *s;
  if (const auto* i = std::get_if<long long>(&cell)) return fmt::format("{}", *i);
  return fmt::format("{:.4g}", std::get<double>(cell));
}

std::string fullText(const Table::Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) {
    if (s->find_first_of(",\"\n") == std::string::npos) return *s;
    std::string quoted = "\"";
    for (char c : *s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  if (const auto* i = std::get_if<long long>(&cell)) return fmt::format("{}", *i);
  return fmt::format("{}", std::get<double>(cell));
}

}  // namespace

Table::Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void Table::addRow(std::vector<Cell> cells) {
  BTF_CHECK(cells.size() == columns_.size());
  rows_.push_back(std::move(cells));
}

std::string Table::toText() const {
  std::vector<std::size_t> width(columns_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    width[c] = columns_[c].size();
    for (const auto& row : rows_) width[c] = std::max(width[c], shortText(row[c]).size());
  }
  std::string out;
  auto line = [&](auto&& text) {
    for (std::size_t c = 0; c < columns_.size(); ++c) out += fmt::format("{:>{}}  ", text(c), width[c]);
    out.back() = '\n';
  };
  line([&](std::size_t c) { return columns_[c]; });
  line([&](std::size_t c) { return std::string(width[c], '-'); });
  for (const auto& row : rows_) line([&](std::size_t c) { return shortText(row[c]); });
  return out;
}

std::string Table::toCsv() const {
  std::string out;
  auto line = [&out](std::size_t count, auto&& text) {
    for (std::size_t c = 0; c < count; ++c) {
      if (c) out.push_back(',');
      out.append(text(c));
    }
    out.push_back('\n');
  };
  line(columns_.size(), [&](std::size_t c) { return fullText(columns_[c]); });
  for (const auto& row : rows_) line(row.size(), [&](std::size_t c) { return fullText(row[c]); });
  return out;
}

nlohmann::json Table::toJson() const {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : rows_) {
    nlohmann::json j;
    for (std::size_t c = 0; c < row.size(); ++c) std::visit([&](const auto& v) { j[columns_[c]] = v; }, row[c]);
    rows.push_back(j);
  }
  return rows;
}

void Table::write(const std::filesystem::path& stem) const {
  writeFileAtomically(stem.string() + ".csv", toCsv());
  writeFileAtomically(stem.string() + ".json", toJson().dump(2) + "\n");
}

}  // namespace btf
