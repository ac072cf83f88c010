// Small text helpers shared by the file readers of data/ (and by the
// diagnosis and reports/).
#pragma once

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

// The whole file as bytes; throws InputError "FILE: cannot open <what>".
std::string ReadFileText(const std::string& path, const std::string& what);

}  // namespace mcswift::data
