// Measurements as the fits see them: one struct per sample and experiment
// type, typed and in SI. fit/ reads no file and sees no image: the pipeline
// (pipeline/campaign.h) makes these from a campaign's channel files, its
// footprint images (through footprints/) and its base property file.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "footprints/measures.h"
#include "model/experiment_type.h"
#include "model/magic_formula.h"
#include "model/relaxation.h"
#include "model/rigid_ring.h"
#include "model/static_contact.h"
#include "model/tandem.h"

namespace mcswift::fit {

// One row of a static_load experiment (Flatplank at standstill).
struct StaticSample {
  model::LoadCase load_case = model::LoadCase::Z;
  double camber = 0;      // rad
  double hub_height = 0;  // m, case C only
  bool from_axle_height = true;
  double axle_height_or_deflection = 0;  // m
  double fz = 0, fy = 0;                 // N
  bool has_mx = false;
  double mx = 0;     // Nm
  int position = 0;  // index of the circumferential position (0 when not recorded)
  // The loop's branch (+1 loading, -1 unloading, 0 unknown) and the
  // position along it (0 at its reversal, 1 at the next, by the abscissa):
  // pipeline::MarkBranches.
  int branch = 0;
  double branch_position = 0;
};

// Circumferential positions: the rig loads the tyre at a few positions on its
// circumference, whose carcass stiffness differs by a few percent (seed
// section 3.2). The fit carries one stiffness factor per position as a nuisance
// parameter, constrained to a mean of one; kMaxPositions bounds their number.
inline constexpr int kMaxPositions = 6;
inline constexpr int kPositionBlock = kMaxPositions - 1;

// Factor of position p out of n: 1 + e[p] for p < n - 1, and the last one
// closes the mean, 1 - sum(e).
template <class T>
T PositionFactor(const T* e, int p, int n) {
  if (n <= 1) return T(1);
  if (p < n - 1) return T(1) + e[p];
  T sum(0);
  for (int q = 0; q < n - 1; ++q) sum += e[q];
  return T(1) - sum;
}

// One row of a rolling_radius experiment.
struct RollingSample {
  double fz = 0, camber = 0, re = 0;
};

// A footprint experiment, analysed: the load and camber it was taken at and
// what the image gave (MODEL.md section 5).
struct FootprintSample {
  double fz = 0, camber = 0;  // N, rad
  footprints::PrintMeasures print;
};

// One row of a step or fixed-axle cleat run over the obstacle (the edge at
// x = 0). Step: the measured axle rise from before the step and the measured
// load; cleat: the measured forces at the fixed axle.
struct EnvelopeSample {
  double x = 0;     // axle position, m
  double fz = 0;    // N
  double rise = 0;  // step: axle height minus its value before the step, m
  double fx = 0;    // cleat: N (when measured)
};

struct EnvelopeRun {
  bool fixed_axle = false;  // cleat_fixed_axle (else step with an air spring)
  model::Road road;
  double fz0 = 0;     // load before the obstacle: step, the mean of the first 5 cm; cleat, `load`
  double camber = 0;  // rad
  bool has_fx = false;
  std::vector<EnvelopeSample> samples;
};

// A relaxation run: Fy against travelled distance at the run's load and camber.
struct RelaxationRun {
  double fz = 0, camber = 0;  // N, rad (the experiment's load and camber)
  std::vector<double> x, fy;  // m, N
  std::vector<double> fz_measured;  // N, when the run has an fz channel (else empty)
};

// The head of a drum record of n samples whose mean is its static level:
// the first 3 % (at least 10 samples), before the cleat.
inline std::size_t HeadSamples(std::size_t n) { return std::max<std::size_t>(10, n * 3 / 100); }

// A drum cleat run (axle fixed): operating point and axle forces about the
// static state (the mean of the record's head, HeadSamples).
struct DrumRunData {
  double fz0 = 0, camber = 0, speed = 0;                   // N, rad, m/s
  double cleat_height = 0, cleat_length = 0;               // m
  double drum_radius = 0;                                  // m
  double fs = 0;                                           // Hz, from the t channel
  double arrival = 0;  // s: first sample where |fz| exceeds 10 times its noise (the cleat's arrival)
  std::vector<double> fx, fy, fz;
  std::vector<double> mx, my, mz;  // N m about the static state, W axes at the wheel centre; empty: not recorded
};

struct ExperimentData {
  std::string id;
  model::ExperimentType type{};
  bool holdout = false;
  double camber = 0;  // rad, for reports and trend analysis
  std::vector<StaticSample> static_samples;
  std::vector<RollingSample> rolling_samples;
  std::vector<FootprintSample> footprint_samples;
  std::vector<EnvelopeRun> envelope_runs;  // one for a step or cleat experiment
  std::vector<RelaxationRun> relaxation_runs;
  std::vector<DrumRunData> drum_runs;
  bool supported = true;  // false: no model for this experiment type yet
};

struct Measurements {
  std::string tire_name;
  double nominal_load = 0;                // N
  std::optional<double> unloaded_radius;  // m
  std::optional<double> width;            // m
  std::vector<ExperimentData> experiments;
  // C_Falpha(Fz) from the base property file's PKY1, PKY2, PKY4, FNOMIN,
  // for the physical relaxation-length law; absent without a base file.
  std::optional<model::CorneringStiffnessLaw> cornering;
  // The drum's slip forces: the base property file's Magic Formula when it
  // has every required key (model::kMagicFormulaKeys); else the keys it
  // lacks, as "[SECTION] KEY" (RequireSlipModel turns them into the error).
  std::optional<model::MagicFormula> magic_formula;
  std::vector<std::string> magic_formula_missing;
  // The drum's longitudinal and yaw residual springs: the base property
  // file's [STRUCTURAL] LONGITUDINAL_STIFFNESS and YAW_STIFFNESS (0:
  // absent, no residual spring; model::RingContact::k_static_structural).
  model::StructuralStiffness structural;
  std::string base_property_file;
  int num_positions = 1;               // distinct circumferential positions
  std::vector<double> position_values;  // the recorded value of each index
};

// The rig camber of sample s and the terms its response takes from it
// (model::MakeCamberTerms): one per run in a batch of samples, whose
// camber and load case are one.
template <class T>
model::CamberTerms<T> SampleCamberTerms(const model::TireParams<T>& p, const model::Switches& sw,
                                        const StaticSample& s) {
  return model::MakeCamberTerms(p, sw, s.load_case, model::RigCamber(p, sw, s.load_case, s.camber));
}

// The static response predicted for a sample: the one code path shared by the
// residual functor (any scalar) and the scoring of a finished fit (double).
// terms: SampleCamberTerms(p, sw, s) when the caller has it, else null.
template <class T>
model::StaticResponse<T> Predict(model::TireParams<T> p, const model::Switches& sw, const StaticSample& s,
                                 const T& position_factor, const model::CamberTerms<T>* terms = nullptr) {
  // The position factor scales the carcass's stiffnesses, which the camber
  // terms do not hold.
  p.c_z0 *= position_factor;
  p.c_z1 *= position_factor;
  p.c_y *= position_factor;
  const T h(s.hub_height), v(s.axle_height_or_deflection);
  const auto respond = [&](const model::TireParams<T>& q, const model::CamberTerms<T>& g) {
    const T delta = s.from_axle_height ? model::DeflectionFromAxleHeight(s.load_case, g, h, v) : v;
    return model::StaticLoad(q, sw, s.load_case, g, h, delta);
  };
  model::StaticResponse<T> y = respond(p, terms != nullptr ? *terms : SampleCamberTerms(p, sw, s));
  // A law beyond the catalogue: the parameter at the tyre's own load (the
  // varied parameter may be the contour's: its terms are the varied ones).
  for (int pass = 0; sw.parameter_variation && pass < model::kVariationPasses; ++pass) {
    model::TireParams<T> q = p;
    model::ApplyVariation(sw, y.fz, s.camber, q);
    y = respond(q, SampleCamberTerms(q, sw, s));
  }
  const T loop = model::RigHysteresis(p, sw, s.branch, s.branch_position);
  y.fz *= loop;
  y.fy *= loop;
  y.mx *= loop;
  y.fy += model::RigCrosstalk(p, sw, y.fz);  // of the force as read
  return y;
}

template <class T>
T Predict(model::TireParams<T> p, const model::Switches& sw, const RollingSample& s, double fz0) {
  model::ApplyVariation(sw, s.fz, s.camber, p);
  return model::EffectiveRollingRadius(p, sw, T(s.camber), T(s.fz), fz0);
}

}  // namespace mcswift::fit
