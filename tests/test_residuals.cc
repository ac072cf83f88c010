// The residual functors of the contact-patch, enveloping, relaxation and drum
// fits (the static ones are checked in test_fit.cc): ceres::GradientChecker on
// every templated functor, at realistic samples and runs made from the
// default parameters with seeded noise; the drum's (automatic differentiation
// through the simulation for the ring, central differences for the contact
// law) column by column against Ridders' extrapolation; and a non-finite
// input rejected by every functor.
#include <ceres/covariance.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "fit/covariance.h"
#include "fit/drum_residual.h"
#include "fit/enveloping_residual.h"
#include "fit/measurements.h"
#include "fit/relaxation_residuals.h"
#include "fit/residuals.h"
#include "gradient_check.h"
#include "model/contact_patch.h"
#include "model/drum_contact.h"
#include "model/relaxation.h"
#include "model/tandem.h"

namespace mcswift::fit {
namespace {

using model::Idx;
using model::P;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A footprint at 1300 N and 20 deg, 3 % longer and 2 % narrower than the
// default laws give (as a print's scatter would).
FootprintSample Footprint(const model::Switches& sw) {
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  FootprintSample f;
  f.fz = 1300;
  f.camber = 20 * kDeg;
  f.print.a_m = 1.03 * model::ContactHalfLength(p, sw, f.fz, f.camber);
  f.print.b_m = 0.98 * model::ContactHalfWidth(p, f.fz);
  return f;
}

// The contact-length law's parameters with a camber effect (the defaults have none).
std::array<double, 4> LengthLaw() {
  const model::ParamVector x = model::DefaultParams();
  return {x[Idx(P::q_a1)], x[Idx(P::q_a2)], 0.3, -0.2};
}

TEST(GradientChecker, ContactLawFunctors) {
  const model::ParamVector x = model::DefaultParams();
  const std::array<double, 4> qa = LengthLaw();
  const std::array<double, 2> qb{x[Idx(P::q_b1)], x[Idx(P::q_b2)]};
  for (const model::ExtensionSet& ext : {model::ExtensionSet::Baseline(), model::ExtensionSet::All()}) {
    const model::Switches sw = model::Switches::From(ext);
    const FootprintSample f = Footprint(sw);
    std::unique_ptr<ceres::CostFunction> length(ContactLengthResidual::Create(f, sw));
    testing::ExpectJacobiansAgree(*length, {qa.data()}, "ContactLengthResidual");
    std::unique_ptr<ceres::CostFunction> width(ContactWidthResidual::Create(f));
    testing::ExpectJacobiansAgree(*width, {qb.data()}, "ContactWidthResidual");
  }
}

TEST(Residuals, ContactLawsRejectNaN) {
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  FootprintSample f = Footprint(sw);
  std::array<double, 4> qa = LengthLaw();
  qa[0] = kNaN;
  double r = 0;
  EXPECT_FALSE(ContactLengthResidual(f, sw)(qa.data(), &r));
  f.print.b_m = kNaN;  // a sample the image analysis could not measure
  const model::ParamVector x = model::DefaultParams();
  const std::array<double, 2> qb{x[Idx(P::q_b1)], x[Idx(P::q_b2)]};
  EXPECT_FALSE(ContactWidthResidual(f)(qb.data(), &r));
}

// The tandem of the default parameters at the run's load and camber.
model::Tandem<double> DefaultTandem(const model::Switches& sw, double fz0, double camber) {
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  return model::MakeTandem(p, model::ContactHalfLength(p, sw, fz0, camber));
}

// A 20 mm step at 1300 N as synth writes one (air spring: the load follows
// the rise a little), every 2 cm of travel, the rise with 50 um of noise.
EnvelopeRun StepRun(const model::Switches& sw, std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  EnvelopeRun run;
  run.road = model::Road::Step(0.02);
  run.fz0 = 1300;
  const model::Tandem<double> t = DefaultTandem(sw, run.fz0, 0.0);
  for (double x = -0.35; x <= 0.45; x += 0.02) {
    EnvelopeSample s;
    s.x = x;
    s.fz = run.fz0 + 2000 * model::TandemEnvelope(t, run.road, x).w + 5 * g(rng);
    s.rise = model::StepAxleRise(p, t, run.road, x, s.fz, run.fz0) + 5e-5 * g(rng);
    run.samples.push_back(s);
  }
  return run;
}

// A 10 x 25 mm cleat at 1300 N and 10 deg, fixed axle, Fz and Fx with 5 N of noise, every cm.
EnvelopeRun CleatRun(const model::Switches& sw, std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  EnvelopeRun run;
  run.fixed_axle = true;
  run.has_fx = true;
  run.road = model::Road::Cleat(0.01, 0.025);
  run.fz0 = 1300;
  run.camber = 10 * kDeg;
  const model::Tandem<double> t = DefaultTandem(sw, run.fz0, run.camber);
  for (double x = -0.3; x <= 0.35; x += 0.01) {
    const model::CleatForces<double> f = model::CleatResponse(p, t, run.road, x, run.fz0);
    run.samples.push_back({x, f.fz + 5 * g(rng), 0.0, f.fx + 5 * g(rng)});
  }
  return run;
}

// The tandem parameters 3 % off the defaults the runs were made with, and
// the contact length's camber law off its defaults (the block's last two).
std::array<double, kTandemBlock> TandemGuess() {
  const model::ParamVector x = model::DefaultParams();
  return {1.03 * x[Idx(P::p_ae)], 0.97 * x[Idx(P::p_be)], 1.03 * x[Idx(P::c_e)], 0.97 * x[Idx(P::p_ls)],
          x[Idx(P::q_ag1)] + 0.05, x[Idx(P::q_ag2)] + 0.2};
}

TEST(GradientChecker, EnvelopeRunFunctor) {
  std::mt19937 rng(3);
  const model::ParamVector x = model::DefaultParams();
  const std::array<double, kTandemBlock> q = TandemGuess();
  const double tau = 2e-5;  // the polish's smooth max (EnvelopingSearch::tau)
  for (const model::ExtensionSet& ext : {model::ExtensionSet::Baseline(), model::ExtensionSet::All()}) {
    const model::Switches sw = model::Switches::From(ext);
    const EnvelopeWeights w;
    std::unique_ptr<ceres::CostFunction> step(EnvelopeRunResidual::Create(StepRun(sw, rng), x, sw, w, tau));
    testing::ExpectJacobiansAgree(*step, {q.data()}, "EnvelopeRunResidual, step");
    std::unique_ptr<ceres::CostFunction> cleat(EnvelopeRunResidual::Create(CleatRun(sw, rng), x, sw, w, tau));
    testing::ExpectJacobiansAgree(*cleat, {q.data()}, "EnvelopeRunResidual, cleat");
  }
}

TEST(Residuals, EnvelopeRunRejectsNaN) {
  std::mt19937 rng(4);
  const model::ParamVector x = model::DefaultParams();
  const model::Switches sw;
  std::array<double, kTandemBlock> q = TandemGuess();
  const EnvelopeRun cleat = CleatRun(sw, rng);
  std::vector<double> r(static_cast<std::size_t>(NumResiduals(cleat, 1)));
  EXPECT_TRUE(EnvelopeRunResidual(cleat, x, sw, {}, 2e-5)(q.data(), r.data()));
  q[1] = kNaN;  // p_be
  EXPECT_FALSE(EnvelopeRunResidual(cleat, x, sw, {}, 2e-5)(q.data(), r.data()));
  EnvelopeRun step = StepRun(sw, rng);
  step.samples[7].rise = kNaN;
  r.assign(static_cast<std::size_t>(NumResiduals(step, 1)), 0.0);
  EXPECT_FALSE(EnvelopeRunResidual(step, x, sw, {}, 2e-5)(TandemGuess().data(), r.data()));
}

// A relaxation run as the Flatplank records it: Fy from Fy_nl = -60 N relaxing
// to -150 N over sigma_y = 0.12 m from x0 = 21.3 mm, every 5 mm over 0.8 m, 2 N of noise.
RelaxationRun RelaxRun() {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  RelaxationRun run;
  run.fz = 1300;
  run.camber = 20 * kDeg;
  for (int i = 0; i <= 160; ++i) {
    run.x.push_back(0.005 * i);
    run.fy.push_back(model::RelaxationFy(-150.0, -60.0, 0.0213, 0.12, run.x.back()) + 2 * g(rng));
  }
  return run;
}

// One run's sigma_y, 5 % above the default law, +- 4 mm.
RelaxationLengthSample LengthSampleOf(const model::Switches& sw) {
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  RelaxationLengthSample s;
  s.fz = 1700;
  s.camber = 30 * kDeg;
  s.sigma = 1.05 * model::RelaxationLength(p, sw, s.fz, s.camber, 1300.0);
  s.sigma_std = 0.004;
  return s;
}

// The lateral stiffness at the sample's load and camber, at a 20 mm deflection.
double LateralStiffnessOf(const RelaxationLengthSample& s) {
  const model::TireParams<double> p = model::Unpack(model::DefaultParams().data());
  return model::LateralStiffness(p, s.camber, 0.02);
}

TEST(GradientChecker, RelaxationFunctors) {
  // Fy_ss, Fy_nl, x0, sigma_y; x0 off the 5 mm grid: at a sample, Fy has a
  // kink in x0 (the tyre starts rolling there) that no derivative matches.
  const std::array<double, 4> q_run{-140.0, -65.0, 0.0187, 0.11};
  std::unique_ptr<ceres::CostFunction> run(RelaxationRunResidual::Create(RelaxRun()));
  testing::ExpectJacobiansAgree(*run, {q_run.data()}, "RelaxationRunResidual");
  const model::ParamVector x = model::DefaultParams();
  const std::array<double, 3> q_law{x[Idx(P::PTY1)], x[Idx(P::PTY2)], 0.4};
  for (const model::ExtensionSet& ext : {model::ExtensionSet::Baseline(), model::ExtensionSet::All()}) {
    const model::Switches sw = model::Switches::From(ext);
    std::unique_ptr<ceres::CostFunction> law(RelaxationLawResidual::Create(LengthSampleOf(sw), 1300.0, x, sw));
    testing::ExpectJacobiansAgree(*law, {q_law.data()}, "RelaxationLawResidual");
  }
  const RelaxationLengthSample s = LengthSampleOf(model::Switches{});
  const model::CorneringStiffnessLaw known{0, 0, 2, 1300};  // PKY4, FNOMIN; PKY1, PKY2 fitted
  const std::array<double, 2> q_phys{18.0, 1.7};
  std::unique_ptr<ceres::CostFunction> phys(PhysicalLawResidual::Create(s, LateralStiffnessOf(s), known));
  testing::ExpectJacobiansAgree(*phys, {q_phys.data()}, "PhysicalLawResidual");
}

TEST(Residuals, RelaxationFunctorsRejectNaN) {
  RelaxationRun bad = RelaxRun();
  bad.fy[40] = kNaN;
  const std::array<double, 4> q_run{-140.0, -65.0, 0.0187, 0.11};
  std::vector<double> r(bad.x.size());
  EXPECT_TRUE(RelaxationRunResidual(RelaxRun())(q_run.data(), r.data()));
  EXPECT_FALSE(RelaxationRunResidual(bad)(q_run.data(), r.data()));

  const model::ParamVector x = model::DefaultParams();
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  const std::array<double, 3> q_law{x[Idx(P::PTY1)], kNaN, 0.4};
  double e = 0;
  EXPECT_FALSE(RelaxationLawResidual(LengthSampleOf(sw), 1300.0, x, sw)(q_law.data(), &e));

  const RelaxationLengthSample s = LengthSampleOf(model::Switches{});
  const std::array<double, 2> q_phys{kNaN, 1.7};
  EXPECT_FALSE(PhysicalLawResidual(s, LateralStiffnessOf(s), {0, 0, 2, 1300})(q_phys.data(), &e));
}

// The drum fit's blocks at the seed ring: q (kRingFitted), the cleat's
// start, the masses (kRingMasses), the contact length's camber law.
struct DrumBlocks {
  double q[8], start[1], mass[3], law[2];
  explicit DrumBlocks(const DrumMeasurement& run) : start{run.cleat.start}, law{0.0, 0.0} {
    const model::RingParams<double> seed = model::SeedRing();
    for (int k = 0; k < 8; ++k) q[k] = seed.*kRingFitted[k].field;
    for (int k = 0; k < 3; ++k) mass[k] = seed.*kRingMasses[k].field;
  }
  std::vector<const double*> Pointers() const { return {q, start, mass, law}; }
};

// A short drum cleat run at 30 km/h and 10 deg (fx, fy and fz fitted), 40 ms
// at 10 kHz, measured on a ring 5 % stiffer than the seed's, 3 N of noise.
DrumMeasurement MakeDrumRun() {
  const model::ParamVector x = model::DefaultParams();
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  const double speed = 30 / 3.6, camber = 10 * kDeg;
  const model::DrumSetup setup = model::MakeDrumSetup(x, sw, 1300, camber, speed);
  DrumMeasurement run;
  run.id = "drum";
  run.contact = setup.contact;
  run.tandem = setup.tandem;
  run.source = {x, sw, 1300, speed, 0, std::nullopt, {}};
  run.cleat.duration = 0.04;
  run.cleat.start = -0.06;
  model::RingParams<double> truth = model::SeedRing();
  truth.f_xz *= 1.05;
  truth.f_y *= 1.05;
  const sim::DrumRun s = SimulateDrumRun(run, truth, run.cleat.start);
  EXPECT_TRUE(s.ok) << s.message;
  std::mt19937 rng(6);
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    run.fx.push_back(s.fx[i] + 3 * g(rng));
    run.fy.push_back(s.fy[i] + 3 * g(rng));
    run.fz.push_back(s.fz[i] + 3 * g(rng));
  }
  return run;
}

DrumWeights DrumWeightsOf() {
  DrumWeights w;
  w.fx = w.fy = w.fz = 1 / 3.0;
  return w;
}

// The drum residual's cost function evaluates, and its Jacobian is finite
// and sees the ring, the timing, the masses and (with law_free) the contact
// length's law.
TEST(DrumResidual, CreateEvaluatesWithAFiniteJacobian) {
  const DrumMeasurement run = MakeDrumRun();
  const DrumBlocks b(run);
  std::unique_ptr<ceres::CostFunction> cf(DrumResidual::Create(run, model::SeedRing(), DrumWeightsOf(), true, true));
  const int m = DrumResidual::NumResiduals(run, true);
  ASSERT_EQ(cf->num_residuals(), m);
  ASSERT_EQ(m, 3 * static_cast<int>(run.fz.size()));
  std::vector<double> r(static_cast<std::size_t>(m));
  const std::vector<int> sizes{8, 1, 3, 2};
  std::vector<std::vector<double>> jac;
  std::vector<double*> jp;
  for (int n : sizes) jac.emplace_back(static_cast<std::size_t>(m * n), kNaN);
  for (std::vector<double>& j : jac) jp.push_back(j.data());
  ASSERT_TRUE(cf->Evaluate(b.Pointers().data(), r.data(), jp.data()));
  double ss = 0;
  for (double v : r) ss += v * v;
  EXPECT_TRUE(std::isfinite(ss));
  EXPECT_GT(ss / m, 1.5) << "the seed ring should miss a ring 5 % stiffer by more than the noise";
  for (std::size_t k = 0; k < jac.size(); ++k) {
    double norm = 0;
    for (double v : jac[k]) {
      ASSERT_TRUE(std::isfinite(v)) << "block " << k;
      norm += v * v;
    }
    EXPECT_GT(norm, 0) << "block " << k << " does not move the residuals";
  }
}

// The Jacobian the fit uses (one ceres::Jet run through the RK4 simulation
// for q, the start and the masses; central differences in double for the
// contact law) against GradientChecker's Ridders extrapolation of the double
// residuals, every block, column by column: |J_col - J_ridders_col| /
// |J_ridders_col| below 1e-4. The run is cambered (fy fitted), and the
// residual springs follow the belt (model::ResidualStiffness): held as
// double constants in the Jet run, the f_xz and m_b columns miss them (by
// 32 % and 27 % when only the vertical one followed). The point is off the measured ring in
// every block. Ridders' steps stay below 1 um of the start (2.5e-7 relative,
// floored at 2.5e-7 absolute, 3 extrapolations from 4 times that): the
// residuals are piecewise smooth in the start, the road's kinks (where a
// cam meets a cleat edge) crossing RK4's stage times every few um of it,
// each crossing moving that column by up to ~0.7 % (Ridders' default steps,
// up to 512 times the initial one, straddle them: 0.4-0.8 % off). Worst
// column seen: 1.3e-7. The start alone (the timing pass) and q with the
// start (the masses held) give the same columns from smaller Jets.
TEST(DrumResidual, AutodiffJacobianMatchesRiddersOnEveryBlock) {
  const DrumMeasurement run = MakeDrumRun();
  ASSERT_GT(std::abs(run.contact.camber), 0.1);
  DrumBlocks b(run);
  for (int k = 0; k < 8; ++k) b.q[k] *= k % 2 ? 0.97 : 1.04;
  b.start[0] += 1.5 * run.contact.speed / run.cleat.fs;
  b.mass[0] *= 1.05;
  b.mass[1] *= 0.96;
  b.mass[2] *= 1.03;
  b.law[0] = 0.1;
  b.law[1] = 0.5;
  std::unique_ptr<ceres::CostFunction> cf(DrumResidual::Create(run, model::SeedRing(), DrumWeightsOf(), true, true));
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 2.5e-7;
  nd.max_num_ridders_extrapolations = 3;
  ceres::GradientChecker checker(cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  ceres::GradientChecker::ProbeResults results;
  const std::vector<const double*> params = b.Pointers();
  checker.Probe(params.data(), 1e-6, &results);
  ASSERT_TRUE(results.return_value);
  static const char* const kBlock[4] = {"q", "start", "mass", "law"};
  double worst = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::MatrixXd& ja = results.jacobians[k];
    const Eigen::MatrixXd& jn = results.numeric_jacobians[k];
    for (Eigen::Index j = 0; j < ja.cols(); ++j) {
      ASSERT_GT(jn.col(j).norm(), 0) << kBlock[k] << " " << j;
      const double gap = (ja.col(j) - jn.col(j)).norm() / jn.col(j).norm();
      worst = std::max(worst, gap);
      EXPECT_LT(gap, 1e-4) << "block " << kBlock[k] << " column " << j << ": |J| " << jn.col(j).norm();
    }
  }
  RecordProperty("worst_column_gap", std::to_string(worst));
  // The same columns from the smaller Jets, and the residuals from the Jet
  // run as from the double one.
  const int m = DrumResidual::NumResiduals(run, true);
  std::vector<double> r(static_cast<std::size_t>(m)), r_jet(r), j_start(r), j_q(static_cast<std::size_t>(8 * m));
  ASSERT_TRUE(cf->Evaluate(params.data(), r.data(), nullptr));
  std::array<double*, 5> timing{nullptr, j_start.data(), nullptr, nullptr, nullptr};
  ASSERT_TRUE(cf->Evaluate(params.data(), r_jet.data(), timing.data()));
  for (int i = 0; i < m; ++i) {
    ASSERT_NEAR(r_jet[static_cast<std::size_t>(i)], r[static_cast<std::size_t>(i)], 1e-12 * (1 + std::abs(r[i])));
    ASSERT_NEAR(j_start[static_cast<std::size_t>(i)], results.jacobians[1](i, 0),
                1e-12 * results.jacobians[1].col(0).lpNorm<Eigen::Infinity>());
  }
  std::array<double*, 5> ring{j_q.data(), j_start.data(), nullptr, nullptr, nullptr};
  ASSERT_TRUE(cf->Evaluate(params.data(), r_jet.data(), ring.data()));
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < 8; ++k)
      ASSERT_NEAR(j_q[static_cast<std::size_t>(8 * i + k)], results.jacobians[0](i, k),
                  1e-12 * results.jacobians[0].col(k).lpNorm<Eigen::Infinity>());
}

// A ring the simulation cannot follow (RK4 at 20 kHz goes unstable for a
// 1 MHz belt mode) or a NaN ring parameter: sim::SimulateDrumCleat reports
// ok = false, and the functor returns true with every residual 1e3 (in noise
// units) -- a large, finite cost, not a NaN and not a failed evaluation --
// and, with the Jacobian asked, a zero Jacobian. A NaN in the measured
// record, with a simulation that runs, is rejected, with or without it.
TEST(DrumResidual, FailedSimulationIsPenalisedNotNaN) {
  const DrumMeasurement run = MakeDrumRun();
  const DrumResidual f(run, model::SeedRing(), DrumWeightsOf(), true, false);
  const int m = DrumResidual::NumResiduals(run, true);
  std::vector<double> r(static_cast<std::size_t>(m));
  std::vector<std::vector<double>> jac;
  for (int n : {8, 1, 3, 2}) jac.emplace_back(static_cast<std::size_t>(m * n), kNaN);
  std::array<double*, 5> jp{jac[0].data(), jac[1].data(), jac[2].data(), jac[3].data(), nullptr};
  for (double f_xz : {1e6, kNaN}) {
    DrumBlocks b(run);
    b.q[0] = f_xz;
    const model::RingParams<double> ring = WithRingMasses(WithRingQ(model::SeedRing(), b.q), b.mass);
    EXPECT_FALSE(SimulateDrumRun(run, ring, b.start[0]).ok) << "f_xz " << f_xz;
    ASSERT_TRUE(f(b.q, b.start, b.mass, b.law, r.data())) << "f_xz " << f_xz;
    for (double v : r) ASSERT_EQ(v, 1e3) << "f_xz " << f_xz;
    r.assign(r.size(), kNaN);
    ASSERT_TRUE(f.Evaluate(b.Pointers().data(), r.data(), jp.data())) << "f_xz " << f_xz;
    for (double v : r) ASSERT_EQ(v, 1e3) << "f_xz " << f_xz;
    for (const std::vector<double>& j : jac)
      for (double v : j) ASSERT_EQ(v, 0.0) << "f_xz " << f_xz;
  }
  DrumMeasurement bad = run;
  bad.fz[100] = kNaN;
  const DrumBlocks b(bad);
  const DrumResidual g(bad, model::SeedRing(), DrumWeightsOf(), true, false);
  EXPECT_FALSE(g(b.q, b.start, b.mass, b.law, r.data()));
  EXPECT_FALSE(g.Evaluate(b.Pointers().data(), r.data(), jp.data()));
}

// A mean fitted to n unit-weighted samples whose errors are equicorrelated
// (rho): by hand, var = (1 + (n - 1) rho) / n; with independent errors
// 1 / n, as ceres::Covariance has it. And a manifold that holds a
// coordinate leaves it a zero row and column. Broken (J^T J in place of
// J^T C J) the correlated variance is 1 / n, 3.4 times too small here.
struct MeanResidual {
  double y;
  template <class T>
  bool operator()(const T* q, T* r) const {
    r[0] = q[0] + 0.5 * q[1] - T(y);
    return true;
  }
};

TEST(Covariance, CorrelatedResidualsByHand) {
  const int n = 9;
  const double rho = 0.3;
  double q[2] = {0, 0};
  ceres::Problem problem;
  for (int i = 0; i < n; ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MeanResidual, 1, 2>(new MeanResidual{0.1 * i}), nullptr, q);
  problem.SetManifold(q, new ceres::SubsetManifold(2, {1}));
  ceres::Solver::Options so;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  Eigen::MatrixXd corr = Eigen::MatrixXd::Constant(n, n, rho);
  corr.diagonal().setOnes();
  const std::vector<double> c = CorrelatedResidualCovariance(problem, {q}, corr);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0], (1 + (n - 1) * rho) / n, 1e-12);
  EXPECT_EQ(c[1], 0);
  EXPECT_EQ(c[3], 0);
  const std::vector<double> independent = CorrelatedResidualCovariance(problem, {q}, Eigen::MatrixXd::Identity(n, n));
  EXPECT_NEAR(independent[0], 1.0 / n, 1e-12);
  EXPECT_TRUE(CorrelatedResidualCovariance(problem, {q}, Eigen::MatrixXd::Identity(n - 1, n - 1)).empty());
}

// A line a + b x fitted to G = 12 groups of 40 or 60 samples whose misfit
// is shared within a group (an offset d_g ~ N(0, 0.5^2), the data's
// contact not the model's, over a run) besides white noise of 0.1: over
// 300 seeded campaigns the std of a is about 0.5 / sqrt(12) = 0.144. The
// group sandwich (GroupSandwichCovariance, the ring fit's stds over its
// runs) gives it within 20 % (the spread's own standard error is 4 %);
// J^T J s^2 gives 0.019, as the ring's stds did. Broken (every sample its
// own group) the sandwich gives J^T J s^2's 0.019 too, and the test fails.
struct LineResidual {
  double x, y;
  template <class T>
  bool operator()(const T* q, T* r) const {
    r[0] = q[0] + q[1] * T(x) - T(y);
    return true;
  }
};

TEST(Covariance, GroupSandwichCoversAMisfitSharedWithinGroups) {
  std::mt19937 rng(17);
  std::normal_distribution<double> unit(0, 1);
  std::uniform_real_distribution<double> along(-1, 1);
  const int g = 12;
  std::vector<int> sizes;
  for (int k = 0; k < g; ++k) sizes.push_back(k % 2 ? 60 : 40);
  std::vector<double> a, sandwich, model_based;
  for (int rep = 0; rep < 300; ++rep) {
    double q[2] = {0, 0};
    ceres::Problem problem;
    int n = 0;
    for (int size : sizes) {
      const double offset = 0.5 * unit(rng);
      for (int i = 0; i < size; ++i, ++n) {
        const double x = along(rng);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(
                                     new LineResidual{x, 1 + 2 * x + offset + 0.1 * unit(rng)}),
                                 nullptr, q);
      }
    }
    ceres::Solver::Options so;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    a.push_back(q[0]);
    const std::vector<double> c = GroupSandwichCovariance(problem, {q}, sizes);
    ASSERT_EQ(c.size(), 4u);
    sandwich.push_back(std::sqrt(c[0]));
    const std::vector<double> m = BlockCovariance(problem, q, 2);
    model_based.push_back(std::sqrt(m[0] * 2 * summary.final_cost / (n - 2)));
  }
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  const double a_mean = mean(a);
  double spread = 0;
  for (double v : a) spread += (v - a_mean) * (v - a_mean);
  spread = std::sqrt(spread / static_cast<double>(a.size() - 1));
  std::printf("std of a: spread %.4f, group sandwich %.4f, J^T J s^2 %.4f\n", spread, mean(sandwich),
              mean(model_based));
  EXPECT_NEAR(spread, 0.5 / std::sqrt(12.0), 0.15 * 0.5 / std::sqrt(12.0));
  EXPECT_NEAR(mean(sandwich) / spread, 1.0, 0.2);
  EXPECT_LT(mean(model_based), 0.25 * spread);
  // Fewer than two groups: nothing to form.
  double q[2] = {0, 0};
  ceres::Problem one;
  one.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(new LineResidual{0, 1}), nullptr, q);
  one.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 2>(new LineResidual{1, 2}), nullptr, q);
  EXPECT_TRUE(GroupSandwichCovariance(one, {q}, {2}).empty());
}

// Issue 19: the static fit's model-based covariance, (J^T J)^-1 from one
// evaluation (NormalMatrix, ScaledPseudoInverse, TangentToAmbient), is
// Ceres's DENSE_SVD covariance of the same solved problem: a quadratic
// y = a + 1e4 b x + c x^2 + d (x^2 + eps x^3) + e x^4 + f x^5, a held by
// a SubsetManifold, f a nuisance block beside them.
// WellConditioned refuses where Ceres's test (singular values of J against
// sqrt(1e-14)) refuses: with eps 1e-9 the columns of c and d are one, with
// 1 they are not. Fails with the ambient mapping left out (the held
// coefficient's row is then another's) or with the conditioning test
// skipped (checked, both).
struct CubicResidual {
  double x, y, eps;
  template <class T>
  bool operator()(const T* q, const T* nuisance, T* r) const {
    const T u(x);
    r[0] = q[0] + 1e4 * q[1] * u + q[2] * u * u + q[3] * (u * u + eps * u * u * u) + q[4] * u * u * u * u +
           nuisance[0] * u * u * u * u * u - T(y);
    return true;
  }
};

TEST(Covariance, NormalMatrixInverseIsCeresDenseSvdCovariance) {
  for (double eps : {1.0, 1e-9}) {
    std::mt19937 rng(5);
    std::normal_distribution<double> unit(0, 1);
    std::uniform_real_distribution<double> along(-1, 1);
    double q[5] = {0, 0, 0, 0, 0}, nuisance[1] = {0};
    ceres::Problem problem;
    for (int i = 0; i < 400; ++i) {
      const double x = along(rng);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CubicResidual, 1, 5, 1>(new CubicResidual{
                                   x, 1 + 0.3 * x - 0.2 * x * x + 0.1 * x * x * x * x * x + 0.01 * unit(rng), eps}),
                               nullptr, q, nuisance);
    }
    problem.SetManifold(q, new ceres::SubsetManifold(5, {0}));
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);

    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;
    co.min_reciprocal_condition_number = 1e-14;
    ceres::Covariance cov(co);
    const std::vector<std::pair<const double*, const double*>> pairs{{q, q}};
    const bool ceres_ok = cov.Compute(pairs, &problem);
    const std::optional<Evaluation> ev = EvaluateOver(problem, {q, nuisance});
    ASSERT_TRUE(ev.has_value());
    const Eigen::MatrixXd h = NormalMatrix(ev->jacobian);
    EXPECT_EQ(WellConditioned(h, 1e-14), ceres_ok) << "eps " << eps;
    EXPECT_EQ(ceres_ok, eps > 1e-6) << "eps " << eps;
    if (!ceres_ok) continue;
    double expected[25];
    cov.GetCovarianceBlock(q, q, expected);
    const Eigen::MatrixXd bi = ScaledPseudoInverse(h, 0.5e-14);
    const std::vector<double> got = TangentToAmbient(problem, q, bi.topLeftCorner(4, 4));
    ASSERT_EQ(got.size(), 25u);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        const double scale = std::sqrt(std::abs(expected[6 * i]) * std::abs(expected[6 * j]));
        EXPECT_NEAR(got[5 * i + j], expected[5 * i + j], 1e-8 * scale) << i << "," << j;
      }
    EXPECT_EQ(got[0], 0.0);  // the held coefficient
    EXPECT_GT(got[3 * 5 + 3], 0.0);
  }
}

// The rms of a quadratic form of Gaussian estimates, over 4000 seeded
// draws of c ~ N(c_true, C): the mean square it implies is unbiased and its
// std covers the truth. The case is the plank's: a direction of large
// variance (std 2 here) along which the true gradient Q c vanishes, so the
// delta method's std at the truth (0.1) is a ninth of the rms's spread.
// Tolerances are five of the draws' own standard errors. Broken (the
// second-order variance dropped: the delta method at the estimate) the
// share of |z| <= 2 falls from 0.998 to 0.845; broken (the bias tr(QC)
// kept) the mean square comes out 4.1 too high.
TEST(Covariance, RmsOfAQuadraticFormCoversItsTruth) {
  const Eigen::Matrix2d q = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d truth(3.0, 0.0);
  const Eigen::Matrix2d cov = Eigen::Vector2d(0.01, 4.0).asDiagonal();
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 4000;
  double sum_square = 0, sum_square2 = 0, sum_sd = 0;
  int within = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d c = truth + Eigen::Vector2d(0.1 * g(rng), 2.0 * g(rng));
    const RmsEstimate e = RmsOfQuadraticForm(q, c, cov);
    ASSERT_TRUE(std::isfinite(e.std) && e.std > 0);
    sum_square += e.square, sum_square2 += e.square * e.square;
    sum_sd += e.square_std;
    within += std::abs((e.rms - 3.0) / e.std) <= 2;
  }
  const double mean = sum_square / n, sd = std::sqrt(sum_square2 / n - mean * mean);
  // At the truth: var = 4 c^T QCQ c + 2 tr(QCQC) = 0.36 + 2 (1e-4 + 16).
  const double sd_truth = std::sqrt(0.36 + 2 * (1e-4 + 16.0));
  EXPECT_NEAR(mean, 9.0, 5 * sd_truth / std::sqrt(n));
  // The draws' spread against the truth's within 10 %, and the mean of
  // the estimated ones not below it (the floor and the square root make
  // them read high in a case this extreme: 1.29).
  EXPECT_NEAR(sd / sd_truth, 1.0, 0.1);
  EXPECT_GT(sum_sd / n / sd_truth, 0.9);
  EXPECT_LT(sum_sd / n / sd_truth, 1.5);
  EXPECT_GE(within, 0.95 * n);
  // Nothing to take a variance from: NaN, and a zero rms.
  const RmsEstimate none = RmsOfQuadraticForm(q, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero());
  EXPECT_EQ(none.rms, 0.0);
  EXPECT_TRUE(std::isnan(none.std));
}

// The cost function's Jacobian blocks `blocks` at params against Ridders'
// extrapolation of its residuals, column by column within 1e-4 (relative
// 2-norms), every column non-zero.
void ExpectBlocksMatchRidders(ceres::CostFunction& cf, const std::vector<const double*>& params,
                              const std::vector<std::size_t>& blocks) {
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 2.5e-7;
  nd.max_num_ridders_extrapolations = 3;
  ceres::GradientChecker checker(&cf, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(params.data(), 1e-6, &results);
  ASSERT_TRUE(results.return_value);
  for (std::size_t k : blocks) {
    const Eigen::MatrixXd& ja = results.jacobians[k];
    const Eigen::MatrixXd& jn = results.numeric_jacobians[k];
    for (Eigen::Index j = 0; j < ja.cols(); ++j) {
      ASSERT_GT(jn.col(j).norm(), 0) << "block " << k << " column " << j;
      EXPECT_LT((ja.col(j) - jn.col(j)).norm() / jn.col(j).norm(), 1e-4) << "block " << k << " column " << j;
    }
  }
}

// With the rig's mode (a fifth block): its columns, by central differences
// of the mode alone on one double run, and the ring's through the mode (the
// Jets pass the linear filter) against Ridders' extrapolation of the double
// residuals, as above; the mode's gains off zero in every channel. Broken
// (the mode left out of the Jet run) the q columns miss by 29-52 %.
TEST(DrumResidual, RigModeBlockAndTheRingThroughItMatchRidders) {
  const DrumMeasurement run = MakeDrumRun();
  DrumBlocks b(run);
  for (int k = 0; k < 8; ++k) b.q[k] *= k % 2 ? 0.97 : 1.04;
  double rig[5] = {61.0, 0.08, 0.3, -0.2, 0.25};
  std::unique_ptr<ceres::CostFunction> cf(
      DrumResidual::Create(run, model::SeedRing(), DrumWeightsOf(), true, false, /*rig_mode=*/true));
  ASSERT_EQ(cf->parameter_block_sizes().size(), 5u);
  std::vector<const double*> params = b.Pointers();
  params.push_back(rig);
  ExpectBlocksMatchRidders(*cf, params, {0, 4});
}

// With the drum's unevenness (a block after the rig's mode when both are
// on): its columns by central differences, and the ring's and the
// timing's from the Jets through the faded-in waves and the matched
// levels, against Ridders' extrapolation of the double residuals. Broken
// (MatchRecordLevels left out of the Jet run) the columns miss by 1-12 %.
TEST(DrumResidual, UnevennessBlockAndTheRingOnItMatchRidders) {
  const DrumMeasurement run = MakeDrumRun();
  DrumBlocks b(run);
  for (int k = 0; k < 8; ++k) b.q[k] *= k % 2 ? 0.97 : 1.04;
  double rig[5] = {61.0, 0.08, 0.3, -0.2, 0.25};
  double uneven[4] = {0.3e-3, -0.2e-3, 0.1e-3, 0.05e-3};
  std::unique_ptr<ceres::CostFunction> cf(DrumResidual::Create(run, model::SeedRing(), DrumWeightsOf(), true, false,
                                                               /*rig_mode=*/true, /*unevenness=*/true));
  ASSERT_EQ(cf->parameter_block_sizes().size(), 6u);
  ASSERT_EQ(cf->parameter_block_sizes()[5], 4);
  std::vector<const double*> params = b.Pointers();
  params.push_back(rig);
  params.push_back(uneven);
  ExpectBlocksMatchRidders(*cf, params, {0, 1, 5});
}

}  // namespace
}  // namespace mcswift::fit
