#include "data/tir.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "data/error.h"
#include "data/text.h"
#include "data/units.h"

namespace mcswift::data {

namespace {

bool Space(char c) { return c == ' ' || c == '\t'; }

std::string Unquote(std::string v) {
  if (v.size() >= 2 && (v.front() == '\'' || v.front() == '"') && v.back() == v.front())
    return v.substr(1, v.size() - 2);
  return v;
}

// Dimension of a key as exponents of length, force, angle, mass, time,
// pressure, from the SI unit data/tir_keys.def declares ("N s/m", "kg m^2").
struct Dim {
  int L = 0, F = 0, A = 0, M = 0, T = 0, P = 0;
};
Dim DimOf(std::string_view unit) {
  Dim d;
  if (unit == "-") return d;
  int sign = 1;  // -1 after the '/'
  std::size_t i = 0;
  while (i < unit.size()) {
    if (unit[i] == ' ') { ++i; continue; }
    if (unit[i] == '/') { sign = -1, ++i; continue; }
    std::size_t j = unit.find_first_of(" /", i);
    if (j == std::string_view::npos) j = unit.size();
    std::string_view token = unit.substr(i, j - i);
    int power = 1;
    if (const std::size_t caret = token.find('^'); caret != std::string_view::npos) {
      power = std::stoi(std::string(token.substr(caret + 1)));
      token = token.substr(0, caret);
    }
    const int e = sign * power;
    if (token == "m") d.L += e;
    else if (token == "N") d.F += e;
    else if (token == "rad") d.A += e;
    else if (token == "kg") d.M += e;
    else if (token == "s") d.T += e;
    else if (token == "Hz") d.T -= e;
    else if (token == "Pa") d.P += e;
    else throw std::logic_error("data/tir_keys.def: unit '" + std::string(unit) + "' is not m, N, rad, kg, s, Hz, Pa");
    i = j;
  }
  return d;
}

enum class Sign { any, positive, non_negative };
struct KeySpec {
  Dim dim;
  Sign sign;
};
const std::map<std::string, KeySpec>& KeySpecs() {
  static const std::map<std::string, KeySpec> specs{
#define MCSWIFT_TIR_KEY(key, unit, sign) {#key, {DimOf(unit), Sign::sign}},
#include "data/tir_keys.def"
#undef MCSWIFT_TIR_KEY
  };
  return specs;
}

// The Magic Formula's coefficients (PCX1, QSZ4, RBY1, SSZ2, PPX1, ...) and
// scaling factors (LFZO, LKYC, ...): dimensionless numbers.
bool MagicFormulaCoefficient(const std::string& key) {
  const auto upper = [](char c) { return c >= 'A' && c <= 'Z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (key.size() >= 4 && std::string("PQRS").find(key[0]) != std::string::npos && upper(key[1]) && upper(key[2]) &&
      std::all_of(key.begin() + 3, key.end(), digit))
    return true;
  return key.size() >= 2 && key[0] == 'L' && std::all_of(key.begin() + 1, key.end(), upper);
}

// Keys whose numbers mcswift knows how to read.
bool KnownKey(const std::string& key) { return KeySpecs().count(key) || MagicFormulaCoefficient(key); }

std::optional<double> UnitFactor(const std::string& quantity, const std::string& unit_text) {
  const std::string u = Lower(Unquote(unit_text));
  static const std::map<std::string, std::map<std::string, double>> table{
      {"LENGTH", {{"meter", 1}, {"metre", 1}, {"m", 1}, {"mm", 1e-3}, {"millimeter", 1e-3},
                  {"millimetre", 1e-3}, {"cm", 1e-2}, {"centimeter", 1e-2}, {"km", 1e3},
                  {"inch", 0.0254}, {"in", 0.0254}, {"foot", 0.3048}}},
      {"FORCE", {{"newton", 1}, {"n", 1}, {"kn", 1e3}, {"kilonewton", 1e3}, {"lbf", 4.4482216152605},
                 {"pound_force", 4.4482216152605}}},
      {"ANGLE", {{"radians", 1}, {"radian", 1}, {"rad", 1}, {"degrees", 3.14159265358979323846 / 180},
                 {"degree", 3.14159265358979323846 / 180}, {"deg", 3.14159265358979323846 / 180}}},
      {"MASS", {{"kg", 1}, {"kilogram", 1}, {"gram", 1e-3}, {"g", 1e-3}, {"pound_mass", 0.45359237}}},
      {"TIME", {{"second", 1}, {"sec", 1}, {"s", 1}, {"millisecond", 1e-3}, {"ms", 1e-3}}},
      {"PRESSURE", {{"pascal", 1}, {"pa", 1}, {"kpa", 1e3}, {"bar", 1e5}, {"mpa", 1e6},
                    {"psi", 6894.757293168}}},
  };
  auto q = table.find(quantity);
  if (q == table.end()) return std::nullopt;
  auto f = q->second.find(u);
  if (f == q->second.end()) return std::nullopt;
  return f->second;
}

// Gives a line that ends the file without a line break (or with a lone CR)
// one, before a line is added after it.
void Terminate(TirLine& l, const std::string& eol) {
  if (l.eol.empty() || l.eol == "\r") l.eol = eol;
}

// Position of a section in the MF-Swift 6.2 layout; sections it does not
// have (MC_EXTENSIONS, a vendor's own) rank after all of them.
int SectionRank(const std::string& section) {
  static const std::array<const char*, 21> kLayout{
      "MDI_HEADER", "UNITS", "MODEL", "DIMENSION", "OPERATING_CONDITIONS", "INERTIA",
      "VERTICAL", "STRUCTURAL", "CONTACT_PATCH", "INFLATION_PRESSURE_RANGE",
      "VERTICAL_FORCE_RANGE", "LONG_SLIP_RANGE", "SLIP_ANGLE_RANGE", "INCLINATION_ANGLE_RANGE",
      "SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "OVERTURNING_COEFFICIENTS",
      "LATERAL_COEFFICIENTS", "ROLLING_COEFFICIENTS", "ALIGNING_COEFFICIENTS",
      "TURNSLIP_COEFFICIENTS"};
  for (std::size_t i = 0; i < kLayout.size(); ++i)
    if (section == kLayout[i]) return static_cast<int>(i);
  return static_cast<int>(kLayout.size());
}

// The shortest decimal text in the file's units that reads back to exactly
// the SI value (e.g. 0.301 m in a millimetre file is "301", not
// "300.99999999999994"); the shortest round-trip text of si/factor otherwise.
std::string FileText(double si, double factor) {
  if (factor == 1.0) return ShortestNumber(si);
  char buf[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, si / factor);
    const std::optional<double> back = ParseNumber(buf);
    if (back && *back * factor == si) return buf;
  }
  return ShortestNumber(si / factor);
}

}  // namespace

namespace {

// The cells of a table row (numbers separated by blanks, tabs or commas,
// up to a $ or ! comment); nullopt when a cell is not a number.
std::optional<std::vector<double>> RowNumbers(const std::string& raw, std::size_t b) {
  std::string text = raw.substr(b, raw.find_first_of("$!", b) - b);
  std::replace(text.begin(), text.end(), ',', ' ');
  std::istringstream in(text);
  std::vector<double> cells;
  std::string token;
  while (in >> token) {
    const std::optional<double> v = ParseNumber(token);
    if (!v) return std::nullopt;
    cells.push_back(*v);
  }
  return cells;
}

// A row of a table: a {column names} header, or numbers.
bool TableRow(const std::string& raw, std::size_t b) {
  if (raw[b] == '{') return true;
  const std::optional<std::vector<double>> cells = RowNumbers(raw, b);
  return cells && !cells->empty();
}

constexpr std::size_t kMaxLine = 64 * 1024;

}  // namespace

TirFile TirFile::Parse(const std::string& text, const std::string& path) {
  TirFile f;
  f.path_ = path;
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    Fail(path, 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n')),
         "", "", "binary data (a NUL byte): not a property file");
  std::string section;
  std::map<std::string, int> seen;  // "SECTION/KEY" -> line
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    TirLine l;
    l.line_no = ++line_no;
    if (nl == std::string::npos) {
      l.raw = text.substr(pos);
      pos = text.size();
    } else {
      l.raw = text.substr(pos, nl - pos);
      l.eol = "\n";
      pos = nl + 1;
    }
    if (l.raw.size() > kMaxLine)
      Fail(path, l.line_no, "", l.raw.substr(0, 40) + "...",
           "line of " + std::to_string(l.raw.size()) + " bytes (at most 64 KiB): not a property file");
    if (!l.raw.empty() && l.raw.back() == '\r') {
      l.raw.pop_back();
      l.eol = "\r" + l.eol;
    }
    std::size_t b = 0;
    while (b < l.raw.size() && Space(l.raw[b])) ++b;
    if (b == l.raw.size()) {
      l.kind = TirLine::Kind::blank;
    } else if (l.raw[b] == '$' || l.raw[b] == '!' || l.raw[b] == '#') {
      l.kind = TirLine::Kind::comment;
    } else if (l.raw[b] == '[') {
      const std::size_t close = l.raw.find(']', b);
      if (close == std::string::npos)
        Fail(path, l.line_no, "", l.raw, "unterminated section header");
      section = Upper(l.raw.substr(b + 1, close - b - 1));
      l.kind = TirLine::Kind::section;
      l.section = section;
    } else if (l.raw.find('=', b) == std::string::npos && TableRow(l.raw, b)) {
      l.kind = TirLine::Kind::table;
      l.section = section;
    } else {
      // KEY = value [$ comment]; '$' or '!' inside quotes is not a comment.
      const std::size_t eq = l.raw.find('=', b);
      if (eq == std::string::npos)
        Fail(path, l.line_no, "", l.raw, "line without '=' outside a comment (not an entry, a section or a table row)");
      std::size_t ke = eq;
      while (ke > b && Space(l.raw[ke - 1])) --ke;
      l.key = Upper(l.raw.substr(b, ke - b));
      if (l.key.empty()) Fail(path, l.line_no, "", l.raw, "entry without a key");
      if (section.empty()) Fail(path, l.line_no, l.key, "", "key outside any section");
      std::size_t vb = eq + 1;
      while (vb < l.raw.size() && Space(l.raw[vb])) ++vb;
      std::size_t ve = vb;
      char quote = 0;
      while (ve < l.raw.size()) {
        const char c = l.raw[ve];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '\'' || c == '"') {
          quote = c;
        } else if (c == '$' || c == '!') {
          break;
        }
        ++ve;
      }
      while (ve > vb && Space(l.raw[ve - 1])) --ve;
      l.kind = TirLine::Kind::entry;
      l.section = section;
      l.value_begin = vb;
      l.value_end = ve;
      const std::string value = l.raw.substr(vb, ve - vb);
      const auto [at, first] = seen.emplace(section + "/" + l.key, l.line_no);
      if (!first) {
        f.warnings_.push_back(Where(path, l.line_no, l.key, value,
                                    "given twice in [" + section + "] (line " + std::to_string(at->second) +
                                        " too): this last one is used, as line-by-line readers assign"));
        at->second = l.line_no;
      }
      if (section != "UNITS" && section != "MDI_HEADER" && KnownKey(l.key) &&
          !value.empty() && !ParseNumber(value))
        f.warnings_.push_back(
            Where(path, l.line_no, l.key, value, "not a number: kept as written, not read by mcswift"));
      if (l.key == "FITTYP" && !value.empty()) {
        const std::optional<double> v = ParseNumber(value);
        const std::set<double> known{5, 6, 21, 52, 61, 62};
        if (!v || !known.count(*v))
          Fail(path, l.line_no, l.key, value,
               "unknown Magic Formula version (FITTYP 5, 6, 21, 52, 61 or 62)");
      }
    }
    f.lines_.push_back(std::move(l));
  }
  // Units must be known for the conversions to be right.
  for (const TirLine& l : f.lines_)
    if (l.kind == TirLine::Kind::entry && l.section == "UNITS" &&
        !UnitFactor(l.key, l.raw.substr(l.value_begin, l.value_end - l.value_begin)) &&
        (l.key == "LENGTH" || l.key == "FORCE" || l.key == "ANGLE" || l.key == "MASS" ||
         l.key == "TIME" || l.key == "PRESSURE"))
      Fail(path, l.line_no, l.key, l.raw.substr(l.value_begin, l.value_end - l.value_begin),
           "unknown unit in [UNITS]");
  return f;
}

TirFile TirFile::Read(const std::string& path) {
  return Parse(ReadFileText(path, "property file"), path);
}

std::string TirFile::Serialize() const {
  std::string out;
  for (const TirLine& l : lines_) out += l.raw + l.eol;
  return out;
}

int TirFile::Find(const std::string& section, const std::string& key) const {
  // The last of a key given twice (Parse warns): what line-by-line readers use.
  const std::string s = Upper(section), k = Upper(key);
  for (std::size_t i = lines_.size(); i-- > 0;)
    if (lines_[i].kind == TirLine::Kind::entry && lines_[i].section == s && lines_[i].key == k)
      return static_cast<int>(i);
  return -1;
}

bool TirFile::Has(const std::string& section, const std::string& key) const {
  return Find(section, key) >= 0;
}

std::optional<std::string> TirFile::Text(const std::string& section, const std::string& key) const {
  const int i = Find(section, key);
  if (i < 0) return std::nullopt;
  const TirLine& l = lines_[static_cast<std::size_t>(i)];
  return l.raw.substr(l.value_begin, l.value_end - l.value_begin);
}

double TirFile::ToSiFactor(const std::string& key) const {
  auto it = KeySpecs().find(Upper(key));
  if (it == KeySpecs().end()) return 1.0;
  const Dim d = it->second.dim;
  return std::pow(UnitToSi("LENGTH"), d.L) * std::pow(UnitToSi("FORCE"), d.F) *
         std::pow(UnitToSi("ANGLE"), d.A) * std::pow(UnitToSi("MASS"), d.M) *
         std::pow(UnitToSi("TIME"), d.T) * std::pow(UnitToSi("PRESSURE"), d.P);
}

std::optional<double> TirFile::Si(const std::string& section, const std::string& key) const {
  const std::optional<std::string> t = Text(section, key);
  if (!t) return std::nullopt;
  const std::optional<double> v = ParseNumber(*t);
  if (!v) return std::nullopt;
  return *v * ToSiFactor(key);
}

std::vector<std::vector<double>> TirFile::TableRows(const std::string& section) const {
  std::vector<std::vector<double>> rows;
  const std::string s = Upper(section);
  for (const TirLine& l : lines_) {
    if (l.kind != TirLine::Kind::table || l.section != s) continue;
    const std::size_t b = l.raw.find_first_not_of(" \t");
    if (l.raw[b] == '{') continue;  // the header
    if (std::optional<std::vector<double>> cells = RowNumbers(l.raw, b)) rows.push_back(std::move(*cells));
  }
  return rows;
}

double TirFile::UnitToSi(const std::string& quantity) const {
  const std::optional<std::string> t = Text("UNITS", quantity);
  return t ? UnitFactor(Upper(quantity), *t).value_or(1.0) : 1.0;
}

std::map<std::string, double> TirFile::SiNumbers() const {
  std::map<std::string, double> out;
  for (const TirLine& l : lines_)
    if (l.kind == TirLine::Kind::entry && !out.count(l.key))
      if (const std::optional<double> v = Si(l.section, l.key)) out[l.key] = *v;
  return out;
}

std::string TirFile::DefaultEol() const {
  for (const TirLine& l : lines_)
    if (l.eol == "\n" || l.eol == "\r\n") return l.eol;
  for (const TirLine& l : lines_)
    if (l.eol == "\r") return "\r\n";  // a last line ending in a lone CR
  return "\n";
}

void TirFile::SetSi(const std::string& section, const std::string& key, double si,
                    const std::string& comment) {
  const double factor = ToSiFactor(key);
  const double in_file = si / factor;
  const int i = Find(section, key);
  if (i >= 0) {
    TirLine& l = lines_[static_cast<std::size_t>(i)];
    const std::string old = l.raw.substr(l.value_begin, l.value_end - l.value_begin);
    const std::optional<double> v = ParseNumber(old);
    // Unchanged, up to the round-off of a conversion there and back (Q_FZ2
    // through c_z1, VERTICAL_STIFFNESS through c_z0 = sqrt(Cz^2 - 4 c_z1
    // Fz0), whose subtraction can cost a few digits of the last ones; a
    // length through metres): the line keeps its bytes. 1e-13 is below the
    // 15 significant digits any file carries, and below any fitted change.
    constexpr double kUnchanged = 1e-13;
    if (v && (*v == in_file || *v * factor == si || std::abs(*v - in_file) <= kUnchanged * std::abs(*v))) return;
    const std::string text = FileText(si, factor);
    // Keep a trailing comment where it was when the new text fits in the
    // value's field plus the blanks after it.
    std::size_t field_end = l.value_end;
    while (field_end < l.raw.size() && Space(l.raw[field_end])) ++field_end;
    const bool has_tail = field_end < l.raw.size();
    std::string replacement = text;
    if (has_tail) {
      const std::size_t width = field_end - l.value_begin;
      if (replacement.size() + 1 <= width) replacement.resize(width, ' ');
      else replacement += ' ';
    }
    l.raw = l.raw.substr(0, l.value_begin) + replacement + l.raw.substr(has_tail ? field_end : l.value_end);
    l.value_end = l.value_begin + text.size();
    return;
  }
  // Append after the last line of the section, creating it if needed.
  const std::string s = Upper(section);
  int last = -1;
  bool in = false;
  for (std::size_t k = 0; k < lines_.size(); ++k) {
    if (lines_[k].kind == TirLine::Kind::section) in = lines_[k].section == s;
    // After the section's last entry (or its header): a comment line that
    // follows it belongs to the next section's banner.
    if (in && (lines_[k].kind == TirLine::Kind::entry || lines_[k].kind == TirLine::Kind::section ||
               lines_[k].kind == TirLine::Kind::table))
      last = static_cast<int>(k);
  }
  const std::string eol = DefaultEol();
  if (last < 0) {
    // A new section goes where MF-Swift 6.2 puts it: before the first section
    // of the file that comes later in that layout (and before that section's
    // banner comments); sections outside the layout go at the end.
    const int rank = SectionRank(s);
    std::size_t at = lines_.size();
    for (std::size_t k = 0; k < lines_.size(); ++k) {
      if (lines_[k].kind != TirLine::Kind::section || SectionRank(lines_[k].section) <= rank) continue;
      at = k;
      while (at > 0 && lines_[at - 1].kind == TirLine::Kind::comment) --at;
      break;
    }
    if (at == lines_.size() && !lines_.empty()) Terminate(lines_.back(), eol);
    TirLine h;
    h.kind = TirLine::Kind::section;
    h.raw = "[" + s + "]";
    h.eol = eol;
    h.section = s;
    lines_.insert(lines_.begin() + static_cast<std::ptrdiff_t>(at), h);
    last = static_cast<int>(at);
  }
  TirLine e;
  e.kind = TirLine::Kind::entry;
  e.section = s;
  e.key = Upper(key);
  std::string head = Upper(key);
  head.resize(std::max<std::size_t>(head.size(), 25), ' ');
  head += "= ";
  e.value_begin = head.size();
  const std::string text = FileText(si, factor);
  e.value_end = e.value_begin + text.size();
  e.raw = head + text;
  if (!comment.empty()) {
    e.raw.resize(std::max<std::size_t>(e.raw.size() + 1, 50), ' ');
    e.raw += "$" + comment;
  }
  e.eol = eol;
  Terminate(lines_[static_cast<std::size_t>(last)], eol);
  lines_.insert(lines_.begin() + last + 1, e);
}

void TirFile::AppendComment(const std::string& text) {
  const std::string eol = DefaultEol();
  if (!lines_.empty()) Terminate(lines_.back(), eol);
  TirLine c;
  c.kind = TirLine::Kind::comment;
  c.raw = text;
  c.eol = eol;
  lines_.push_back(c);
}

std::vector<std::string> TirFile::UnknownKeys() const {
  std::vector<std::string> out;
  for (const TirLine& l : lines_)
    if (l.kind == TirLine::Kind::entry && l.section != "UNITS" && l.section != "MDI_HEADER" &&
        !KnownKey(l.key))
      out.push_back("[" + l.section + "] " + l.key);
  return out;
}

bool IsKnownKey(const std::string& key) { return KnownKey(key); }

std::vector<std::string> CheckTir(const TirFile& tir) {
  std::vector<std::string> problems;
  // Range pairs: the lower bound must be below the upper one, in its section.
  static const std::array<std::pair<const char*, const char*>, 5> kRanges{{
      {"FZMIN", "FZMAX"}, {"PRESMIN", "PRESMAX"}, {"KPUMIN", "KPUMAX"}, {"ALPMIN", "ALPMAX"},
      {"CAMMIN", "CAMMAX"}}};
  for (const TirLine& l : tir.lines()) {
    if (l.kind != TirLine::Kind::entry) continue;
    const std::optional<double> v = tir.Si(l.section, l.key);
    if (!v) continue;
    const std::string text = *tir.Text(l.section, l.key);
    const auto spec = KeySpecs().find(l.key);
    const Sign sign = spec == KeySpecs().end() ? Sign::any : spec->second.sign;
    if (sign == Sign::positive && !(*v > 0))
      problems.push_back(Where(tir.path(), l.line_no, l.key, text, "must be positive"));
    if (sign == Sign::non_negative && !(*v >= 0))
      problems.push_back(Where(tir.path(), l.line_no, l.key, text, "must not be negative"));
    for (const auto& [lo_key, hi_key] : kRanges) {
      if (l.key != hi_key) continue;
      const std::optional<double> lo = tir.Si(l.section, lo_key);
      if (lo && !(*lo < *v))
        problems.push_back(Where(tir.path(), l.line_no, l.key, text,
                                 std::string(lo_key) + " must be below " + hi_key));
    }
  }
  return problems;
}

}  // namespace mcswift::data
