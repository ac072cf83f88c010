// The parameter declarations of the forward model: every fitted quantity is
// declared exactly once here (name, property-file key, unit, default, bounds).
// Packing into optimiser vectors, bounds, fit.json and the .tir writer all read
// this one table (STYLE.md item 2).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace mcswift::model {

// Index of each parameter in the model's parameter vector. The order matches
// kParamSpecs below; a test checks the names line up.
enum class P : std::size_t {
  R0,     // unloaded radius [m]
  c_z0,   // radial carcass law, linear term [N/m]            (MODEL.md eq. 1, seed eq. 3.1)
  c_z1,   // radial carcass law, quadratic term [N/m^2]
  c_y,    // axial carcass stiffness [N/m]
  b_s,    // contour ellipse semi-axis, axial [m]              (elliptic_contour)
  c_s,    // contour ellipse semi-axis, radial [m]             (elliptic_contour)
  BREFF,  // effective rolling radius law                      (MODEL.md section 4)
  DREFF,
  FREFF,
  q_a1,   // contact half-length law a = q_a1 Fz + q_a2 sqrt(Fz) [m/N]   (MODEL.md section 5)
  q_a2,   //                                                  [m/sqrt(N)]
  q_b1,   // contact half-width law b = q_b1 Fz + q_b2 Fz^(1/3) [m/N]
  q_b2,   //                                                  [m/N^(1/3)]
  q_ag1,  // a(Fz, g) = a(Fz, 0) (1 + q_ag1 |g| + q_ag2 g^2) [1/rad]   (camber_contact_length)
  q_ag2,  //                                                  [1/rad^2]
  p_ae,   // tandem cam semi-length / R0 (ELLIPS_LENGTH)       (MODEL.md section 6)
  p_be,   // tandem cam semi-height / R0 (ELLIPS_HEIGHT)
  c_e,    // tandem cam exponent (ELLIPS_ORDER)
  p_ls,   // cam distance / contact length 2a (ELLIPS_SHIFT)
  PTY1,   // relaxation length law sigma_y = PTY1 R0 sin(2 atan(Fz/(PTY2 Fz0)))  (section 7)
  PTY2,
  p_tyg,  // camber_relaxation: sigma_y (1 + p_tyg |g|) [1/rad]
  f_xz,   // rigid ring, belt against rim with the rim fixed (section 8) [Hz]
  f_y,
  f_gp,   // camber and yaw (f_gamma = f_psi)
  f_theta,
  zeta_xz,  // damping ratios [-]
  zeta_y,
  zeta_gp,
  zeta_theta,
  m_b,    // belt mass [kg] (held: the drum runs cannot separate it from the stiffness)
  I_bx,   // belt inertia about x and z [kg m^2]
  I_by,   // belt inertia about the spin axis [kg m^2]
  q_bv,   // speed dependence of the in-plane translational stiffness (seed eq. 5.6)
  q_bvt,  // ... and of the wind-up stiffness
  kCount
};

inline constexpr std::size_t kNumParams = static_cast<std::size_t>(P::kCount);

constexpr std::size_t Idx(P p) { return static_cast<std::size_t>(p); }

// The static model (sections 1-4) uses the leading parameters only; the
// static fit's parameter block is this slice of the vector, so its
// derivatives do not carry the contact-patch laws (fitted apart).
inline constexpr std::size_t kNumStaticParams = Idx(P::FREFF) + 1;

struct ParamSpec {
  std::string_view name;         // name in fit.json (INTERFACES.md)
  std::string_view key;          // property-file key, empty when it has none
  std::string_view section;      // property-file section, e.g. "VERTICAL"
  std::string_view unit;         // SI unit of the value
  double default_value;          // seed values (seed-figures.yaml) or MF-typical
  double lower;                  // bounds used by every fit
  double upper;
  std::string_view description;  // one line, for reports and .tir comments
};

// Defaults: the seed tire (Bridgestone 120/70ZR17 front, 250 kPa): radial law of
// seed eq. 3.1 (1.5 N/mm^2, 163 N/mm), c_y = 140 N/mm (seed section 6.3),
// R0 = 299 mm, and a plausible 120/70 crown ellipse. BREFF/DREFF/FREFF are
// MF-Tyre 6.1 typical values. The contact-patch laws are fitted to the seed's
// footprint tables 3.7 and 3.8 (camber 0: 2a = 103.7 mm at 1300 N). The
// tandem defaults are the seed's motorcycle fit (table 6.3); the bounds are
// the wider motorcycle domain the fit must search. PTY1, PTY2 put sigma_y
// at 38 / 50 / 49 mm at 700 / 1300 / 2000 N (Fz0 1300 N) before any camber
// growth.
inline constexpr std::array<ParamSpec, kNumParams> kParamSpecs{{
    {"R0", "UNLOADED_RADIUS", "DIMENSION", "m", 0.299, 0.10, 1.00,
     "Free tyre radius"},
    {"c_z0", "VERTICAL_STIFFNESS", "VERTICAL", "N/m", 163.0e3, 1.0e3, 2.0e6,
     "Tyre vertical stiffness at FNOMIN, the radial law's tangent (MC_C_Z0: its linear term)"},
    {"c_z1", "Q_FZ2", "VERTICAL", "N/m^2", 1.5e6, -5.0e6, 5.0e8,
     "Radial law quadratic term (Q_FZ2 = c_z1 R0^2 / FNOMIN)"},
    {"c_y", "LATERAL_STIFFNESS", "STRUCTURAL", "N/m", 140.0e3, 1.0e3, 2.0e6,
     "Axial carcass (lateral) stiffness"},
    {"b_s", "MC_CONTOUR_A", "VERTICAL", "m", 0.070, 0.005, 0.50,
     "Contour ellipse, axial semi-axis (MC_CONTOUR_A = b_s / WIDTH)"},
    {"c_s", "MC_CONTOUR_B", "VERTICAL", "m", 0.060, 0.005, 0.50,
     "Contour ellipse, radial semi-axis (MC_CONTOUR_B = c_s / WIDTH)"},
    {"BREFF", "BREFF", "VERTICAL", "-", 8.4, 0.0, 50.0,
     "Low load stiffness of effective rolling radius"},
    {"DREFF", "DREFF", "VERTICAL", "-", 0.27, 0.0, 5.0,
     "Peak value of effective rolling radius"},
    {"FREFF", "FREFF", "VERTICAL", "-", 0.07, -1.0, 5.0,
     "High load stiffness of effective rolling radius"},
    {"q_a1", "Q_RA2", "CONTACT_PATCH", "m/N", 1.27e-6, -1.0e-4, 1.0e-4,
     "Contact half-length, linear term (Q_RA2 = q_a1 Cz)"},
    {"q_a2", "Q_RA1", "CONTACT_PATCH", "m/N^0.5", 1.39e-3, 0.0, 2.0e-2,
     "Contact half-length, square-root term (Q_RA1 = q_a2 sqrt(Cz/R0))"},
    {"q_b1", "Q_RB2", "CONTACT_PATCH", "m/N", 5.1e-6, -1.0e-4, 1.0e-4,
     "Contact half-width, linear term (Q_RB2 = q_b1 Cz R0 / WIDTH)"},
    {"q_b2", "Q_RB1", "CONTACT_PATCH", "m/N^(1/3)", 1.16e-3, 0.0, 5.0e-2,
     "Contact half-width, cube-root term (Q_RB1 = q_b2 (Cz R0)^(1/3) / WIDTH)"},
    {"q_ag1", "", "MC_EXTENSIONS", "1/rad", 0.0, -2.0, 5.0,
     "Contact length growth with camber, linear in |camber|"},
    {"q_ag2", "", "MC_EXTENSIONS", "1/rad^2", 0.0, -5.0, 10.0,
     "Contact length growth with camber, quadratic"},
    {"p_ae", "ELLIPS_LENGTH", "CONTACT_PATCH", "-", 1.8, 0.5, 3.0,
     "Semi-major axis of the enveloping ellipse / R0"},
    {"p_be", "ELLIPS_HEIGHT", "CONTACT_PATCH", "-", 1.0, 0.3, 2.0,
     "Semi-minor axis of the enveloping ellipse / R0"},
    {"c_e", "ELLIPS_ORDER", "CONTACT_PATCH", "-", 1.34, 1.0, 3.0,
     "Order of the enveloping ellipse"},
    {"p_ls", "ELLIPS_SHIFT", "CONTACT_PATCH", "-", 0.74, 0.3, 1.2,
     "Distance of the two cams / contact length"},
    {"PTY1", "PTY1", "LATERAL_COEFFICIENTS", "-", 0.17, 0.005, 5.0,
     "Peak value of relaxation length sigma_y / R0"},
    {"PTY2", "PTY2", "LATERAL_COEFFICIENTS", "-", 1.2, 0.05, 20.0,
     "Shape factor of the relaxation length law"},
    {"p_tyg", "", "MC_EXTENSIONS", "1/rad", 0.0, -5.0, 100.0,
     "Relaxation length growth with camber, linear in |camber|"},
    // Rigid ring: seed table 6.3, MC-Swift column.
    {"f_xz", "FREQ_LONG", "STRUCTURAL", "Hz", 185.0, 5.0, 1000.0,
     "Undamped frequency of the belt, longitudinal and vertical (rim fixed)"},
    {"f_y", "FREQ_LAT", "STRUCTURAL", "Hz", 53.0, 5.0, 1000.0, "Undamped frequency of the belt, lateral"},
    {"f_gp", "FREQ_YAW", "STRUCTURAL", "Hz", 110.0, 5.0, 1000.0,
     "Undamped frequency of the belt, yaw and camber"},
    {"f_theta", "FREQ_WINDUP", "STRUCTURAL", "Hz", 188.0, 5.0, 1000.0,
     "Undamped frequency of the belt, wind-up"},
    {"zeta_xz", "DAMP_LONG", "STRUCTURAL", "-", 0.4542, 1e-4, 0.95, "Damping ratio, longitudinal and vertical"},
    {"zeta_y", "DAMP_LAT", "STRUCTURAL", "-", 0.03, 1e-4, 0.95, "Damping ratio, lateral"},
    {"zeta_gp", "DAMP_YAW", "STRUCTURAL", "-", 0.04, 1e-4, 0.95, "Damping ratio, yaw and camber"},
    {"zeta_theta", "DAMP_WINDUP", "STRUCTURAL", "-", 0.0147, 1e-4, 0.95, "Damping ratio, wind-up"},
    {"m_b", "BELT_MASS", "INERTIA", "kg", 3.50, 0.1, 50.0, "Belt mass"},
    {"I_bx", "BELT_IXX", "INERTIA", "kg m^2", 0.10, 1e-3, 10.0, "Belt inertia about x (and z)"},
    {"I_by", "BELT_IYY", "INERTIA", "kg m^2", 0.20, 1e-3, 10.0, "Belt inertia about the spin axis"},
    // Seed eq. 5.6: c = c0 (1 - q sqrt(|W|)), W the spin (rad/s); 0: the
    // MF-Swift 6.0 ring. Written under [MC_EXTENSIONS]: MF-Swift's Q_BVX /
    // Q_BVT are documented with another law.
    {"q_bv", "", "MC_EXTENSIONS", "(s/rad)^0.5", 0.0, -0.05, 0.05,
     "Speed dependence of the belt's in-plane translational stiffness"},
    {"q_bvt", "", "MC_EXTENSIONS", "(s/rad)^0.5", 0.0, -0.05, 0.05,
     "Speed dependence of the belt's wind-up stiffness"},
}};

constexpr const ParamSpec& Spec(P p) { return kParamSpecs[Idx(p)]; }

// Lookup by fit.json name; nullopt when unknown.
std::optional<P> ParamByName(std::string_view name);

using ParamVector = std::array<double, kNumParams>;

// The defaults of every parameter, in vector order.
ParamVector DefaultParams();

}  // namespace mcswift::model
