// The one exception type for bad user input. Its message names the file, the
// line (when known), the key or column and the offending value, so that the
// command line can print it as is and exit with status 1.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace mcswift::data {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// text as a message may show it: control bytes and bytes outside valid
// UTF-8 as \xNN, cut after max_bytes with "... (N bytes)" (a 10-MB value or
// a binary file's bytes never reach the terminal whole; 160 bytes keep
// a deep absolute path whole).
std::string Printable(const std::string& text, std::size_t max_bytes = 160);

// Whether text is valid UTF-8 (RFC 3629: no overlong forms, no surrogates).
bool ValidUtf8(const std::string& text);

// "FILE:LINE: key 'KEY': value 'VALUE': REASON" with the empty parts left
// out, KEY and VALUE Printable.
std::string Where(const std::string& file, int line, const std::string& key,
                  const std::string& value, const std::string& reason);

[[noreturn]] void Fail(const std::string& file, int line, const std::string& key,
                       const std::string& value, const std::string& reason);

}  // namespace mcswift::data
