// Campaign YAML: every rejection is an InputError (a yaml-cpp exception
// escaping would be exit status 2, an internal error, for a user's typo).
#include <cstdint>
#include <string>

#include "data/campaign.h"
#include "data/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mcswift::data::ParseCampaign(text, "/nonexistent/fuzz.yaml", {});
  } catch (const mcswift::data::InputError&) {
  }
  return 0;
}
