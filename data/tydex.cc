#include "data/tydex.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "data/error.h"
#include "data/text.h"
#include "data/units.h"

namespace mcswift::data {

namespace {

struct CodeName {
  std::string_view code, name, description;
};
// The first code of a name is the one written. Codes of TYDEX 1.3 where the
// format has one (forces and moments in the W axis system, FXW ..., and in
// the wheel's C axis system, FX ..., which the campaign's reader rotates to
// W axes by the experiment's camber (data::ToRoadAxes), RUNTIME,
// INCLANGL, LONGVEL, SLIPANGL, MEASNUMB); the rest are mcswift's,
// documented in docs/tydex.md.
constexpr std::array<CodeName, 22> kCodes{{
    {"RUNTIME", "t", "Running time"},
    {"TRAVDIST", "x", "Travelled distance"},
    {"FXW", "fx", "Longitudinal force"},
    {"FX", "fxc", "Longitudinal force, C axes"},
    {"FYW", "fy", "Lateral force"},
    {"FY", "fyc", "Lateral force, C axes"},
    {"FZW", "fz", "Vertical force"},
    {"FZ", "fzc", "Vertical force, C axes"},
    {"MXW", "mx", "Overturning moment"},
    {"MX", "mxc", "Overturning moment, C axes"},
    {"MYW", "my", "Rolling resistance moment"},
    {"MY", "myc", "Rolling resistance moment, C axes"},
    {"MZW", "mz", "Aligning moment"},
    {"MZ", "mzc", "Aligning moment, C axes"},
    {"LOADRAD", "axle_height", "Axle height over the road"},
    {"TYREDEFL", "deflection", "Vertical tyre deflection"},
    {"POSITION", "position", "Circumferential position index"},
    {"INCLANGL", "camber", "Inclination angle"},
    {"EFFRAD", "re", "Effective rolling radius"},
    {"LONGVEL", "speed", "Longitudinal velocity"},
    {"SLIPANGL", "slip_angle", "Slip angle"},
    {"MEASNUMB", "measurement_number", "Measurement point number"},
}};

constexpr std::string_view kMissing = "NOTAVAIL";

// Blanks are what the >> of Tokens() skips, so that a line that trims to
// something always has a token.
constexpr const char* kBlanks = " \t\r\n\v\f";
std::string TrimBlanks(std::string_view s) { return data::Trim(s, kBlanks); }
std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}
std::string Join(const std::vector<std::string>& t, std::size_t b, std::size_t e) {
  std::string out;
  for (std::size_t i = b; i < e && i < t.size(); ++i) out += (i > b ? " " : "") + t[i];
  return out;
}
std::string Field(const std::string& line, std::size_t b, std::size_t e) {
  if (b >= line.size()) return "";
  return TrimBlanks(std::string_view(line).substr(b, e - b));
}

struct ChannelLine {
  std::string code, description, unit;
  double factor = 1.0, offset = 0.0;
};

// The numbers after a channel's unit: factor and up to two offsets.
bool Numbers(const std::vector<std::string>& t, std::size_t from, ChannelLine* c) {
  if (t.size() - from > 3) return false;
  double v[3] = {1.0, 0.0, 0.0};
  for (std::size_t i = from; i < t.size(); ++i) {
    const std::optional<double> x = ParseNumber(t[i]);
    if (!x || !std::isfinite(*x)) return false;
    v[i - from] = *x;
  }
  c->factor = v[0];
  c->offset = v[1] + v[2];
  return true;
}

// Fixed columns first (name 1-10, description 11-40, unit 41-50, numbers
// after); else blank-separated, the unit being the leftmost known unit symbol
// followed by one to three numbers only.
bool ParseChannelLine(const std::string& line, ChannelLine* c) {
  const std::string name = Field(line, 0, 10);
  if (line.size() > 50 && !name.empty() && name.find(' ') == std::string::npos) {
    const std::string unit = Field(line, 40, 50);
    const std::vector<std::string> nums = Tokens(line.substr(50));
    if (LookUpUnit(unit) && !nums.empty() && Numbers(nums, 0, c)) {
      c->code = name;
      c->description = Field(line, 10, 40);
      c->unit = unit;
      return true;
    }
  }
  const std::vector<std::string> t = Tokens(line);
  for (std::size_t u = 1; u + 1 < t.size(); ++u) {
    // A numeric unit ("1") only with all three numbers after it, so that a
    // misspelt unit before "1 0 0" is an error, not unit "1" with factor 0.
    const bool numeric = ParseNumber(t[u]).has_value();
    if (!LookUpUnit(t[u]) || (numeric && t.size() - u - 1 != 3) || !Numbers(t, u + 1, c)) continue;
    c->code = t[0];
    c->description = Join(t, 1, u);
    c->unit = t[u];
    return true;
  }
  return false;
}

// Header and constant lines: fixed columns when the line is long enough,
// else name first and value last.
TydexEntry ParseEntry(const std::string& line, int line_no, bool with_unit) {
  TydexEntry e;
  e.line = line_no;
  const std::string name = Field(line, 0, 10);
  const std::size_t value_col = with_unit ? 50 : 40;
  if (line.size() > value_col && !name.empty() && name.find(' ') == std::string::npos) {
    e.name = name;
    e.description = Field(line, 10, 40);
    if (with_unit) e.unit = Field(line, 40, 50);
    e.value = Field(line, value_col, line.size());
    return e;
  }
  const std::vector<std::string> t = Tokens(line);
  e.name = t.empty() ? "" : t[0];
  if (t.size() >= 2) e.value = t.back();
  std::size_t desc_end = t.size() >= 2 ? t.size() - 1 : t.size();
  if (with_unit && t.size() >= 3 && LookUpUnit(t[t.size() - 2])) {
    e.unit = t[t.size() - 2];
    --desc_end;
  }
  e.description = Join(t, std::min<std::size_t>(1, t.size()), std::max<std::size_t>(1, desc_end));
  return e;
}

std::string Pad(std::string s, std::size_t width) {
  if (s.size() >= width) s = s.substr(0, width - 1);
  s.resize(width, ' ');
  return s;
}

}  // namespace

std::string_view ChannelForCode(std::string_view code) {
  const std::string u = Upper(std::string(code));
  for (const CodeName& c : kCodes)
    if (c.code == u) return c.name;
  return {};
}

std::string_view CodeForChannel(std::string_view name) {
  for (const CodeName& c : kCodes)
    if (c.name == name) return c.code;
  return {};
}

TydexData ParseTydex(const std::string& text, const std::string& path, const ReadOptions& options) {
  std::istringstream in(text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? text.substr(3) : text);
  return ParseTydex(in, path, options);
}

// Two passes over the data block: the first checks the rows' lengths and
// finds the channels that are NOTAVAIL in every row (left out), the second
// converts the rows; nothing but the kept values is held.
TydexData ParseTydex(std::istream& in, const std::string& path, const ReadOptions& options) {
  TydexData out;
  enum class Block { none, header, comments, constants, channels, data, end, other };
  Block block = Block::none;
  bool seen_channels = false, seen_data = false;
  std::vector<ChannelLine> channels;
  std::vector<int> channel_lines;
  std::vector<bool> present;  // a value other than NOTAVAIL in some row
  std::size_t rows = 0;
  std::streampos data_start;
  int data_line = 0;

  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = TrimBlanks(line);
    if (trimmed.rfind("**", 0) == 0) {
      const std::string name = Upper(TrimBlanks(trimmed.substr(2)));
      if (name == "HEADER") block = Block::header;
      else if (name == "COMMENTS") block = Block::comments;
      else if (name == "CONSTANTS") block = Block::constants;
      else if (name == "MEASURCHANNELS") {
        if (seen_channels) Fail(path, line_no, "**MEASURCHANNELS", "", "second channel block");
        block = Block::channels;
        seen_channels = true;
      } else if (name == "MEASURDATA") {
        if (!seen_channels)
          Fail(path, line_no, "**MEASURDATA", "", "data block before **MEASURCHANNELS");
        if (seen_data) Fail(path, line_no, "**MEASURDATA", "", "second data block");
        block = Block::data;
        seen_data = true;
        data_start = in.tellg();
        data_line = line_no;
        present.assign(channels.size(), false);
      } else if (name == "END") block = Block::end;
      else block = Block::other;
      continue;
    }
    if (trimmed.empty() && block != Block::comments) continue;
    switch (block) {
      case Block::none:
        Fail(path, line_no, "", trimmed.substr(0, 40), "text before the first ** block");
      case Block::header:
        out.header.push_back(ParseEntry(line, line_no, false));
        break;
      case Block::comments:
        out.comments.push_back(line);
        break;
      case Block::constants:
        out.constants.push_back(ParseEntry(line, line_no, true));
        break;
      case Block::channels: {
        ChannelLine c;
        if (!ParseChannelLine(line, &c))
          Fail(path, line_no, Tokens(line).front(), trimmed.substr(0, 60),
               "a channel line needs name, description, a known unit and a conversion factor");
        channels.push_back(c);
        channel_lines.push_back(line_no);
        break;
      }
      case Block::data: {
        const std::vector<std::string> cells = Tokens(line);
        if (cells.size() != channels.size())
          Fail(path, line_no, "", "",
               "row has " + std::to_string(cells.size()) + " values, **MEASURCHANNELS declares " +
                   std::to_string(channels.size()));
        for (std::size_t c = 0; c < cells.size(); ++c) present[c] = present[c] || cells[c] != kMissing;
        ++rows;
        break;
      }
      case Block::end:
        Fail(path, line_no, "**END", trimmed.substr(0, 40), "text after **END");
      case Block::other:
        break;
    }
  }
  if (!seen_channels) Fail(path, 0, "**MEASURCHANNELS", "", "block missing");
  if (!seen_data) Fail(path, 0, "**MEASURDATA", "", "block missing");
  if (channels.empty()) Fail(path, 0, "**MEASURCHANNELS", "", "no channels declared");

  // Channels that are NOTAVAIL in every row are left out.
  ChannelTableBuilder builder(path, options);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (!present[c] && rows > 0) continue;
    const std::string_view mapped = ChannelForCode(channels[c].code);
    const std::string name = mapped.empty() ? Lower(channels[c].code) : std::string(mapped);
    builder.AddColumn(name, channels[c].unit, channel_lines[c], channels[c].factor,
                      channels[c].offset);
  }
  in.clear();
  if (rows > 0) in.seekg(data_start);
  if (!in) Fail(path, data_line, "**MEASURDATA", "", "cannot read the data block again (not a seekable file)");
  line_no = data_line;
  std::vector<std::string> kept;
  for (std::size_t r = 0; r < rows && std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (TrimBlanks(line).empty()) continue;
    const std::vector<std::string> cells = Tokens(line);
    kept.clear();
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (present[c]) kept.push_back(cells[c]);
    builder.AddRow(kept, line_no, kMissing);
    ++r;
  }
  out.channels = builder.Finish();
  return out;
}

TydexData ReadTydex(const std::string& path, const ReadOptions& options) {
  std::ifstream in = OpenInputFile(path, "TYDEX file");
  return ParseTydex(in, path, options);
}

std::string FormatTydex(const TydexMeta& meta, const std::vector<std::string>& names,
                        const std::vector<std::string>& units,
                        const std::vector<std::vector<double>>& columns_si) {
  std::string out = "**HEADER\n";
  const auto header = [&](const std::string& n, const std::string& d, const std::string& v) {
    out += Pad(n, 10) + Pad(d, 30) + v + "\n";
  };
  header("RELEASE", "Release of TYDEX-Format", "1.3");
  header("MEASID", "Measurement ID", meta.measid);
  header("SUPPLIER", "Data supplier", meta.supplier);
  out += "**COMMENTS\n";
  for (const std::string& c : meta.comments) out += c + "\n";
  out += "**CONSTANTS\n";
  for (const TydexEntry& c : meta.constants)
    out += Pad(c.name, 10) + Pad(c.description, 30) + Pad(c.unit, 10) + c.value + "\n";
  out += "**MEASURCHANNELS\n";
  std::vector<double> factor;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string_view code = CodeForChannel(names[c]);
    if (code.empty()) throw std::logic_error("FormatTydex: no TYDEX code for " + names[c]);
    const std::optional<Unit> u = LookUpUnit(units[c]);
    if (!u) throw std::logic_error("FormatTydex: unknown unit " + units[c]);
    factor.push_back(1.0 / u->to_si);
    std::string_view desc;
    for (const CodeName& k : kCodes)
      if (k.code == code) desc = k.description;
    out += Pad(std::string(code), 10) + Pad(std::string(desc), 30) + Pad(units[c], 10) + "1 0 0\n";
  }
  out += "**MEASURDATA\n" + FormatRows(columns_si, factor, ' ') + "**END\n";
  return out;
}

ChannelTable ReadChannelFile(const std::string& path, const ReadOptions& options) {
  const std::string ext = path.size() >= 4 ? Lower(path.substr(path.size() - 4)) : "";
  if (ext == ".tdx") return ReadTydex(path, options).channels;
  return ReadChannelCsv(path, options);
}

}  // namespace mcswift::data
