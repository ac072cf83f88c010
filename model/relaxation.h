// MODEL.md section 7: lateral relaxation on the Flatplank (rolling at low
// speed from standstill, fixed axle height). Templated on the scalar.
#pragma once

#include <cmath>

#include "model/static_contact.h"

namespace mcswift::model {

// One run: Fy = Fy_nl up to x0 (the tyre has not rolled), then
// Fy_ss + (Fy_nl - Fy_ss) exp(-(x - x0)/sigma) (seed eq. 3.2).
template <class T>
T RelaxationFy(const T& fy_ss, const T& fy_nl, const T& x0, const T& sigma, double x) {
  using std::exp;
  if (!(T(x) > x0)) return fy_nl;
  return fy_ss + (fy_nl - fy_ss) * exp(-(T(x) - x0) / sigma);
}

// The relaxation length law: sigma_y = PTY1 R0 sin(2 atan(Fz/(PTY2 Fz0)))
// (MF, camber independent), times (1 + p_tyg |g|) with camber_relaxation.
template <class T>
T RelaxationLength(const TireParams<T>& p, const Switches& sw, double fz, double camber, double fz0) {
  using std::atan;
  using std::sin;
  const T s = p.PTY1 * p.R0 * sin(T(2) * atan(T(fz) / (p.PTY2 * T(fz0))));
  if (!sw.camber_relaxation) return s;
  return s * (T(1) + p.p_tyg * T(std::abs(camber)));
}

}  // namespace mcswift::model
