// MODEL.md section 5: the contact patch's half-length a and half-width b as
// functions of the vertical load (and, with camber_contact_length, of the
// camber). Templated on the scalar; no clamps.
#pragma once

#include <cmath>

#include "model/static_contact.h"

namespace mcswift::model {

// a = (q_a1 Fz + q_a2 sqrt(Fz)) (1 + q_ag1 |g| + q_ag2 g^2), the camber factor
// only with camber_contact_length. Fz > 0 (a footprint without load is not
// a measurement).
template <class T, class S>
T ContactHalfLength(const TireParams<T>& p, const Switches& sw, const S& fz, const S& camber) {
  using std::abs;
  using std::sqrt;
  const T a0 = p.q_a1 * fz + p.q_a2 * sqrt(fz);
  if (!sw.camber_contact_length) return a0;
  const S g = abs(camber);
  return a0 * (T(1) + p.q_ag1 * g + p.q_ag2 * g * g);
}

// b = q_b1 Fz + q_b2 Fz^(1/3); the seed finds the width unchanged with camber
// (within 1 mm at 10 degrees), so no camber term.
template <class T, class S>
T ContactHalfWidth(const TireParams<T>& p, const S& fz) {
  using std::cbrt;
  return p.q_b1 * fz + p.q_b2 * cbrt(fz);
}

}  // namespace mcswift::model
