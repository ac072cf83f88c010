#include "data/channels.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "data/error.h"
#include "data/text.h"
#include "model/axes.h"

namespace mcswift::data {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

constexpr std::array<ChannelSpec, 21> kChannels{{
    {"t", Dimension::time, 0.0, 1e6},
    {"x", Dimension::length, -100.0, 100.0},
    {"fx", Dimension::force, -1e5, 1e5},
    {"fy", Dimension::force, -1e5, 1e5},
    {"fz", Dimension::force, -200.0, 1e5},
    {"mx", Dimension::moment, -1e4, 1e4},
    {"my", Dimension::moment, -1e4, 1e4},
    {"mz", Dimension::moment, -1e4, 1e4},
    {"fxc", Dimension::force, -1e5, 1e5},  // C axes (the wheel's; ToRoadAxes)
    {"fyc", Dimension::force, -1e5, 1e5},
    {"fzc", Dimension::force, -1e5, 1e5},  // the range of W's fz and fy: at camber either may be either
    {"mxc", Dimension::moment, -1e4, 1e4},
    {"myc", Dimension::moment, -1e4, 1e4},
    {"mzc", Dimension::moment, -1e4, 1e4},
    {"axle_height", Dimension::length, 1e-3, 2.0},
    {"deflection", Dimension::length, -0.05, 0.5},
    {"position", Dimension::dimensionless, 0.0, 1e3},
    {"camber", Dimension::angle, -90.0 * kDeg, 90.0 * kDeg},
    {"re", Dimension::length, 1e-3, 2.0},
    {"speed", Dimension::speed, 0.0, 200.0},
    {"slip_angle", Dimension::angle, -90.0 * kDeg, 90.0 * kDeg},
}};

// The cells of one CSV line, trimmed, into `out` (reused from row to row:
// a row costs no allocation once the cells have grown to their size).
void SplitComma(const std::string& line, std::vector<std::string>& out) {
  std::size_t n = 0, begin = 0;
  for (;;) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    if (n == out.size()) out.emplace_back();
    std::string_view cell(line.data() + begin, end - begin);
    const auto b = cell.find_first_not_of(" \t\r");
    cell = b == std::string_view::npos ? std::string_view() : cell.substr(b, cell.find_last_not_of(" \t\r") - b + 1);
    out[n++].assign(cell.data(), cell.size());
    if (end == line.size()) break;
    begin = end + 1;
  }
  out.resize(n);
}

}  // namespace

const ChannelSpec* LookUpChannel(std::string_view name) {
  for (const auto& c : kChannels)
    if (c.name == name) return &c;
  return nullptr;
}

const std::vector<double>& ChannelTable::Get(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) Fail(file, 0, name, "", "channel missing");
  return it->second;
}

ChannelTableBuilder::ChannelTableBuilder(std::string file, ReadOptions options)
    : options_(std::move(options)) {
  table_.file = std::move(file);
}

void ChannelTableBuilder::AddColumn(const std::string& name, const std::string& unit, int line,
                                    double factor, double offset) {
  const std::string& path = table_.file;
  if (name.empty()) Fail(path, line, "", unit, "channel has no name");
  if (table_.values.count(name)) Fail(path, line, name, "", "duplicated channel");
  const std::optional<Unit> u = LookUpUnit(unit);
  if (!u) Fail(path, line, name, unit, "unknown unit");
  const ChannelSpec* spec = LookUpChannel(name);
  if (spec && spec->dimension != u->dimension)
    Fail(path, line, name, unit,
         "unit is a " + std::string(DimensionName(u->dimension)) + ", channel '" + name +
             "' needs a " + std::string(DimensionName(spec->dimension)));
  if (!std::isfinite(factor) || factor == 0.0 || !std::isfinite(offset))
    Fail(path, line, name, std::to_string(factor), "conversion factor must be finite and non-zero");
  table_.names.push_back(name);
  columns_.push_back({factor * u->to_si, offset * u->to_si, spec, &table_.values[name]});
  row_.resize(columns_.size());
}

void ChannelTableBuilder::AddRow(const std::vector<std::string>& cells, int line,
                                 std::string_view missing) {
  const std::string& path = table_.file;
  if (cells.size() != columns_.size())
    Fail(path, line, "", "",
         "row has " + std::to_string(cells.size()) + " values, the file declares " +
             std::to_string(columns_.size()) + " channels" +
             (cells.size() > columns_.size() ? " (decimal commas? mcswift reads '.' decimals)" : ""));
  std::string bad;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::optional<double> v = ParseNumber(cells[c]);
    const bool nan_text = cells[c] == "nan" || cells[c] == "NaN" || cells[c] == "NAN" ||
                          (!missing.empty() && cells[c] == missing);
    if (!v && !nan_text) Fail(path, line, table_.names[c], cells[c], "not a number");
    row_[c] = v ? *v * columns_[c].scale + columns_[c].offset : std::nan("");
    if (!bad.empty()) continue;
    const ChannelSpec* spec = columns_[c].spec;
    if (!std::isfinite(row_[c])) {
      bad = Where(path, line, table_.names[c], cells[c], "not a finite number");
    } else if (spec && (row_[c] < spec->lo || row_[c] > spec->hi)) {
      bad = Where(path, line, table_.names[c], cells[c], "outside the physical range");
    }
  }
  if (!bad.empty()) {
    if (!options_.drop_bad_rows) throw InputError(bad + " (use --drop-bad-rows to drop such rows)");
    if (options_.warn) options_.warn("warning: dropped row: " + bad);
    return;
  }
  for (std::size_t c = 0; c < cells.size(); ++c) columns_[c].values->push_back(row_[c]);
  table_.lines.push_back(line);
}

ChannelTable ChannelTableBuilder::Finish() {
  if (table_.rows() == 0) Fail(table_.file, 0, "", "", "channel file has no data rows");
  // The columns grew by doubling: up to half of each is unused.
  for (auto& [name, column] : table_.values) column.shrink_to_fit();
  table_.lines.shrink_to_fit();
  return std::move(table_);
}

ChannelTable ReadChannelCsv(const std::string& path, const ReadOptions& options) {
  std::ifstream in = OpenInputFile(path, "channel file");
  return ParseChannelCsv(in, path, options);
}

ChannelTable ParseChannelCsv(const std::string& text, const std::string& path,
                             const ReadOptions& options) {
  std::istringstream in(text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text);
  return ParseChannelCsv(in, path, options);
}

ChannelTable ParseChannelCsv(std::istream& in, const std::string& path, const ReadOptions& options) {
  ChannelTableBuilder builder(path, options);

  std::string line;
  int line_no = 0;
  // Header: the first non-empty line.
  while (std::getline(in, line)) {
    ++line_no;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) Fail(path, 0, "", "", "empty channel file (no header row)");
  // A spreadsheet's other CSV dialects, named rather than read as one column.
  for (const auto& [sep, name] : {std::pair<char, const char*>{';', "';'"}, {'\t', "tabs"}})
    if (line.find(sep) != std::string::npos && line.find(',') == std::string::npos)
      Fail(path, line_no, "", "",
           std::string("this file uses ") + name +
               " to separate its columns: mcswift reads ',' CSV with '.' decimals (name[unit],name[unit],...)");
  std::vector<std::string> cells;
  SplitComma(line, cells);
  for (const std::string& col : cells) {
    const auto open = col.find('[');
    const auto close = col.rfind(']');
    if (open == std::string::npos || close == std::string::npos || close < open ||
        close + 1 != col.size())
      Fail(path, line_no, col, "", "column header must be name[unit]");
    builder.AddColumn(Trim(col.substr(0, open)), Trim(col.substr(open + 1, close - open - 1)),
                      line_no);
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    SplitComma(line, cells);
    builder.AddRow(cells, line_no);
  }
  return builder.Finish();
}

void ToRoadAxes(ChannelTable& t, std::optional<double> camber) {
  const auto rename = [&t](const std::string& from, const std::string& to) {
    t.values[to] = std::move(t.values.at(from));
    t.values.erase(from);
    for (std::string& n : t.names)
      if (n == from) n = to;
  };
  for (const char* q : {"fx", "fy", "fz", "mx", "my", "mz"}) {
    const std::string w = q, c = w + "c";
    if (t.Has(w) && t.Has(c))
      Fail(t.file, 0, c, "", "channel given in both W and C axes ('" + w + "' and '" + c + "'): keep one");
  }
  for (const char* q : {"fx", "mx"})
    if (t.Has(std::string(q) + "c")) rename(std::string(q) + "c", q);
  for (const auto& [y, z] : {std::pair<std::string, std::string>{"fy", "fz"}, {"my", "mz"}}) {
    const std::string yc = y + "c", zc = z + "c";
    if (!t.Has(yc) && !t.Has(zc)) continue;
    const std::string& given = t.Has(yc) ? yc : zc;
    if (!camber)
      Fail(t.file, 0, given, "",
           "a C-axis channel needs the experiment's camber to be rotated to W axes, and this experiment has none");
    if (*camber == 0) {
      if (t.Has(yc)) rename(yc, y);
      if (t.Has(zc)) rename(zc, z);
      continue;
    }
    if (!t.Has(yc) || !t.Has(zc)) {
      const std::string& missing = t.Has(yc) ? zc : yc;
      char deg[32];
      std::snprintf(deg, sizeof deg, "%.6g", *camber / kDeg);
      Fail(t.file, 0, given, "",
           "a C-axis channel at camber " + std::string(deg) + " deg is rotated to W axes with its pair, and '" +
               missing + "' is missing");
    }
    std::vector<double>& vy = t.values.at(yc);
    std::vector<double>& vz = t.values.at(zc);
    for (std::size_t i = 0; i < vy.size(); ++i) {
      const model::YZ<double> r = model::RoadFromWheel(vy[i], vz[i], *camber);
      vy[i] = r.y, vz[i] = r.z;
    }
    rename(yc, y);
    rename(zc, z);
  }
}

std::string FormatRows(const std::vector<std::vector<double>>& columns_si,
                       const std::vector<double>& factor, char separator) {
  std::string out;
  const std::size_t n = columns_si.empty() ? 0 : columns_si[0].size();
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < columns_si.size(); ++c) {
      if (c) out += separator;
      out += ShortestNumber(columns_si[c][r] * factor[c]);
    }
    out += "\n";
  }
  return out;
}

std::string FormatChannelCsv(const std::vector<std::string>& names,
                             const std::vector<std::string>& units,
                             const std::vector<std::vector<double>>& columns_si) {
  std::string out;
  std::vector<double> factor;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::optional<Unit> u = LookUpUnit(units[c]);
    if (!u) throw std::logic_error("FormatChannelCsv: unknown unit " + units[c]);
    factor.push_back(1.0 / u->to_si);
    out += (c ? "," : "") + names[c] + "[" + units[c] + "]";
  }
  out += "\n";
  return out + FormatRows(columns_si, factor, ',');
}

}  // namespace mcswift::data
