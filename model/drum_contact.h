// The drum cleat test's contact from the static model (MODEL.md sections 1,
// 5, 6 and 8): the residual vertical spring in series with the belt's
// (1/c_z,total = 1/c_bz + 1/c_rz, seed eq. 4.1, c_z,total the tangent of the
// radial law at the run's load), the tandem with the contact length at the
// load and camber, and the slip forces of the base property file's Magic
// Formula (or linear slip stiffnesses without one). Shared by the fit and synth.
#pragma once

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
  double c_total = 0;  // tangent vertical stiffness of the static law at the load, N/m
};

// The residual vertical spring in series with the belt's: 1/c_total = 1/c_bz + 1/c_rz.
// In T it carries the derivatives of the belt's c_bz (m_b and f_xz).
template <class T>
T ResidualVerticalStiffness(double c_total, const RingParams<T>& ring) {
  return T(1) / (T(1 / c_total) - T(1) / Springs(ring).c_z);
}

inline DrumSetup MakeDrumSetup(const ParamVector& x, const Switches& sw, double fz0, double camber, double speed,
                               const std::optional<MagicFormula>& mf = std::nullopt, const LinearSlip& slip = {},
                               double fz_nominal = 0) {
  const TireParams<double> p = Unpack(x.data());
  const double delta = TravelForLoad(p, sw, LoadCase::Z, 0.0, fz0);
  const double c_total = p.c_z0 + 2 * p.c_z1 * delta;
  DrumSetup s;
  s.c_total = c_total;
  s.contact.speed = speed;
  s.contact.radius = p.R0;
  s.contact.fz0 = fz0;
  s.contact.camber = camber;
  s.contact.c_rz = ResidualVerticalStiffness(c_total, RingOf(x));
  s.contact.mf = mf;
  s.contact.c_kappa = slip.kappa_per_fz * fz0;
  s.contact.c_alpha = slip.alpha_per_fz * fz0;
  s.contact.c_gamma = slip.gamma_per_fz * fz0;
  // The non-lagging lateral force per unit normal force: the static model's
  // dFy/dFz in case Z at the load, with the carcass cambered.
  if (sw.cambered_carcass && camber != 0) {
    const double h = 1e-5, d = TravelForLoad(p, sw, LoadCase::Z, camber, fz0);
    const StaticResponse<double> up = StaticLoad(p, sw, LoadCase::Z, camber, 0.0, d + h);
    const StaticResponse<double> down = StaticLoad(p, sw, LoadCase::Z, camber, 0.0, d - h);
    s.contact.fy_per_fz = (up.fy - down.fy) / (up.fz - down.fz);
  }
  s.contact.sigma_y = RelaxationLength(p, sw, fz0, camber, fz_nominal > 0 ? fz_nominal : fz0);
  const double a = ContactHalfLength(p, sw, fz0, camber);
  s.contact.sigma_c = a;  // contact-patch relaxation ~ the half length (sigma_c = a m, m ~ 1 at small slip)
  s.tandem = MakeTandem(p, a);
  return s;
}

}  // namespace mcswift::model
