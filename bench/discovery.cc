// The discovery benchmark (not run in CI): for each class of campaign,
// `seeds` synthetic campaigns with truth drawn from plausible ranges
// (synth::PlantDrawn), diagnosed without being told what was planted, at
// each noise level. Prints the confusion matrix of the first finding, the
// correct-first-finding rate, the false-cause and false-law rates on the
// effect-free classes and the median gain on the held-out data of the
// revealing experiments.
//
//   build/bench/discovery [--seeds 20] [--noise 1,2] [--threads 2] [--classes C,C,...]
//
// A class is PLANTED[@TYPE+TYPE...]: PLANTED is `none`, a catalogue entry
// (a tyre mechanism or a rig artefact, its truth drawn), or a law beyond the catalogue `PARAM~CONDITION` (its
// coefficient drawn, 1.5e-4 to 5e-4 per N or 0.3 to 1 per rad, either
// sign, on a tyre with both static mechanisms); @TYPES restricts the
// campaign to those experiment types (a partial campaign). Default: `none`
// and every tyre mechanism of the catalogue on the full default campaign.
// The first finding is the law found if any, else the planted rig artefact
// if it is named, else the first cause, else `none`.
//
// docs/discovery.md has the figures and the commands that produced them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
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

struct Class {
  std::string name;                      // as given
  std::string planted;                   // "none", a catalogue entry, or a law "c_y~fz"
  std::vector<std::string> experiments;  // empty: every default type
  bool law() const { return planted.find('~') != std::string::npos; }
};

Class ParseClass(const std::string& text) {
  Class c;
  c.name = text;
  const auto at = text.find('@');
  c.planted = text.substr(0, at);
  if (at != std::string::npos) {
    std::stringstream ss(text.substr(at + 1));
    for (std::string t; std::getline(ss, t, '+');) c.experiments.push_back(t);
  }
  return c;
}

// Plants class c's truth in o (seeded by rng); throws std::invalid_argument
// for a name that is neither a catalogue entry nor a law.
void PlantClass(const Class& c, std::mt19937& rng, synth::Options& o) {
  o.experiments = c.experiments;
  if (c.planted == "none") return;
  if (!c.law()) {
    const auto e = model::ExtensionByName(c.planted);
    if (!e) throw std::invalid_argument("unknown class '" + c.planted + "'");
    synth::PlantDrawn(*e, rng, o);
    return;
  }
  synth::PlantDrawn(model::Extension::elliptic_contour, rng, o);
  synth::PlantDrawn(model::Extension::cambered_carcass, rng, o);
  const bool per_newton = c.planted.find("~fz") != std::string::npos;
  std::uniform_real_distribution<double> size(per_newton ? 1.5e-4 : 0.3, per_newton ? 5e-4 : 1.0);
  const double k = (rng() % 2 ? 1.0 : -1.0) * size(rng);
  synth::PlantVariation(c.planted + "=" + std::to_string(k), o);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, threads = 2;
  std::vector<double> noises{1.0, 2.0};
  std::vector<Class> classes{ParseClass("none")};
  for (const auto& spec : model::Catalogue())
    if (spec.kind == model::MechanismKind::tyre_mechanism) classes.push_back(ParseClass(std::string(spec.name)));
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seeds")) seeds = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--noise")) {
      noises.clear();
      std::stringstream ss(argv[i + 1]);
      std::string item;
      while (std::getline(ss, item, ',')) noises.push_back(std::stod(item));
    } else if (!std::strcmp(argv[i], "--classes")) {
      classes.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string item; std::getline(ss, item, ',');) classes.push_back(ParseClass(item));
    } else {
      std::fprintf(stderr, "usage: discovery [--seeds N] [--noise L,L] [--threads N] [--classes C,C,...]\n");
      return 1;
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("mcswift-discovery-" + std::to_string(std::random_device{}()));
  for (double noise : noises) {
    std::map<std::string, std::map<std::string, int>> confusion;  // class -> first finding -> count
    std::vector<std::string> findings{"none"};                     // the matrix's columns, in order of appearance
    int correct = 0, planted_runs = 0, false_cause = 0, false_law = 0, free_runs = 0, wrong_extra = 0;
    std::vector<double> gains, seconds;
    for (std::size_t c = 0; c < classes.size(); ++c) {
      const Class& k = classes[c];
      for (int s = 0; s < seeds; ++s) {
        synth::Options o;
        o.seed = static_cast<std::uint32_t>(1000 * c + s + 1);
        o.noise_level = noise;
        std::mt19937 rng(o.seed + 77);
        try {
          PlantClass(k, rng, o);
        } catch (const std::exception& ex) {
          std::fprintf(stderr, "discovery: %s\n", ex.what());
          return 1;
        }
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
        const std::string law =
            d.variations.empty() ? "" : d.variations.front().parameter + "~" + d.variations.front().with;
        // A planted rig artefact is found when it is named (synth's default rig adds its loop to
        // every campaign, so `hysteresis` beside a planted one is no finding of its own).
        bool artefact_named = false;
        for (const auto& a : d.artefacts) artefact_named = artefact_named || a.name == k.planted;
        const std::string first = !law.empty()      ? law
                                  : artefact_named  ? k.planted
                                  : d.causes.empty() ? "none"
                                                     : d.causes.front();
        if (std::find(findings.begin(), findings.end(), first) == findings.end()) findings.push_back(first);
        ++confusion[k.name][first];
        if (k.planted == "none") {
          ++free_runs;
          false_cause += !d.causes.empty();
          false_law += !d.variations.empty();
        } else {
          ++planted_runs;
          correct += first == k.planted;
          // A law's campaign has both static mechanisms planted: those are no extra cause.
          int extra = 0;
          for (const auto& x : d.causes)
            extra += x != k.planted && !(k.law() && (x == "elliptic_contour" || x == "cambered_carcass"));
          // A wrong finding: another law, or (a catalogue class) another first cause.
          const bool wrong = k.law() ? !law.empty() && law != k.planted : first != k.planted && first != "none";
          wrong_extra += extra > 0 || wrong || (!k.law() && !law.empty());
          if (first == k.planted) {
            int at = k.law() ? d.variations.front().candidate : -1;
            for (const auto& a : d.artefacts)
              if (a.name == k.planted) at = a.candidate;
            if (at < 0) at = d.cause_candidate[0];
            const diagnosis::Candidate& cand = d.candidates[static_cast<std::size_t>(at)];
            gains.push_back(1 - cand.holdout_revealing_after / cand.holdout_revealing_before);
          }
        }
        std::fprintf(stderr, "noise %.1f class %-32s seed %4u: causes [", noise, k.name.c_str(), o.seed);
        for (const auto& x : d.causes) std::fprintf(stderr, " %s", x.c_str());
        std::fprintf(stderr, " ] artefacts [");
        for (const auto& a : d.artefacts) std::fprintf(stderr, " %s", a.name.c_str());
        std::fprintf(stderr, " ] law [ %s ] %.1f s\n", law.c_str(), seconds.back());
      }
    }
    std::printf("\nnoise level %.1f, %d seeds per class\n", noise, seeds);
    std::printf("%-46s", "class \\ first finding");
    for (const auto& f : findings) std::printf(" %22s", f.c_str());
    std::printf("\n");
    for (const Class& k : classes) {
      std::printf("%-46s", k.name.c_str());
      for (const auto& f : findings) std::printf(" %22d", confusion[k.name][f]);
      std::printf("\n");
    }
    if (planted_runs > 0) {
      std::printf("correct first cause: %d / %d (%.1f %%)\n", correct, planted_runs, 100.0 * correct / planted_runs);
      std::printf("planted campaigns with a wrong or extra cause: %d / %d\n", wrong_extra, planted_runs);
      std::printf("median held-out gain on the revealing experiments (correct finds): %.1f %%\n",
                  100 * Median(gains));
    }
    if (free_runs > 0) {
      std::printf("false cause, effect-free campaigns: %d / %d (%.1f %%)\n", false_cause, free_runs,
                  100.0 * false_cause / free_runs);
      std::printf("false law, effect-free campaigns: %d / %d (%.1f %%)\n", false_law, free_runs,
                  100.0 * false_law / free_runs);
    }
    std::printf("median diagnosis time: %.1f s (%d threads)\n", Median(seconds), threads);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
}
