// The whole path of `mcswift fit` up to its outputs, on files written to a
// folder: a fuzzed campaign, the channel files it may point to (CSV and
// TYDEX) and a footprint image, read, turned into measurements, fitted
// (when the campaign is small and static: a drum or relaxation fit costs
// seconds, which would starve the fuzzer) and written as fit.json and
// tire.tir text.
//
// The input is the four files' bytes in order, each ended by a line
// "%%%": campaign.yaml, a.csv, b.tdx, fp.png (fuzz/corpus/pipeline has a
// seed). Property: a rejection is an InputError or an invalid_argument
// (`mcswift` says "error" and exits 1), never another exception (exit 2,
// "internal error"); a fit gives finite values to its identified
// parameters; the outputs are produced.
#include <glog/logging.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "data/campaign.h"
#include "data/error.h"
#include "data/text.h"
#include "footprints/codec.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"
#include "reports/results.h"

namespace fs = std::filesystem;
using namespace mcswift;

namespace {

// The folder the files are written to: in the working directory (.ci/fuzz
// runs in build-fuzz/), one per process, reused from input to input.
const fs::path& Folder() {
  static const fs::path dir = [] {
    fs::path d = fs::current_path() / ("fuzz_pipeline-files-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void Write(const fs::path& p, std::string_view bytes) {
  std::ofstream o(p, std::ios::binary | std::ios::trunc);
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool SmallAndStatic(const fit::Measurements& m) {
  std::size_t samples = 0;
  for (const auto& e : m.experiments) {
    if (!e.supported) continue;
    if (e.type != model::ExperimentType::static_load && e.type != model::ExperimentType::footprint &&
        e.type != model::ExperimentType::rolling_radius)
      return false;
    samples += e.static_samples.size() + e.rolling_samples.size();
  }
  return samples <= 200;
}

}  // namespace

// Ceres' log off, as `mcswift` has it (rank deficiency is in the results).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FLAGS_minloglevel = 3;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  data::Limits().max_file_bytes = 1 << 20;
  data::Limits().max_image_pixels = 1'000'000;
  // As in fuzz_image: without the codec module every image would be a
  // rejection and the run would look clean; this throws, uncaught, instead.
  static const std::string& module = footprints::CodecModulePath();
  (void)module;
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const char* names[] = {"campaign.yaml", "a.csv", "b.tdx", "fp.png"};
  std::size_t at = 0;
  for (const char* name : names) {
    const std::size_t end = std::min(in.find("%%%\n", at), in.size());
    Write(Folder() / name, in.substr(at, end - at));
    at = std::min(end + 4, in.size());
  }
  try {
    const data::Campaign campaign = data::LoadCampaign((Folder() / "campaign.yaml").string(), {});
    const fit::Measurements m = pipeline::FromCampaign(campaign);
    if (!SmallAndStatic(m)) return 0;
    pipeline::CampaignOptions o;
    o.static_fit.threads = 1;
    const pipeline::CampaignFit r = pipeline::FitCampaign(m, o);
    for (std::size_t i = 0; i < model::kNumParams; ++i)
      if (r.identified[i] && !std::isfinite(r.value[i])) std::abort();
    reports::RunInfo info;
    info.campaign_file = campaign.file;
    info.tire_name = campaign.tire.name;
    info.nominal_load = campaign.tire.nominal_load;
    if (reports::FitJson(r, info).empty()) std::abort();
    if (reports::TirFile(r, info, campaign.tire.base_property_file).empty()) std::abort();
  } catch (const data::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
