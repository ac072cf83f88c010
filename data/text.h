// Small text helpers shared by the file readers of data/ (and by the
// diagnosis and reports/).
#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

namespace mcswift::data {

std::string Upper(std::string s);
std::string Lower(std::string s);

// s without the given blanks at either end.
std::string Trim(std::string_view s, std::string_view blanks = " \t\r");

// v with `digits` significant digits (ostream's default format), "n/a" when
// it is not finite: numbers in sentences and tables of the reports.
std::string Significant(double v, int digits = 3);

// The limits on what the readers take in, process-wide (the command line
// sets them: --max-input-mb, --max-image-mpixels). The defaults fit a
// 600-dpi A3 scan (7016 x 9921 px, 69.6 Mpx; 209 MB as 8-bit RGB) and a
// channel file of some millions of rows.
struct InputLimits {
  std::uintmax_t max_file_bytes = 512ull << 20;  // any one input file
  std::uintmax_t max_image_pixels = 100'000'000;  // an image's width x height
};
InputLimits& Limits();

// Why path cannot be read as an input file of at most max_bytes, or
// nullopt when it can: missing, a directory, not a regular file (a FIFO, a
// device, a socket: read, they block or never end), or too large.
// Symbolic links are followed.
std::optional<std::string> NotAnInputFile(const std::string& path, std::uintmax_t max_bytes);

// The whole file as bytes, a UTF-8 byte-order mark at its start removed;
// throws InputError "FILE: <reason>" when NotAnInputFile (at
// Limits().max_file_bytes) or it cannot be opened.
std::string ReadFileText(const std::string& path, const std::string& what);

// The same file opened for reading line by line (the channel readers
// stream: their memory grows with the rows kept, not with the text), past a
// UTF-8 byte-order mark; the same checks and errors.
std::ifstream OpenInputFile(const std::string& path, const std::string& what);

}  // namespace mcswift::data
