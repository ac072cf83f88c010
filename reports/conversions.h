// Property-file conversions, each the exact inverse of its partner (tested
// both ways in tests/test_reports.cc, with the golden numbers of MODEL.md).
// mcswift's parameters are physical (N/m, m, Hz ...); the MF-Swift 6.2 keys
// are often normalised by R0, FNOMIN, WIDTH or the vertical stiffness Cz.
#pragma once

namespace mcswift::reports {

// Radial law F_r = c_z1 rho^2 + c_z0 rho (MODEL.md section 1) and the MF
// 6.1/6.2 vertical law Fz = Fz0 (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2), where every
// reader (MFeval, MBSim, Simscape) derives Q_FZ1 = sqrt((Cz R0/Fz0)^2 -
// 4 Q_FZ2) from Cz = VERTICAL_STIFFNESS: so c_z1 = Q_FZ2 Fz0 / R0^2 and
// VERTICAL_STIFFNESS = sqrt(c_z0^2 + 4 c_z1 Fz0), the law's tangent at FNOMIN
// (model::NominalVerticalStiffness), not c_z0.
double QFz2FromCz1(double c_z1, double r0, double fz0);
double Cz1FromQFz2(double q_fz2, double r0, double fz0);
double VerticalStiffnessFromLaw(double c_z0, double c_z1, double fz0);
// c_z0 = sqrt(Cz^2 - 4 c_z1 Fz0); NaN when the file's Cz is below what its
// own Q_FZ2 allows (a law that never reaches FNOMIN).
double Cz0FromVerticalStiffness(double cz, double c_z1, double fz0);
// Q_FZ1 = c_z0 R0 / Fz0 (written only where a base file already has the key).
double QFz1FromCz0(double c_z0, double r0, double fz0);

// BREFF, DREFF, FREFF and PTY2 are normalised by the nominal load and the
// vertical stiffness (MODEL.md section 4 as MF readers evaluate it:
// r_e = R_omega - (Fz0/Cz) DREFF atan(BREFF Fz/Fz0) - FREFF Fz/Cz). A file
// whose FNOMIN or Cz differs from the normalisation the fit used carries the
// same law with BREFF' = BREFF Fz0'/Fz0, DREFF' = DREFF (Cz'/Fz0')/(Cz/Fz0),
// FREFF' = FREFF Cz'/Cz and PTY2' = PTY2 Fz0/Fz0'.
struct ReffKeys {
  double breff, dreff, freff;
};
struct Normalisation {
  double fz0, cz;  // N, N/m
};
ReffKeys RenormaliseReff(ReffKeys k, Normalisation from, Normalisation to);
double RenormalisePty2(double pty2, double fz0_from, double fz0_to);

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
