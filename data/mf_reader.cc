// Reference evaluation of the MF 6.1 / 6.2 property-file formulas; the
// formulas and their sources are listed in mf_reader.h.
#include "data/mf_reader.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mcswift::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Values go into error messages with enough digits to be re-entered.
std::string Num(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

void RequireFiniteLoad(double fz, const char* function) {
  if (!std::isfinite(fz) || fz < 0) {
    throw std::invalid_argument(std::string(function) +
                                ": the vertical load must be a finite value "
                                ">= 0 N, got " + Num(fz));
  }
}

}  // namespace

MfReader::MfReader(std::map<std::string, double> keys,
                   std::optional<int> fittyp)
    : keys_(std::move(keys)) {
  // A NaN or infinity anywhere would silently poison every result, so reject
  // it up front and name the key.
  for (const auto& [key, value] : keys_) {
    if (!std::isfinite(value)) {
      throw std::invalid_argument("property key " + key +
                                  " is not a finite number");
    }
  }

  if (fittyp) {
    fittyp_ = *fittyp;
  } else if (auto it = keys_.find("FITTYP"); it != keys_.end()) {
    fittyp_ = static_cast<int>(std::lround(it->second));
  }
  if (fittyp_ != 61 && fittyp_ != 62) {
    throw std::invalid_argument(
        "FITTYP " + std::to_string(fittyp_) +
        " is not MF 6.1 (61) or MF 6.2 (62); this reader implements only "
        "those (MF 5.2, FITTYP 6 or 21, uses other radius and patch laws)");
  }

  // The three keys every vertical formula is scaled by; the order is the one
  // the constructor's contract names.
  r0_ = Require("UNLOADED_RADIUS", "the free tyre radius R0");
  fz0_ = Require("FNOMIN", "the nominal load Fz0");
  cz_ = Require("VERTICAL_STIFFNESS", "the vertical stiffness Cz0");
  for (const auto& [key, value] :
       {std::pair<const char*, double>{"UNLOADED_RADIUS", r0_},
        {"FNOMIN", fz0_},
        {"VERTICAL_STIFFNESS", cz_}}) {
    if (!(value > 0)) {
      throw std::invalid_argument(std::string(key) + " must be > 0, got " +
                                  Num(value));
    }
  }

  q_re0_ = Get("Q_RE0", 1.0);
  q_fz2_ = Get("Q_FZ2", 0.0);

  // Q_FZ1 is chosen so that the tangent stiffness at Fz = FNOMIN equals
  // VERTICAL_STIFFNESS ([B] eq. (4)). A negative radicand means the file's
  // Q_FZ2 is too large for its stiffness: no real Q_FZ1 exists, and clamping
  // it to 0 (as some readers do) would hide a broken file.
  const double s = cz_ * r0_ / fz0_;
  const double radicand = s * s - 4.0 * q_fz2_;
  if (radicand < 0) {
    throw std::invalid_argument(
        "Q_FZ1 = sqrt((VERTICAL_STIFFNESS*UNLOADED_RADIUS/FNOMIN)^2 - "
        "4*Q_FZ2) has no real value: VERTICAL_STIFFNESS = " + Num(cz_) +
        " N/m, UNLOADED_RADIUS = " + Num(r0_) + " m, FNOMIN = " + Num(fz0_) +
        " N, Q_FZ2 = " + Num(q_fz2_) + " give a radicand of " +
        Num(radicand) + " < 0");
  }
  q_fz1_ = std::sqrt(radicand);
}

double MfReader::LateralStiffness(double fz) const {
  const auto it = keys_.find("LATERAL_STIFFNESS");
  if (it == keys_.end()) throw std::invalid_argument("LATERAL_STIFFNESS is missing: no lateral stiffness to evaluate");
  const double dfz = (fz - fz0_) / fz0_;
  return it->second * (1.0 + Get("PCFY1", 0.0) * dfz + Get("PCFY2", 0.0) * dfz * dfz);
}

double MfReader::Get(const std::string& key, double fallback) const {
  auto it = keys_.find(key);
  return it == keys_.end() ? fallback : it->second;
}

double MfReader::Require(const std::string& key, const char* what) const {
  auto it = keys_.find(key);
  if (it == keys_.end()) {
    throw std::invalid_argument("missing property key " + key + " (" + what +
                                ")");
  }
  return it->second;
}

std::optional<double> MfReader::FileQFz1() const {
  auto it = keys_.find("Q_FZ1");
  if (it == keys_.end()) return std::nullopt;
  return it->second;
}

double MfReader::FreeRadius() const { return r0_ * q_re0_; }

double MfReader::VerticalForce(double deflection_m) const {
  if (std::isnan(deflection_m)) {
    throw std::invalid_argument("VerticalForce: the deflection is NaN");
  }
  if (deflection_m <= 0) return 0.0;  // the tyre is off the ground
  const double x = deflection_m / r0_;
  const double fz = fz0_ * (q_fz1_ * x + q_fz2_ * x * x);
  // Only a Q_FZ2 < 0 curve can turn negative, far past its peak; a tyre
  // cannot pull on the road, so report no force there.
  return fz > 0 ? fz : 0.0;
}

double MfReader::TangentStiffness(double deflection_m) const {
  const double x = deflection_m > 0 ? deflection_m / r0_ : 0.0;
  return fz0_ / r0_ * (q_fz1_ + 2.0 * q_fz2_ * x);
}

double MfReader::Deflection(double fz) const {
  RequireFiniteLoad(fz, "Deflection");
  if (fz == 0) return 0.0;
  const double c = fz / fz0_;
  // Root of Q_FZ2 x^2 + Q_FZ1 x - c = 0 on the rising branch. Written as
  // 2c / (Q_FZ1 + sqrt(...)) rather than (-Q_FZ1 + sqrt(...)) / (2 Q_FZ2) so
  // that it stays exact as Q_FZ2 -> 0 (no cancellation, no 0/0).
  const double disc = q_fz1_ * q_fz1_ + 4.0 * q_fz2_ * c;
  if (disc < 0) {
    // Q_FZ2 < 0: the force peaks at x = -Q_FZ1 / (2 Q_FZ2).
    const double fz_peak = -fz0_ * q_fz1_ * q_fz1_ / (4.0 * q_fz2_);
    throw std::domain_error("Deflection: Fz = " + Num(fz) +
                            " N exceeds the largest force the vertical law "
                            "reaches with Q_FZ2 = " + Num(q_fz2_) + ", " +
                            Num(fz_peak) + " N");
  }
  const double denom = q_fz1_ + std::sqrt(disc);
  return r0_ * 2.0 * c / denom;
}

double MfReader::LoadedRadius(double fz) const {
  return FreeRadius() - Deflection(fz);
}

double MfReader::RollingRadiusLaw(double rho_fz) const {
  const double breff = Require("BREFF", "effective rolling radius, low load");
  const double dreff = Require("DREFF", "effective rolling radius, peak");
  const double freff = Require("FREFF", "effective rolling radius, high load");
  return FreeRadius() -
         fz0_ / cz_ * (dreff * std::atan(breff * rho_fz) + freff * rho_fz);
}

double MfReader::EffectiveRollingRadius(double fz) const {
  RequireFiniteLoad(fz, "EffectiveRollingRadius");
  return RollingRadiusLaw(fz / fz0_);
}

double MfReader::EffectiveRollingRadiusDeflectionForm(double fz) const {
  RequireFiniteLoad(fz, "EffectiveRollingRadiusDeflectionForm");
  return RollingRadiusLaw(Deflection(fz) * cz_ / fz0_);
}

double MfReader::ContactHalfLength(double fz) const {
  RequireFiniteLoad(fz, "ContactHalfLength");
  const double q_ra1 = Require("Q_RA1", "contact length, square-root term");
  const double q_ra2 = Require("Q_RA2", "contact length, linear term");
  // Fz / (Cz R0) is the linear-spring deflection over R0; readers use the
  // pressure-corrected file stiffness here, not the tangent stiffness.
  const double n = fz / (cz_ * r0_);
  return r0_ * (q_ra2 * n + q_ra1 * std::sqrt(n));
}

double MfReader::ContactHalfWidth(double fz) const {
  RequireFiniteLoad(fz, "ContactHalfWidth");
  const double width = Require("WIDTH", "nominal section width");
  const double q_rb1 = Require("Q_RB1", "contact width, cube-root term");
  const double q_rb2 = Require("Q_RB2", "contact width, linear term");
  const double n = fz / (cz_ * r0_);
  return width * (q_rb2 * n + q_rb1 * std::cbrt(n));
}

std::vector<RingMode> MfReader::RingModes() const {
  struct Spec {
    const char* name;
    const char* freq_key;
    const char* damp_key;
    const char* inertia_key;
    bool rotational;
  };
  // FREQ_LONG is the in-plane translation of the belt, fore/aft and vertical
  // alike; FREQ_YAW the out-of-plane rotations about z (yaw) and x (camber),
  // both with BELT_IXX since the ring is axisymmetric (I_zz = I_xx).
  static constexpr Spec kSpecs[] = {
      {"longitudinal", "FREQ_LONG", "DAMP_LONG", "BELT_MASS", false},
      {"vertical", "FREQ_LONG", "DAMP_LONG", "BELT_MASS", false},
      {"lateral", "FREQ_LAT", "DAMP_LAT", "BELT_MASS", false},
      {"yaw", "FREQ_YAW", "DAMP_YAW", "BELT_IXX", true},
      {"camber", "FREQ_YAW", "DAMP_YAW", "BELT_IXX", true},
      {"windup", "FREQ_WINDUP", "DAMP_WINDUP", "BELT_IYY", true},
  };
  std::vector<RingMode> modes;
  for (const Spec& spec : kSpecs) {
    auto f = keys_.find(spec.freq_key);
    auto m = keys_.find(spec.inertia_key);
    if (f == keys_.end() || m == keys_.end()) continue;
    if (!(f->second > 0)) {
      throw std::invalid_argument(std::string(spec.freq_key) +
                                  " must be > 0 Hz, got " + Num(f->second));
    }
    if (!(m->second > 0)) {
      throw std::invalid_argument(std::string(spec.inertia_key) +
                                  " must be > 0, got " + Num(m->second));
    }
    RingMode mode;
    mode.name = spec.name;
    mode.frequency_key = spec.freq_key;
    mode.inertia_key = spec.inertia_key;
    mode.frequency_hz = f->second;
    mode.inertia = m->second;
    if (auto d = keys_.find(spec.damp_key); d != keys_.end()) {
      mode.damping_ratio = d->second;
      mode.damping_given = true;
    }
    // Single degree of freedom against a fixed rim: omega^2 = c / m.
    const double omega = 2.0 * kPi * mode.frequency_hz;
    mode.stiffness = mode.inertia * omega * omega;
    // zeta = k / (2 sqrt(c m)), the critical-damping fraction.
    mode.damping =
        2.0 * mode.damping_ratio * std::sqrt(mode.stiffness * mode.inertia);
    mode.stiffness_unit = spec.rotational ? "N m/rad" : "N/m";
    mode.damping_unit = spec.rotational ? "N m s/rad" : "N s/m";
    modes.push_back(std::move(mode));
  }
  return modes;
}

}  // namespace mcswift::data
