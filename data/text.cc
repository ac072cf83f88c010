#include "data/text.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "data/error.h"

namespace mcswift::data {

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(std::string_view s, std::string_view blanks) {
  const auto b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(blanks);
  return std::string(s.substr(b, e - b + 1));
}

InputLimits& Limits() {
  static InputLimits limits;
  return limits;
}

std::optional<std::string> NotAnInputFile(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "no such file";
  if (fs::is_directory(st)) return "is a directory, not a file";
  if (!fs::is_regular_file(st)) return "is not a regular file (a FIFO, a device or a socket): not read";
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return "cannot read its size (" + ec.message() + ")";
  if (size > max_bytes) {
    const auto amount = [](std::uintmax_t b) {
      if (b < (1u << 20)) return std::to_string(b) + " bytes";
      std::ostringstream o;
      o.setf(std::ios::fixed);
      o.precision(1);
      o << static_cast<double>(b) / (1u << 20) << " MB";
      return o.str();
    };
    return "is " + amount(size) + ", more than the limit of " + amount(max_bytes) + " (--max-input-mb raises it)";
  }
  return std::nullopt;
}

std::ifstream OpenInputFile(const std::string& path, const std::string& what) {
  if (const std::optional<std::string> why = NotAnInputFile(path, Limits().max_file_bytes))
    Fail(path, 0, "", "", what + ": " + *why);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "", "", "cannot open " + what);
  char bom[3] = {};
  in.read(bom, 3);
  if (!(in.gcount() == 3 && bom[0] == '\xEF' && bom[1] == '\xBB' && bom[2] == '\xBF')) {
    in.clear();
    in.seekg(0);
  }
  return in;
}

std::string ReadFileText(const std::string& path, const std::string& what) {
  std::ifstream in = OpenInputFile(path, what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Significant(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

}  // namespace mcswift::data
