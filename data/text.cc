#include "data/text.h"

#include <cctype>
#include <cmath>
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

std::string ReadFileText(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "", "", "cannot open " + what);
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
