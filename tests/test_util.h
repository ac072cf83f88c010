// Helpers shared by the tests: scratch folders and synthetic campaigns on disk.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "synth/synth.h"

namespace mcswift::testing {

inline std::filesystem::path ScratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::temp_directory_path() / "mcswift-tests" /
                            (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline void WriteFile(const std::filesystem::path& p, const std::string& content) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
}

// A fit's start away from synth's default truth: every parameter but R0
// (held at the campaign's measured radius) scaled by 1 + U(-fraction,
// fraction), seeded. Recovery tests start here, never at the truth.
inline model::ParamVector PerturbedStart(std::uint32_t seed, double fraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-fraction, fraction);
  model::ParamVector x = model::DefaultParams();
  for (std::size_t i = 0; i < model::kNumParams; ++i)
    if (i != model::Idx(model::P::R0)) x[i] *= 1.0 + u(rng);
  return x;
}

// Writes a synthetic campaign and returns the path of its campaign.yaml.
inline std::string WriteSynth(const synth::Options& o, const std::string& name) {
  const std::filesystem::path dir = ScratchDir(name);
  for (const auto& [rel, content] : synth::MakeCampaign(o)) WriteFile(dir / rel, content);
  return (dir / "campaign.yaml").string();
}

// The ring fit's stds (the ring's and its drum artefacts') cover the truth
// less than a calibrated std would: the largest rms of z = (estimate -
// truth) / std of a ring parameter over synth's drum campaigns at seeds
// 1-10 is 1.48 (zeta_y; docs/ring.md), and the drum's four harmonics on
// the catalogue's drum_unevenness campaign have a chi^2 of 13.4 (1.8^2 per
// harmonic). Issue 15's calibration of ring fits is open; the tests' std
// checks on them use stds scaled by this measured factor, not the claim.
inline constexpr double kRingStdCoverage = 1.55;

}  // namespace mcswift::testing
