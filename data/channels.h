// Channel files: CSV with one header row of `name[unit]` columns (INTERFACES.md).
// Values are converted to SI on read. Rows with NaN or an out-of-range value are
// rejected with file, row and channel named, or dropped with a warning when the
// caller asks for it; never silently used.
#pragma once

#include <functional>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "data/units.h"

namespace mcswift::data {

struct ChannelTable {
  std::string file;
  std::vector<std::string> names;                     // column order as in the file
  std::map<std::string, std::vector<double>> values;  // SI
  std::vector<int> lines;                             // file line of every kept row

  std::size_t rows() const { return lines.size(); }
  bool Has(const std::string& name) const { return values.count(name) != 0; }
  const std::vector<double>& Get(const std::string& name) const;  // throws if absent
};

struct ReadOptions {
  bool drop_bad_rows = false;
  std::function<void(const std::string&)> warn;  // receives one line per dropped row
  // A campaign's paths (data, image, tire.base_property_file) must resolve,
  // symbolic links followed, inside the campaign file's folder; true lets
  // them lead anywhere (--allow-outside-paths). A campaign may come from
  // someone else: by default it cannot make mcswift read /etc/passwd.
  bool allow_outside_paths = false;
};

// The dimension and plausible physical range of each known channel name.
struct ChannelSpec {
  std::string_view name;
  Dimension dimension;
  double lo, hi;  // SI
};
const ChannelSpec* LookUpChannel(std::string_view name);

ChannelTable ReadChannelCsv(const std::string& path, const ReadOptions& options);

// The same from text in memory (`path` names it in messages; a leading
// byte-order mark is skipped), and from a stream, line by line.
ChannelTable ParseChannelCsv(const std::string& text, const std::string& path,
                             const ReadOptions& options);
ChannelTable ParseChannelCsv(std::istream& in, const std::string& path, const ReadOptions& options);

// Forces and moments given in the wheel's C axes (`fxc`, `fyc`, `fzc`,
// `mxc`, `myc`, `mzc`; TYDEX FX, FY, ...) as the W-axis channels the model
// is compared with (`fx`, ...): x components as they are, the (y, z) pairs
// rotated by the experiment's camber (model/axes.h). `camber` is empty for
// an experiment type without one. A channel given in both axis systems, a
// C-axis y or z without its pair at camber, or C-axis channels where there
// is no camber are errors naming the file and the channel.
void ToRoadAxes(ChannelTable& table, std::optional<double> camber);

// The one place where a channel file's columns and rows are checked, shared
// by the CSV and TYDEX readers: a column's unit must be known and of the
// channel's dimension; a row must have one cell per column; a cell that is
// not finite (NaN, TYDEX NOTAVAIL) or outside the channel's physical range
// rejects the row, or drops it with a warning under --drop-bad-rows.
class ChannelTableBuilder {
 public:
  ChannelTableBuilder(std::string file, ReadOptions options);
  // SI value = (cell * factor + offset) * unit's SI factor.
  void AddColumn(const std::string& name, const std::string& unit, int line,
                 double factor = 1.0, double offset = 0.0);
  // A cell equal to `missing` (besides nan/NaN/NAN) reads as not a number.
  void AddRow(const std::vector<std::string>& cells, int line, std::string_view missing = "");
  ChannelTable Finish();

 private:
  ChannelTable table_;
  ReadOptions options_;
  struct Column {
    double scale, offset;
    const ChannelSpec* spec;
    std::vector<double>* values;  // the column in table_.values (a map's nodes stay put)
  };
  std::vector<Column> columns_;
  std::vector<double> row_;
};

// Data rows of a channel file: column c of SI values times factor[c] (to the
// file's unit), shortest round-trip text, one row per line.
std::string FormatRows(const std::vector<std::vector<double>>& columns_si,
                       const std::vector<double>& factor, char separator);

// Writes SI values with the given units per column (one header row). Used by
// `mcswift synth`. Units must be known symbols of the channel's dimension.
std::string FormatChannelCsv(const std::vector<std::string>& names,
                             const std::vector<std::string>& units,
                             const std::vector<std::vector<double>>& columns_si);

}  // namespace mcswift::data
