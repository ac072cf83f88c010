// The motorcycle Magic Formula's pure-slip forces (seed appendix A, eqs.
// A.4 and A.5; the MF-MCTyre form of De Vries and Pacejka): the slip and
// camber contributions share one sine, so together they respect the
// friction limit D. Used for the slip forces of the rigid ring's contact
// (MODEL.md section 8). Templated on the scalar; coefficients are data.
//
//   Fx0 = Dx sin[Cx atan{Bx k - Ex (Bx k - atan(Bx k))}]
//   Fy0 = Dy sin[Cy atan{By a - Ey (By a - atan(By a))}
//               + Cg atan{Bg g - Eg (Bg g - atan(Bg g))}]
// with dfz = (Fz - Fz0')/Fz0', Fz0' = FNOMIN LFZO and
//   Dx = (PDX1 + PDX2 dfz)/(1 + PDX3 g^2) LMUX Fz,   Cx = PCX1 LCX,
//   Kx = Fz (PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX,     Bx = Kx/(Cx Dx),
//   Ex = (PEX1 + PEX2 dfz + PEX3 dfz^2)(1 - PEX4 sgn k) LEX,
//   Dy = (PDY1 + PDY2 dfz)/(1 + PDY3 g^2) LMUY Fz,   Cy = PCY1 LCY,
//   Ky = PKY1 Fz0' sin(PKY4 atan(Fz/(PKY2 Fz0')))/(1 + PKY3 g^2) LKY,  By = Ky/(Cy Dy),
//   Ey = (PEY1 + PEY2 dfz) LEY,
//   Kg = (PKY6 + PKY7 dfz) Fz LKYC,  Cg = PCY2,  Eg = PEY5,  Bg = Kg/(Cg Dy).
// The camber factors are 1/(1 + p g^2), not MF 6.x's (1 - p g^2), so that
// they stay positive up to the 50 deg of a motorcycle.
//
// Signs follow the ring (model/rigid_ring.h), not the file's axis system:
// the slip force opposes the sliding (Fx = +Kx k for k > 0, Fy = +Ky a with
// a the slip angle that opposes the contact's lateral sliding) and the camber
// thrust points along -y for positive camber, toward the lean side, as the
// static non-lagging force does (MODEL.md section 8; seed figs. 6.7-6.8:
// Fy_ss < 0 for positive camber). Stiffnesses and peaks are used
// by magnitude (|PKY1|, |PKY6|, ...), as the physical relaxation law does,
// so ISO files (PKY1 < 0) and adapted-SAE files give the same tyre. The
// shifts (PHX*, PVX*, PHY*, PVY*) are left out: the ring works about the
// static state, where they only add constants. Combined slip is not modelled
// (the drum cleat's slips are small and mostly longitudinal).
#pragma once

#include <cmath>

namespace mcswift::model {

struct MagicFormula {
  double fnomin = 0;
  // [LONGITUDINAL_COEFFICIENTS]
  double pcx1 = 0, pdx1 = 0, pdx2 = 0, pdx3 = 0, pex1 = 0, pex2 = 0, pex3 = 0, pex4 = 0, pkx1 = 0, pkx2 = 0,
         pkx3 = 0;
  // [LATERAL_COEFFICIENTS]
  double pcy1 = 0, pcy2 = 0, pdy1 = 0, pdy2 = 0, pdy3 = 0, pey1 = 0, pey2 = 0, pey5 = 0, pky1 = 0, pky2 = 0,
         pky3 = 0, pky4 = 2, pky6 = 0, pky7 = 0;
  // [SCALING_COEFFICIENTS]
  double lfzo = 1, lcx = 1, lmux = 1, lex = 1, lkx = 1, lcy = 1, lmuy = 1, ley = 1, lky = 1, lkyc = 1;
  // MF 6.1's car form (a file without PCY2, MagicFormulaFy): the camber
  // shifts the slip angle; with sin_camber (FITTYP >= 61) through
  // gamma* = sin(gamma), as MF 6.1 readers do.
  bool camber_shift = false, sin_camber = false;
  double pky5 = 0, pvy3 = 0, pvy4 = 0;
};

// Where each coefficient lives in a property file. A required key has no
// sensible default: without it the slip model does not exist.
struct MagicFormulaKey {
  const char* section;
  const char* key;
  double MagicFormula::*field;
  bool required;
};

inline constexpr MagicFormulaKey kMagicFormulaKeys[] = {
    {"VERTICAL", "FNOMIN", &MagicFormula::fnomin, true},
    {"LONGITUDINAL_COEFFICIENTS", "PCX1", &MagicFormula::pcx1, true},
    {"LONGITUDINAL_COEFFICIENTS", "PDX1", &MagicFormula::pdx1, true},
    {"LONGITUDINAL_COEFFICIENTS", "PDX2", &MagicFormula::pdx2, false},
    {"LONGITUDINAL_COEFFICIENTS", "PDX3", &MagicFormula::pdx3, false},
    {"LONGITUDINAL_COEFFICIENTS", "PEX1", &MagicFormula::pex1, false},
    {"LONGITUDINAL_COEFFICIENTS", "PEX2", &MagicFormula::pex2, false},
    {"LONGITUDINAL_COEFFICIENTS", "PEX3", &MagicFormula::pex3, false},
    {"LONGITUDINAL_COEFFICIENTS", "PEX4", &MagicFormula::pex4, false},
    {"LONGITUDINAL_COEFFICIENTS", "PKX1", &MagicFormula::pkx1, true},
    {"LONGITUDINAL_COEFFICIENTS", "PKX2", &MagicFormula::pkx2, false},
    {"LONGITUDINAL_COEFFICIENTS", "PKX3", &MagicFormula::pkx3, false},
    {"LATERAL_COEFFICIENTS", "PCY1", &MagicFormula::pcy1, true},
    {"LATERAL_COEFFICIENTS", "PCY2", &MagicFormula::pcy2, false},  // absent: MF 6.1's camber (camber_shift)
    {"LATERAL_COEFFICIENTS", "PDY1", &MagicFormula::pdy1, true},
    {"LATERAL_COEFFICIENTS", "PDY2", &MagicFormula::pdy2, false},
    {"LATERAL_COEFFICIENTS", "PDY3", &MagicFormula::pdy3, false},
    {"LATERAL_COEFFICIENTS", "PEY1", &MagicFormula::pey1, false},
    {"LATERAL_COEFFICIENTS", "PEY2", &MagicFormula::pey2, false},
    {"LATERAL_COEFFICIENTS", "PEY5", &MagicFormula::pey5, false},
    {"LATERAL_COEFFICIENTS", "PKY1", &MagicFormula::pky1, true},
    {"LATERAL_COEFFICIENTS", "PKY2", &MagicFormula::pky2, true},
    {"LATERAL_COEFFICIENTS", "PKY3", &MagicFormula::pky3, false},
    {"LATERAL_COEFFICIENTS", "PKY4", &MagicFormula::pky4, false},
    {"LATERAL_COEFFICIENTS", "PKY5", &MagicFormula::pky5, false},
    {"LATERAL_COEFFICIENTS", "PKY6", &MagicFormula::pky6, true},
    {"LATERAL_COEFFICIENTS", "PKY7", &MagicFormula::pky7, false},
    {"LATERAL_COEFFICIENTS", "PVY3", &MagicFormula::pvy3, false},
    {"LATERAL_COEFFICIENTS", "PVY4", &MagicFormula::pvy4, false},
    {"SCALING_COEFFICIENTS", "LFZO", &MagicFormula::lfzo, false},
    {"SCALING_COEFFICIENTS", "LCX", &MagicFormula::lcx, false},
    {"SCALING_COEFFICIENTS", "LMUX", &MagicFormula::lmux, false},
    {"SCALING_COEFFICIENTS", "LEX", &MagicFormula::lex, false},
    {"SCALING_COEFFICIENTS", "LKX", &MagicFormula::lkx, false},
    {"SCALING_COEFFICIENTS", "LCY", &MagicFormula::lcy, false},
    {"SCALING_COEFFICIENTS", "LMUY", &MagicFormula::lmuy, false},
    {"SCALING_COEFFICIENTS", "LEY", &MagicFormula::ley, false},
    {"SCALING_COEFFICIENTS", "LKY", &MagicFormula::lky, false},
    {"SCALING_COEFFICIENTS", "LKYC", &MagicFormula::lkyc, false},
};

// Coefficients of the order of a 120/70 ZR17 front motorcycle tyre at
// 1300 N (cornering stiffness ~12 per unit load, camber stiffness ~0.95,
// friction 1.3): synth's truth for the drum's slip forces. Not the seed's
// tyre, whose property file is not published.
inline MagicFormula TypicalMotorcycleFront() {
  MagicFormula m;
  m.fnomin = 1300;
  m.pcx1 = 1.6, m.pdx1 = 1.3, m.pdx2 = -0.1, m.pex1 = 0.2, m.pkx1 = 22, m.pkx3 = 0.2;
  m.pcy1 = 0.9, m.pcy2 = 0.6, m.pdy1 = 1.3, m.pdy2 = -0.1, m.pdy3 = 0.3, m.pey1 = -1.0, m.pey5 = -2.0;
  m.pky1 = -12, m.pky2 = 1.8, m.pky3 = 0.5, m.pky4 = 2, m.pky6 = -0.95, m.pky7 = -0.1;
  return m;
}

namespace mf_detail {
// y = D sin(C atan(B x - E (B x - atan(B x)))): the Magic Formula's core,
// returned as its sine's argument so the lateral force can add camber's.
template <class T>
T Argument(const T& B, const T& C, const T& E, const T& x) {
  using std::atan;
  const T bx = B * x;
  return C * atan(bx - E * (bx - atan(bx)));
}
}  // namespace mf_detail

// The cornering stiffness at zero camber, K_ya0 = |PKY1| Fz0 sin(PKY4 atan(Fz/(PKY2 Fz0))), N/rad.
template <class T, class F>
T CorneringStiffness(const T& pky1, const T& pky2, double pky4, const F& fz, double fz0) {
  using std::abs;
  using std::atan;
  using std::sin;
  return abs(pky1) * T(fz0) * sin(T(pky4) * atan(T(fz) / (pky2 * T(fz0))));
}

// Pure longitudinal slip force, N. No force without contact.
template <class T>
T MagicFormulaFx(const MagicFormula& m, const T& kappa, const T& fz, double camber) {
  using std::abs;
  using std::exp;
  using std::sin;
  if (!(fz > T(0))) return T(0);
  const double fz0 = m.fnomin * m.lfzo;
  const T dfz = (fz - T(fz0)) / T(fz0);
  const T D = abs((T(m.pdx1) + T(m.pdx2) * dfz) / T(1 + m.pdx3 * camber * camber) * T(m.lmux)) * fz;
  const T C(m.pcx1 * m.lcx);
  const T K = abs(fz * (T(m.pkx1) + T(m.pkx2) * dfz) * exp(T(m.pkx3) * dfz) * T(m.lkx));
  const T B = K / (C * D);
  const double sgn = kappa > T(0) ? 1.0 : kappa < T(0) ? -1.0 : 0.0;
  const T E = (T(m.pex1) + T(m.pex2) * dfz + T(m.pex3) * dfz * dfz) * T((1 - m.pex4 * sgn) * m.lex);
  return D * sin(mf_detail::Argument(B, C, E, kappa));
}

// MF 6.1's pure lateral force (Pacejka, Tire and Vehicle Dynamics, 3rd
// ed., eqs. 4.E19-4.E30) for a car-form file, in the ring's signs:
//   Fy0 = D sin[C atan{B x - E (B x - atan(B x))}] + S_V,  x = alpha + S_H,
//   D = (PDY1 + PDY2 dfz)(1 - PDY3 g*^2) LMUY Fz,  C = PCY1 LCY,  E = (PEY1 + PEY2 dfz)(1 + PEY5 g*^2) LEY,
//   K = |PKY1| Fz0' sin(PKY4 atan(Fz/((PKY2 + PKY5 g*^2) Fz0')))(1 - PKY3 |g*|) LKY,  B = K/(C D),
//   thrust K_g0 g* = |PKY6 + PKY7 dfz| Fz LKYC g* toward the lean side,
//   S_V = Fz (PVY3 + PVY4 dfz) g* LKYC LMUY (with PKY6's sign as the thrust's),
//   S_H = (-K_g0 g* - S_V)/K,
// g* = sin(g) (FITTYP >= 61) or g. The load and slip shifts PHY1/2,
// PVY1/2 and the curvature's asymmetry PEY3/4 are left out, as for the
// motorcycle form (the ring works about the static state).
template <class T>
T MagicFormula61Fy(const MagicFormula& m, const T& alpha, double camber, const T& fz) {
  using std::abs;
  using std::atan;
  using std::sin;
  const double fz0 = m.fnomin * m.lfzo;
  const T dfz = (fz - T(fz0)) / T(fz0);
  const T Kg = abs((T(m.pky6) + T(m.pky7) * dfz) * fz * T(m.lkyc));
  const double g = m.sin_camber ? std::sin(camber) : camber, g2 = g * g;
  const T D = abs((T(m.pdy1) + T(m.pdy2) * dfz) * T((1 - m.pdy3 * g2) * m.lmuy)) * fz;
  const T C(m.pcy1 * m.lcy);
  const T K = CorneringStiffness(T(m.pky1), T(m.pky2 + m.pky5 * g2), m.pky4, fz, fz0) *
              T((1 - m.pky3 * std::abs(g)) * std::abs(m.lky));
  const T E = (T(m.pey1) + T(m.pey2) * dfz) * T((1 + m.pey5 * g2) * m.ley);
  const double thrust_sign = m.pky6 < 0 ? -1.0 : 1.0;  // the file's: S_V's sign against the thrust's
  const T sv = -T(thrust_sign) * fz * (T(m.pvy3) + T(m.pvy4) * dfz) * T(g * m.lkyc * m.lmuy);
  const T sh = (-Kg * T(g) - sv) / K;
  return D * sin(mf_detail::Argument(K / (C * D), C, E, alpha + sh)) + sv;
}

// Pure lateral force at slip angle alpha and camber, N (the ring's signs:
// +Ky alpha, and a camber thrust of the non-lagging force's sign).
template <class T>
T MagicFormulaFy(const MagicFormula& m, const T& alpha, double camber, const T& fz) {
  using std::abs;
  using std::atan;
  using std::sin;
  if (!(fz > T(0))) return T(0);
  if (m.camber_shift) return MagicFormula61Fy(m, alpha, camber, fz);
  const double fz0 = m.fnomin * m.lfzo;
  const double g2 = camber * camber;
  const T dfz = (fz - T(fz0)) / T(fz0);
  const T D = abs((T(m.pdy1) + T(m.pdy2) * dfz) / T(1 + m.pdy3 * g2) * T(m.lmuy)) * fz;
  const T C(m.pcy1 * m.lcy);
  const T K = CorneringStiffness(T(m.pky1), T(m.pky2), m.pky4, fz, fz0) / T(1 + m.pky3 * g2) * T(std::abs(m.lky));
  const T E = (T(m.pey1) + T(m.pey2) * dfz) * T(m.ley);
  const T Kg = abs((T(m.pky6) + T(m.pky7) * dfz) * fz * T(m.lkyc));
  const T Cg(m.pcy2);
  const T Bg = Kg / (Cg * D);
  return D * sin(mf_detail::Argument(K / (C * D), C, E, alpha) + mf_detail::Argument(Bg, Cg, T(m.pey5), T(-camber)));
}

}  // namespace mcswift::model
