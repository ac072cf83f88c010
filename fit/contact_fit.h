// The contact-patch laws from footprints (MODEL.md section 5): a Ceres fit of
// a = q_a1 Fz + q_a2 sqrt(Fz) (times 1 + q_ag1 |g| + q_ag2 g^2 with
// camber_contact_length) and of b = q_b1 Fz + q_b2 Fz^(1/3), each law its own
// least-squares problem with its own noise level, standard deviations from
// the covariance scaled by the residual variance. The MF-Swift keys
// (Q_RA1/2, Q_RB1/2) follow by the exact conversions of reports/conversions.h.
#pragma once

#include "fit/static_fit.h"

namespace mcswift::fit {

// Fits the laws into r (value, std, identified of q_a1 ... q_ag2, their
// correlations), adds the footprint estimates and repeatability, and scores
// every experiment again. Parameters no footprint set can identify are held:
// the a and b laws need two distinct loads, the camber terms two (q_ag1) or
// three (q_ag1 and q_ag2) distinct camber magnitudes.
void FitContactLaws(const Measurements& m, const FitOptions& o, FitResult& r);

Repeatability FootprintRepeatability(const Measurements& m);

}  // namespace mcswift::fit
