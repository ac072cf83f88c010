// The drum cleat test's contact from the static model (MODEL.md sections 1,
// 2, 4, 5, 6 and 8): the static model's tangent stiffness at the run's load
// and camber (the residual springs are what the belt leaves of it,
// model::ResidualStiffness), the contact point's levers R0y, R0z from the
// contour, the spin from the effective rolling radius, the tandem with the
// contact length at the load and camber, and the slip forces of the base
// property file's Magic Formula (or linear slip stiffnesses without one);
// longitudinally and in yaw, the base file's LONGITUDINAL_STIFFNESS and
// YAW_STIFFNESS when it has them (no static test of the campaign measures
// them).
// Shared by the fit and synth.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "model/contact_patch.h"
#include "model/relaxation.h"
#include "model/rigid_ring.h"
#include "model/static_contact.h"
#include "model/tandem.h"

namespace mcswift::model {

// The rig artefact drum_unevenness: the drum's radius R_d + sum over k =
// 1, 2 of c_k cos(k theta) + s_k sin(k theta), theta the drum's angle from
// the cleat; its parameters in the order {c_1, s_1, c_2, s_2}.
inline constexpr P kDrumHarmonicParams[4] = {P::drum_h1_cos, P::drum_h1_sin, P::drum_h2_cos, P::drum_h2_sin};

// The harmonics h (kDrumHarmonicParams' order) of x.
inline std::array<double, 4> DrumHarmonicsOf(const ParamVector& x) {
  return {x[Idx(kDrumHarmonicParams[0])], x[Idx(kDrumHarmonicParams[1])], x[Idx(kDrumHarmonicParams[2])],
          x[Idx(kDrumHarmonicParams[3])]};
}

// The drum's radius deviation (m) at angle theta (rad) from the cleat.
inline double DrumRadiusDeviation(const std::array<double, 4>& h, double theta) {
  return h[0] * std::cos(theta) + h[1] * std::sin(theta) + h[2] * std::cos(2 * theta) + h[3] * std::sin(2 * theta);
}

inline RingParams<double> RingOf(const ParamVector& x) { return RingOf(x.data()); }

// Linear slip stiffnesses when no Magic Formula is at hand: typical
// motorcycle values per unit load (longitudinal 20, cornering 12, camber
// 0.9 per rad).
struct LinearSlip {
  double kappa_per_fz = 20.0, alpha_per_fz = 12.0, gamma_per_fz = 0.9;
};

struct DrumSetup {
  RingContact contact;
  Tandem<double> tandem;
};

// The static model's tangent stiffness at a load and camber, W axes
// (RingContact::k_static): loaded in case Z to fz0 with the contact stuck
// (MODEL.md section 3), dF/d(road towards the axle) of
//   cambered_carcass: F_r' e_r e_r^T + c_y e_a e_a^T,
//   baseline:         F_r' e_r e_r^T + c_y (1, 0)(1, 0)^T,
// F_r' the radial law's tangent at the radial deflection of that load,
// e_r = (sin g, -cos g), e_a = (cos g, sin g).
inline PlaneStiffness<double> StaticTangent(const TireParams<double>& p, const Switches& sw, double fz0,
                                            double camber) {
  const double cg = std::cos(camber), sg = std::sin(camber);
  const double delta = TravelForLoad(p, sw, LoadCase::Z, camber, fz0);
  const double fr = p.c_z0 + 2 * p.c_z1 * std::max(0.0, delta * cg);
  PlaneStiffness<double> k{fr * sg * sg, -fr * sg * cg, fr * cg * cg};
  if (sw.cambered_carcass) {
    k.yy += p.c_y * cg * cg;
    k.yz += p.c_y * cg * sg;
    k.zz += p.c_y * sg * sg;
  } else {
    k.yy += p.c_y;
  }
  return k;
}

inline DrumSetup MakeDrumSetup(const ParamVector& x, const Switches& sw, double fz0, double camber, double speed,
                               const std::optional<MagicFormula>& mf = std::nullopt, const LinearSlip& slip = {},
                               double fz_nominal = 0, const StructuralStiffness& structural = {}) {
  TireParams<double> p = Unpack(x.data());
  ApplyVariation(sw, fz0, camber, p);
  const FreeContour<double> contour = Contour(p, sw, camber);
  DrumSetup s;
  s.contact.speed = speed;
  s.contact.radius = EffectiveRollingRadius(p, sw, camber, fz0, fz_nominal > 0 ? fz_nominal : fz0);
  s.contact.r0y = contour.r0y;
  s.contact.r0z = contour.r0z;
  s.contact.fz0 = fz0;
  s.contact.camber = camber;
  s.contact.k_static = StaticTangent(p, sw, fz0, camber);
  s.contact.k_static_structural = structural;
  s.contact.mf = mf;
  s.contact.c_kappa = slip.kappa_per_fz * fz0;
  s.contact.c_alpha = slip.alpha_per_fz * fz0;
  s.contact.c_gamma = slip.gamma_per_fz * fz0;
  const double a = ContactHalfLength(p, sw, fz0, camber);
  s.contact.sigma_c = a;  // contact-patch relaxation ~ the half length (sigma_c = a m, m ~ 1 at small slip)
  // The side force's pneumatic trail at small slip: a / 3, the brush
  // model's with a parabolic pressure (Pacejka, Tire and Vehicle Dynamics,
  // ch. 3).
  s.contact.trail = a / 3;
  s.tandem = MakeTandem(p, a);
  return s;
}

}  // namespace mcswift::model
