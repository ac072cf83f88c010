// TYDEX files: accepted data are finite, one value per row in every channel.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "data/error.h"
#include "data/tydex.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool drop : {false, true}) {
    mcswift::data::ReadOptions o;
    o.drop_bad_rows = drop;
    try {
      const mcswift::data::TydexData d = mcswift::data::ParseTydex(text, "fuzz.tdx", o);
      for (const auto& [name, v] : d.channels.values) {
        if (v.size() != d.channels.rows()) std::abort();
        for (double x : v)
          if (!std::isfinite(x)) std::abort();
      }
    } catch (const mcswift::data::InputError&) {
    }
  }
  return 0;
}
