// MODEL.md section 7: lateral relaxation on the Flatplank (rolling at low
// speed from standstill, fixed axle height). Templated on the scalar.
#pragma once

#include <cmath>

#include "model/magic_formula.h"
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

// plank_unevenness (MODEL.md "Rig and measurement artefacts"): the Flatplank
// is not flat, and every run that crosses a stretch of it sees the same
// disturbance of the lateral force there. Modelled as a uniform cubic
// B-spline in the plank position x over [lo, lo + (size - 3) h] with `size`
// coefficients, constant beyond: no assumed shape, a resolution h the fit
// chooses, and an interpolation error of order (h k)^4 / 384 for a
// wavenumber k (a piecewise-linear profile's (h k)^2 / 8 is large enough to
// bias the runs' relaxation lengths). A constant disturbance is each run's
// Fy_ss and Fy_nl (the basis sums to one), so the fit holds the
// coefficients' mean at zero.
struct PlankGrid {
  double lo = 0, h = 1;
  int size = 0;  // coefficients; 0: no profile
  double hi() const { return lo + (size - 3) * h; }
  // The first of the four coefficients that act at x, and their weights.
  struct Span {
    int i;
    double w[4];
  };
  Span At(double x) const {
    const int intervals = size - 3;
    double u = (x - lo) / h;
    u = u < 0 ? 0 : (u > intervals ? intervals : u);
    int i = static_cast<int>(u);
    if (i >= intervals) i = intervals - 1;
    const double t = u - i, t2 = t * t, t3 = t2 * t, r = 1 - t;
    return {i, {r * r * r / 6, (3 * t3 - 6 * t2 + 4) / 6, (-3 * t3 + 3 * t2 + 3 * t + 1) / 6, t3 / 6}};
  }
};

// The disturbance at x from the coefficients c (size grid.size).
template <class T>
T PlankDisturbance(const PlankGrid& grid, const T* c, double x) {
  if (grid.size < 4) return T(0);
  const PlankGrid::Span s = grid.At(x);
  T d = T(0);
  for (int m = 0; m < 4; ++m) d += c[s.i + m] * T(s.w[m]);
  return d;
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

// The physical law (MODEL.md section 7, seed eq. 6.1): sigma_y =
// C_Falpha(Fz)/c_ch(g), the cornering stiffness over the tyre's lateral
// stiffness. With the carcass cambered, c_ch = c_y cos^2 g + c_r(delta) sin^2 g,
// c_r the tangent radial stiffness at the deflection of the load.
// C_Falpha is the Magic Formula's K_ya0 = |PKY1| Fz0 sin(PKY4 atan(Fz/(PKY2 Fz0)))
// (PKY4 = 2 in MF 5.2 files; model::CorneringStiffness, shared with the
// drum's Magic Formula).
struct CorneringStiffnessLaw {
  double pky1 = 0, pky2 = 0, pky4 = 2, fz0 = 0;
  // The domain a fit of PKY1, PKY2 searches when no property file gives
  // them (MF files carry PKY1 about 10-30, PKY2 about 1-5): wide, positive.
  static constexpr double kPky1Lower = 1e-3, kPky1Upper = 1e3;
  static constexpr double kPky2Lower = 0.05, kPky2Upper = 100;
};


template <class T>
T LateralStiffness(const TireParams<T>& p, double camber, const T& delta) {
  const double c = std::cos(camber), s = std::sin(camber);
  const T c_r = p.c_z0 + T(2) * p.c_z1 * delta;
  return p.c_y * T(c * c) + c_r * T(s * s);
}

// Fixed axle height during relaxation (MODEL.md section 7): the tyre was
// loaded to fz0 in case Z (axle travel delta), then rolls; the contact point
// moves across until the carcass carries the lateral force fy. Returns the
// vertical force then: with cambered_carcass the rotated axial spring turns
// part of the lateral deflection into Fz (seed figure 6.9).
inline double FixedAxleFz(const TireParams<double>& p, const Switches& sw, double camber, double delta, double fy) {
  const double cg = std::cos(camber), sg = std::sin(camber);
  // Fy falls with d_y (the carcass pushes the axle back): bisection on d_y.
  double lo = -0.2, hi = 0.2;
  StaticResponse<double> r{};
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    CarcassForce(p, sw, cg, sg, mid, -delta, r);
    (r.fy > fy ? lo : hi) = mid;
  }
  CarcassForce(p, sw, cg, sg, 0.5 * (lo + hi), -delta, r);
  return r.fz;
}

}  // namespace mcswift::model
