// MODEL.md section 8: the rigid ring (SWIFT belt) on a fixed axle, with a
// residual-spring contact, Magic Formula (or linear) slip forces with
// contact-patch relaxation, and the effective road of the tandem as input. State,
// parameters and inputs are apart; the integrator is outside (sim/).
// Templated on the scalar.
//
// Belt coordinates relative to the axle, wheel frame (x forward, y left,
// z up; rotations gamma about x, theta about y (wind-up), psi about z):
//   m x''   = -c_x x - k_x (x' - W z) + F_x
//   m z''   = -c_z z - k_z (z' + W x) + F_z          (rotating damper, spin W)
//   I_y th'' = -c_th th - k_th th' + M_y
//   m y''   = -c_y y - k_y y' + F_y
//   I_x ga'' = -c_g ga - k_g ga' + I_y W ps' + M_x    (gyroscopic coupling)
//   I_z ps'' = -c_p ps - k_p ps' - I_y W ga' + M_z
// with c = M (2 pi f)^2 and k = 2 zeta sqrt(c M) per DOF (f_x = f_z,
// f_gamma = f_psi). The gyroscopic and rotating-damper terms do no work on
// an undamped ring: its energy is conserved.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "model/axes.h"
#include "model/magic_formula.h"
#include "model/static_contact.h"

namespace mcswift::model {

template <class T>
struct RingParams {
  T m_b, I_bx, I_by;                    // kg, kg m^2 (I_bz = I_bx)
  T f_xz, f_y, f_gp, f_theta;           // Hz, belt against rim, rim fixed, at standstill
  T zeta_xz, zeta_y, zeta_gp, zeta_theta;
  // Seed eq. 5.6: the in-plane stiffnesses soften with the spin W,
  // c = c0 (1 - q sqrt(|W|)) (x and z: q_bv, wind-up: q_bvt); the dampers
  // keep their standstill values. 0: speed independent (MF-Swift 6.0).
  T q_bv = T(0), q_bvt = T(0);
};

// The ring's parameters from the model vector (the registry, model/params.def).
template <class T>
RingParams<T> RingOf(const T* x) {
  return {x[Idx(P::m_b)],    x[Idx(P::I_bx)],    x[Idx(P::I_by)],       x[Idx(P::f_xz)], x[Idx(P::f_y)],
          x[Idx(P::f_gp)],   x[Idx(P::f_theta)], x[Idx(P::zeta_xz)],    x[Idx(P::zeta_y)],
          x[Idx(P::zeta_gp)], x[Idx(P::zeta_theta)], x[Idx(P::q_bv)], x[Idx(P::q_bvt)]};
}

// A ring's parameters in the scalar T, as constants (no derivatives).
template <class T>
RingParams<T> LiftRing(const RingParams<double>& p) {
  return {T(p.m_b),     T(p.I_bx),   T(p.I_by),    T(p.f_xz),    T(p.f_y),  T(p.f_gp),  T(p.f_theta),
          T(p.zeta_xz), T(p.zeta_y), T(p.zeta_gp), T(p.zeta_theta), T(p.q_bv), T(p.q_bvt)};
}

// The registry's defaults: seed table 6.3, MC-Swift column.
inline RingParams<double> SeedRing() {
  const ParamVector x = DefaultParams();
  return RingOf(x.data());
}

template <class T>
struct RingSprings {
  T c_x, c_z, c_y, c_g, c_p, c_th;  // N/m, N m/rad
  T k_x, k_z, k_y, k_g, k_p, k_th;  // N s/m, N m s/rad
};

template <class T>
RingSprings<T> Springs(const RingParams<T>& p, double spin = 0) {
  using std::sqrt;
  const T two_pi(2 * 3.14159265358979323846);
  const auto c = [&](const T& mass, const T& f) { return mass * (two_pi * f) * (two_pi * f); };
  const auto k = [&](const T& mass, const T& cc, const T& zeta) { return T(2) * zeta * sqrt(cc * mass); };
  RingSprings<T> s;
  s.c_x = s.c_z = c(p.m_b, p.f_xz);
  s.c_y = c(p.m_b, p.f_y);
  s.c_g = s.c_p = c(p.I_bx, p.f_gp);
  s.c_th = c(p.I_by, p.f_theta);
  s.k_x = s.k_z = k(p.m_b, s.c_x, p.zeta_xz);
  s.k_y = k(p.m_b, s.c_y, p.zeta_y);
  s.k_g = s.k_p = k(p.I_bx, s.c_g, p.zeta_gp);
  s.k_th = k(p.I_by, s.c_th, p.zeta_theta);
  const double root = std::sqrt(std::abs(spin));
  s.c_x *= T(1) - p.q_bv * T(root);
  s.c_z *= T(1) - p.q_bv * T(root);
  s.c_th *= T(1) - p.q_bvt * T(root);
  return s;
}

// State: belt displacements q = (x, y, z, gamma, theta, psi), their rates,
// the contact-patch filtered slips (kappa', alpha') and the relaxed part
// of the normal force's change (the non-lagging lateral force's memory).
enum RingState : int {
  kX, kY, kZ, kGamma, kTheta, kPsi, kVx, kVy, kVz, kWgamma, kWtheta, kWpsi, kKappa, kAlpha, kFzRelaxed, kRingStates
};

// The contact and the operating point.
struct RingContact {
  double speed = 0;        // V, drum surface speed, m/s
  double radius = 0.3;     // effective rolling radius r_e, m (spin W = V / r_e)
  double fz0 = 1300;       // static load, N
  double camber = 0;       // rad
  double c_rz = 0;         // residual vertical stiffness (in series with the belt's), N/m
  // Slip forces: the Magic Formula when given, else linear stiffnesses.
  std::optional<MagicFormula> mf;
  double c_kappa = 0;      // longitudinal slip stiffness, N
  double c_alpha = 0;      // cornering stiffness, N/rad
  double c_gamma = 0;      // camber stiffness, N/rad: the thrust is -c_gamma g Fz/Fz0, toward the lean side
  double sigma_c = 0.05;   // contact-patch relaxation length, m
  // cambered_carcass: the contact is stuck, so a change of the normal force
  // brings a lateral force at once (the non-lagging force of the static
  // model, MODEL.md section 3), fy_per_fz per newton; rolling, it relaxes
  // over sigma_y as the Flatplank relaxation does. 0 in the baseline, whose
  // residual lateral spring stays parallel to the road.
  double fy_per_fz = 0;
  double sigma_y = 0.05;  // m
};

// Inputs at time t: the effective road under the tyre (tandem of section 6).
template <class T>
struct RoadInput {
  T w = T(0);       // effective height, m (up)
  T beta_y = T(0);  // effective forward slope, rad (negative when the front is higher)
};

// Forces of the contact on the belt (wheel frame) and the axle forces.
template <class T>
struct RingForces {
  T fz_road;              // normal force from the road, N (>= 0)
  T fx, fy, fz, mx, my, mz;  // on the belt, wheel frame
};

// c_rz: the residual vertical stiffness in T, in place of c.c_rz (a fit
// whose c_rz follows the ring's parameters carries their derivatives).
template <class T>
RingForces<T> ContactForces(const RingContact& c, const T* s, const RoadInput<T>& road, const T& c_rz) {
  // Belt displacement along the road normal: z cos g + y sin g (the belt's
  // displacement is in C axes; camber rotates the wheel about x).
  const T normal = RoadFromWheel(s[kY], s[kZ], c.camber).z;
  T fz = T(c.fz0) + c_rz * (road.w - normal);
  if (!(fz > T(0))) fz = T(0);  // the tyre leaves the drum: no tension
  // Slip forces from the filtered slips, and the obstacle's slope force.
  // (alpha' > 0 is the contact sliding to +y: the force opposes it.)
  const T fx_slip = c.mf ? MagicFormulaFx(*c.mf, s[kKappa], fz, c.camber) : T(c.c_kappa) * s[kKappa];
  const T fx_obstacle = fz * road.beta_y;  // a climbing front pushes the tyre back (beta_y < 0)
  const T fy_slip = (c.mf ? MagicFormulaFy(*c.mf, T(-s[kAlpha]), c.camber, fz)
                          : -T(c.c_alpha) * s[kAlpha] - T(c.c_gamma) * T(c.camber) * fz / T(c.fz0)) +
                    T(c.fy_per_fz) * (fz - T(c.fz0) - s[kFzRelaxed]);
  RingForces<T> f;
  f.fz_road = fz;
  const T fx = fx_slip + fx_obstacle;
  // Road-frame (W) lateral and normal forces into the wheel frame (C).
  f.fx = fx;
  const YZ<T> wheel = WheelFromRoad(fy_slip, fz, c.camber);
  f.fy = wheel.y;
  f.fz = wheel.z;
  const T r(c.radius);
  f.my = -r * fx;  // the longitudinal force at the contact winds the belt up
  f.mx = r * fy_slip;
  f.mz = T(0);
  return f;
}

template <class T>
RingForces<T> ContactForces(const RingContact& c, const T* s, const RoadInput<T>& road) {
  return ContactForces(c, s, road, T(c.c_rz));
}

// The contact forces of the static state (belt at rest, flat road): the
// displacements are about it, so the rim carries these at rest.
template <class T>
RingForces<T> StaticContactForces(const RingContact& c, const T& c_rz) {
  T zero[kRingStates];
  for (T& v : zero) v = T(0);
  return ContactForces(c, zero, RoadInput<T>{}, c_rz);
}

template <class T>
RingForces<T> StaticContactForces(const RingContact& c) {
  return StaticContactForces(c, T(c.c_rz));
}

// d(state)/dt for the ring on a fixed axle; f0 = StaticContactForces(c)
// (a run computes it once; it does not depend on c_rz), c_rz the residual
// vertical stiffness (ContactForces).
template <class T>
void RingDerivative(const RingParams<T>& p, const RingContact& c, const T* s, const RoadInput<T>& road, T* ds,
                    const RingForces<T>& f0, const T& c_rz) {
  const double spin = c.radius > 0 ? c.speed / c.radius : 0.0;
  const RingSprings<T> k = Springs(p, spin);
  const T W(spin);
  const RingForces<T> f = ContactForces(c, s, road, c_rz);
  for (int i = 0; i < 6; ++i) ds[i] = s[kVx + i];
  ds[kVx] = (-k.c_x * s[kX] - k.k_x * (s[kVx] - W * s[kZ]) + f.fx - f0.fx) / p.m_b;
  ds[kVz] = (-k.c_z * s[kZ] - k.k_z * (s[kVz] + W * s[kX]) + f.fz - f0.fz) / p.m_b;
  ds[kVy] = (-k.c_y * s[kY] - k.k_y * s[kVy] + f.fy - f0.fy) / p.m_b;
  ds[kWtheta] = (-k.c_th * s[kTheta] - k.k_th * s[kWtheta] + f.my - f0.my) / p.I_by;
  ds[kWgamma] = (-k.c_g * s[kGamma] - k.k_g * s[kWgamma] + p.I_by * W * s[kWpsi] + f.mx - f0.mx) / p.I_bx;
  ds[kWpsi] = (-k.c_p * s[kPsi] - k.k_p * s[kWpsi] - p.I_by * W * s[kWgamma] + f.mz - f0.mz) / p.I_bx;
  // Contact-patch relaxation of the slips (sigma_c / V) x' + x = slip, with
  // the belt's slip velocities: longitudinal -(x' - r theta') / V, lateral
  // -(y' + V psi) / V.
  if (c.speed > 0) {
    const T V(c.speed);
    const T kappa = -(s[kVx] - T(c.radius) * s[kWtheta]) / V;
    const T alpha = (s[kVy] + V * s[kPsi]) / V;
    ds[kKappa] = (kappa - s[kKappa]) * V / T(c.sigma_c);
    ds[kAlpha] = (alpha - s[kAlpha]) * V / T(c.sigma_c);
    ds[kFzRelaxed] = (f.fz_road - T(c.fz0) - s[kFzRelaxed]) * V / T(c.sigma_y);
  } else {
    ds[kKappa] = ds[kAlpha] = ds[kFzRelaxed] = T(0);
  }
}

template <class T>
void RingDerivative(const RingParams<T>& p, const RingContact& c, const T* s, const RoadInput<T>& road, T* ds,
                    const RingForces<T>& f0) {
  RingDerivative(p, c, s, road, ds, f0, T(c.c_rz));
}

template <class T>
void RingDerivative(const RingParams<T>& p, const RingContact& c, const T* s, const RoadInput<T>& road, T* ds) {
  RingDerivative(p, c, s, road, ds, StaticContactForces<T>(c));
}

// The forces the axle feels from the belt (the measured hub forces), about
// the static state: spring and damper forces of the belt on the rim, in the
// wheel's C axes (RoadFromWheel gives them in W axes, as rigs report them).
template <class T>
std::array<T, 6> AxleForces(const RingParams<T>& p, const RingContact& c, const T* s) {
  const double spin = c.radius > 0 ? c.speed / c.radius : 0.0;
  const RingSprings<T> k = Springs(p, spin);
  const T W(spin);
  return {k.c_x * s[kX] + k.k_x * (s[kVx] - W * s[kZ]),
          k.c_y * s[kY] + k.k_y * s[kVy],
          k.c_z * s[kZ] + k.k_z * (s[kVz] + W * s[kX]),
          k.c_g * s[kGamma] + k.k_g * s[kWgamma],
          k.c_th * s[kTheta] + k.k_th * s[kWtheta],
          k.c_p * s[kPsi] + k.k_p * s[kWpsi]};
}

// Kinetic plus spring energy of the belt relative to the axle (no contact;
// the standstill springs).
template <class T>
T RingEnergy(const RingParams<T>& p, const T* s) {
  const RingSprings<T> k = Springs(p);
  const T half(0.5);
  return half * p.m_b * (s[kVx] * s[kVx] + s[kVy] * s[kVy] + s[kVz] * s[kVz]) +
         half * p.I_bx * (s[kWgamma] * s[kWgamma] + s[kWpsi] * s[kWpsi]) + half * p.I_by * s[kWtheta] * s[kWtheta] +
         half * (k.c_x * s[kX] * s[kX] + k.c_y * s[kY] * s[kY] + k.c_z * s[kZ] * s[kZ] + k.c_g * s[kGamma] * s[kGamma] +
                 k.c_p * s[kPsi] * s[kPsi] + k.c_th * s[kTheta] * s[kTheta]);
}

}  // namespace mcswift::model
