// The static contact model of MODEL.md sections 1-4: radial/axial carcass
// springs, the cross-section contour, Flatplank load cases Z, R and C, and the
// effective rolling radius. Pure functions templated on the scalar so that the
// same code serves double evaluation, Ceres autodiff (ceres::Jet) and the
// diagnosis. No files, no optimiser, no state.
#pragma once

#include <array>
#include <cmath>
#include <utility>

#include "model/extensions.h"
#include "model/params.h"

namespace mcswift::model {

// The parameters the static, contact-patch, tandem and relaxation models
// read, unpacked from the model vector by name (params.def). The ring's are
// not members (model/rigid_ring.h unpacks them into RingParams): a member
// costs every Jet residual its zeroing and its copy.
#define MCSWIFT_MEMBER_static_contact(name) T name{};
#define MCSWIFT_MEMBER_contact_patch(name) T name{};
#define MCSWIFT_MEMBER_tandem(name) T name{};
#define MCSWIFT_MEMBER_relaxation(name) T name{};
#define MCSWIFT_MEMBER_ring(name)
template <class T>
struct TireParams {
#define MCSWIFT_PARAM(name, key, section, unit, def, lo, hi, group, ...) MCSWIFT_MEMBER_##group(name)
#include "model/params.def"
#undef MCSWIFT_PARAM
};
#undef MCSWIFT_MEMBER_static_contact
#undef MCSWIFT_MEMBER_contact_patch
#undef MCSWIFT_MEMBER_tandem
#undef MCSWIFT_MEMBER_relaxation
#undef MCSWIFT_MEMBER_ring

// Each parameter's member, by vector index; null for the ring's.
#define MCSWIFT_FIELD_static_contact(name) &TireParams<T>::name,
#define MCSWIFT_FIELD_contact_patch(name) &TireParams<T>::name,
#define MCSWIFT_FIELD_tandem(name) &TireParams<T>::name,
#define MCSWIFT_FIELD_relaxation(name) &TireParams<T>::name,
#define MCSWIFT_FIELD_ring(name) nullptr,
template <class T>
inline constexpr std::array<T TireParams<T>::*, kNumParams> kFieldOf{{
#define MCSWIFT_PARAM(name, key, section, unit, def, lo, hi, group, ...) MCSWIFT_FIELD_##group(name)
#include "model/params.def"
#undef MCSWIFT_PARAM
}};
#undef MCSWIFT_FIELD_static_contact
#undef MCSWIFT_FIELD_contact_patch
#undef MCSWIFT_FIELD_tandem
#undef MCSWIFT_FIELD_relaxation
#undef MCSWIFT_FIELD_ring

#define MCSWIFT_SET_static_contact(name) p.name = x[Idx(P::name)];
#define MCSWIFT_SET_contact_patch(name) p.name = x[Idx(P::name)];
#define MCSWIFT_SET_tandem(name) p.name = x[Idx(P::name)];
#define MCSWIFT_SET_relaxation(name) p.name = x[Idx(P::name)];
#define MCSWIFT_SET_ring(name)
template <class T>
TireParams<T> Unpack(const T* x) {
  TireParams<T> p;
#define MCSWIFT_PARAM(name, key, section, unit, def, lo, hi, group, ...) MCSWIFT_SET_##group(name)
#include "model/params.def"
#undef MCSWIFT_PARAM
  return p;
}
#undef MCSWIFT_SET_static_contact
#undef MCSWIFT_SET_contact_patch
#undef MCSWIFT_SET_tandem
#undef MCSWIFT_SET_relaxation
#undef MCSWIFT_SET_ring

// The static fit's block only (x holds kStaticParams in their order); every
// other parameter, which no static response uses, is zero.
template <class T, std::size_t... K>
void UnpackStaticInto(TireParams<T>& p, const T* x, std::index_sequence<K...>) {
  ((p.*kFieldOf<T>[Idx(kStaticParams[K])] = x[K]), ...);
}

template <class T>
TireParams<T> UnpackStatic(const T* x) {
  TireParams<T> p;
  UnpackStaticInto(p, x, std::make_index_sequence<kNumStaticParams>{});
  return p;
}

// Which mechanisms are on, as plain flags for the inner loops (one per
// mechanisms.def entry).
struct Switches {
#define MCSWIFT_MECHANISM(name, ...) bool name = false;
#include "model/mechanisms.def"
#undef MCSWIFT_MECHANISM
  std::optional<Variation> variation;  // parameter_variation's law
  static Switches From(const ExtensionSet& s) {
    Switches sw;
#define MCSWIFT_MECHANISM(name, ...) sw.name = s.Has(Extension::name);
#include "model/mechanisms.def"
#undef MCSWIFT_MECHANISM
    sw.variation = s.variation();
    return sw;
  }
};

// A law beyond the catalogue (Variation) at a sample of load fz and
// camber: p's target times 1 + var_k1 u (+ var_k2 u^2). No-op without one.
template <class T, class S>
void ApplyVariation(const Switches& sw, const S& fz, double camber, TireParams<T>& p) {
  if (!sw.parameter_variation || !sw.variation) return;
  const Variation& v = *sw.variation;
  const T u = VariationArgument<T>(v, T(fz), camber);
  T factor = T(1) + p.var_k1 * u;
  if (v.order > 1) factor += p.var_k2 * (u * u);
  p.*kFieldOf<T>[Idx(v.target)] *= factor;
}

// Passes of the fixed point load -> varied parameter -> load of a static
// response under a load-dependent law (the tyre's own load, not the
// measured one, which carries the rig's loop and noise): each pass shrinks
// the error by the law's share of the response (0.13 for c_y at 30 deg and
// 30 % per 1.3 kN, test Variation.TheParameterFollowsItsLawAtTheTyresOwnLoad).
inline constexpr int kVariationPasses = 8;

enum class LoadCase { Z, R, C };

// MODEL.md section 1, seed eq. 3.1: F_r = c_z1*rho^2 + c_z0*rho for rho > 0.
// The branch is on the deflection (state), not on a fitted value: a tyre
// carries no tension when it lifts off.
template <class T>
T RadialForce(const TireParams<T>& p, const T& rho_r) {
  if (rho_r > T(0)) return (p.c_z1 * rho_r + p.c_z0) * rho_r;
  return T(0);
}

// The unloaded tyre at camber: where the first-touch point sits in the wheel
// frame and how high the axle is above the road.
template <class T>
struct FreeContour {
  T h0;   // unloaded axle height [m]
  T r0y;  // axial offset of the contact point, R0y (along e_a) [m]
  T r0z;  // radial distance of the contact point, R0z (along e_r) [m]
};

// MODEL.md section 2. With elliptic_contour the contact point is at parameter
// t* with tan(t*) = -(b_s/c_s)*tan(g); cos t* and sin t* are written through
// S = sqrt((c_s cos g)^2 + (b_s sin g)^2) so that no atan/tan singularity
// appears anywhere in |g| < 90 deg:
//   cos t* = c_s cos g / S,  sin t* = -b_s sin g / S,  h0 = (R0 - c_s) cos g + S.
// Baseline: flat contour, contact on the centre plane at R0, h0 = R0 cos g.
template <class T>
FreeContour<T> Contour(const TireParams<T>& p, const Switches& sw, const T& camber) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cg = cos(camber), sg = sin(camber);
  if (!sw.elliptic_contour) return {p.R0 * cg, T(0), p.R0};
  const T a = p.c_s * cg, b = p.b_s * sg;
  const T S = sqrt(a * a + b * b);
  const T cos_t = a / S, sin_t = -b / S;
  return {(p.R0 - p.c_s) * cg + S, p.b_s * sin_t, p.R0 - p.c_s + p.c_s * cos_t};
}

// Forces of the road on the tyre at the hub, and the geometry of the loaded
// tyre, in the road frame (y lateral, z up).
template <class T>
struct StaticResponse {
  T fy, fz;         // [N]
  T mx;             // moment about the axle of F applied at the contact point [Nm]
  T axle_height;    // above the road [m]
  T rho_r, rho_a;   // radial and axial carcass deflections [m]
  T contact_y;      // lateral position of the contact point relative to the axle [m]
};

// Carcass forces for an axle displacement d = (d_y, d_z) relative to the stuck
// contact point (MODEL.md section 3). e_r = (sin g, -cos g), e_a = (cos g, sin g).
//   cambered_carcass: F = -F_r(d.e_r) e_r - c_y (d.e_a) e_a
//   baseline:         F = -F_r(d.e_r) e_r - c_y d_y (1, 0)
template <class T>
void CarcassForce(const TireParams<T>& p, const Switches& sw, const T& cg, const T& sg,
                  const T& d_y, const T& d_z, StaticResponse<T>& out) {
  out.rho_r = d_y * sg - d_z * cg;
  out.rho_a = d_y * cg + d_z * sg;
  const T f_r = RadialForce(p, out.rho_r);
  if (sw.cambered_carcass) {
    const T f_a = p.c_y * out.rho_a;
    out.fy = -f_r * sg - f_a * cg;
    out.fz = f_r * cg - f_a * sg;
  } else {
    out.fy = -f_r * sg - p.c_y * d_y;
    out.fz = f_r * cg;
  }
}

// The rig artefact camber_offset: the camber the Flatplank sets for the one
// it records, recorded + the offset of the camber mechanism that serves the
// load case (the hub's for Z and C, the road's for R). The static model
// takes the set camber; the offset belongs to the rig, not to the tyre.
template <class T>
T RigCamber(const TireParams<T>& p, const Switches& sw, LoadCase load_case, double recorded) {
  if (!sw.camber_offset) return T(recorded);
  return T(recorded) + (load_case == LoadCase::R ? p.camber_offset_R : p.camber_offset_ZC);
}

// The rig artefact hysteresis: the factor on a static loop's forces at
// position s along the branch `branch` (+1 loading, -1 unloading, 0 unknown:
// none), s = 0 at the branch's reversal and 1 at the next,
//   1 + b (eta_flat + eta 4 s (1 - s)).
// A branch-dependent force term odd in b: at a given deflection the two
// branches straddle the elastic force, whose law is then the mean of the
// branches whatever the loop's shape, so the term cannot bias the tyre's
// stiffness or contour. The lens (eta) closes the loop at both reversals,
// as a quasi-static Flatplank loop between fixed load limits does (seed
// figure 3.5); the flat part (eta_flat) is the Coulomb-like friction of the
// rig, which does not close. Rate-independent: the loops are quasi-static.
template <class T>
T RigHysteresis(const TireParams<T>& p, const Switches& sw, int branch, double s) {
  if (!sw.hysteresis || branch == 0) return T(1);
  return T(1) + double(branch) * (p.hysteresis_flat + p.hysteresis * (4 * s * (1 - s)));
}

// The rig artefact load_cell_crosstalk: what the lateral channel reads of
// the vertical force fz, k fz. Added to the lateral force as read; tyre
// conicity (not modelled) would add the same on one mounting.
template <class T>
T RigCrosstalk(const TireParams<T>& p, const Switches& sw, const T& fz) {
  if (!sw.load_cell_crosstalk) return T(0);
  return p.crosstalk_fz_fy * fz;
}

// What a static sample's response takes from its camber alone: cos g,
// sin g and the free contour the load case starts from (at g for Z and R,
// at 0 for C, which is cambered after loading). A run's samples, whose
// camber is one, can share them.
template <class T>
struct CamberTerms {
  T cg, sg;
  FreeContour<T> contour;
};

template <class T>
CamberTerms<T> MakeCamberTerms(const TireParams<T>& p, const Switches& sw, LoadCase load_case, const T& camber) {
  using std::cos;
  using std::sin;
  return {cos(camber), sin(camber), Contour(p, sw, load_case == LoadCase::C ? T(0) : camber)};
}

// Static Flatplank loading (MODEL.md section 3). `delta` is the loading
// coordinate of the case:
//   Z: vertical axle travel after first touch at camber g;
//   R: axle travel along the wheel's radial line at camber g;
//   C: vertical axle travel at camber 0, after which the hub is cambered by g
//      about the rig's hub rotation point at height hub_height above the road.
// hub_height is used by case C only; g is MakeCamberTerms of the load case
// at the camber.
template <class T>
StaticResponse<T> StaticLoad(const TireParams<T>& p, const Switches& sw, LoadCase load_case,
                             const CamberTerms<T>& g, const T& hub_height, const T& delta) {
  StaticResponse<T> out{};
  const T& cg = g.cg;
  const T& sg = g.sg;
  T d_y, d_z;  // axle relative to the stuck point, from first touch
  T r_y, r_z;  // contact point relative to the axle
  if (load_case == LoadCase::C) {
    // First touch at g = 0 (contact on the centre plane at R0z(0)), loaded by
    // delta, then the rigid rotation about H = (0, hub_height) carries the
    // first-touch material point to Q = H + Rot(g)((0, -delta) - H) while the
    // contact point stays at the origin: d = Q.
    const FreeContour<T>& c0 = g.contour;
    const T arm = delta + hub_height;
    d_y = arm * sg;
    d_z = hub_height - arm * cg;
    // Axle: A = H + Rot(g)((0, h0(0) - delta) - H).
    const T up = c0.h0 - delta - hub_height;
    r_y = up * sg;  // contact (origin) minus axle
    r_z = -(hub_height + up * cg);
  } else {
    const FreeContour<T>& c = g.contour;
    if (load_case == LoadCase::Z) {
      d_y = T(0);
      d_z = -delta;
    } else {
      d_y = delta * sg;
      d_z = -delta * cg;
    }
    // r = R0y e_a + R0z e_r - d
    r_y = c.r0y * cg + c.r0z * sg - d_y;
    r_z = c.r0y * sg - c.r0z * cg - d_z;
  }
  CarcassForce(p, sw, cg, sg, d_y, d_z, out);
  out.axle_height = -r_z;
  out.contact_y = r_y;
  out.mx = r_y * out.fz - r_z * out.fy;
  return out;
}

// The same at camber `camber`.
template <class T>
StaticResponse<T> StaticLoad(const TireParams<T>& p, const Switches& sw, LoadCase load_case, const T& camber,
                             const T& hub_height, const T& delta) {
  return StaticLoad(p, sw, load_case, MakeCamberTerms(p, sw, load_case, camber), hub_height, delta);
}

// Inverse of the axle-height relation of StaticLoad: the loading coordinate
// delta that puts the axle at `axle_height` (MODEL.md section 3).
template <class T>
T DeflectionFromAxleHeight(LoadCase load_case, const CamberTerms<T>& g, const T& hub_height, const T& axle_height) {
  switch (load_case) {
    case LoadCase::Z:
      return g.contour.h0 - axle_height;
    case LoadCase::R:
      return (g.contour.h0 - axle_height) / g.cg;
    case LoadCase::C:
    default:
      return g.contour.h0 - hub_height - (axle_height - hub_height) / g.cg;
  }
}

// The same at camber `camber`.
template <class T>
T DeflectionFromAxleHeight(const TireParams<T>& p, const Switches& sw, LoadCase load_case,
                           const T& camber, const T& hub_height, const T& axle_height) {
  return DeflectionFromAxleHeight(load_case, MakeCamberTerms(p, sw, load_case, camber), hub_height, axle_height);
}

// Vertical deflection of the free-rolling tyre under a vertical load fz at
// camber g (case-Z kinematics, no lateral constraint other than the carcass):
// fz = c_z1 cos^3 g * d^2 + (c_z0 cos^2 g [+ c_y sin^2 g]) * d, solved in the
// cancellation-free form d = 2 fz / (B + sqrt(B^2 + 4 A fz)).
template <class T>
T VerticalDeflection(const TireParams<T>& p, const Switches& sw, const T& camber, const T& fz) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cg = cos(camber), sg = sin(camber);
  const T A = p.c_z1 * cg * cg * cg;
  T B = p.c_z0 * cg * cg;
  if (sw.cambered_carcass) B += p.c_y * sg * sg;
  return T(2) * fz / (B + sqrt(B * B + T(4) * A * fz));
}

// MODEL.md section 1: the vertical stiffness Cz of an MF 6.1/6.2 property
// file (VERTICAL_STIFFNESS) is the tangent of the radial law at the nominal
// load, not its slope at zero deflection. Readers derive
// Q_FZ1 = sqrt((Cz R0/Fz0)^2 - 4 Q_FZ2); with Q_FZ1 = c_z0 R0/Fz0 and
// Q_FZ2 = c_z1 R0^2/Fz0 that is Cz = sqrt(c_z0^2 + 4 c_z1 Fz0), which is
// dF_r/drho where F_r(rho) = Fz0. The same Cz normalises the effective
// rolling radius law (section 4) and the contact-patch keys (section 5).
template <class T>
T NominalVerticalStiffness(const T& c_z0, const T& c_z1, double fz0) {
  using std::sqrt;
  return sqrt(c_z0 * c_z0 + T(4) * c_z1 * T(fz0));
}

// MODEL.md section 4 (MF 6.1/6.2 form):
//   r_e = R_omega - (Fz0/Cz)(DREFF atan(BREFF rho_Fz) + FREFF rho_Fz),
//   Cz = NominalVerticalStiffness (VERTICAL_STIFFNESS), rho_Fz = Fz/Fz0,
// R_omega = R0 (baseline) or R0z(g) (elliptic_contour).
// rho_Fz is the normalised load, as every open MF 6.1/6.2 reader has it
// (MFeval, Chrono, TyreDyn, MBSim; Besselink et al. 2010 eq. 7). MODEL.md
// writes rho_z Cz/Fz0, which is the same only for a linear radial law; the
// readers' form is taken so that the BREFF/DREFF/FREFF a file carries give
// its readers the radius that was fitted (docs/propertyfile.md).
template <class T>
T EffectiveRollingRadius(const TireParams<T>& p, const Switches& sw, const T& camber,
                         const T& fz, double fz0) {
  using std::atan;
  const T cz = NominalVerticalStiffness(p.c_z0, p.c_z1, fz0);
  const T rho_fz = fz / T(fz0);
  const T r_omega = Contour(p, sw, camber).r0z;
  return r_omega - (T(fz0) / cz) * (p.DREFF * atan(p.BREFF * rho_fz) + p.FREFF * rho_fz);
}

// The loading coordinate delta (cases Z, R) that carries the load fz at
// this camber: bisection over 0-0.2 m, the static model's Fz growing with
// delta. For synthetic data and cross-checks, not for fits.
inline double TravelForLoad(const TireParams<double>& p, const Switches& sw, LoadCase load_case,
                            double camber, double fz) {
  double lo = 0.0, hi = 0.2;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StaticLoad(p, sw, load_case, camber, 0.0, mid).fz < fz ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace mcswift::model
