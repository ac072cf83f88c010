// MODEL.md section 6: the tandem of elliptical cams (Schmeitz) over a road
// of piecewise-constant height (steps, cleats, or a sampled profile), and the
// quasi-static step and fixed-axle cleat tests built on it. Templated on the
// scalar for the parameters; the road and the axle position are data.
//
// The cam's height over the road at X is Z(X) = max over x of
// [h(X + x) + z_e(x)]. For a road that is constant on segments, the max over
// one segment is where the segment comes closest to the cam's centre
// (z_e falls with |x|), so Z is exact in O(segments) per point, not a scan of
// a grid. That max is not smooth in X or in the parameters; `SmoothMax`
// replaces it by a log-sum-exp of width tau for gradient-based polishing.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "model/static_contact.h"

namespace mcswift::model {

// h = height[i] on [start[i], start[i + 1]); before start[0] the road is at 0
// and the last segment runs to infinity. A step of H at 0: {0}, {H}; a cleat
// of H and length L: {0, L}, {H, 0}.
struct Road {
  std::vector<double> start;
  std::vector<double> height;
  static Road Step(double h) { return {{0.0}, {h}}; }
  static Road Cleat(double h, double length) { return {{0.0, length}, {h, 0.0}}; }
};

template <class T>
struct Tandem {
  T a_e, b_e, c_e;  // cam semi-length, semi-height (m), exponent
  T ls;             // distance of the two cams (m)
};

// Tandem geometry from the parameters: a_e = p_ae R0, b_e = p_be R0,
// ls = p_ls 2a, a the contact half-length at the load (section 5).
template <class T>
Tandem<T> MakeTandem(const TireParams<T>& p, const T& half_length) {
  return {p.p_ae * p.R0, p.p_be * p.R0, p.c_e, p.p_ls * T(2) * half_length};
}

// Cam profile below its centre, z_e(x) = b_e (1 - (|x|/a_e)^c_e)^(1/c_e); the
// caller guarantees |x| < a_e.
template <class T>
T CamProfile(const Tandem<T>& t, const T& x) {
  using std::abs;
  using std::pow;
  if (x == T(0)) return t.b_e;  // the centre (pow(0, c_e) has no derivative in c_e)
  return t.b_e * pow(T(1) - pow(abs(x) / t.a_e, t.c_e), T(1) / t.c_e);
}

// Z(X) for one cam centred at X (a scalar: the centre moves with ls); tau > 0
// gives the smooth max tau log(sum exp(v / tau)) over the segments (an upper
// bound, within tau log(n) of the max), tau = 0 the exact max.
template <class T>
T CamHeight(const Tandem<T>& t, const Road& road, const T& X, double tau = 0.0) {
  using std::abs;
  using std::exp;
  using std::log;
  const std::size_t n = road.start.size();
  // Value of the cam over segment i (of n + 1, the first from -infinity at
  // height 0); false when the segment lies beyond the cam.
  // With `floor`, a segment whose value cannot exceed *floor is skipped
  // before the pow: for 1 <= c_e <= m (m = 2, 4, 8) and u = |x|/a_e < 1,
  // (1 - u^c)^(1/c) <= 1 - u^c/c (concave in u^c) <= 1 - u^m/c, a bound in
  // multiplications only. It prunes; it never changes the exact max.
  const auto over = [&](std::size_t i, T* v, const T* floor) {
    T x_star(0);  // the segment's point closest to the cam's centre
    if (i > 0 && T(road.start[i - 1]) - X > T(0)) x_star = T(road.start[i - 1]) - X;
    else if (i < n && T(road.start[i]) - X < T(0)) x_star = T(road.start[i]) - X;
    if (!(abs(x_star) < t.a_e)) return false;
    const T h(i == 0 ? 0.0 : road.height[i - 1]);
    if (floor && t.c_e >= T(1) && t.c_e <= T(8)) {
      const T u = abs(x_star) / t.a_e;
      T um = u * u;
      for (double m = 2; m < 8 && t.c_e > T(m); m *= 2) um *= um;
      if (!(h + t.b_e * (T(1) - um / t.c_e) > *floor)) return false;
    }
    *v = h + CamProfile(t, x_star);
    return true;
  };
  // The segment under the centre gives its height + b_e; a segment no higher
  // cannot beat it (z_e <= b_e), so the exact max skips it (and its pow).
  std::size_t centre = 0;
  while (centre < n && X >= T(road.start[centre])) ++centre;
  const double h_centre = centre == 0 ? 0.0 : road.height[centre - 1];
  T best = T(h_centre) + t.b_e, v(0);
  int count = 1;
  for (std::size_t i = 0; i <= n; ++i) {
    if (i == centre) continue;
    if (!(tau > 0) && (i == 0 ? 0.0 : road.height[i - 1]) <= h_centre) continue;
    if (over(i, &v, tau > 0 ? nullptr : &best)) {
      ++count;
      if (v > best) best = v;
    }
  }
  if (!(tau > 0) || count < 2) return best;
  T sum(0);
  for (std::size_t i = 0; i <= n; ++i)
    if (over(i, &v, nullptr)) sum += exp((v - best) / tau);
  return best + tau * log(sum);
}

template <class T>
struct Envelope {
  T w;       // effective height of the road under the tyre (m)
  T beta_y;  // effective road slope (rad), negative when the front is higher
};

// Two cams ls apart around the axle position X (front at X + ls/2):
// w = (Zf + Zr)/2 - b_e, beta_y = -atan((Zf - Zr)/ls). X is data (a double)
// or in T (the drum fit's timing nuisance carries its derivative).
template <class T, class S>
Envelope<T> TandemEnvelope(const Tandem<T>& t, const Road& road, const S& X, double tau = 0.0) {
  using std::atan;
  const T zf = CamHeight(t, road, T(X) + T(0.5) * t.ls, tau);
  const T zr = CamHeight(t, road, T(X) - T(0.5) * t.ls, tau);
  return {T(0.5) * (zf + zr) - t.b_e, -atan((zf - zr) / t.ls)};
}

// The value of a scalar without its derivatives: a double as it is, an
// automatic-differentiation number (ceres::Jet, nested or not) by its
// part `a`.
inline double PassiveValue(double x) { return x; }
template <class J>
double PassiveValue(const J& j) {
  return PassiveValue(j.a);
}

// The point of [lo, hi] where the concave f (double -> double) is
// largest: an end where f falls inward, else by golden-section search to
// a width of 1e-6 of the interval (the value's error is second order in it
// where f is smooth, and at most the slope times 2.5e-8 m across a cam's
// cusp over a 25 mm cleat), the ends included.
template <class F>
double GoldenMax(const F& f, double lo, double hi) {
  constexpr double kInvPhi = 0.6180339887498949;
  // An end where f falls inward is the max of a concave f (a cam resting
  // on a cleat's corner, most of the time it touches): four evaluations.
  const double step = 1e-6 * (hi - lo), f_lo = f(lo), f_hi = f(hi);
  if (f_lo >= f(lo + step) && f_lo >= f_hi) return lo;
  if (f_hi >= f(hi - step) && f_hi >= f_lo) return hi;
  double a = lo, b = hi;
  double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 29; ++k) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kInvPhi * (b - a), f2 = f(x2);
    } else {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kInvPhi * (b - a), f1 = f(x1);
    }
  }
  double best = f1 > f2 ? x1 : x2, f_best = std::max(f1, f2);
  if (f_lo > f_best) best = lo, f_best = f_lo;
  if (f_hi > f_best) best = hi;
  return best;
}

// A cleat on a drum (MODEL.md section 8): an annular sector of radial
// height h_c and arc length L on a drum of radius R_d, which turns under
// the tyre. In the tyre's frame (x forward from the contact point at the
// drum's top, z up) the drum's surface at the arc s from the contact point
// is (R_d sin(s/R_d), R_d cos(s/R_d) - R_d) and the cleat's top, at the arcs
// u - X for u in [0, L] (X the contact point's arc position, the axle's
// in the road's coordinate of a flat road's Road::Cleat), lies h_c further
// out. The cam centred at x = c rests on these points: its height
// Z(c) = max over them of z + z_e(x - c), the flat road's CamHeight with the
// drum's circle under it. Each max is of a unimodal function along one arc
// (both parts concave), found by GoldenMax in doubles; Z is then evaluated
// in T at that point, which carries Z's derivatives exactly (the envelope
// theorem: at the max, the point's own variation does not count).
struct DrumCleatGeometry {
  double drum_radius;   // R_d, m
  double cleat_height;  // h_c, m
  double cleat_length;  // L, m (along the drum's surface)
};

// The cam at x = c on the bare drum: max over the surface's arc s of
// R_d cos(s/R_d) - R_d + z_e(R_d sin(s/R_d) - c), at s between 0 and the
// arc under the cam's centre (the surface falls from the top, z_e from c).
template <class T>
T CamHeightOnDrum(const Tandem<T>& t, const DrumCleatGeometry& g, const T& c) {
  using std::cos;
  using std::sin;
  const double rd = g.drum_radius, cd = PassiveValue(c);
  const Tandem<double> td{PassiveValue(t.a_e), PassiveValue(t.b_e), PassiveValue(t.c_e), PassiveValue(t.ls)};
  const double end = rd * std::asin(std::clamp(cd / rd, -1.0, 1.0));
  const auto at = [&](double s) { return rd * std::cos(s / rd) - rd + CamProfile(td, rd * std::sin(s / rd) - cd); };
  const double s = GoldenMax(at, std::min(0.0, end), std::max(0.0, end));
  return T(rd * std::cos(s / rd) - rd) + CamProfile(t, T(rd * std::sin(s / rd)) - c);
}

// One cam of a tandem on the drum, for a run: its height on the bare drum
// (CamHeightOnDrum) and the contact positions X between which the cleat
// can reach it at all. Outside (x_lo, x_hi) no point of the cleat's top
// (at most h_c above the bare drum's circle) comes within the horizontal
// distance d* of the cam's centre at which h_c + z_e(d*) equals the bare
// height (z_e inverted in closed form), so the cam rests on the bare drum:
// most of a run, with no search and no trigonometry.
template <class T>
struct CamOnDrum {
  T bare;
  double x_lo = 0, x_hi = 0;
};

template <class T>
CamOnDrum<T> MakeCamOnDrum(const Tandem<T>& t, const DrumCleatGeometry& g, const T& c) {
  CamOnDrum<T> cam{CamHeightOnDrum(t, g, c)};
  const double rd = g.drum_radius, rt = rd + g.cleat_height, cd = PassiveValue(c);
  const double ae = PassiveValue(t.a_e), be = PassiveValue(t.b_e), ce = PassiveValue(t.c_e);
  const double q = std::clamp((PassiveValue(cam.bare) - g.cleat_height) / be, 0.0, 1.0);
  const double reach = ae * std::pow(1 - std::pow(q, ce), 1 / ce);
  const auto arc = [&](double x) { return rd * std::asin(std::clamp(x / rt, -1.0, 1.0)); };
  constexpr double kMargin = 1e-9;  // m
  cam.x_lo = -arc(cd + reach) - kMargin;
  cam.x_hi = g.cleat_length - arc(cd - reach) + kMargin;
  return cam;
}

// The cam at x = c with the cleat's top at the arcs u - X, u in [0, L]:
// the larger of the bare drum's and the cleat's.
template <class T, class S>
T CamHeightOverDrumCleat(const Tandem<T>& t, const DrumCleatGeometry& g, const CamOnDrum<T>& cam, const T& c,
                         const S& X) {
  using std::cos;
  using std::sin;
  const double xd = PassiveValue(X);
  if (!(xd > cam.x_lo && xd < cam.x_hi)) return cam.bare;
  const double rd = g.drum_radius, rt = rd + g.cleat_height;
  const double cd = PassiveValue(c), ae = PassiveValue(t.a_e);
  const Tandem<double> td{ae, PassiveValue(t.b_e), PassiveValue(t.c_e), PassiveValue(t.ls)};
  // The cleat's arcs u under the cam (|x(u) - c| < a_e, x increasing with u).
  const auto arc_at = [&](double x) { return xd + rd * std::asin(std::clamp(x / rt, -1.0, 1.0)); };
  const double lo = std::max(0.0, arc_at(cd - ae)), hi = std::min(g.cleat_length, arc_at(cd + ae));
  if (!(lo < hi)) return cam.bare;
  const auto at = [&](double u) {
    const double x = rt * std::sin((u - xd) / rd) - cd;
    if (!(std::abs(x) < ae)) return -std::numeric_limits<double>::infinity();
    return rt * std::cos((u - xd) / rd) - rd + CamProfile(td, x);
  };
  const double u = GoldenMax(at, lo, hi);
  if (!(at(u) > PassiveValue(cam.bare))) return cam.bare;
  const T theta = (T(u) - T(X)) / rd;
  return T(rt) * cos(theta) - T(rd) + CamProfile(t, T(rt) * sin(theta) - c);
}

// The two cams of a tandem on the drum (MakeCamOnDrum), constant along a run.
template <class T>
struct DrumCams {
  CamOnDrum<T> front, rear;
};
template <class T>
DrumCams<T> MakeDrumCams(const Tandem<T>& t, const DrumCleatGeometry& g) {
  return {MakeCamOnDrum(t, g, T(T(0.5) * t.ls)), MakeCamOnDrum(t, g, T(T(-0.5) * t.ls))};
}

// The tandem's envelope over a cleat on a drum: the two cams ls apart
// about the contact point over the drum's circle with the cleat
// (CamHeightOverDrumCleat), less their height on the bare drum, so that
// w = 0 and beta_y = 0 away from the cleat as on a flat road. X: the
// contact point's position in the flat road's coordinate (the cleat on
// [0, L]); on a flat road (R_d -> infinity) it is TandemEnvelope over
// Road::Cleat(h_c, L).
template <class T, class S>
Envelope<T> TandemEnvelopeOnDrum(const Tandem<T>& t, const DrumCleatGeometry& g, const DrumCams<T>& cams,
                                 const S& X) {
  using std::atan;
  const T zf = CamHeightOverDrumCleat(t, g, cams.front, T(T(0.5) * t.ls), X) - cams.front.bare;
  const T zr = CamHeightOverDrumCleat(t, g, cams.rear, T(T(-0.5) * t.ls), X) - cams.rear.bare;
  return {T(0.5) * (zf + zr), -atan((zf - zr) / t.ls)};
}

template <class T>
struct Envelope3D {
  T w;       // effective height, m
  T beta_y;  // effective slope along x, rad (negative when the front is higher)
  T beta_x;  // effective slope across, rad (positive when the road is higher at +y)
};

// 3D (MODEL.md section 6): n_t tandems side by side over the width 2b, at
// the centres of n_t equal strips, each of n_c cams spread evenly over ls
// (n_c = 2 is the 2D tandem's pair, n_c = 1 one cam at X). `road_at(y)` is
// the road profile along x at lateral position y. w and beta_y average over
// the tandems; beta_x is the slope of the tandems' w across y (least squares).
template <class T, class RoadAt>
Envelope3D<T> TandemEnvelope3D(const Tandem<T>& t, double half_width, int n_t, int n_c,
                               const RoadAt& road_at, double X, double tau = 0.0) {
  using std::atan;
  T w_sum(0), slope_sum(0), wy(0);
  double y_sum = 0, yy = 0;
  std::vector<T> w(static_cast<std::size_t>(n_t));
  for (int j = 0; j < n_t; ++j) {
    const double y = -half_width + (2 * j + 1) * half_width / n_t;
    const Road& road = road_at(y);
    T z_sum(0), z_first(0), z_last(0);
    for (int k = 0; k < n_c; ++k) {
      const T xk = n_c == 1 ? T(X) : T(X) - T(0.5) * t.ls + t.ls * T(double(k) / (n_c - 1));
      const T z = CamHeight(t, road, xk, tau);
      z_sum += z;
      if (k == 0) z_first = z;
      if (k == n_c - 1) z_last = z;
    }
    w[static_cast<std::size_t>(j)] = z_sum / T(n_c) - t.b_e;
    w_sum += w[static_cast<std::size_t>(j)];
    if (n_c > 1) slope_sum += (z_last - z_first) / t.ls;
    y_sum += y;
  }
  const T w_mean = w_sum / T(n_t);
  const double y_mean = y_sum / n_t;
  for (int j = 0; j < n_t; ++j) {
    const double y = -half_width + (2 * j + 1) * half_width / n_t;
    wy += (w[static_cast<std::size_t>(j)] - w_mean) * T(y - y_mean);
    yy += (y - y_mean) * (y - y_mean);
  }
  return {w_mean, -atan(slope_sum / T(n_t)), yy > 0 ? atan(wy / T(yy)) : T(0)};
}

// Vertical deflection of the radial law at camber 0 for a load fz:
// c_z1 rho^2 + c_z0 rho = fz (MODEL.md section 1).
template <class T, class S>
T RadialDeflection(const TireParams<T>& p, const S& fz) {
  using std::sqrt;
  if (!(fz > S(0))) return T(0);
  return T(2) * fz / (p.c_z0 + sqrt(p.c_z0 * p.c_z0 + T(4) * p.c_z1 * fz));
}

// Step test with an air spring (seed eq. 3.3 to first order in beta_y): the
// measured axle height change from before the step, given the measured load
// fz at X and the load fz0 before the step.
template <class T>
T StepAxleRise(const TireParams<T>& p, const Tandem<T>& t, const Road& road, double X, double fz,
               double fz0, double tau = 0.0) {
  return TandemEnvelope(t, road, X, tau).w - (RadialDeflection(p, fz) - RadialDeflection(p, fz0));
}

template <class T>
struct CleatForces {
  T fz, fx;
};

// Fixed-axle cleat: the deflection is the initial one (from the initial load
// fz0) plus w; Fz by the radial law, Fx = Fz tan(beta_y), the resultant
// normal to the effective road plane (retarding while the tyre climbs).
template <class T>
CleatForces<T> CleatResponse(const TireParams<T>& p, const Tandem<T>& t, const Road& road, double X,
                             double fz0, double tau = 0.0) {
  using std::tan;
  const Envelope<T> e = TandemEnvelope(t, road, X, tau);
  const T rho = RadialDeflection(p, fz0) + e.w;
  const T fz = RadialForce(p, rho);
  return {fz, fz * tan(e.beta_y)};
}

}  // namespace mcswift::model
