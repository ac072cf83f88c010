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
//   I_x ga'' = -c_g ga - k_g (ga' - W ps) + I_y W ps' + M_x    (gyroscopic coupling)
//   I_z ps'' = -c_p ps - k_p (ps' + W ga) - I_y W ga' + M_z
// with c = M (2 pi f)^2 and k = 2 zeta sqrt(c M) per DOF (f_x = f_z,
// f_gamma = f_psi); the rotating dampers in x, z and in gamma, psi are the
// seed's eqs. 5.12, 5.14, 5.15 and 5.17 on a fixed axle. The gyroscopic and rotating-damper terms do no work on
// an undamped ring: its energy is conserved.
#pragma once

#include <array>
#include <cmath>
#include <limits>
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
// and the longitudinal and lateral anchors of the contact patch on the road
// (ContactForces).
enum RingState : int {
  kX, kY, kZ, kGamma, kTheta, kPsi, kVx, kVy, kVz, kWgamma, kWtheta, kWpsi, kAnchorX, kAnchorY, kRingStates
};

// A symmetric stiffness in the road's (y, z) plane, W axes (N/m): the
// force of a spring on the body at its first end is K (second - first).
template <class T>
struct PlaneStiffness {
  T yy{}, yz{}, zz{};
};

// The tyre's static stiffnesses with the contact stuck that no static
// test of a campaign measures, from the base property file's [STRUCTURAL]
// section: the drum contact's longitudinal and yaw residual springs are
// what the belt leaves of them (RingContact). 0: not given.
struct StructuralStiffness {
  double longitudinal = 0;  // LONGITUDINAL_STIFFNESS, N/m
  double yaw = 0;           // YAW_STIFFNESS, N m/rad
};

// The contact and the operating point. The contact is the seed's (eqs.
// 5.28-5.40, MODEL.md section 8): a contact body, massless here, joined to
// the belt by residual springs and held on the road. The road holds it
// vertically (a rigid road: the seed's stiff road spring in the limit) and
// laterally through the contact-patch elements, whose relaxation
// (sigma_c alpha-dot' + V alpha' = V_sy, seed eq. 5.57) is a spring
// C_Falpha / sigma_c to a point anchored on the road at standstill and a
// damper rolling slowly. The residual springs are what remains of the
// static model's carcass (its tangent at the run's load and camber, with
// cambered_carcass or without) once the belt's compliance is taken out in
// series (seed eqs. 4.1, 5.30-5.31); with cambered_carcass they rotate with
// the wheel, and the non-lagging lateral force follows from that geometry.
struct RingContact {
  double speed = 0;        // V, drum surface speed, m/s
  double radius = 0.3;     // effective rolling radius r_e, m: spin W = V / r_e, and the belt's wind-up slip r_e theta'
  double r0y = 0;          // the contact point from the belt's centre along e_a (R0y of MODEL.md section 2), m
  double r0z = 0.3;        // ... and along e_r (R0z): the levers of the contact forces on the belt, m
  double fz0 = 1300;       // static load, N
  double camber = 0;       // rad
  // The static model's tangent stiffness at the run's load and camber, W
  // axes (force of the road on the tyre per displacement of the road
  // towards the axle, contact stuck; MODEL.md section 3). All zero: no
  // contact (the belt alone on its rim).
  PlaneStiffness<double> k_static{};
  // The tyre's static longitudinal and yaw stiffnesses, contact stuck: the
  // longitudinal residual spring is what the belt leaves of the first
  // (seed eq. 5.30; 0: none, the contact body moves with the belt), the
  // residual yaw spring of the second (seed eq. 5.32, turned by the
  // aligning moment, ContactForces; 0: none, the contact body's yaw
  // follows the belt's).
  StructuralStiffness k_static_structural;
  // The pneumatic trail of the side-slip force, m: the aligning moment
  // -trail (Fy(alpha', Fz) - Fy(0, Fz)) of the road on the contact body.
  double trail = 0;
  // Slip forces: the Magic Formula when given, else linear stiffnesses.
  std::optional<MagicFormula> mf;
  double c_kappa = 0;      // longitudinal slip stiffness, N
  double c_alpha = 0;      // cornering stiffness, N/rad
  double c_gamma = 0;      // camber stiffness, N/rad: the thrust is -c_gamma g Fz/Fz0, toward the lean side
  double sigma_c = 0.05;   // contact-patch relaxation length, m
  bool HasContact() const { return k_static.yy != 0 || k_static.yz != 0 || k_static.zz != 0; }
};

// Inputs at time t: the effective road under the tyre (tandem of section 6).
template <class T>
struct RoadInput {
  T w = T(0);       // effective height, m (up)
  T beta_y = T(0);  // effective forward slope, rad (negative when the front is higher)
};

// The belt's compliance at the contact point, W axes: its lateral and
// radial springs and its camber spring through the levers (R0z, R0y) of
// the contact point (the seed's 1/c_by + r^2/c_bgamma of eq. 5.31).
template <class T>
PlaneStiffness<T> BeltCompliance(const RingParams<T>& p, const RingContact& c) {
  const RingSprings<T> k = Springs(p);
  // In C axes: the belt's (y, z) and its camber rotation gamma moves the
  // contact point by (r0z, r0y) gamma.
  const T cyy = T(1) / k.c_y + T(c.r0z * c.r0z) / k.c_g;
  const T cyz = T(c.r0z * c.r0y) / k.c_g;
  const T czz = T(1) / k.c_z + T(c.r0y * c.r0y) / k.c_g;
  // To W: B_W = R B_C R^T, R the rotation C -> W (RoadFromWheel).
  const YZ<T> a = RoadFromWheel(T(1), T(0), c.camber), b = RoadFromWheel(T(0), T(1), c.camber);
  return {cyy * a.y * a.y + T(2) * cyz * a.y * b.y + czz * b.y * b.y,
          cyy * a.y * a.z + cyz * (a.y * b.z + a.z * b.y) + czz * b.y * b.z,
          cyy * a.z * a.z + T(2) * cyz * a.z * b.z + czz * b.z * b.z};
}

// The residual springs, W axes: (K_static^-1 - B)^-1, B the belt's
// compliance at the contact point (seed eqs. 4.1, 5.30-5.31: the contact
// patch elements' own compliance neglected in the series, as the seed
// does). Not positive definite when the belt is softer than the static
// contact in some direction: then every entry is NaN, which ends a run
// (and a fit's step) rather than simulating a spring that pushes.
template <class T>
PlaneStiffness<T> ResidualStiffness(const RingParams<T>& p, const RingContact& c) {
  const PlaneStiffness<double>& k = c.k_static;
  if (!c.HasContact()) return {T(0), T(0), T(0)};
  const PlaneStiffness<T> b = BeltCompliance(p, c);
  const double det_k = k.yy * k.zz - k.yz * k.yz;
  const T yy = T(k.zz / det_k) - b.yy, yz = T(-k.yz / det_k) - b.yz, zz = T(k.yy / det_k) - b.zz;
  const T det = yy * zz - yz * yz;
  if (!(det > T(0)) || !(yy > T(0))) {
    const T nan(std::numeric_limits<double>::quiet_NaN());
    return {nan, nan, nan};
  }
  return {zz / det, -yz / det, yy / det};
}

// The longitudinal residual spring's compliance, m/N (seed eq. 5.30):
// 1 / LONGITUDINAL_STIFFNESS less the belt's at the contact point in the
// slip's coordinate x - r_e theta - R0y psi (its spring, its wind-up
// through the levers R0z of the moment and r_e of the tread's flow, its yaw
// through R0y), so that at standstill the stuck tyre has the static
// stiffness. 0 without a static longitudinal stiffness; NaN when the belt
// is softer than it (ResidualStiffness).
template <class T>
T LongitudinalResidualCompliance(const RingParams<T>& p, const RingContact& c) {
  const double k_static_x = c.k_static_structural.longitudinal;
  if (k_static_x <= 0) return T(0);
  const RingSprings<T> k = Springs(p);
  const T belt = T(1) / k.c_x + T(c.radius * c.r0z) / k.c_th + T(c.r0y * c.r0y) / k.c_p;
  const T residual = T(1 / k_static_x) - belt;
  if (!(residual > T(0))) return T(std::numeric_limits<double>::quiet_NaN());
  return residual;
}

// The residual yaw spring's compliance, rad/(N m) (seed eq. 5.32): 1 /
// YAW_STIFFNESS less the belt's yaw compliance. 0 without a static yaw
// stiffness; NaN when the belt is softer than it.
template <class T>
T YawResidualCompliance(const RingParams<T>& p, const RingContact& c) {
  const double k_static_psi = c.k_static_structural.yaw;
  if (k_static_psi <= 0) return T(0);
  const T residual = T(1 / k_static_psi) - T(1) / Springs(p).c_p;
  if (!(residual > T(0))) return T(std::numeric_limits<double>::quiet_NaN());
  return residual;
}

// What a run computes once: the residual springs (in T: they carry the
// ring's derivatives), the slip forces' linearisations at the static state
// (lateral: value, d/dalpha', d/dFz; longitudinal: d/dkappa'), which start
// the contact's solve, and that solve's coefficients (ContactForces):
// G = K_yz / K_yy, S = K_zz - K_yz G, H = (1 - G dFy/dFz) K_yy.
template <class T>
struct ContactConstants {
  PlaneStiffness<T> k;
  T kx_compliance{};  // LongitudinalResidualCompliance
  T kpsi_compliance{};  // YawResidualCompliance
  double fy0 = 0, fy_alpha = 0, fy_fz = 0, fx_kappa = 0;
  T G{}, S{}, H{};
};

// The lateral slip force of the road on the contact body, W axes, at the
// filtered slip alpha' (> 0: the contact slides to +y) and normal force fz.
template <class T>
T LateralSlipForce(const RingContact& c, const T& alpha, const T& fz) {
  if (c.mf) return MagicFormulaFy(*c.mf, T(-alpha), c.camber, fz);
  return -T(c.c_alpha) * alpha - T(c.c_gamma * c.camber / c.fz0) * fz;
}

// The longitudinal slip force of the road on the contact body at the
// filtered slip kappa' and normal force fz.
template <class T>
T LongitudinalSlipForce(const RingContact& c, const T& kappa, const T& fz) {
  if (c.mf) return MagicFormulaFx(*c.mf, kappa, fz, c.camber);
  return T(c.c_kappa) * kappa;
}

template <class T>
ContactConstants<T> PrepareContact(const RingParams<T>& p, const RingContact& c) {
  ContactConstants<T> out;
  out.k = ResidualStiffness(p, c);
  out.kx_compliance = LongitudinalResidualCompliance(p, c);
  out.kpsi_compliance = YawResidualCompliance(p, c);
  const double h_a = 1e-6, h_z = 1e-3 * c.fz0;
  out.fy0 = LateralSlipForce(c, 0.0, c.fz0);
  out.fy_alpha = (LateralSlipForce(c, h_a, c.fz0) - LateralSlipForce(c, -h_a, c.fz0)) / (2 * h_a);
  out.fy_fz = (LateralSlipForce(c, 0.0, c.fz0 + h_z) - LateralSlipForce(c, 0.0, c.fz0 - h_z)) / (2 * h_z);
  out.fx_kappa = (LongitudinalSlipForce(c, h_a, c.fz0) - LongitudinalSlipForce(c, -h_a, c.fz0)) / (2 * h_a);
  if (c.HasContact()) {
    out.G = out.k.yz / out.k.yy;
    out.S = out.k.zz - out.k.yz * out.G;
    out.H = (T(1) - out.G * T(out.fy_fz)) * out.k.yy;
  }
  return out;
}

// Forces of the contact on the belt (wheel frame) and the axle forces.
template <class T>
struct RingForces {
  T fz_road;                 // normal force from the road, N (>= 0)
  T alpha;                   // the contact patch's filtered slip alpha', rad
  T kappa;                   // ... and kappa'
  T psi_contact;             // the contact body's yaw from the belt's, rad (the residual yaw spring's)
  T fx, fy, fz, mx, my, mz;  // on the belt, wheel frame, about its centre
};

// The contact forces at state s. With the belt's contact point displaced
// by b (W axes) and the road risen by w, the massless contact body, on the
// road (its height w), has K (c - b) = (dFy, dFz) for the slip force's and
// the normal force's changes from the static state, K the residual
// springs. The contact patch's anchor xi = sigma_c alpha' - c_y (its rate
// V (psi cos g - alpha'), seed eq. 5.57 with V_sy = c_y' + V psi cos g)
// makes that two equations for alpha' and Fz:
//   sigma_c alpha' - dFy / K_yy = xi + b_y - K_yz (w - b_z) / K_yy,
//   dFz = (K_yz / K_yy) dFy + (K_zz - K_yz^2 / K_yy) (w - b_z),
// dFy = Fy(alpha', Fz) - Fy(0, Fz0). They are solved with the slip force's
// static linearisation and two chord corrections for the Magic Formula's
// curvature, each ~15 times closer (a third moves a seed drum run by at
// most 0.03 N at 40 deg and 70 km/h, against 3 N of noise; a linear slip
// law is exact at the first). Longitudinally likewise: with u = x - r_e
// theta - R0y psi the belt's contact point in the slip's coordinate (the
// tread flows at r_e), the anchor xi_x = sigma_c kappa' + u + F_c / K_rx
// (its rate -V kappa', seed eq. 5.56 with the residual spring's stretch
// F_c / K_rx in the contact body's slip velocity), F_c = Fx + Fz beta_y
// the residual spring's force: the slip force and the obstacle's push,
// which acts on the contact body (seed eq. 5.37), gives
//   sigma_c kappa' + Fx(kappa', Fz) / K_rx = xi_x - u - Fz beta_y / K_rx,
// solved in the same way: the push moves the contact body on the road,
// and the slip force it makes holds part of it. The belt feels the road's forces at
// the contact point, (0, R0y, -R0z) in C axes; the obstacle's longitudinal
// push, normal to the effective road plane, passes through the wheel's
// centre (MODEL.md section 8): only the slip force winds the belt up.
// The side-slip force acts a pneumatic trail behind the contact's centre:
// its aligning moment M_z = -trail (Fy(alpha', Fz) - Fy(0, Fz)) about the
// road's normal turns the massless contact body against the residual yaw
// spring (psi_contact = M_z / c_rpsi, seed eqs. 5.36 and 5.38 with no
// inertia), which turns the patch's heading (RingDerivative), and reaches
// the belt through that spring.
template <class T>
RingForces<T> ContactForces(const RingContact& c, const T* s, const RoadInput<T>& road, const ContactConstants<T>& k0) {
  const PlaneStiffness<T>& K = k0.k;
  RingForces<T> f{T(0), T(0), T(0), T(0), T(0), T(0), T(0), T(0), T(0), T(0)};
  if (!c.HasContact()) return f;
  const YZ<T> b = RoadFromWheel(T(s[kY] + T(c.r0z) * s[kGamma]), T(s[kZ] + T(c.r0y) * s[kGamma]), c.camber);
  const T compress = road.w - b.z;
  const T &G = k0.G, &S = k0.S, &H = k0.H;
  const T R = s[kAnchorY] + b.y - K.yz * compress / K.yy;
  const T sigma(c.sigma_c);
  T r(0), alpha(0), dfz(0), dfy(0);
  for (int pass = 0; pass < 3; ++pass) {
    alpha = (R + (r + T(k0.fy_fz) * S * compress) / H) / (sigma - T(k0.fy_alpha) / H);
    dfz = (G * (T(k0.fy_alpha) * alpha + r) + S * compress) / (T(1) - G * T(k0.fy_fz));
    if (!(T(c.fz0) + dfz > T(0))) break;
    dfy = LateralSlipForce(c, alpha, T(c.fz0) + dfz) - T(k0.fy0);
    if (!c.mf) break;  // linear: exact
    r = dfy - T(k0.fy_alpha) * alpha - T(k0.fy_fz) * dfz;
  }
  T fz = T(c.fz0) + dfz, fy = T(k0.fy0) + dfy;
  if (!(fz > T(0))) {  // the tyre leaves the drum: no tension, no slip force
    fz = fy = T(0);
    alpha = (R - T(k0.fy0) / K.yy) / sigma;
  }
  f.fz_road = fz;
  f.alpha = alpha;
  const T u = s[kX] - T(c.radius) * s[kTheta] - T(c.r0y) * s[kPsi];
  const T& cx = k0.kx_compliance;
  const T fx_obstacle = fz * road.beta_y;  // a climbing front pushes the tyre back (beta_y < 0)
  const T lead = s[kAnchorX] - u - fx_obstacle * cx, denominator = sigma + T(k0.fx_kappa) * cx;
  T kappa = lead / denominator, fx_slip = LongitudinalSlipForce(c, kappa, fz);
  for (int pass = 0; pass < 2 && c.mf && cx != T(0); ++pass) {
    kappa = (lead - (fx_slip - T(k0.fx_kappa) * kappa) * cx) / denominator;
    fx_slip = LongitudinalSlipForce(c, kappa, fz);
  }
  f.kappa = kappa;
  const YZ<T> wheel = WheelFromRoad(fy, fz, c.camber);
  f.fx = fx_slip + fx_obstacle;
  f.fy = wheel.y;
  f.fz = wheel.z;
  // Moments about the belt's centre of the forces at (0, r0y, -r0z).
  f.mx = T(c.r0z) * wheel.y + T(c.r0y) * wheel.z;
  f.my = -T(c.r0z) * fx_slip;
  f.mz = -T(c.r0y) * fx_slip;
  if (c.trail != 0 && fz > T(0)) {
    const T aligning = -T(c.trail) * (fy - LateralSlipForce(c, T(0), fz));
    f.psi_contact = aligning * k0.kpsi_compliance;
    // The road's normal in C axes is (0, sin g, cos g).
    f.my += aligning * T(std::sin(c.camber));
    f.mz += aligning * T(std::cos(c.camber));
  }
  return f;
}


// The contact forces of the static state (belt at rest, flat road): the
// displacements are about it, so the rim carries these at rest.
template <class T>
RingForces<T> StaticContactForces(const RingContact& c, const ContactConstants<T>& k0) {
  T zero[kRingStates];
  for (T& v : zero) v = T(0);
  return ContactForces(c, zero, RoadInput<T>{}, k0);
}

template <class T>
RingForces<T> StaticContactForces(const RingContact& c, const RingParams<T>& p) {
  return StaticContactForces(c, PrepareContact(p, c));
}

// d(state)/dt for the ring on a fixed axle; k0 = PrepareContact(p, c) and
// f0 = StaticContactForces(c, k0), which a run computes once.
template <class T>
void RingDerivative(const RingParams<T>& p, const RingContact& c, const T* s, const RoadInput<T>& road, T* ds,
                    const ContactConstants<T>& k0, const RingForces<T>& f0) {
  const double spin = c.radius > 0 ? c.speed / c.radius : 0.0;
  const RingSprings<T> k = Springs(p, spin);
  const T W(spin);
  const RingForces<T> f = ContactForces(c, s, road, k0);
  for (int i = 0; i < 6; ++i) ds[i] = s[kVx + i];
  ds[kVx] = (-k.c_x * s[kX] - k.k_x * (s[kVx] - W * s[kZ]) + f.fx - f0.fx) / p.m_b;
  ds[kVz] = (-k.c_z * s[kZ] - k.k_z * (s[kVz] + W * s[kX]) + f.fz - f0.fz) / p.m_b;
  ds[kVy] = (-k.c_y * s[kY] - k.k_y * s[kVy] + f.fy - f0.fy) / p.m_b;
  ds[kWtheta] = (-k.c_th * s[kTheta] - k.k_th * s[kWtheta] + f.my - f0.my) / p.I_by;
  ds[kWgamma] =
      (-k.c_g * s[kGamma] - k.k_g * (s[kWgamma] - W * s[kPsi]) + p.I_by * W * s[kWpsi] + f.mx - f0.mx) / p.I_bx;
  ds[kWpsi] = (-k.c_p * s[kPsi] - k.k_p * (s[kWpsi] + W * s[kGamma]) - p.I_by * W * s[kWgamma] + f.mz - f0.mz) / p.I_bx;
  // Contact-patch relaxation (seed eqs. 5.56-5.57, ContactForces): the
  // longitudinal anchor moves against kappa', the lateral one with the
  // heading psi cos g + psi_contact against alpha'. At standstill both stay.
  if (c.speed > 0) {
    const T V(c.speed);
    ds[kAnchorX] = -V * f.kappa;
    ds[kAnchorY] = -V * (s[kPsi] * T(std::cos(c.camber)) + f.psi_contact + f.alpha);
  } else {
    ds[kAnchorX] = ds[kAnchorY] = T(0);
  }
}

template <class T>
void RingDerivative(const RingParams<T>& p, const RingContact& c, const T* s, const RoadInput<T>& road, T* ds) {
  const ContactConstants<T> k0 = PrepareContact(p, c);
  RingDerivative(p, c, s, road, ds, k0, StaticContactForces(c, k0));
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
          k.c_g * s[kGamma] + k.k_g * (s[kWgamma] - W * s[kPsi]),
          k.c_th * s[kTheta] + k.k_th * s[kWtheta],
          k.c_p * s[kPsi] + k.k_p * (s[kWpsi] + W * s[kGamma])};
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
