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

#include <cmath>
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
