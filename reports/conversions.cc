#include "reports/conversions.h"

#include <cmath>

#include "model/static_contact.h"

namespace mcswift::reports {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

double QFz2FromCz1(double c_z1, double r0, double fz0) { return c_z1 * r0 * r0 / fz0; }
double Cz1FromQFz2(double q_fz2, double r0, double fz0) { return q_fz2 * fz0 / (r0 * r0); }
double VerticalStiffnessFromLaw(double c_z0, double c_z1, double fz0) {
  return model::NominalVerticalStiffness(c_z0, c_z1, fz0);
}
double Cz0FromVerticalStiffness(double cz, double c_z1, double fz0) {
  const double radicand = cz * cz - 4.0 * c_z1 * fz0;
  return radicand > 0 ? std::sqrt(radicand) : std::nan("");
}
double QFz1FromCz0(double c_z0, double r0, double fz0) { return c_z0 * r0 / fz0; }

ReffKeys RenormaliseReff(ReffKeys k, Normalisation from, Normalisation to) {
  const double s_from = from.cz / from.fz0, s_to = to.cz / to.fz0;
  return {k.breff * to.fz0 / from.fz0, k.dreff * s_to / s_from, k.freff * to.cz / from.cz};
}
double RenormalisePty2(double pty2, double fz0_from, double fz0_to) { return pty2 * fz0_from / fz0_to; }

double ContourFraction(double semi_axis, double width) { return semi_axis / width; }
double SemiAxisFromFraction(double fraction, double width) { return fraction * width; }

LengthLaw HalfLengthLaw(PatchKeys q_ra, double r0, double cz) {
  return {q_ra.k2 / cz, q_ra.k1 * std::sqrt(r0 / cz)};
}
PatchKeys QRaKeys(LengthLaw a, double r0, double cz) {
  return {a.q2 / std::sqrt(r0 / cz), a.q1 * cz};
}
double HalfLength(LengthLaw a, double fz) { return a.q1 * fz + a.q2 * std::sqrt(fz); }

LengthLaw HalfWidthLaw(PatchKeys q_rb, double width, double r0, double cz) {
  return {width * q_rb.k2 / (cz * r0), width * q_rb.k1 / std::cbrt(cz * r0)};
}
PatchKeys QRbKeys(LengthLaw b, double width, double r0, double cz) {
  return {b.q2 * std::cbrt(cz * r0) / width, b.q1 * cz * r0 / width};
}
double HalfWidth(LengthLaw b, double fz) { return b.q1 * fz + b.q2 * std::cbrt(fz); }

double RingStiffness(double f, double m) { return m * (kTwoPi * f) * (kTwoPi * f); }
double RingFrequency(double c, double m) { return std::sqrt(c / m) / kTwoPi; }
double RingDamping(double zeta, double c, double m) { return 2.0 * zeta * std::sqrt(c * m); }
double RingDampingRatio(double k, double c, double m) { return k / (2.0 * std::sqrt(c * m)); }

}  // namespace mcswift::reports
