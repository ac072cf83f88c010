// TYDEX 1.3 measurement files (.tdx), read and written.
//
// A file is a sequence of blocks opened by `**NAME` lines: **HEADER,
// **COMMENTS, **CONSTANTS, **MEASURCHANNELS, **MEASURDATA and an optional
// **END. Header and constant lines are "NAME  description  [unit]  value";
// channel lines are "NAME  description  unit  factor [offset [offset]]", in the
// fixed columns of the format (name 1-10, description 11-40, unit 41-50) or
// separated by blanks. A measured value reads as raw*factor + offsets, in the
// channel's unit, then converts to SI. NOTAVAIL marks a missing value: a
// channel that is NOTAVAIL throughout is treated as absent, a NOTAVAIL cell in
// a channel that has data makes its row a bad row (rejected, or dropped with
// --drop-bad-rows, like NaN in a CSV). Other blocks are skipped.
//
// Channel codes map to the channel names of INTERFACES.md (docs/tydex.md has
// the table); a code without a mapping is kept under its lower-case name.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "data/channels.h"

namespace mcswift::data {

struct TydexEntry {
  std::string name, description, unit, value;
  int line = 0;
};

struct TydexData {
  std::vector<TydexEntry> header, constants;
  std::vector<std::string> comments;
  ChannelTable channels;  // names of INTERFACES.md, SI values
};

// Throws InputError (file, line, key) for a data row with the wrong number of
// values, a channel line without unit or factor, an unknown unit, a value that
// is not a number, a missing **MEASURCHANNELS or **MEASURDATA block.
TydexData ParseTydex(const std::string& text, const std::string& path, const ReadOptions& options);
TydexData ParseTydex(std::istream& in, const std::string& path, const ReadOptions& options);
TydexData ReadTydex(const std::string& path, const ReadOptions& options);

// The channel name a TYDEX code maps to ("FZW" -> "fz"); empty if none.
std::string_view ChannelForCode(std::string_view code);
// The code mcswift writes for a channel name ("fz" -> "FZW"); empty if none.
std::string_view CodeForChannel(std::string_view name);

struct TydexMeta {
  std::string measid;  // measurement id (the experiment id)
  std::string supplier = "mcswift";
  std::vector<std::string> comments;
  std::vector<TydexEntry> constants;  // name, description, unit, value
};

// A TYDEX 1.3 file of the given channels (SI columns written in `units`, the
// shortest text that reads back to the same number, factor 1 and offsets 0).
// Throws std::logic_error for a channel without a code or an unknown unit.
std::string FormatTydex(const TydexMeta& meta, const std::vector<std::string>& names,
                        const std::vector<std::string>& units,
                        const std::vector<std::vector<double>>& columns_si);

// Reads a channel file by its extension: .tdx (any case) as TYDEX, else CSV.
ChannelTable ReadChannelFile(const std::string& path, const ReadOptions& options);

}  // namespace mcswift::data
