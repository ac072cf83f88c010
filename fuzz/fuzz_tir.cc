// Property files: anything accepted must serialise back byte for byte, and
// setting a value must give a file that parses again with that value.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "data/error.h"
#include "data/tir.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mcswift::data::TirFile t = mcswift::data::TirFile::Parse(text, "fuzz.tir");
    if (t.Serialize() != text) std::abort();  // lossless
    (void)mcswift::data::CheckTir(t);
    (void)t.UnknownKeys();
    t.SetSi("VERTICAL", "VERTICAL_STIFFNESS", 163000.5);
    t.SetSi("MC_EXTENSIONS", "MC_Q_AG1", 0.25);
    const mcswift::data::TirFile back = mcswift::data::TirFile::Parse(t.Serialize(), "fuzz2.tir");
    const auto v = back.Si("VERTICAL", "VERTICAL_STIFFNESS");
    if (!v || std::abs(*v - 163000.5) > 1e-6 * 163000.5) std::abort();
  } catch (const mcswift::data::InputError&) {
  }
  return 0;
}
