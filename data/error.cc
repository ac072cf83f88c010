#include "data/error.h"

namespace mcswift::data {

std::string Where(const std::string& file, int line, const std::string& key,
                  const std::string& value, const std::string& reason) {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  m += ":";
  if (!key.empty()) m += " key '" + key + "':";
  if (!value.empty()) m += " value '" + value + "':";
  m += " " + reason;
  return m;
}

void Fail(const std::string& file, int line, const std::string& key, const std::string& value,
          const std::string& reason) {
  throw InputError(Where(file, line, key, value, reason));
}

}  // namespace mcswift::data
