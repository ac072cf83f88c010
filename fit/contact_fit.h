// The contact-patch laws from footprints (MODEL.md section 5): a Ceres fit of
// a = q_a1 Fz + q_a2 sqrt(Fz) (times 1 + q_ag1 |g| + q_ag2 g^2 with
// camber_contact_length) and of b = q_b1 Fz + q_b2 Fz^(1/3), each law its own
// least-squares problem with its own noise level, standard deviations from
// the covariance scaled by the residual variance. The MF-Swift keys
// (Q_RA1/2, Q_RB1/2) follow by the exact conversions of reports/conversions.h.
#pragma once

#include <vector>

#include "fit/measurements.h"
#include "fit/stage.h"
#include "model/params.h"

namespace mcswift::fit {

struct ContactOptions {
  std::vector<model::P> fixed;  // held at their value in the state
  Progress progress;

  bool IsFixed(model::P p) const { return Listed(fixed, p); }
};

// Repeated footprints of one condition (load and camber): the pooled
// within-condition standard deviation of a and b.
struct Repeatability {
  int conditions = 0;  // conditions with two or more prints
  int prints = 0;      // prints in those conditions
  double a = 0, b = 0; // m, NaN when no condition was repeated
};

// The laws (value, std, identified of q_a1 ... q_ag2, their correlations
// within each law), every footprint's estimates (with the repeatability as
// their std) and its pressure-map check, and the repeatability as the report.
struct ContactLawFit : StageOutput {
  Repeatability repeatability;
};

// Parameters no footprint set can identify are held: the a and b laws need
// two distinct loads, the camber terms two (q_ag1) or three (q_ag1 and
// q_ag2) distinct camber magnitudes. The laws start from `state` (and its
// model says whether the camber terms exist); a campaign without footprints
// gives no parameter.
ContactLawFit FitContactLaws(const Measurements& m, const ContactOptions& o, const ParameterState& state);

Repeatability FootprintRepeatability(const Measurements& m);

}  // namespace mcswift::fit
