// TYDEX files: accepted data are finite, one value per row in every channel.
#include <cstdint>
#include <string>

#include "check_table.h"
#include "data/error.h"
#include "data/tydex.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool drop : {false, true}) {
    mcswift::data::ReadOptions o;
    o.drop_bad_rows = drop;
    try {
      CheckTable(mcswift::data::ParseTydex(text, "fuzz.tdx", o).channels);
    } catch (const mcswift::data::InputError&) {
    }
  }
  return 0;
}
