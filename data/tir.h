// MF-Tyre/MF-Swift property files (.tir), read and written losslessly:
// every line is kept as written (comments, alignment, key order, unknown
// sections, CRLF), values are looked up by section and key case-insensitively,
// and setting a value rewrites only that value's characters. [UNITS] is
// honoured for the keys whose dimension is known: values convert to SI on
// read and back to the file's own units on write.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcswift::data {

struct TirLine {
  // table: a row of a section's table ([SHAPE], [DEFLECTION_LOAD_CURVE],
  // [BOTTOMING_CURVE], ...): numbers, or a {column names} header; kept as is.
  enum class Kind { blank, comment, section, entry, table };
  Kind kind = Kind::blank;
  std::string raw;      // the line as written, without its terminator
  std::string eol;      // "\n", "\r\n" or "" for a last line without one
  int line_no = 0;
  std::string section;  // upper-case section of the line (entries and headers)
  std::string key;      // upper-case key (entries)
  std::size_t value_begin = 0, value_end = 0;  // the value's bytes in raw
};

class TirFile {
 public:
  // Throws InputError (file, line, key, value) for what makes the file
  // unusable: binary data, a line over 64 KiB, a line that is neither an
  // entry, a comment, a section header nor a table row, a key outside any
  // section, an unterminated section header, an unknown FITTYP, an unknown
  // unit in [UNITS]. What a reader can live with is a warning (warnings()):
  // a key given twice in a section (the last wins, as line-by-line readers
  // assign), text in a key mcswift reads as a number (kept verbatim).
  static TirFile Parse(const std::string& text, const std::string& path);
  static TirFile Read(const std::string& path);

  std::string Serialize() const;
  const std::string& path() const { return path_; }
  const std::vector<TirLine>& lines() const { return lines_; }
  // "FILE:LINE: key 'K': value 'V': reason", one per problem a reader survives.
  const std::vector<std::string>& warnings() const { return warnings_; }

  bool Has(const std::string& section, const std::string& key) const;
  // The value text as written (quotes kept), without a trailing comment.
  std::optional<std::string> Text(const std::string& section, const std::string& key) const;
  // The number in SI (converted through [UNITS] when the key's dimension is known).
  std::optional<double> Si(const std::string& section, const std::string& key) const;
  // The numeric rows of a section's table (every table of that name, in
  // order; the {header} rows left out), in the file's units.
  std::vector<std::vector<double>> TableRows(const std::string& section) const;
  // The factor to SI of a [UNITS] quantity ("LENGTH", "FORCE", ...): 1 when
  // the file gives none (MF files default to SI).
  double UnitToSi(const std::string& quantity) const;
  // Every numeric entry in SI by its upper-case key, the first of a key that
  // is repeated across sections (MF keys are unique in a file): what an MF
  // reader (data/mf_reader.h) takes.
  std::map<std::string, double> SiNumbers() const;
  // Sets a number given in SI, written in the file's units with the shortest
  // text that reads back to the same double. A value that already reads back
  // to the same number leaves its line untouched. A missing key is appended
  // at the end of its section (the section is appended when missing).
  void SetSi(const std::string& section, const std::string& key, double si,
             const std::string& comment = "");
  // Appends a comment line ("$..." or "!...") at the end of the file.
  void AppendComment(const std::string& text);

  // Keys whose dimension mcswift does not know (listed by `mcswift tir check`).
  std::vector<std::string> UnknownKeys() const;

 private:
  double ToSiFactor(const std::string& key) const;
  int Find(const std::string& section, const std::string& key) const;
  std::string DefaultEol() const;

  std::string path_;
  std::vector<TirLine> lines_;
  std::vector<std::string> warnings_;
};

// Validation for `mcswift tir check`: returns one message per problem
// ("FILE:LINE: key 'K': value 'V': reason"); empty when the file is sound.
std::vector<std::string> CheckTir(const TirFile& tir);

// Whether mcswift reads the key's number (data/tir_keys.def, or a Magic
// Formula coefficient or scaling factor): only those are converted through
// [UNITS] and checked.
bool IsKnownKey(const std::string& key);

}  // namespace mcswift::data
