// The ring's frequencies and damping ratios from synthetic drum cleat runs:
// a planted ring (not the seed's) at cambers 0, 10, 30 deg and 30 / 70 km/h,
// with force noise, fitted from the seed's values as the start. Required:
// frequencies within 2 %, damping ratios within 10 % (the issue's
// tolerances), and the truth within 3 standard deviations (scaled by the
// stds' measured coverage, kRingStdCoverage).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "data/campaign.h"
#include "fit/measurements.h"
#include "fit/modal.h"
#include "fit/drum_residual.h"
#include "fit/ring_fit.h"
#include "model/drum_contact.h"
#include "test_util.h"
#include "pipeline/campaign.h"
#include "pipeline/fit_campaign.h"

namespace mcswift::fit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

using testing::kRingStdCoverage;

// Each parameter identified, within the 2 % (frequencies) or 10 %
// (everything else) of the truth, and within 3 standard deviations. With
// `where_resolved`, the 2 % / 10 % is asked only of a parameter whose 3 std
// are inside it: a campaign of a few runs may not resolve a damping ratio to
// 10 %, and asking it would test the noise's draw, not the fit.
void ExpectRecovered(const pipeline::CampaignFit& r, const model::ParamVector& truth,
                     std::initializer_list<model::P> params, bool where_resolved = false) {
  for (model::P p : params) {
    const std::size_t k = model::Idx(p);
    const bool freq = k >= model::Idx(model::P::f_xz) && k <= model::Idx(model::P::f_theta);
    const double tol = freq ? 0.02 : 0.10;
    const bool resolved = 3 * r.std[k] < tol * std::abs(truth[k]);
    std::printf("%-10s truth %8.4f fit %8.4f +- %.4f%s\n", model::Spec(p).name.data(), truth[k], r.value[k], r.std[k],
                resolved ? "" : " (3 std beyond the tolerance)");
    ASSERT_TRUE(r.identified[k]) << model::Spec(p).name;
    if (resolved || !where_resolved) {
      EXPECT_NEAR(r.value[k] / truth[k], 1.0, tol) << model::Spec(p).name;
    }
    EXPECT_LT(std::abs(r.value[k] - truth[k]), 3 * kRingStdCoverage * r.std[k])
        << model::Spec(p).name << " " << r.value[k] << " +- " << r.std[k] << " truth " << truth[k];
  }
}

// A rig's mode in a force channel, as the test plants it: F + gain (u - F),
// u'' + 2 zeta w u' + w^2 u = w^2 F by semi-implicit Euler at 400 steps per
// sample, F linear between samples (not the fit's model::RigModeResponse;
// first order: at 20 steps its frequency came out 1.7e-4 high, 2.8 of the
// fit's stds).
struct PlantedRigMode {
  double hz, zeta, gain[3];  // gains of fx, fy, fz
};

std::vector<double> ThroughPlantedMode(const std::vector<double>& f, double fs, double hz, double zeta, double gain) {
  const int sub = 400;
  const double w = 2 * M_PI * hz, h = 1 / fs / sub;
  double u = f[0], v = 0;
  std::vector<double> out{f[0]};
  for (std::size_t k = 0; k + 1 < f.size(); ++k) {
    for (int j = 1; j <= sub; ++j) {
      const double fk = f[k] + (f[k + 1] - f[k]) * j / sub;
      v += h * (w * w * (fk - u) - 2 * zeta * w * v);
      u += h * v;
    }
    out.push_back(f[k + 1] + gain * (u - f[k + 1]));
  }
  return out;
}

// The tyre's mechanisms of MC-Swift on: the contact a drum run of the full
// model has (its residual springs cambered).
const model::Switches kMcSwift = model::Switches::From(model::ExtensionSet::All());

// Six noisy runs of a ring on the default tyre's drum contact: cambers 0,
// 10, 30 deg at 30 and 70 km/h, 0.1 s at 10 kHz; rig: read through a rig's
// mode; uneven: on a drum of radius 1.25 m out of round by these harmonics
// (sim::DrumHarmonics), rolled in them for 0.15 s before the record and
// the noisy channels taken about their head, as the campaign's reader does.
std::vector<DrumMeasurement> SixRuns(const model::RingParams<double>& truth, unsigned seed,
                                     const PlantedRigMode* rig = nullptr, const double* uneven = nullptr) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<DrumMeasurement> runs;
  for (double camber : {0.0, 10.0, 30.0})
    for (double kmh : {30.0, 70.0}) {
      DrumMeasurement r;
      r.id = std::to_string(static_cast<int>(camber)) + "_" + std::to_string(static_cast<int>(kmh));
      const model::DrumSetup setup =
          model::MakeDrumSetup(model::DefaultParams(), kMcSwift, 1300, camber * kDeg, kmh / 3.6);
      r.contact = setup.contact;
      r.tandem = setup.tandem;
      r.cleat.duration = 0.1;
      r.cleat.start = -0.06;
      sim::DrumCleat planted = r.cleat;
      if (uneven) {
        planted.unevenness = sim::DrumHarmonics(uneven, 2, r.cleat.drum_radius);
        planted.preroll = 0.15;
      }
      sim::DrumRun s = sim::SimulateDrumCleat(truth, r.contact, r.tandem, planted);
      EXPECT_TRUE(s.ok) << s.message;
      if (rig) {
        s.fx = ThroughPlantedMode(s.fx, r.cleat.fs, rig->hz, rig->zeta, rig->gain[0]);
        s.fy = ThroughPlantedMode(s.fy, r.cleat.fs, rig->hz, rig->zeta, rig->gain[1]);
        s.fz = ThroughPlantedMode(s.fz, r.cleat.fs, rig->hz, rig->zeta, rig->gain[2]);
      }
      for (std::size_t i = 0; i < s.t.size(); ++i) {
        r.fx.push_back(s.fx[i] + 3 * g(rng));
        r.fy.push_back(s.fy[i] + 3 * g(rng));
        r.fz.push_back(s.fz[i] + 5 * g(rng));
      }
      if (uneven)  // about the head's mean, as pipeline::FromCampaign reads a record
        for (std::vector<double>* c : {&r.fx, &r.fy, &r.fz}) {
          const std::size_t head = HeadSamples(c->size());
          double mean = 0;
          for (std::size_t i = 0; i < head; ++i) mean += (*c)[i] / static_cast<double>(head);
          for (double& v : *c) v -= mean;
        }
      // The fit starts the run's timing a few samples of travel off its
      // truth, as a record's timing against the cleat is never known exactly.
      const double sample = (kmh / 3.6) / r.cleat.fs;
      r.cleat.start += (runs.size() % 2 ? 1.0 : -1.0) * (2.0 + static_cast<double>(runs.size() % 3)) * sample;
      runs.push_back(r);
    }
  return runs;
}

// A ring that is not the seed's, the fits' start.
// The ring's frequencies within 2 % and damping ratios within 10 % of the
// truth where the runs resolve them so (3 std inside: ExpectRecovered),
// and each within 3 of its stds. Only slip forces wind the belt up (the
// obstacle's push passes through the wheel's centre), so six runs resolve
// zeta_theta to about 15 % (1 std).
void ExpectRingRecovered(const model::RingParams<double>& truth, const RingFit& f) {
  for (int k = 0; k < 8; ++k) {
    const double t = truth.*kRingFitted[k].field, v = f.value.*kRingFitted[k].field;
    const double sd = f.std[static_cast<std::size_t>(k)];
    const double tol = k < 4 ? 0.02 : 0.10;
    const bool resolved = 3 * sd < tol * std::abs(t);
    std::printf("%-12s truth %8.4f fit %8.4f +- %.4f%s\n", model::Spec(kRingFitted[k].param).name.data(), t, v, sd,
                resolved ? "" : " (3 std beyond the tolerance)");
    if (resolved) {
      EXPECT_NEAR(v / t, 1.0, tol) << model::Spec(kRingFitted[k].param).name;
    }
    EXPECT_LT(std::abs(v - t), 3 * sd) << model::Spec(kRingFitted[k].param).name;
  }
}

model::RingParams<double> PlantedRing() {
  model::RingParams<double> truth = model::SeedRing();
  truth.f_xz = 170;
  truth.f_y = 60;
  truth.f_gp = 100;
  truth.f_theta = 200;
  truth.zeta_xz = 0.35;
  truth.zeta_y = 0.04;
  truth.zeta_gp = 0.05;
  truth.zeta_theta = 0.02;
  return truth;
}

TEST(RingFit, RecoversPlantedFrequenciesAndDampingFromDrumRuns) {
  const model::RingParams<double> truth = PlantedRing();
  const std::vector<DrumMeasurement> runs = SixRuns(truth, 17);
  const RingFit f = FitRing(runs, model::SeedRing(), 2);
  std::printf("ring fit: %d iterations, rms %.3f (noise units), loaded vertical %.1f Hz\n", f.iterations, f.rms, f.loaded_vertical_hz);
  EXPECT_TRUE(f.converged) << f.message;
  const double got[8] = {f.value.f_xz, f.value.f_y, f.value.f_gp, f.value.f_theta,
                         f.value.zeta_xz, f.value.zeta_y, f.value.zeta_gp, f.value.zeta_theta};
  const double want[8] = {truth.f_xz, truth.f_y, truth.f_gp, truth.f_theta,
                          truth.zeta_xz, truth.zeta_y, truth.zeta_gp, truth.zeta_theta};
  const char* names[8] = {"f_xz", "f_y", "f_gp", "f_theta", "zeta_xz", "zeta_y", "zeta_gp", "zeta_theta"};
  for (int i = 0; i < 8; ++i) {
    std::printf("%-10s truth %8.4f fit %8.4f +- %.4f\n", names[i], want[i], got[i], f.std[i]);
    EXPECT_NEAR(got[i] / want[i], 1.0, i < 4 ? 0.02 : 0.10) << names[i] << " " << got[i] << " +- " << f.std[i];
    EXPECT_LT(std::abs(got[i] - want[i]), 3 * f.std[i]) << names[i] << " " << got[i] << " +- " << f.std[i];
  }
  // The final cost against its expectation: residuals in units of each
  // channel's estimated noise, so 2 cost / n = rms^2 is 1 within the chi^2
  // scatter sqrt(2/n) (n = 18 000: 0.011) and that of the 18 noise
  // estimates (median of second differences, about 0.074 each on 1000
  // samples in sigma^2, 0.017 averaged): 0.020; 4 of it. The control fits
  // the timing alone, the ring held at the seed's: far outside.
  const double band = 4 * std::sqrt(2.0 / 18000 + 0.074 * 0.074 / 18);
  EXPECT_NEAR(f.rms * f.rms, 1.0, band);
  const RingFit held = FitRing(runs, model::SeedRing(), 2, /*timing_only=*/true);
  EXPECT_GT(held.rms * held.rms, 1.0 + band) << "the control: a ring not fitted must not fit to the noise";
}

// Drum runs at camber 0 alone hold nothing of the out-of-plane modes (a
// symmetric tyre's fy, mx, mz stay still by symmetry; issue 17: such a fit
// had reported f_y and f_gp "identified" without a std, f_y wandered to
// 37 Hz). Of SixRuns' runs the camber-0 pair: f_y, f_gp, zeta_y, zeta_gp
// stay at the start, held, with no std; the in-plane ring is fitted as
// before (2 % / 10 %). Fails without the hold (f_y moves off its start).
TEST(RingFit, RunsAtCamberZeroLeaveTheOutOfPlaneModesHeld) {
  const model::RingParams<double> truth = PlantedRing();
  std::vector<DrumMeasurement> runs = SixRuns(truth, 17);
  runs.erase(std::remove_if(runs.begin(), runs.end(), [](const DrumMeasurement& r) { return r.contact.camber != 0; }),
             runs.end());
  ASSERT_EQ(runs.size(), 2u);
  const model::RingParams<double> start = model::SeedRing();
  const RingFit f = FitRing(runs, start, 2);
  EXPECT_TRUE(f.converged) << f.message;
  for (int k : {1, 2, 5, 6}) {
    EXPECT_TRUE(f.held[static_cast<std::size_t>(k)]) << k;
    EXPECT_TRUE(std::isnan(f.std[static_cast<std::size_t>(k)])) << k;
  }
  EXPECT_EQ(f.value.f_y, start.f_y);
  EXPECT_EQ(f.value.f_gp, start.f_gp);
  EXPECT_EQ(f.value.zeta_y, start.zeta_y);
  EXPECT_EQ(f.value.zeta_gp, start.zeta_gp);
  EXPECT_FALSE(f.held[0] || f.held[3] || f.held[4] || f.held[7]);
  EXPECT_NEAR(f.value.f_xz / truth.f_xz, 1.0, 0.02);
  EXPECT_NEAR(f.value.zeta_xz / truth.zeta_xz, 1.0, 0.10);
  EXPECT_TRUE(std::isfinite(f.std[0]) && f.std[0] > 0);
}

// A hub mode at 37 Hz read into every channel (rig_resonance): the ring
// fitted with the rig's mode, its start searched for in the residuals,
// recovers the ring as without it (2 % / 10 % and 3 std), and the mode's
// frequency, damping and gains within 2 std (the figure). The
// control, the same runs fitted without the mode, takes it for the tyre's:
// a frequency off by more than 2 % or a residual far above the noise.
// Four noisy runs at camber (10 and 30 deg, 30 and 70 km/h) whose contact
// is built from x with the carcass cambered, their source set, so that the
// contact can be built again from another x.
std::vector<DrumMeasurement> CamberedRuns(const model::ParamVector& x, const model::RingParams<double>& truth,
                                          unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  model::Switches sw;
  sw.cambered_carcass = true;
  std::vector<DrumMeasurement> runs;
  for (double camber : {10.0, 30.0})
    for (double kmh : {30.0, 70.0}) {
      DrumMeasurement r;
      r.id = std::to_string(static_cast<int>(camber)) + "_" + std::to_string(static_cast<int>(kmh));
      const model::DrumSetup setup = model::MakeDrumSetup(x, sw, 1300, camber * kDeg, kmh / 3.6, {}, {}, 1300);
      r.contact = setup.contact;
      r.tandem = setup.tandem;
      r.source = {x, sw, 1300, kmh / 3.6, 1300, std::nullopt, {}};
      r.cleat.duration = 0.1;
      r.cleat.start = -0.06;
      const sim::DrumRun s = sim::SimulateDrumCleat(truth, r.contact, r.tandem, r.cleat);
      EXPECT_TRUE(s.ok) << s.message;
      for (std::size_t i = 0; i < s.t.size(); ++i) {
        r.fx.push_back(s.fx[i] + 3 * g(rng));
        r.fy.push_back(s.fy[i] + 3 * g(rng));
        r.fz.push_back(s.fz[i] + 5 * g(rng));
      }
      runs.push_back(r);
    }
  return runs;
}

// Two-step estimation of the ring: its linearised response S to the held
// axial stiffness (through the non-lagging force of the cambered contact)
// is what refitting the ring on contacts built from c_y + delta gives, and
// the stds grow by S sigma. Fails if S is computed from the wrong
// residuals or columns (the refit by hand disagrees), or not added.
TEST(RingFit, TheRingsStdsCountTheHeldContact) {
  const model::ParamVector x = model::DefaultParams();
  const std::vector<DrumMeasurement> runs = CamberedRuns(x, PlantedRing(), 23);
  const RingFit f = FitRing(runs, model::SeedRing(), 2);
  ASSERT_TRUE(f.converged) << f.message;
  const std::size_t cy = model::Idx(model::P::c_y);
  ParameterState state;
  state.value = x;
  state.std.fill(std::nan(""));
  state.std[cy] = 0.05 * x[cy];
  state.identified[cy] = true;
  const HeldSensitivity h = RingSensitivityToHeld(runs, f, {}, false, state);
  ASSERT_EQ(h.held, std::vector<std::size_t>{cy});
  ASSERT_EQ(h.s.rows(), 8 + static_cast<Eigen::Index>(runs.size()));  // the ring, each run's timing
  EXPECT_EQ(h.law, -1);
  // By hand: the contacts from c_y a fifth of its std up (1 %: at 5 % the
  // response is already curved, zeta_y -0.0133 against -0.0186), the ring
  // refitted from f.
  const double delta = 0.2 * state.std[cy];
  model::ParamVector moved = x;
  moved[cy] += delta;
  std::vector<DrumMeasurement> again = runs;
  for (DrumMeasurement& r : again) {
    const model::DrumSetup s = model::MakeDrumSetup(moved, r.source.sw, 1300, r.contact.camber, r.source.speed, {}, {}, 1300);
    r.contact = s.contact;
    r.tandem = s.tandem;
    r.source.x = moved;
  }
  const RingFit g = FitRing(again, f.value, 2);
  ASSERT_TRUE(g.converged) << g.message;
  const double before[8] = {f.value.f_xz, f.value.f_y, f.value.f_gp, f.value.f_theta,
                            f.value.zeta_xz, f.value.zeta_y, f.value.zeta_gp, f.value.zeta_theta};
  const double after[8] = {g.value.f_xz, g.value.f_y, g.value.f_gp, g.value.f_theta,
                           g.value.zeta_xz, g.value.zeta_y, g.value.zeta_gp, g.value.zeta_theta};
  int compared = 0;
  for (int k = 0; k < 8; ++k) {
    const double predicted = h.s(k, 0) * delta, refit = after[k] - before[k];
    std::printf("%-10s shift by refit %+.5f, linearised %+.5f (std %.5f)\n", model::Spec(kRingFitted[k].param).name.data(),
                refit, predicted, f.std[static_cast<std::size_t>(k)]);
    if (std::abs(predicted) < 0.5 * f.std[static_cast<std::size_t>(k)]) continue;  // below the noise's reach
    ++compared;
    EXPECT_NEAR(refit, predicted, 0.15 * std::abs(predicted)) << model::Spec(kRingFitted[k].param).name;
  }
  EXPECT_GT(compared, 0) << "c_y 1 % off moves no ring parameter by half a std: nothing was checked";
  RingFit with = f;
  AddHeldUncertainty(h, state, with);
  for (int k = 0; k < 8; ++k) {
    const double s = f.std[static_cast<std::size_t>(k)], add = h.s(k, 0) * state.std[cy];
    EXPECT_NEAR(with.std[static_cast<std::size_t>(k)], std::sqrt(s * s + add * add), 1e-12 * (s + std::abs(add)));
  }
}

TEST(RingFit, RigModeIsFittedApartFromTheRing) {
  const model::RingParams<double> truth = PlantedRing();
  const PlantedRigMode planted{37, 0.05, {0.3, 0.2, 0.25}};
  const std::vector<DrumMeasurement> runs = SixRuns(truth, 29, &planted);
  RigMode rig;
  rig.on = true;
  const RingFit f = FitRing(runs, model::SeedRing(), 2, false, {}, false, rig);
  ASSERT_TRUE(f.rig.on);
  const double rig_truth[5] = {planted.hz, planted.zeta, planted.gain[0], planted.gain[1], planted.gain[2]};
  for (int k = 0; k < 5; ++k) {
    std::printf("%-12s truth %8.4f fit %8.4f +- %.4f\n", model::Spec(kRigModeParams[k]).name.data(), rig_truth[k],
                f.rig.value[static_cast<std::size_t>(k)], f.rig_std[static_cast<std::size_t>(k)]);
    EXPECT_LT(std::abs(f.rig.value[static_cast<std::size_t>(k)] - rig_truth[k]), 2 * f.rig_std[static_cast<std::size_t>(k)])
        << model::Spec(kRigModeParams[k]).name;
  }
  ExpectRingRecovered(truth, f);
  EXPECT_LT(f.rms, 1.1);
  const RingFit without = FitRing(runs, model::SeedRing(), 2);
  double worst = 0;
  for (int k = 0; k < 4; ++k)
    worst = std::max(worst, std::abs((without.value.*kRingFitted[k].field) / (truth.*kRingFitted[k].field) - 1));
  std::printf("without the mode: rms %.3f of the noise, worst frequency %.1f %% off\n", without.rms, 100 * worst);
  EXPECT_TRUE(worst > 0.02 || without.rms > 1.5) << "the control: a ring alone should not follow the rig's mode";
}

// An out-of-round drum (0.3 mm once, 0.1 mm twice per revolution, a
// sum the ring's fit sees as a swell of fz and fx through each record):
// fitted with the runs' timing, then with the ring, it leaves the ring as
// recovered as without it (2 % / 10 % and 3 std) and its own harmonics
// within 2 std. The control, without it, is left with a residual 53 times
// the noise. Broken (the fit's waves not faded in, kUnevennessPreroll 0:
// the ring starts from rest in a moving road) the harmonics miss by up to
// 50 std and the rms is 1.37; (each record's level compared, not matched:
// MatchRecordLevels left out) drum_h1_cos misses by 2.8 std.
TEST(RingFit, DrumUnevennessIsFittedApartFromTheRing) {
  const model::RingParams<double> truth = PlantedRing();
  const double planted[4] = {0.3e-3, -0.15e-3, 0.1e-3, 0.06e-3};
  const std::vector<DrumMeasurement> runs = SixRuns(truth, 31, nullptr, planted);
  DrumUnevenness uneven;
  uneven.on = true;
  const RingFit f = FitRing(runs, model::SeedRing(), 2, false, {}, false, {}, uneven);
  ASSERT_TRUE(f.uneven.on);
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf("%-12s truth %8.4f fit %8.4f +- %.4f mm\n", model::Spec(kDrumUnevennessParams[k]).name.data(),
                1e3 * planted[k], 1e3 * f.uneven.value[k], 1e3 * f.uneven_std[k]);
    EXPECT_LT(std::abs(f.uneven.value[k] - planted[k]), 2 * f.uneven_std[k]) << model::Spec(kDrumUnevennessParams[k]).name;
  }
  ExpectRingRecovered(truth, f);
  EXPECT_LT(f.rms, 1.1);
  const RingFit without = FitRing(runs, model::SeedRing(), 2);
  std::printf("without the unevenness: rms %.3f of the noise\n", without.rms);
  EXPECT_GT(without.rms, 1.5) << "the control: a ring alone should not follow the drum's swell";
}

// synth's rig behaviour, as the seed's data had: a rig mode at 80 Hz shows
// as a peak in the fz spectrum; an out-of-round drum as the quasi-static
// swell of the vertical force by hand: 0.3 mm once per revolution from the
// cleat (w = A cos(x / R), x = -0.3 m + V t), the record about its head, so
// at its end fz - plain = c_total (w(x_end) - w(x_head)), -74 N at 50 km/h.
// The same seed gives both records the same noise. Broken (the cos part
// planted as a sin) it is +64 N against -74.
TEST(RingFit, SynthRigResonanceAndDrumUnevennessShowInTheRecords) {
  const auto run_of = [](synth::Options o, const std::string& name) {
    o.seed = 3;
    o.experiments = {"drum_cleat"};
    const Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, name), {}));
    for (const ExperimentData& e : m.experiments)
      if (e.id == "drum_0_50") return e.drum_runs.at(0);
    ADD_FAILURE() << "no drum_0_50";
    return DrumRunData{};
  };
  synth::Options plain, rig, rough;
  rig.effects = rig.effects.With(model::Extension::rig_resonance);
  rig.truth[model::Idx(model::P::rig_hz)] = 80;
  const double amplitude = 0.3e-3, radius = 1.25;
  rough.effects = rough.effects.With(model::Extension::drum_unevenness);
  rough.truth[model::Idx(model::P::drum_h1_cos)] = amplitude;
  const DrumRunData a = run_of(plain, "rig_plain"), b = run_of(rig, "rig_80"), c = run_of(rough, "rig_rough");
  const auto band = [](const std::vector<double>& y, double fs, double lo, double hi) {
    const Psd p = WelchPsd(y, fs, 512);
    double acc = 0;
    for (std::size_t k = 0; k < p.f.size(); ++k)
      if (p.f[k] >= lo && p.f[k] <= hi) acc += p.p[k];
    return acc;
  };
  EXPECT_GT(band(b.fz, b.fs, 70, 90), 2 * band(a.fz, a.fs, 70, 90));
  EXPECT_EQ(c.drum_radius, radius);
  const double c_total = model::MakeDrumSetup(synth::PlantedTruth(rough), model::Switches{}, c.fz0, 0, c.speed,
                                              rough.slip)
                             .contact.k_static.zz;
  const std::size_t n = c.fz.size(), head = HeadSamples(n), tail = static_cast<std::size_t>(0.01 * c.fs);
  const auto w = [&](std::size_t i) { return amplitude * std::cos((-0.3 + c.speed * static_cast<double>(i) / c.fs) / radius); };
  double w_head = 0, w_tail = 0, f_tail = 0;
  for (std::size_t i = 0; i < head; ++i) w_head += w(i) / static_cast<double>(head);
  for (std::size_t i = n - tail; i < n; ++i) {
    w_tail += w(i) / static_cast<double>(tail);
    f_tail += (c.fz[i] - a.fz[i]) / static_cast<double>(tail);
  }
  const double expected = c_total * (w_tail - w_head);
  std::printf("fz swell at the record's end: %.1f N, by hand %.1f N (c_total %.0f N/mm)\n", f_tail, expected,
              1e-3 * c_total);
  EXPECT_LT(expected, -40);
  EXPECT_NEAR(f_tail, expected, 0.05 * std::abs(expected));
}

// camber_contact_length planted and no footprints: the contact length's
// camber law comes from the drum runs (the notch's law, held in the ring's
// fit), and the ring is recovered through it. Planted
// values the synth does not use by default; six runs at 50 km/h.
TEST(RingFit, ContactLengthLawFromDrumRunsAloneWithTheRing) {
  synth::Options o;
  o.seed = 41;
  o.effects = model::ExtensionSet::Parse("cambered_carcass,camber_contact_length");
  o.experiments = {"static_load", "drum_cleat"};
  o.truth[model::Idx(model::P::f_y)] = 62;
  o.truth[model::Idx(model::P::f_gp)] = 120;
  o.truth[model::Idx(model::P::zeta_theta)] = 0.02;
  o.truth[model::Idx(model::P::zeta_y)] = 0.025;
  o.truth[model::Idx(model::P::q_ag1)] = 0.07;
  o.truth[model::Idx(model::P::q_ag2)] = 0.7;
  Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, "drum_law"), {}));
  std::vector<ExperimentData> kept;
  for (const ExperimentData& e : m.experiments)
    if (e.drum_runs.empty() || e.id.substr(e.id.size() - 3) == "_50") kept.push_back(e);
  m.experiments = kept;
  pipeline::CampaignOptions fo;
  fo.static_fit.model = o.effects;
  fo.static_fit.threads = 2;
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, fo);
  EXPECT_TRUE(r.drum_notch.sets_contact_length);
  // Six runs at one speed: zeta_gp's std is about 8 % of its value (in W
  // axes, -19.5 % at z -2.5), so its 10 % is asked only where resolved.
  ExpectRecovered(r, o.truth,
                  {model::P::q_ag1, model::P::q_ag2, model::P::f_xz, model::P::f_y, model::P::f_gp, model::P::f_theta,
                   model::P::zeta_xz, model::P::zeta_y, model::P::zeta_gp, model::P::zeta_theta},
                  /*where_resolved=*/true);
}

// The belt mass and camber/yaw inertia when asked: a fixed axle sees them
// through the loaded modes (belt and contact springs together), so they
// are fitted with the frequencies; planted 20 % off the seed's.
TEST(RingFit, BeltMassAndInertiaWhenAsked) {
  model::RingParams<double> truth = model::SeedRing();
  truth.m_b = 4.2;
  truth.I_bx = 0.12;
  const RingFit f = FitRing(SixRuns(truth, 23), model::SeedRing(), 2, false, {true, true, false});
  EXPECT_TRUE(f.converged) << f.message;
  const struct {
    const char* name;
    double got, want, std;
  } cases[] = {{"m_b", f.value.m_b, truth.m_b, f.mass_std[0]}, {"I_bx", f.value.I_bx, truth.I_bx, f.mass_std[1]}};
  for (const auto& c : cases) {
    std::printf("%-5s truth %.4f fit %.4f +- %.4f\n", c.name, c.want, c.got, c.std);
    ASSERT_TRUE(std::isfinite(c.std)) << c.name;
    EXPECT_NEAR(c.got / c.want, 1.0, 0.05) << c.name << " " << c.got << " +- " << c.std;
    EXPECT_LT(std::abs(c.got - c.want), 3 * c.std) << c.name << " " << c.got << " +- " << c.std;
  }
  EXPECT_EQ(f.value.I_by, model::SeedRing().I_by);  // held
  EXPECT_TRUE(std::isnan(f.mass_std[2]));
  EXPECT_NEAR(f.value.f_xz / truth.f_xz, 1.0, 0.02);
}

// End to end: a synthetic drum campaign (the seed's 18 runs: cambers 0-40
// deg, 30/50/70 km/h, cleat 6 x 25 mm) with static runs, through
// FromCampaign and FitCampaign: the contact from the static fit, the cleat's
// timing from each record, FREQ_*/DAMP_* into the results.
TEST(RingFit, SynthDrumCampaignGivesFreqAndDamp) {
  synth::Options o;
  o.seed = 8;
  o.effects = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
  o.experiments = {"static_load", "drum_cleat"};
  o.truth[model::Idx(model::P::f_xz)] = 175;
  o.truth[model::Idx(model::P::f_y)] = 58;
  o.truth[model::Idx(model::P::f_gp)] = 95;
  o.truth[model::Idx(model::P::zeta_y)] = 0.035;
  const Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, "drum"), {}));
  pipeline::CampaignOptions fo;
  fo.static_fit.model = o.effects;
  fo.static_fit.threads = 2;
  const pipeline::CampaignFit r = pipeline::FitCampaign(m, fo);
  // zeta_theta is resolved to about 10 % (1 std) by 18 runs: only the slip
  // force winds the belt up (model::ContactForces).
  ExpectRecovered(r, o.truth, {model::P::f_xz, model::P::f_y, model::P::f_gp, model::P::f_theta, model::P::zeta_xz,
                               model::P::zeta_y, model::P::zeta_gp, model::P::zeta_theta},
                  /*where_resolved=*/true);
  int drum = 0;
  for (const ExperimentScore& e : r.experiments)
    if (e.type == model::ExperimentType::drum_cleat) {
      ++drum;
      EXPECT_TRUE(e.fitted) << e.id << ": " << e.note;
      EXPECT_EQ(e.channels.size(), 3u);
      // At 30-40 deg the lateral decay shows a loaded mode above the
      // rim-fixed f_y: the peak is not FREQ_LAT (MODEL.md section 8). In W
      // axes fy is the contact's lateral force alone (no share of Fz): the
      // mode is 61-66 Hz against 58 (in wheel axes 68-73 Hz), and at 30 km/h
      // its decay is too weak to resolve it: 50 and 70 km/h.
      const bool fast = e.id.size() > 3 && e.id.substr(e.id.size() - 3) != "_30";
      if ((e.id.rfind("drum_30", 0) == 0 || e.id.rfind("drum_40", 0) == 0) && fast) {
        const auto it = std::find_if(e.estimates.begin(), e.estimates.end(),
                                     [](const Estimate& x) { return x.name == "fy_loaded_mode_f"; });
        ASSERT_NE(it, e.estimates.end()) << e.id;
        EXPECT_GT(it->value - o.truth[model::Idx(model::P::f_y)], 2 * it->std) << e.id;
        EXPECT_LT(it->std, 0.02 * it->value) << e.id;
      }
    }
  EXPECT_EQ(drum, 18);

  // Bad records are reported, not fitted: a clipped fz, too low a sample
  // rate, a record that stops at the cleat.
  Measurements bad = m;
  std::vector<ExperimentData> drums;
  for (const ExperimentData& e : bad.experiments)
    if (!e.drum_runs.empty()) drums.push_back(e);
  drums.resize(3);
  for (double& v : drums[0].drum_runs[0].fz) v = std::min(v, 50.0);
  drums[1].drum_runs[0].fs = 500;
  drums[2].drum_runs[0].fz.resize(static_cast<std::size_t>(drums[2].drum_runs[0].arrival * 5000) + 20);
  bad.experiments = drums;
  pipeline::CampaignFit rb;
  rb.model = fo.static_fit.model;
  rb.value = r.value;
  rb.std.fill(NAN);
  rb.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, NAN);
  rb.experiments = Score(bad, rb.value, rb.model, {});
  pipeline::Apply(bad, FitDrumRuns(bad, pipeline::DrumOptionsOf(fo), rb), rb);
  EXPECT_NE(rb.experiments[0].note.find("clipped"), std::string::npos) << rb.experiments[0].note;
  EXPECT_NE(rb.experiments[1].note.find("sample rate"), std::string::npos) << rb.experiments[1].note;
  EXPECT_NE(rb.experiments[2].note.find("before the decay"), std::string::npos) << rb.experiments[2].note;
  for (const ExperimentScore& e : rb.experiments) EXPECT_FALSE(e.fitted);
}

// The camber-dependent tandem length from the drum spectra alone: planted
// through camber_contact_length (no footprints in the campaign), the notch
// of each run gives ls, and ls(g)/ls(0) gives q_ag1, q_ag2. The effect-free
// tyre gives a length that does not grow.
TEST(RingFit, DrumNotchFindsTheCamberDependentTandemLength) {
  for (const bool planted : {true, false}) {
    synth::Options o;
    o.seed = 12;
    o.effects = model::ExtensionSet::Parse(planted ? "elliptic_contour,cambered_carcass,camber_contact_length"
                                                   : "elliptic_contour,cambered_carcass");
    o.truth[model::Idx(model::P::q_ag1)] = planted ? 0.1 : 0.0;
    o.truth[model::Idx(model::P::q_ag2)] = planted ? 0.54 : 0.0;
    o.experiments = {"static_load", "drum_cleat"};
    const Measurements m = pipeline::FromCampaign(data::LoadCampaign(testing::WriteSynth(o, planted ? "notch" : "flat"), {}));
    pipeline::CampaignOptions fo;
    fo.static_fit.model = model::ExtensionSet::Parse("elliptic_contour,cambered_carcass");
    fo.fit_ring = false;
    const pipeline::CampaignFit r = pipeline::FitCampaign(m, fo);
    ASSERT_TRUE(r.drum_notch.fitted);
    EXPECT_EQ(r.drum_notch.runs, 18);
    const double g = 40 * kDeg;
    const double truth = 1 + o.truth[model::Idx(model::P::q_ag1)] * g + o.truth[model::Idx(model::P::q_ag2)] * g * g;
    const double found = 1 + r.drum_notch.q_ag1 * g + r.drum_notch.q_ag2 * g * g;
    std::printf("%s: ls0 %.2f mm, growth at 40 deg %.4f (truth %.4f), q_ag1 %.3f +- %.3f, q_ag2 %.3f +- %.3f\n",
                planted ? "planted" : "effect-free", 1e3 * r.drum_notch.ls0, found, truth, r.drum_notch.q_ag1,
                r.drum_notch.q_ag1_std, r.drum_notch.q_ag2, r.drum_notch.q_ag2_std);
    EXPECT_NEAR(found, truth, 0.02);
  }
}

}  // namespace
}  // namespace mcswift::fit
