#include "data/error.h"

#include <cstdio>

namespace mcswift::data {

namespace {

// The length of the valid UTF-8 sequence at s[i] of more than one byte, 0
// when there is none: RFC 3629's table, so no overlong form, no surrogate,
// nothing above U+10FFFF (what a strict reader, nlohmann::json's, takes).
std::size_t Utf8Sequence(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  const std::size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  // The second byte's range depends on the first; the later ones are 80-BF.
  const unsigned char lo = c == 0xE0 ? 0xA0 : c == 0xF0 ? 0x90 : 0x80;
  const unsigned char hi = c == 0xED ? 0x9F : c == 0xF4 ? 0x8F : 0xBF;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  return n;
}

}  // namespace

bool ValidUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (static_cast<unsigned char>(text[i]) < 0x80) continue;
    const std::size_t n = Utf8Sequence(text, i);
    if (n == 0) return false;
    i += n - 1;
  }
  return true;
}

std::string Printable(const std::string& text, std::size_t max_bytes) {
  std::string out;
  std::size_t i = 0;
  for (; i < text.size() && out.size() < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else if (const std::size_t n = c >= 0x80 ? Utf8Sequence(text, i) : 0; n > 0) {
      out.append(text, i, n);
      i += n - 1;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string Where(const std::string& file, int line, const std::string& key,
                  const std::string& value, const std::string& reason) {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  m += ":";
  if (!key.empty()) m += " key '" + Printable(key) + "':";
  if (!value.empty()) m += " value '" + Printable(value) + "':";
  m += " " + reason;
  return m;
}

void Fail(const std::string& file, int line, const std::string& key, const std::string& value,
          const std::string& reason) {
  throw InputError(Where(file, line, key, value, reason));
}

}  // namespace mcswift::data
