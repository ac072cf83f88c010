// The static identification: gradient checks of every residual functor,
// recovery of planted parameters from synthetic campaigns, honest
// uncertainties, identifiability and non-convergence as a result.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <tuple>

#include "data/campaign.h"
#include "fit/measurements.h"
#include "fit/manifold.h"
#include "fit/residuals.h"
#include "fit/static_fit.h"
#include "gradient_check.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::fit {
namespace {

using model::Idx;
using model::P;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Measurements Load(const std::string& path) {
  return pipeline::FromCampaign(data::LoadCampaign(path, {}));
}

model::ParamVector Perturbed(std::uint32_t seed, double fraction) { return testing::PerturbedStart(seed, fraction); }

double ChannelRms(const StaticFit& r, const std::string& channel) {
  double acc = 0;
  int n = 0;
  for (const ExperimentScore& e : r.experiments)
    for (const ChannelScore& c : e.channels)
      if (c.channel == channel && e.fitted) acc += c.rms * c.rms * c.n, n += c.n;
  return std::sqrt(acc / n);
}

TEST(GradientChecker, EveryResidualFunctor) {
  model::ParamVector start = Perturbed(3, 0.1);
  start[Idx(P::var_k1)] = 0.2;  // a law beyond the catalogue, in the last model
  start[Idx(P::var_k2)] = -0.1;
  const StaticBlock x = GatherStatic(start);
  std::array<double, kPositionBlock> e{0.01, -0.02, 0, 0, 0};
  for (const model::ExtensionSet& ext :
       {model::ExtensionSet::Baseline(), model::ExtensionSet::All(),
        model::ExtensionSet::All().With(model::Variation{P::c_y, model::Condition::load, 2, 1300.0})}) {
    const model::Switches sw = model::Switches::From(ext);
    for (model::LoadCase lc : {model::LoadCase::Z, model::LoadCase::R, model::LoadCase::C}) {
      for (double camber_deg : {0.0, 17.0, 44.0}) {
        StaticSample s;
        s.load_case = lc;
        s.camber = camber_deg * kDeg;
        s.hub_height = 0.05;
        s.axle_height_or_deflection = lc == model::LoadCase::C ? 0.24 : 0.2 + 0.06 * std::cos(s.camber);
        s.fz = 1500;
        s.fy = -80;
        s.has_mx = true;
        s.mx = 5;
        s.position = 1;
        std::unique_ptr<ceres::CostFunction> cf(StaticLoadResidual::Create(s, sw, {}, 3));
        testing::ExpectJacobiansAgree(*cf, {x.data(), e.data()}, "StaticLoadResidual");
      }
    }
    RollingSample rs{1700.0, 33 * kDeg, 0.29};
    std::unique_ptr<ceres::CostFunction> cf(RollingRadiusResidual::Create(rs, sw, {}, 1300.0));
    testing::ExpectJacobiansAgree(*cf, {x.data()}, "RollingRadiusResidual");
  }
}

// A law beyond the catalogue acts at the tyre's own load: the response
// under c_y(Fz) = c_y0 (1 + k (Fz - Fz0) / Fz0) is the response of the
// model without the law at c_y evaluated, by hand, at that response's Fz
// (the fixed point), and it differs from the one at c_y0. Reading the law
// at the measured Fz instead (which carries the rig's loop and noise), or
// without the passes, fails the first check.
TEST(Variation, TheParameterFollowsItsLawAtTheTyresOwnLoad) {
  model::ParamVector x = model::DefaultParams();
  x[Idx(P::c_y)] = 140e3;
  x[Idx(P::var_k1)] = 0.3;
  const model::Switches plain = model::Switches::From(model::ExtensionSet::All());
  const model::Switches law =
      model::Switches::From(model::ExtensionSet::All().With(model::Variation{P::c_y, model::Condition::load, 1, 1300.0}));
  for (model::LoadCase lc : {model::LoadCase::Z, model::LoadCase::R}) {
    StaticSample s;
    s.load_case = lc;
    s.camber = 30 * kDeg;
    s.from_axle_height = false;
    s.axle_height_or_deflection = 0.016;  // about 3 kN
    s.fz = 1000;                          // what a rig recorded: not the law's load
    const model::StaticResponse<double> y = Predict(model::Unpack(x.data()), law, s, 1.0);
    ASSERT_GT(y.fz, 2000);
    model::ParamVector by_hand = x;
    by_hand[Idx(P::c_y)] *= 1 + 0.3 * (y.fz - 1300) / 1300;
    const model::StaticResponse<double> z = Predict(model::Unpack(by_hand.data()), plain, s, 1.0);
    EXPECT_NEAR(y.fy, z.fy, 1e-6 * std::abs(z.fy));
    EXPECT_NEAR(y.fz, z.fz, 1e-6 * z.fz);
    // Case R loads along the wheel's radial line: the axial spring, and c_y's law, have no part in it.
    const model::StaticResponse<double> without = Predict(model::Unpack(x.data()), plain, s, 1.0);
    if (lc == model::LoadCase::Z) {
      EXPECT_GT(std::abs(y.fy - without.fy), 0.05 * std::abs(without.fy));
    }
  }
  // The coefficient as diagnosis.json reports it: per N of load.
  const model::VariationCoefficient k =
      model::CoefficientOf(model::Variation{P::c_y, model::Condition::load, 1, 1300.0}, x);
  EXPECT_DOUBLE_EQ(k.value, 0.3 / 1300);
  EXPECT_EQ(k.unit, "1/N");
}

TEST(Residuals, NonFiniteIsRejected) {
  model::ParamVector x = model::DefaultParams();
  x[Idx(P::c_s)] = std::nan("");
  StaticSample s;
  s.camber = 10 * kDeg;
  s.axle_height_or_deflection = 0.28;
  StaticLoadResidual f(s, model::Switches::From(model::ExtensionSet::All()), {}, 1);
  std::array<double, kPositionBlock> e{};
  double r[3];
  EXPECT_FALSE(f(GatherStatic(x).data(), e.data(), r));
}

// Issue 19: the batched static blocks (MakeStaticBatch) give, bit for bit,
// the residuals and the Jacobian of one StaticLoadResidual per sample, in
// the same order (the sandwich's groups count consecutive residuals), over
// a synthetic campaign's static samples at several positions, with a batch
// that is not a whole run, every lane width MakeStaticBatch picks, and the
// held parameters and offsets dropped by the same manifold in both
// problems. Fails if a batch row or column is misplaced (the sample,
// parameter or position offset of another row or lane), or if a held
// column leaks into the tangent Jacobian.
TEST(Residuals, StaticBatchEqualsOneBlockPerSample) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.seed = 17;
  o.experiments = {"static_load"};
  const Measurements m = Load(testing::WriteSynth(o, "batch"));
  ASSERT_GT(m.num_positions, 2);
  std::vector<StaticSample> samples;
  for (const ExperimentData& e : m.experiments)
    samples.insert(samples.end(), e.static_samples.begin(), e.static_samples.end());
  ASSERT_GT(samples.size(), 200u);
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  const ChannelScales w{4.0, 3.0, 0.5, 5e-4};
  struct Case {
    std::vector<P> free;  // empty: every static parameter
    int free_positions;
  };
  const std::vector<Case> cases{{{}, kPositionBlock},
                                {{}, 0},
                                {{P::c_z0, P::c_y}, 1},  // 3 lanes
                                {{P::c_z0, P::c_z1, P::c_y, P::b_s, P::c_s}, 2},
                                {{P::c_z1, P::b_s, P::c_s, P::hysteresis, P::hysteresis_flat, P::camber_offset_R,
                                  P::crosstalk_fz_fy, P::var_k1},
                                 3},
                                {{P::c_z0, P::c_z1, P::c_y, P::b_s, P::c_s, P::hysteresis, P::hysteresis_flat,
                                  P::camber_offset_ZC, P::camber_offset_R, P::crosstalk_fz_fy, P::var_k1, P::var_k2},
                                 m.num_positions - 1}};
  for (const Case& c : cases) {
    const auto is_free = [&](P p) { return c.free.empty() || std::find(c.free.begin(), c.free.end(), p) != c.free.end(); };
    const StaticLanes lanes = StaticLanes::Of(is_free, c.free_positions);
    StaticBlock x = GatherStatic(Perturbed(5, 0.1));
    std::array<double, kPositionBlock> e{0.012, -0.007, 0.003, 0, 0};
    const auto evaluate = [&](bool batched) {
      ceres::Problem::Options po;
      po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      po.manifold_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem problem(po);
      if (batched) {
        for (std::size_t at = 0; at < samples.size(); at += 37)
          problem.AddResidualBlock(
              MakeStaticBatch({samples.begin() + static_cast<std::ptrdiff_t>(at),
                               samples.begin() + static_cast<std::ptrdiff_t>(std::min(samples.size(), at + 37))},
                              sw, w, m.num_positions, lanes),
              nullptr, x.data(), e.data());
      } else {
        for (const StaticSample& s : samples)
          problem.AddResidualBlock(StaticLoadResidual::Create(s, sw, w, m.num_positions), nullptr, x.data(), e.data());
      }
      std::vector<int> held_x, held_e;
      for (std::size_t k = 0; k < lanes.x.size(); ++k)
        if (lanes.x[k] < 0) held_x.push_back(static_cast<int>(k));
      for (std::size_t k = 0; k < lanes.e.size(); ++k)
        if (lanes.e[k] < 0) held_e.push_back(static_cast<int>(k));
      if (!held_x.empty()) problem.SetManifold(x.data(), new ceres::SubsetManifold(StaticLanes::kX, held_x));
      if (held_e.size() == lanes.e.size())
        problem.SetParameterBlockConstant(e.data());
      else if (!held_e.empty())
        problem.SetManifold(e.data(), new ceres::SubsetManifold(kPositionBlock, held_e));
      double cost = 0;
      std::vector<double> r;
      ceres::CRSMatrix j;
      EXPECT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &r, nullptr, &j));
      return std::make_tuple(r, j.rows, j.cols, j.values);
    };
    const auto one = evaluate(false), batch = evaluate(true);
    const std::string what = std::to_string(lanes.count) + " lanes";
    ASSERT_EQ(std::get<0>(one).size(), 3 * samples.size());
    EXPECT_EQ(std::get<0>(batch), std::get<0>(one)) << what;
    EXPECT_EQ(std::get<1>(batch), std::get<1>(one)) << what;
    EXPECT_EQ(std::get<2>(batch), std::get<2>(one)) << what;
    EXPECT_EQ(std::get<3>(batch), std::get<3>(one)) << what;
  }
}

// The acceptance case: both mechanisms planted at the default noise,
// fitted from a perturbed start with the full model. The tolerance that
// matters is the one derived from the noise: every identified parameter lies
// within 3 of its own standard deviations of the truth (the stds come from the
// covariance scaled by the residual variance). The 3 % / 10 % bounds of the
// issue are checked as well.
TEST(Recovery, FullModelRecoversPlantedParameters) {
  for (std::uint32_t seed : {11u, 12u, 13u}) {
    synth::Options o;
    o.effects = model::ExtensionSet::All();
    o.seed = seed;
    const Measurements m = Load(testing::WriteSynth(o, "s" + std::to_string(seed)));
    StaticOptions f;
    f.model = model::ExtensionSet::All();
    f.start = Perturbed(seed, 0.25);
    const StaticFit r = FitStatic(m, f);
    ASSERT_TRUE(r.report.usable) << r.report.message;
    EXPECT_TRUE(r.report.converged) << r.report.message;
    const auto rel = [&](P p) { return std::abs(r.state.value[Idx(p)] / o.truth[Idx(p)] - 1.0); };
    EXPECT_LT(rel(P::c_y), 0.03);
    EXPECT_LT(rel(P::b_s), 0.10);
    EXPECT_LT(rel(P::c_s), 0.10);
    // The static experiments identify the static parameters (up to FREFF);
    // the contact-patch laws come from footprints.
    for (std::size_t i = 0; i <= Idx(P::FREFF); ++i) {
      if (i == Idx(P::R0)) {
        EXPECT_FALSE(r.state.identified[i]);  // held at the campaign's unloaded radius
        continue;
      }
      ASSERT_TRUE(r.state.identified[i]) << model::kParamSpecs[i].name;
      EXPECT_LT(std::abs(r.state.value[i] - o.truth[i]), 3.0 * r.state.std[i])
          << model::kParamSpecs[i].name << " seed " << seed << ": " << r.state.value[i] << " +- "
          << r.state.std[i] << " truth " << o.truth[i];
    }
    // The planted circumferential spread (+-1.5 %) is recovered.
    ASSERT_EQ(r.report.position_factors.size(), 3u);
    EXPECT_NEAR(r.report.position_factors[0], 0.985, 0.002);
    EXPECT_NEAR(r.report.position_factors[2], 1.015, 0.002);
  }
}

// The final cost against its expectation. The fit weighs each channel by
// the scatter of its own first-pass residuals, so its cost is n/2 whatever
// the model; the test weighs by the noise synth planted instead. With the
// artefacts the model has no term for switched off (hysteresis, noise in
// the loading coordinate), chi^2 = sum (r / sigma)^2 of a right model is
// n - p within the chi^2 scatter sqrt(2 n); 4 of it. The control: the
// baseline on the same data, far outside.
double Chi2(const StaticFit& r, const synth::Noise& noise, int* n) {
  const std::map<std::string, double> sigma{{"fz", noise.fz}, {"fy", noise.fy}, {"mx", noise.mx}, {"re", noise.re}};
  double chi2 = 0;
  *n = 0;
  for (const ExperimentScore& e : r.experiments) {
    if (!e.fitted) continue;
    for (const ChannelScore& c : e.channels) {
      const auto s = sigma.find(c.channel);
      if (s == sigma.end()) continue;
      for (double v : c.residual) chi2 += (v / s->second) * (v / s->second), ++*n;
    }
  }
  return chi2;
}

TEST(Recovery, FinalCostMatchesThePlantedNoise) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.seed = 31;
  o.noise.hysteresis = 0;
  o.noise.axle_height = 0;
  o.experiments = {"static_load", "rolling_radius"};
  const Measurements m = Load(testing::WriteSynth(o, "chi2"));
  StaticOptions f;
  f.model = model::ExtensionSet::All();
  f.start = Perturbed(31, 0.25);
  const StaticFit full = FitStatic(m, f);
  ASSERT_TRUE(full.report.converged) << full.report.message;
  int n = 0, p = 0;
  const double chi2 = Chi2(full, o.noise, &n);
  for (bool free : full.state.free) p += free;
  p += m.num_positions - 1;  // the circumferential position factors
  ASSERT_GT(n, 1000);
  const double band = 4 * std::sqrt(2.0 * n);
  EXPECT_NEAR(chi2, n - p, band) << "n " << n << " p " << p;
  std::printf("chi2 %.1f n %d p %d band %.1f\n", chi2, n, p, band);
  f.model = model::ExtensionSet::Baseline();
  const StaticFit base = FitStatic(m, f);
  int nb = 0;
  EXPECT_GT(Chi2(base, o.noise, &nb), n - p + band) << "the control: the baseline must not fit to the noise";
}

// A parameter the data push onto a bound of its range is at_bound and never
// identified: a tyre whose axial stiffness (500 N/m) lies below c_y's range
// (1000 N/m up) drives the fit onto the bound. The control: the default
// tyre's c_y (140 N/mm) is identified and off its bounds.
TEST(Bounds, AParameterOnABoundIsNeverIdentified) {
  for (const double c_y : {500.0, 140e3}) {
    synth::Options o;
    o.seed = 35;
    o.experiments = {"static_load", "rolling_radius"};
    o.effects = model::ExtensionSet::Parse("cambered_carcass");
    const std::size_t k = model::Idx(model::P::c_y);
    o.truth[k] = c_y;
    pipeline::CampaignOptions c;
    c.static_fit.model = model::ExtensionSet::Parse("cambered_carcass");
    const pipeline::CampaignFit r = pipeline::FitCampaign(Load(testing::WriteSynth(o, "c" + std::to_string(c_y))), c);
    const bool below = c_y < model::Spec(model::P::c_y).lower;
    EXPECT_TRUE(r.free[k]);
    EXPECT_EQ(r.at_bound[k], below) << r.value[k];
    EXPECT_EQ(r.identified[k], !below) << r.value[k];
    for (std::size_t i = 0; i < model::kNumParams; ++i)
      EXPECT_FALSE(r.identified[i] && r.at_bound[i]) << model::kParamSpecs[i].name;
  }
}

// fit.json's misfit: the worst residual against the measurements' own noise
// (errors in variables included). Clean data with the axle height noisy to
// 0.05 mm fit to the noise; 2.5 % loop hysteresis, which no model in the
// catalogue has, and the baseline on a tyre with both static mechanisms
// are far above it.
TEST(Misfit, SaysWhenTheResidualIsFarAboveTheNoise) {
  const auto misfit = [](double hysteresis, const model::ExtensionSet& model, const std::string& name) {
    synth::Options o;
    o.effects = model::ExtensionSet::All();
    o.seed = 33;
    o.noise.hysteresis = hysteresis;
    o.noise.axle_height = 0.05e-3;
    o.experiments = {"static_load", "rolling_radius"};
    pipeline::CampaignOptions c;
    c.static_fit.model = model;
    return pipeline::FitCampaign(Load(testing::WriteSynth(o, name)), c).misfit;
  };
  const pipeline::Misfit clean = misfit(0.0, model::ExtensionSet::All(), "clean");
  EXPECT_FALSE(clean.far) << clean.group << " " << clean.ratio;
  EXPECT_LT(clean.ratio, 1.5) << clean.group;
  const pipeline::Misfit loops = misfit(0.025, model::ExtensionSet::All(), "loops");
  EXPECT_TRUE(loops.far) << loops.group << " " << loops.ratio;
  EXPECT_NE(loops.group.find("static_load"), std::string::npos) << loops.group;
  const pipeline::Misfit base = misfit(0.0, model::ExtensionSet::Baseline(), "base");
  EXPECT_TRUE(base.far) << base.group << " " << base.ratio;
  std::printf("misfit: clean %.2f (%s), loops %.2f (%s), baseline %.2f (%s)\n", clean.ratio, clean.group.c_str(),
              loops.ratio, loops.group.c_str(), base.ratio, base.group.c_str());
}

// Fitting the same data with the baseline leaves the non-lagging lateral
// force unexplained: its Fy residual is far above the full model's.
TEST(Recovery, BaselineLeavesLargeFyResidual) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.seed = 21;
  const Measurements m = Load(testing::WriteSynth(o, "c"));
  StaticOptions f;
  f.model = model::ExtensionSet::All();
  const StaticFit full = FitStatic(m, f);
  f.model = model::ExtensionSet::Baseline();
  const StaticFit base = FitStatic(m, f);
  ASSERT_TRUE(full.report.usable && base.report.usable);
  const double fy_full = ChannelRms(full, "fy"), fy_base = ChannelRms(base, "fy");
  // Full model: Fy residual at the planted noise + hysteresis level (< 15 N).
  EXPECT_LT(fy_full, 15.0);
  EXPECT_GT(fy_base, 10.0 * fy_full);
  EXPECT_GT(base.nrmse, 5.0 * full.nrmse);
  // The baseline has no contour: b_s, c_s are not identified, not invented.
  EXPECT_FALSE(base.state.identified[Idx(P::b_s)]);
  EXPECT_FALSE(base.state.identified[Idx(P::c_s)]);
  EXPECT_FALSE(base.state.free[Idx(P::b_s)]);
}

// Standard deviations are the noise's: doubling the noise doubles them.
TEST(Uncertainty, StdScalesWithNoise) {
  std::array<double, 2> sd{};
  for (int k = 0; k < 2; ++k) {
    synth::Options o;
    o.effects = model::ExtensionSet::All();
    o.seed = 31;
    o.noise_level = 1.0 + k;
    const StaticFit r = FitStatic(Load(testing::WriteSynth(o, "n" + std::to_string(k))), {});
    sd[k] = r.state.std[Idx(P::c_y)];
  }
  EXPECT_GT(sd[1] / sd[0], 1.6);
  EXPECT_LT(sd[1] / sd[0], 2.5);
}

// Parameters no experiment can see are held and marked, never invented.
TEST(Identifiability, WithoutRollingRadiusTheReffLawIsNotIdentified) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.experiments = {"static_load"};
  const StaticFit r = FitStatic(Load(testing::WriteSynth(o, "s")), {});
  ASSERT_TRUE(r.report.usable);
  for (P p : {P::BREFF, P::DREFF, P::FREFF}) {
    EXPECT_FALSE(r.state.identified[Idx(p)]);
    EXPECT_TRUE(std::isnan(r.state.std[Idx(p)]));
    EXPECT_EQ(r.state.value[Idx(p)], model::Spec(p).default_value);
  }
  EXPECT_TRUE(r.state.identified[Idx(P::c_y)]);
}

TEST(Identifiability, R0WhenAsked) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.truth[Idx(P::R0)] = 0.301;
  o.seed = 5;
  Measurements m = Load(testing::WriteSynth(o, "r"));
  m.unloaded_radius = 0.295;  // a poor tape measurement
  StaticOptions f;
  f.also_free = {P::R0};
  f.start = Perturbed(5, 0.1);
  (*f.start)[Idx(P::R0)] = 0.295;  // the tape measurement is the start
  const StaticFit r = FitStatic(m, f);
  ASSERT_TRUE(r.state.identified[Idx(P::R0)]);
  EXPECT_LT(std::abs(r.state.value[Idx(P::R0)] - 0.301), 3 * r.state.std[Idx(P::R0)]);
  EXPECT_LT(r.state.std[Idx(P::R0)], 1e-4);
}

// Holdout experiments are scored but never fitted.
TEST(Holdout, ScoredNotFitted) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.holdout = {"static_z_30"};
  const StaticFit r = FitStatic(Load(testing::WriteSynth(o, "h")), {});
  bool seen = false;
  for (const ExperimentScore& e : r.experiments)
    if (e.id == "static_z_30") {
      seen = true;
      EXPECT_TRUE(e.holdout);
      EXPECT_FALSE(e.fitted);
      EXPECT_LT(e.nrmse, 0.05);  // predicts the unseen camber
    }
  EXPECT_TRUE(seen);
}

// The held-out score leaves out a channel that is noise alone: a loop of
// 200 samples (a ramp of 3000 N with 3 N of noise, residual 10 N rms) beside
// an Fy of noise only (residual at the noise): SignalNrmse is the ramp's
// nrmse alone, CombinedNrmse five times more, nearly all of it the noise
// channel's. A channel of fewer than 8 samples (no noise estimate) counts;
// noise everywhere is NaN. Broken (no channel left out) the first
// expectation fails by a factor of 5.
TEST(Holdout, SignalNrmseLeavesOutChannelsThatAreNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> fz, fy, rz, ry;
  for (int i = 0; i < 200; ++i) {
    const double ramp = 3000.0 * (i < 100 ? i : 199 - i) / 99.0;
    fz.push_back(ramp + 3 * g(rng)), rz.push_back(10 * g(rng));
    fy.push_back(3 * g(rng)), ry.push_back(3 * g(rng));
  }
  const ChannelScore z = MakeChannel("fz", rz, fz), y = MakeChannel("fy", ry, fy);
  EXPECT_NEAR(SignalNrmse({z, y}), z.nrmse, 1e-15);
  EXPECT_GT(CombinedNrmse({z, y}), 5 * SignalNrmse({z, y}));
  const ChannelScore few = MakeChannel("a", {0.001, -0.002, 0.001}, {0.05, 0.06, 0.07});
  EXPECT_NEAR(SignalNrmse({y, few}), few.nrmse, 1e-15);
  EXPECT_TRUE(std::isnan(SignalNrmse({y})));
}

// A fit that runs out of iterations is a result, not an exception.
TEST(NonConvergence, IsReportedNotThrown) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  const Measurements m = Load(testing::WriteSynth(o, "x"));
  StaticOptions f;
  f.max_iterations = 1;
  f.start = Perturbed(99, 0.6);
  StaticFit r;
  EXPECT_NO_THROW(r = FitStatic(m, f));
  EXPECT_FALSE(r.report.converged);
  EXPECT_FALSE(r.report.message.empty());
}

// Load-cell glitches: 2 % of the static rows read Fz 5000 N too high. They
// pull the least-squares radial law far from the truth (the control: c_z0
// off by more than 5 standard deviations of the fit of the clean data), and
// the Huber fit stays within 3 of them, against the truth synth planted.
// (Glitches in Fy alone do not hurt: the pooled channel weights then let the
// clean Fz carry c_y.)
TEST(Robust, HuberLossSurvivesOutliersThatHurtLeastSquares) {
  synth::Options o;
  o.effects = model::ExtensionSet::All();
  o.seed = 8;
  // No loop hysteresis: its residual, correlated along each branch,
  // inflates the clean fit's stds (AR(1)), which are this test's yardstick.
  o.noise.hysteresis = 0;
  const Measurements clean = Load(testing::WriteSynth(o, "o"));
  Measurements m = clean;
  std::mt19937 rng(1);
  int spiked = 0;
  for (ExperimentData& e : m.experiments)
    for (StaticSample& s : e.static_samples)
      if (rng() % 50 == 0) s.fz += 5000.0, ++spiked;
  ASSERT_GT(spiked, 20);
  const model::ParamVector truth = synth::PlantedTruth(o);
  StaticOptions f;
  f.start = Perturbed(8, 0.1);
  const StaticFit reference = FitStatic(clean, f);
  const StaticFit plain = FitStatic(m, f);
  f.loss = Loss::huber;
  const StaticFit robust = FitStatic(m, f);
  const std::size_t k = Idx(P::c_z0);
  ASSERT_TRUE(reference.state.identified[k] && plain.state.identified[k] && robust.state.identified[k]);
  EXPECT_GT(std::abs(plain.state.value[k] - truth[k]), 5 * reference.state.std[k])
      << "the control: these outliers must hurt least squares: " << plain.state.value[k] << " against " << truth[k];
  for (P p : {P::c_z0, P::c_z1, P::c_y})
    EXPECT_LT(std::abs(robust.state.value[Idx(p)] - truth[Idx(p)]), 3 * reference.state.std[Idx(p)])
        << model::Spec(p).name << ": " << robust.state.value[Idx(p)] << " against " << truth[Idx(p)]
        << " (clean fit's std " << reference.state.std[Idx(p)] << ")";
}

}  // namespace
}  // namespace mcswift::fit
