// Lateral relaxation: per-run lengths against the truth, the seed's table
// 3.4 planted and camber_relaxation preferred by BIC, a run too short to
// see the decay, and the cross-check of Fy_nl with the static model.
#include <gtest/gtest.h>

#include <cmath>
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

// Writes relaxation runs with given lengths (no law behind them).
std::string WriteRuns(const std::vector<std::array<double, 3>>& runs, double travel, const std::string& name,
                      const std::string& base_tir = "") {
  const auto dir = testing::ScratchDir(name);
  std::string y = "tire:\n  name: t\n  unloaded_radius: 0.299 m\n  nominal_load: 1300 N\n";
  if (!base_tir.empty()) {
    testing::WriteFile(dir / "base.tir", base_tir);
    y += "  base_property_file: base.tir\n";
  }
  y += "experiments:\n";
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 3.0);
  int k = 0;
  for (const auto& [fz, camber_deg, sigma] : runs) {
    std::vector<std::vector<double>> cols(2);
    for (double x = -0.02; x <= travel; x += 1e-3) {
      cols[0].push_back(x);
      cols[1].push_back(model::RelaxationFy(0.9 * fz * camber_deg * kDeg, 0.1 * fz * camber_deg * kDeg, 0.0, sigma, x) +
                        g(rng));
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
