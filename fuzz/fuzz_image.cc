// Footprint images: the checks before decoding (header, structure, pixel
// limit), OpenCV's decoders, and the print analysis on what they decode.
// Property: a rejection is a FootprintError; a decoded image is non-empty
// and within the pixel limit; an accepted print has finite, positive
// measures with 2a, 2b within the outline's L, W.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "data/text.h"
#include "footprints/codec.h"
#include "footprints/footprint.h"

namespace fp = mcswift::footprints;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Small limits: a fuzzed header may claim any size, and a decode must
  // stay fast and small for the fuzzer.
  mcswift::data::Limits().max_image_pixels = 4'000'000;
  // The codecs are a module loaded on first use: were it missing, every
  // input would be a FootprintError and the run would look clean. This
  // throws, uncaught, instead.
  static const std::string& module = fp::CodecModulePath();
  (void)module;
  const std::vector<unsigned char> bytes(data, data + size);
  cv::Mat image;
  try {
    image = fp::DecodeImage(bytes);
  } catch (const fp::FootprintError&) {
    return 0;
  }
  if (image.empty() || image.total() > mcswift::data::Limits().max_image_pixels) std::abort();
  fp::AnalysisOptions o;
  o.scale_m_per_px = 1e-3;  // a 1-mm pixel: a few hundred pixels make a plausible print
  try {
    const fp::Footprint f = fp::AnalysePrint(image, o);
    for (double v : {f.length_m, f.width_m, f.a_m, f.b_m, f.gross_area_m2})
      if (!(std::isfinite(v) && v > 0)) std::abort();
    if (!(2 * f.a_m <= f.length_m * (1 + 1e-9)) || !(2 * f.b_m <= f.width_m * (1 + 1e-9))) std::abort();
    if (!(f.net_area_m2 >= 0 && f.net_area_m2 <= f.gross_area_m2 * (1 + 1e-9))) std::abort();
  } catch (const fp::FootprintError&) {
  }
  return 0;
}
