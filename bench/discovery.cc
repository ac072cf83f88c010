// The discovery benchmark (not run in CI): for every catalogue extension and
// for effect-free campaigns, `seeds` synthetic campaigns with truth drawn
// from plausible ranges (synth::PlantDrawn), diagnosed without being told
// what was planted, at each noise level. Prints the confusion matrix of the
// first cause, the correct-first-cause rate, the false-cause rate and the
// median gain on the held-out data of the revealing experiments.
//
//   build/bench/discovery [--seeds 20] [--noise 1,2] [--threads 2]
//
// docs/discovery.md has the figures and the command that produced them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "data/campaign.h"
#include "diagnosis/diagnosis.h"
#include "fit/measurements.h"
#include "synth/synth.h"
#include "pipeline/campaign.h"

namespace {

using namespace mcswift;
namespace fs = std::filesystem;

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, threads = 2;
  std::vector<double> noises{1.0, 2.0};
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--noise")) {
      noises.clear();
      std::stringstream ss(argv[i + 1]);
      std::string item;
      while (std::getline(ss, item, ',')) noises.push_back(std::stod(item));
    } else {
      std::fprintf(stderr, "usage: discovery [--seeds N] [--noise L,L] [--threads N]\n");
      return 1;
    }
  }
  // Classes: "none" and every catalogue extension.
  std::vector<std::string> classes{"none"};
  for (const auto& spec : model::Catalogue()) classes.emplace_back(spec.name);
  const fs::path dir = fs::temp_directory_path() / ("mcswift-discovery-" + std::to_string(std::random_device{}()));
  for (double noise : noises) {
    std::map<std::string, std::map<std::string, int>> confusion;  // planted -> first cause -> count
    int correct = 0, planted_runs = 0, false_cause = 0, free_runs = 0, wrong_extra = 0;
    std::vector<double> gains, seconds;
    for (std::size_t c = 0; c < classes.size(); ++c) {
      for (int s = 0; s < seeds; ++s) {
        synth::Options o;
        o.seed = static_cast<std::uint32_t>(1000 * c + s + 1);
        o.noise_level = noise;
        std::mt19937 rng(o.seed + 77);
        if (c > 0) synth::PlantDrawn(static_cast<model::Extension>(c - 1), rng, o);
        fs::remove_all(dir);
        for (const auto& [rel, content] : synth::MakeCampaign(o)) {
          fs::create_directories((dir / rel).parent_path());
          std::ofstream(dir / rel, std::ios::binary) << content;
        }
        const fit::Measurements m = pipeline::FromCampaign(data::LoadCampaign((dir / "campaign.yaml").string(), {}));
        diagnosis::Options dopt;
        dopt.threads = threads;
        const auto t0 = std::chrono::steady_clock::now();
        const diagnosis::Diagnosis d = diagnosis::Diagnose(m, dopt);
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        const std::string first = d.causes.empty() ? "none" : d.causes.front();
        ++confusion[classes[c]][first];
        if (c == 0) {
          ++free_runs;
          false_cause += !d.causes.empty();
        } else {
          ++planted_runs;
          correct += first == classes[c];
          wrong_extra += d.causes.size() > 1 || (first != classes[c] && first != "none");
          if (first == classes[c]) {
            const diagnosis::Candidate& cand = d.candidates[static_cast<std::size_t>(d.cause_candidate[0])];
            gains.push_back(1 - cand.holdout_revealing_after / cand.holdout_revealing_before);
          }
        }
        std::fprintf(stderr, "noise %.1f planted %-22s seed %4u: causes [", noise, classes[c].c_str(), o.seed);
        for (const auto& x : d.causes) std::fprintf(stderr, " %s", x.c_str());
        std::fprintf(stderr, " ] %.1f s\n", seconds.back());
      }
    }
    std::printf("\nnoise level %.1f, %d seeds per class\n", noise, seeds);
    std::printf("%-24s", "planted \\ first cause");
    for (const auto& k : classes) std::printf(" %22s", k.c_str());
    std::printf("\n");
    for (const auto& p : classes) {
      std::printf("%-24s", p.c_str());
      for (const auto& k : classes) std::printf(" %22d", confusion[p][k]);
      std::printf("\n");
    }
    std::printf("correct first cause: %d / %d (%.1f %%)\n", correct, planted_runs, 100.0 * correct / planted_runs);
    std::printf("false cause, effect-free campaigns: %d / %d (%.1f %%)\n", false_cause, free_runs,
                100.0 * false_cause / free_runs);
    std::printf("planted campaigns with a wrong or extra cause: %d / %d\n", wrong_extra, planted_runs);
    std::printf("median held-out gain on the revealing experiments (correct finds): %.1f %%\n",
                100 * Median(gains));
    std::printf("median diagnosis time: %.1f s (%d threads)\n", Median(seconds), threads);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
}
