// Independent reference evaluation of the Magic Formula 6.1 / 6.2 (MF-Tyre /
// MF-Swift) property-file formulas for the quantities a reader derives from
// the [DIMENSION], [VERTICAL], [CONTACT_PATCH], [INERTIA] and [STRUCTURAL]
// keys: vertical force and deflection, loaded and effective rolling radius,
// contact-patch size, Q_FZ1, and the rigid-ring (MF-Swift) belt modes.
//
// Written from the published equations only, with no dependency on any other
// project file, so that it can check what the rest of the project writes and
// show what an independent MF reader would compute from a .tir file.
//
// Operating point. Every function is evaluated at standstill (wheel speed
// Omega = 0, so the Q_V1 / Q_V2 speed terms vanish), camber 0, Fx = Fy = 0 and
// nominal inflation pressure (dpi = 0, so PFZ1 has no effect and
// Cz = VERTICAL_STIFFNESS). Scaling factors (LFZO, ...) are taken as 1.
// Bottoming (BOTTOM_OFFST, BOTTOM_STIFF, RIM_RADIUS) is ignored: the force is
// the smooth MF law for any deflection.
//
// Formulas, in this file's notation (x = rho / R0, R0 = UNLOADED_RADIUS,
// Fz0 = FNOMIN, Cz0 = VERTICAL_STIFFNESS, W = WIDTH):
//
// quantity              formula                              published in
// --------------------  -----------------------------------  ---------------
// free radius           R_Omega = R0 (Q_RE0 + Q_V1             [B] eq. (1);
//                         (Omega R0 / V0)^2)                   [P] (A3.1)
//                         -> R0 Q_RE0 at Omega = 0
// stiffness at pressure Cz = Cz0 (1 + PFZ1 dpi) -> Cz0         [B] eq. (5)
// Q_FZ1 (derived)       Q_FZ1 = sqrt((Cz0 R0/Fz0)^2            [B] eq. (4),
//                                    - 4 Q_FZ2)                rearranged;
//                                                              [P] (A3.4)
// vertical force        Fz = (1 + Q_V2 abs(Omega) R0/V0        [P] (A3.3)
//                             - (Q_FCX Fx/Fz0)^2
//                             - (Q_FCY Fy/Fz0)^2)
//                            (1 + PFZ1 dpi)
//                            (Q_FZ1 x + Q_FZ2 x^2) Fz0
//                         -> Fz0 (Q_FZ1 x + Q_FZ2 x^2) here.
//                       MF-Swift 6.2 adds (rho/R0)^Q_FCY2 and  MF-Swift 6.2
//                       S_Fy,gamma to the Fy term and a        manual
//                       camber deflection (Q_CAM1..3); [P]     [P] (4.E68)
//                       adds Q_FZ3 gamma^2 x. All vanish here.
// deflection            x = 2c / (Q_FZ1 + sqrt(Q_FZ1^2         root of the
//                              + 4 Q_FZ2 c)), c = Fz/Fz0       line above
// loaded radius         R_L = R_Omega - rho                    [P] (A3.3), [B]
// eff. rolling radius   Re = R_Omega - (Fz0/Cz)                [B] eq. (7);
//                         (DREFF atan(BREFF rho_Fz)            [P] (A3.6);
//                          + FREFF rho_Fz),                    MF 6.1 / 6.2
//                         rho_Fz = Fz/Fz0                      manuals
// same, deflection form rho_Fz = rho Cz/Fz0 (normalized        [P], Swift
//                         deflection rho_d)                    chapter
// contact half length   a = R0 (Q_RA2 Fz/(Cz R0)               [B] eq. (9);
//                           + Q_RA1 sqrt(Fz/(Cz R0)))          [P] (A3.7)
// contact half width    b = W (Q_RB2 Fz/(Cz R0)                [B] eq. (10);
//                          + Q_RB1 (Fz/(Cz R0))^(1/3))         [P] (A3.8)
// ring stiffness        c = m (2 pi f)^2, rim fixed            MF-Swift 6.1 /
// ring damping          k = 2 zeta sqrt(c m)                   6.2 manual,
//                                                              [STRUCTURAL]
//
// [B] I.J.M. Besselink, A.J.C. Schmeitz, H.B. Pacejka, "An improved Magic
//     Formula/Swift tyre model that can handle inflation pressure changes",
//     Vehicle System Dynamics 48(S1), 2010.
// [P] H.B. Pacejka, "Tire and Vehicle Dynamics", 3rd ed., Elsevier 2012
//     (appendix 3 equation numbers as the open readers' comments cite
//     them; the book itself was not at hand).
//
// Where the open readers differ (checked against MFeval, its Julia port,
// Project Chrono's ChMFTire (MF 5.2-6.2), TyreDyn, MBSim's MagicFormula62 and
// MathWorks' generated vdyncsmtire code):
//  * rho_Fz in Re: MFeval, Chrono, TyreDyn and MBSim (labelled "Manual") use
//    Fz/Fz0, as [B] eq. (7) does; MBSim keeps the deflection form
//    rho Cz/Fz0 in a comment labelled "Pacejka", and one open MATLAB MF 6.2
//    class uses it. The two agree when Q_FZ2 = 0; EffectiveRollingRadius
//    uses Fz/Fz0, EffectiveRollingRadiusDeflectionForm the other one.
//  * Cz in the contact patch: the pressure-corrected Cz0 (1 + PFZ1 dpi)
//    (MFeval, TyreDyn, MathWorks), never the tangent stiffness; at nominal
//    pressure this is VERTICAL_STIFFNESS. MBSim instead writes the patch in
//    rho/R0, which equals Fz/(Cz R0) only when Q_FZ2 = 0.
//  * Q_FZ1: MFeval (no Q_FZ1 parameter at all, for FITTYP 6/21/61/62),
//    Chrono, TyreDyn and MBSim always derive it and ignore a file value;
//    MathWorks' block takes a non-zero Q_FZ1 parameter and derives it only
//    when it is 0. This class always derives it; FileQFz1() reports a file
//    value so a caller can flag a disagreement.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcswift::data {

// One belt mode of the MF-Swift rigid ring with the rim held fixed.
struct RingMode {
  std::string name;            // "longitudinal", "vertical", "lateral", ...
  std::string frequency_key;   // FREQ_LONG, ...
  std::string inertia_key;     // BELT_MASS, BELT_IXX or BELT_IYY
  double frequency_hz = 0;
  double damping_ratio = 0;    // DAMP_*; 0 when the key is absent
  bool damping_given = false;  // whether the DAMP_* key was present
  double inertia = 0;          // kg or kg m^2
  double stiffness = 0;        // c = m (2 pi f)^2
  double damping = 0;          // k = 2 zeta sqrt(c m)
  std::string stiffness_unit;  // "N/m" or "N m/rad"
  std::string damping_unit;    // "N s/m" or "N m s/rad"
};

class MfReader {
 public:
  // `keys`: property-file keys, UPPER-CASE without section, values in SI.
  // FITTYP comes from `fittyp` if given, else from keys["FITTYP"], else 62;
  // only 61 and 62 are accepted (5.2 files use other patch and radius laws).
  // Throws std::invalid_argument naming the first missing or non-positive
  // required key (UNLOADED_RADIUS, FNOMIN, VERTICAL_STIFFNESS), a non-finite
  // value, or a negative Q_FZ1 radicand.
  explicit MfReader(std::map<std::string, double> keys,
                    std::optional<int> fittyp = std::nullopt);

  int Fittyp() const { return fittyp_; }

  // Derived Q_FZ1 (see the table). Always derived, as MF 6.1/6.2 readers do.
  double QFz1() const { return q_fz1_; }
  double QFz2() const { return q_fz2_; }
  // The Q_FZ1 key of the file, if it has one; it is not used.
  std::optional<double> FileQFz1() const;

  // Free radius at standstill, R0 * Q_RE0 (Q_RE0 defaults to 1).
  double FreeRadius() const;

  // Fz for a deflection rho (m) below R_Omega. rho <= 0 gives 0; a force that
  // the quadratic would make negative (Q_FZ2 < 0, far past its peak) is 0.
  double VerticalForce(double deflection_m) const;
  // dFz/drho at rho; equals VERTICAL_STIFFNESS at Fz = FNOMIN by construction.
  double TangentStiffness(double deflection_m) const;
  // Inverse of VerticalForce (closed form) for fz >= 0. Throws
  // std::invalid_argument for fz < 0 or non-finite, std::domain_error when
  // Q_FZ2 < 0 and fz is above the largest force the quadratic reaches.
  double Deflection(double fz) const;

  // R_Omega - Deflection(fz).
  double LoadedRadius(double fz) const;
  // [B] eq. (7), rho_Fz = fz / FNOMIN. Throws std::invalid_argument naming
  // the first of BREFF, DREFF, FREFF that is missing: a reference should not
  // make up a radius law the file does not state.
  double EffectiveRollingRadius(double fz) const;
  // The same law with rho_Fz = Deflection(fz) * Cz / FNOMIN.
  double EffectiveRollingRadiusDeflectionForm(double fz) const;

  // [B] eqs. (9), (10) with Cz = VERTICAL_STIFFNESS. Throw
  // std::invalid_argument naming a missing Q_RA1/Q_RA2 (resp. WIDTH, Q_RB1,
  // Q_RB2) or for fz < 0.
  double ContactHalfLength(double fz) const;
  double ContactHalfWidth(double fz) const;

  // The tyre's lateral stiffness at load fz: LATERAL_STIFFNESS (1 + PCFY1
  // dfz + PCFY2 dfz^2) (1 + PCFY3 dpi) -> LATERAL_STIFFNESS (1 + PCFY1 dfz
  // + PCFY2 dfz^2), dfz = (fz - FNOMIN) / FNOMIN ([P] (A3.10), as TyreDyn's
  // MF 6.x stiffness module has it; PCFY1, PCFY2 default to 0). Throws
  // std::invalid_argument when LATERAL_STIFFNESS is missing.
  double LateralStiffness(double fz) const;

  // Belt modes in the order longitudinal, vertical (FREQ_LONG, BELT_MASS),
  // lateral (FREQ_LAT, BELT_MASS), yaw, camber (FREQ_YAW, BELT_IXX), windup
  // (FREQ_WINDUP, BELT_IYY). A mode whose FREQ_* or inertia key is missing is
  // left out; a non-positive frequency or inertia throws
  // std::invalid_argument.
  std::vector<RingMode> RingModes() const;

 private:
  // Re = R_Omega - (Fz0/Cz)(DREFF atan(BREFF rho_Fz) + FREFF rho_Fz).
  double RollingRadiusLaw(double rho_fz) const;
  double Get(const std::string& key, double fallback) const;
  double Require(const std::string& key, const char* what) const;

  std::map<std::string, double> keys_;
  int fittyp_ = 62;
  double r0_ = 0;
  double fz0_ = 0;
  double cz_ = 0;
  double q_re0_ = 1;
  double q_fz1_ = 0;
  double q_fz2_ = 0;
};

}  // namespace mcswift::data
