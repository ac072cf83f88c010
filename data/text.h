// Small text helpers shared by the file readers of data/ (and reports/).
#pragma once

#include <string>

namespace mcswift::data {

std::string Upper(std::string s);
std::string Lower(std::string s);

// The whole file as bytes; throws InputError "FILE: cannot open <what>".
std::string ReadFileText(const std::string& path, const std::string& what);

}  // namespace mcswift::data
