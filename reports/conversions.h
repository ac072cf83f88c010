// Property-file conversions, each the exact inverse of its partner (tested
// both ways in tests/test_reports.cc, with the golden numbers of MODEL.md).
// mcswift's parameters are physical (N/m, m, Hz ...); the MF-Swift 6.2 keys
// are often normalised by R0, FNOMIN, WIDTH or the vertical stiffness Cz.
#pragma once

namespace mcswift::reports {

// Radial law (MODEL.md section 1) and the MF 6.1/6.2 vertical law
// Fz = Fz0 (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2), Q_FZ1 = Cz R0/Fz0: so
// c_z0 = VERTICAL_STIFFNESS and c_z1 = Q_FZ2 Fz0 / R0^2.
double QFz2FromCz1(double c_z1, double r0, double fz0);
double Cz1FromQFz2(double q_fz2, double r0, double fz0);

// Contour semi-axes as fractions of WIDTH: b_s = MC_CONTOUR_A * WIDTH (axial),
// c_s = MC_CONTOUR_B * WIDTH (radial).
double ContourFraction(double semi_axis, double width);
double SemiAxisFromFraction(double fraction, double width);

// Contact half-length (MODEL.md section 5): a = q_a1 Fz + q_a2 sqrt(Fz), and
// the property-file form a = R0 (Q_RA2 Fz/(Cz R0) + Q_RA1 sqrt(Fz/(Cz R0))):
// Q_RA1 is the square-root term, so q_a1 = Q_RA2/Cz, q_a2 = Q_RA1 sqrt(R0/Cz).
struct LengthLaw {
  double q1, q2;  // mcswift: linear and root coefficients (m/N, m/sqrt(N))
};
struct PatchKeys {
  double k1, k2;  // Q_RA1, Q_RA2 or Q_RB1, Q_RB2 (dimensionless)
};
LengthLaw HalfLengthLaw(PatchKeys q_ra, double r0, double cz);
PatchKeys QRaKeys(LengthLaw a, double r0, double cz);
double HalfLength(LengthLaw a, double fz);

// Contact half-width: b = q_b1 Fz + q_b2 Fz^(1/3) and the property-file form
// b = WIDTH (Q_RB2 Fz/(Cz R0) + Q_RB1 (Fz/(Cz R0))^(1/3)): q_b1 =
// WIDTH Q_RB2/(Cz R0), q_b2 = WIDTH Q_RB1/(Cz R0)^(1/3).
LengthLaw HalfWidthLaw(PatchKeys q_rb, double width, double r0, double cz);
PatchKeys QRbKeys(LengthLaw b, double width, double r0, double cz);
double HalfWidth(LengthLaw b, double fz);

// Rigid ring (MODEL.md section 8): a belt mode of mass (or inertia) m with
// frequency f (Hz, rim fixed) and damping ratio zeta has stiffness
// c = m (2 pi f)^2 and damping k = 2 zeta sqrt(c m).
double RingStiffness(double f, double m);
double RingFrequency(double c, double m);
double RingDamping(double zeta, double c, double m);
double RingDampingRatio(double k, double c, double m);

}  // namespace mcswift::reports
