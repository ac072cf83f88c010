// Lateral relaxation: per-run lengths against the truth, the seed's table
// 3.4 planted and camber_relaxation preferred by BIC, a run too short to
// see the decay, and the cross-check of Fy_nl with the static model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "data/campaign.h"
#include "data/channels.h"
#include "fit/measurements.h"
#include "fit/relaxation.h"
#include "model/relaxation.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::fit {
namespace {

using model::Idx;
using model::P;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double Estimate(const ExperimentScore& e, const std::string& name) {
  for (const fit::Estimate& s : e.estimates)
    if (s.name == name) return s.value;
  return NAN;
}

TEST(Relaxation, SynthRunsAndLawsRecovered) {
  synth::Options o;
  o.seed = 12;
  o.effects = model::ExtensionSet::All();
  o.experiments = {"relaxation"};
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, "synth"), {}));
  // The relaxation law starts away from the truth (PTY1, PTY2 at the
  // defaults synth plants, p_tyg at 17); the carcass, which these runs cannot
  // identify, is known (the Fy_nl cross-check needs it).
  pipeline::CampaignOptions f;
  f.static_fit.start = model::DefaultParams();
  (*f.static_fit.start)[Idx(P::PTY1)] *= 1.3;
  (*f.static_fit.start)[Idx(P::PTY2)] *= 0.7;
  (*f.static_fit.start)[Idx(P::p_tyg)] = 5.0;
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, f);
  const model::ParamVector truth = synth::PlantedTruth(o);
  const model::TireParams<double> t = model::Unpack(truth.data());
  ASSERT_EQ(r.relaxation.runs, 9);
  EXPECT_EQ(r.relaxation.usable, 9);
  for (std::size_t i = 0; i < m.experiments.size(); ++i) {
    const RelaxationRun& run = m.experiments[i].relaxation_runs.at(0);
    const double sigma = model::RelaxationLength(t, model::Switches::From(o.effects), run.fz, run.camber, 1300.0);
    EXPECT_NEAR(Estimate(r.experiments[i], "sigma_y") / sigma, 1.0, 0.03) << m.experiments[i].id;
    EXPECT_EQ(r.experiments[i].note.find("disagrees"), std::string::npos) << r.experiments[i].note;
    // Fz at the fixed axle changes as the lateral force relaxes (cambered
    // carcass); the model's prediction from the fitted Fy curve matches.
    const double measured = Estimate(r.experiments[i], "fz_change");
    EXPECT_NEAR(Estimate(r.experiments[i], "fz_change_model"), measured, 3.0 + 0.1 * std::abs(measured))
        << m.experiments[i].id;
  }
  for (P p : {P::PTY1, P::PTY2, P::p_tyg}) {
    ASSERT_TRUE(r.identified[Idx(p)]);
    EXPECT_LT(std::abs(r.value[Idx(p)] - truth[Idx(p)]), 3 * r.std[Idx(p)])
        << model::Spec(p).name << " " << r.value[Idx(p)] << " +- " << r.std[Idx(p)];
  }
  EXPECT_EQ(r.relaxation.preferred, "camber_relaxation");
}

// Writes relaxation runs with given lengths (no law behind them), each
// with the same lateral-force disturbance along the plank added.
std::string WriteRuns(const std::vector<std::array<double, 3>>& runs, double travel, const std::string& name,
                      const std::string& base_tir = "",
                      const std::function<double(double)>& plank = [](double) { return 0.0; },
                      double noise = 3.0) {
  const auto dir = testing::ScratchDir(name);
  std::string y = "tire:\n  name: t\n  unloaded_radius: 0.299 m\n  nominal_load: 1300 N\n";
  if (!base_tir.empty()) {
    testing::WriteFile(dir / "base.tir", base_tir);
    y += "  base_property_file: base.tir\n";
  }
  y += "experiments:\n";
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, noise);
  int k = 0;
  for (const auto& [fz, camber_deg, sigma] : runs) {
    std::vector<std::vector<double>> cols(2);
    for (double x = -0.02; x <= travel; x += 1e-3) {
      cols[0].push_back(x);
      cols[1].push_back(model::RelaxationFy(0.9 * fz * camber_deg * kDeg, 0.1 * fz * camber_deg * kDeg, 0.0, sigma, x) +
                        plank(x) + g(rng));
    }
    const std::string file = "r" + std::to_string(k) + ".csv";
    testing::WriteFile(dir / file, data::FormatChannelCsv({"x", "fy"}, {"m", "N"}, cols));
    y += "  - id: r" + std::to_string(k++) + "\n    type: relaxation\n    load: " + std::to_string(fz) +
         " N\n    camber: " + std::to_string(camber_deg) + " deg\n    data: " + file + "\n";
  }
  testing::WriteFile(dir / "campaign.yaml", y);
  return (dir / "campaign.yaml").string();
}

// Seed table 3.4 (m): 5 deg 0.08, 0.12, 0.13; 10 deg 0.14, 0.19, 0.21; 15 deg
// 0.19 at 700, 1300, 2000 N. Planted as the runs' lengths, recovered within
// 3 %; the camber law is preferred by BIC over the load-only MF law.
TEST(Relaxation, SeedTableIsRecoveredAndCamberLawPreferred) {
  const std::vector<std::array<double, 3>> table{{700, 5, 0.08},  {1300, 5, 0.12},  {2000, 5, 0.13},
                                                 {700, 10, 0.14}, {1300, 10, 0.19}, {2000, 10, 0.21},
                                                 {700, 15, 0.19}};
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(WriteRuns(table, 1.0, "seed"), {}));
  pipeline::CampaignOptions o;
  o.static_fit.model = model::ExtensionSet::Baseline().With(model::Extension::camber_relaxation);
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, o);
  for (std::size_t i = 0; i < table.size(); ++i)
    EXPECT_NEAR(Estimate(r.experiments[i], "sigma_y") / table[i][2], 1.0, 0.03) << i;
  EXPECT_EQ(r.relaxation.usable, 7);
  EXPECT_EQ(r.relaxation.preferred, "camber_relaxation");
  EXPECT_LT(r.relaxation.bic_camber, r.relaxation.bic_baseline - 6);  // "strong" evidence
  EXPECT_TRUE(r.identified[Idx(P::p_tyg)]);
  EXPECT_GT(r.value[Idx(P::p_tyg)], 3 * r.std[Idx(P::p_tyg)]);
  // The physical law C_Falpha/c_ch shortens sigma_y with camber when the
  // radial stiffness exceeds the axial one: the seed's lengths grow, so it
  // loses (the seed's own observation, section 6.4).
  EXPECT_EQ(r.relaxation.physical_source, "PKY1, PKY2 fitted");
  EXPECT_GT(r.relaxation.bic_physical, r.relaxation.bic_camber + 6);
}

// The seed's table 3.4 runs over one uneven stretch of plank: a 12 N bump
// 60 mm wide at 0.25 m and a 6 N ripple of 90 mm wavelength, the same in
// every run (not synth's shape, not the fit's B-spline), with 1 N of noise
// (a plain per-run fit then has stds of about 1 %, as the runs). A
// length fitted per run takes the disturbance for the approach and misses
// by more than 5 % (the control below); with plank_unevenness every length
// is within 3 std, the worst within 5 % and the median within 2 % (the
// issue's figures), and the disturbance's rms is recovered within 3 std.
// The weakest run (700 N, 5 deg: 49 N of force change) has a std of about
// 3 % beside the shared profile; at 3 N of noise it is 7-10 % and 5 % is
// out of reach for it.
TEST(Relaxation, AnUnevenPlankSharedByAllRunsIsEstimatedAndTheLengthsRecovered) {
  const std::vector<std::array<double, 3>> table{{700, 5, 0.08},  {1300, 5, 0.12},  {2000, 5, 0.13},
                                                 {700, 10, 0.14}, {1300, 10, 0.19}, {2000, 10, 0.21},
                                                 {700, 15, 0.19}};
  const auto plank = [](double x) {
    return 12.0 * std::exp(-0.5 * std::pow((x - 0.25) / 0.03, 2)) + 6.0 * std::sin(2 * 3.14159265358979 * x / 0.09);
  };
  // Its rms about the mean over the stretch every run crosses.
  double acc = 0, acc2 = 0;
  int n = 0;
  for (double x = -0.02; x <= 1.0; x += 1e-5, ++n) acc += plank(x), acc2 += plank(x) * plank(x);
  const double rms = std::sqrt(acc2 / n - (acc / n) * (acc / n));
  const Measurements m =
      pipeline::FromCampaign(data::LoadCampaign(WriteRuns(table, 1.0, "plank", "", plank, 1.0), {}));
  const auto errors = [&](const pipeline::CampaignFit& r, bool check_z) {
    std::vector<double> e;
    for (std::size_t i = 0; i < table.size(); ++i) {
      const double sigma = Estimate(r.experiments[i], "sigma_y");
      e.push_back(std::abs(sigma / table[i][2] - 1));
      if (!check_z) continue;
      double sd = NAN;
      for (const fit::Estimate& s : r.experiments[i].estimates)
        if (s.name == "sigma_y") sd = s.std;
      EXPECT_LT(std::abs(sigma - table[i][2]), 3 * sd) << i << ": " << sigma << " +- " << sd;
    }
    std::sort(e.begin(), e.end());
    return e;
  };
  pipeline::CampaignOptions o;
  o.static_fit.model = model::ExtensionSet::Parse("camber_relaxation,plank_unevenness");
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, o);
  const std::vector<double> e = errors(r, true);
  EXPECT_LT(e.back(), 0.05);
  EXPECT_LT(e[e.size() / 2], 0.02);
  const std::size_t k = Idx(P::plank_unevenness);
  ASSERT_TRUE(r.identified[k]);
  EXPECT_LT(std::abs(r.value[k] - rms), 3 * r.std[k]) << r.value[k] << " +- " << r.std[k] << " truth " << rms;
  EXPECT_LT(r.std[k], 0.3 * rms);
  EXPECT_EQ(r.relaxation.plank.runs, 7);
  // Control: without the artefact the same runs give lengths off by more.
  o.static_fit.model = model::ExtensionSet::Parse("camber_relaxation");
  EXPECT_GT(errors(pipeline::FitCampaign(m, o), false).back(), 0.05);
}

// synth's uneven plank (three sines, 10 N rms) under its nine runs, once
// with the camber law (runs of 0.47 to 1.36 m: the profile must cover the
// long runs' tails too, or their unmodelled disturbance biases every
// length through the shared profile) and once without it (nearly equal
// lengths: a profile shaped like the runs' common exponential trades
// against their Fy_nl, a direction the covariance must not drop). Every
// length and the rms within 3 std.
TEST(Relaxation, SynthPlankLengthsAndRmsWithinThreeStd) {
  for (const char* effects : {"camber_relaxation", "baseline"}) {
    synth::Options o;
    o.seed = 5;
    o.effects = model::ExtensionSet::Parse(effects).With(model::Extension::plank_unevenness);
    o.truth[Idx(P::plank_unevenness)] = 10.0;
    o.experiments = {"relaxation"};
    const Measurements m =
        pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, std::string("plank_") + effects), {}));
    pipeline::CampaignOptions f;
    f.static_fit.model = o.effects;
    const pipeline::CampaignFit r = pipeline::FitCampaign(m, f);
    const model::TireParams<double> t = model::Unpack(synth::PlantedTruth(o).data());
    for (std::size_t i = 0; i < m.experiments.size(); ++i) {
      const RelaxationRun& run = m.experiments[i].relaxation_runs.at(0);
      const double sigma = model::RelaxationLength(t, model::Switches::From(o.effects), run.fz, run.camber, 1300.0);
      double est = NAN, sd = NAN;
      for (const fit::Estimate& s : r.experiments[i].estimates)
        if (s.name == "sigma_y") est = s.value, sd = s.std;
      EXPECT_LT(std::abs(est - sigma), 3 * sd) << effects << " " << m.experiments[i].id << ": " << est << " +- " << sd
                                               << " truth " << sigma;
    }
    const std::size_t k = Idx(P::plank_unevenness);
    ASSERT_TRUE(r.identified[k]) << effects;
    EXPECT_LT(std::abs(r.value[k] - 10.0), 3 * r.std[k]) << effects << ": " << r.value[k] << " +- " << r.std[k];
  }
}

// The plank's rms over twelve seeds of one planted plank (10 N, synth's
// three sines, 3 N of noise; seeds 10-21): within 3 std on every one. Its
// estimate is a quadratic form of the profile's coefficients, taken
// without its bias and with its second-order variance
// (fit::RmsOfQuadraticForm). Broken (back to the delta method on the
// biased rms) seeds 10, 15 and 19 are 3.0, 4.9 and 4.0 std low.
TEST(Relaxation, PlankRmsCoversItsTruthOverTwelveSeeds) {
  for (unsigned seed = 10; seed <= 21; ++seed) {
    synth::Options o;
    o.seed = seed;
    o.effects = model::ExtensionSet::Parse("mcswift").With(model::Extension::plank_unevenness);
    o.truth[Idx(P::plank_unevenness)] = 10.0;
    o.experiments = {"relaxation"};
    const Measurements m = pipeline::FromCampaign(
        data::LoadCampaign(testing::WriteSynth(o, "plank_rms_" + std::to_string(seed)), {}));
    pipeline::CampaignOptions f;
    f.static_fit.model = o.effects;
    const pipeline::CampaignFit r = pipeline::FitCampaign(m, f);
    const std::size_t k = Idx(P::plank_unevenness);
    ASSERT_TRUE(r.identified[k]) << seed;
    EXPECT_LT(std::abs(r.value[k] - 10.0), 3 * r.std[k]) << "seed " << seed << ": " << r.value[k] << " +- " << r.std[k];
  }
}

// Lengths planted from sigma_y = C_Falpha(Fz)/c_ch(g) with the MF cornering
// stiffness of a base property file and this tyre's default carcass: with the
// file the law has nothing free and is preferred; without it PKY1 and PKY2 are
// recovered from the lengths.
TEST(Relaxation, PhysicalLawPlantedIsPreferred) {
  const model::CorneringStiffnessLaw law{-14.0, 1.6, 2.0, 1300.0};
  model::ParamVector x = model::DefaultParams();
  x[Idx(P::R0)] = 0.299;
  const model::TireParams<double> p = model::Unpack(x.data());
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  std::vector<std::array<double, 3>> runs;
  for (double camber : {5.0, 15.0, 30.0})
    for (double fz : {700.0, 1300.0, 2000.0}) {
      const double delta = model::TravelForLoad(p, sw, model::LoadCase::Z, camber * kDeg, fz);
      runs.push_back({fz, camber,
                      model::CorneringStiffness(law.pky1, law.pky2, law.pky4, fz, law.fz0) /
                          model::LateralStiffness(p, camber * kDeg, delta)});
    }
  const std::string tir = "[VERTICAL]\nFNOMIN = 1300\n[LATERAL_COEFFICIENTS]\nPKY1 = -14\nPKY2 = 1.6\n";
  for (const bool with_file : {true, false}) {
    const Measurements m =
        pipeline::FromCampaign(data::LoadCampaign(WriteRuns(runs, 1.2, with_file ? "phys_tir" : "phys", with_file ? tir : ""), {}));
    ASSERT_EQ(m.cornering.has_value(), with_file);
    const pipeline::CampaignFit r = pipeline::FitCampaign(m, pipeline::CampaignOptions{});
    EXPECT_EQ(r.relaxation.usable, 9);
    EXPECT_EQ(r.relaxation.preferred, "physical") << with_file;
    EXPECT_LT(r.relaxation.bic_physical, std::min(r.relaxation.bic_baseline, r.relaxation.bic_camber) - 6);
    if (!with_file) {
      EXPECT_NEAR(r.relaxation.physical_pky1, 14.0, 0.03 * 14.0);
      EXPECT_NEAR(r.relaxation.physical_pky2, 1.6, 0.05 * 1.6);
    }
  }
}

TEST(Relaxation, ShortRunIsNotIdentifiable) {
  const Measurements m =
      pipeline::FromCampaign(data::LoadCampaign(WriteRuns({{1300, 10, 0.19}, {700, 10, 0.14}}, 0.15, "short"), {}));
  pipeline::CampaignFit r = pipeline::FitCampaign(m, pipeline::CampaignOptions{});
  EXPECT_EQ(r.relaxation.usable, 0);
  for (const ExperimentScore& e : r.experiments) {
    EXPECT_NE(e.note.find("sigma not identifiable"), std::string::npos) << e.note;
    EXPECT_FALSE(e.fitted);
  }
  EXPECT_FALSE(r.identified[Idx(P::PTY1)]);
}

// The runs' Fy_nl is a tenth of the camber thrust, unlike the static model
// of this tyre: the cross-check says so.
TEST(Relaxation, FyNlMismatchIsReported) {
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(WriteRuns({{1300, 15, 0.19}}, 1.0, "cross"), {}));
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, pipeline::CampaignOptions{});
  EXPECT_NE(r.experiments[0].note.find("disagrees with the static model"), std::string::npos)
      << r.experiments[0].note;
}

}  // namespace
}  // namespace mcswift::fit
