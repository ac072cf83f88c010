// drum_sim.cc — an independent simulator of the motorcycle-tyre drum cleat test.
//
// Written from the published descriptions only (MODEL.md sections 1-3, 6, 8; the
// MC-Swift thesis, ch. 5; seed-figures.yaml), not from the mcswift sources, so that
// its data can check whether the mcswift fit recovers rigid-ring parameters it did
// not synthesise itself. Equation numbers "(5.xx)" refer to the thesis, "M§n" to
// MODEL.md. Every modelling choice is listed in README.md next to this file.
//
// Build: g++ -O2 -std=c++17 -I/usr/include/eigen3 drum_sim.cc -o drum_sim
// Use:   drum_sim --out DIR [--seed N] [--noise N] [--hub-mode] [--set NAME=VALUE ...]
//        drum_sim --selfcheck
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec = Eigen::Matrix<double, 17, 1>;
static const double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// Parameters: the planted truth (SI; frequencies in Hz) and the simulation options.
// One table, so --set, truth.json and the property file all read the same values.
// ---------------------------------------------------------------------------
struct Param { double value; const char* unit; const char* what; };
using Params = std::map<std::string, Param>;

// Least-squares fit of y = p1*f1(F) + p2*f2(F) (footprint laws, M§5, seed table 3.7/3.8).
static void Fit2(const std::vector<double>& F, const std::vector<double>& y,
                 double (*f1)(double), double (*f2)(double), double& p1, double& p2) {
  Eigen::MatrixXd A(F.size(), 2); Eigen::VectorXd b(F.size());
  for (size_t i = 0; i < F.size(); ++i) { A(i, 0) = f1(F[i]); A(i, 1) = f2(F[i]); b(i) = y[i]; }
  Eigen::Vector2d p = A.colPivHouseholderQr().solve(b); p1 = p(0); p2 = p(1);
}

static Params DefaultParams() {
  Params P;
  auto set = [&](const char* n, double v, const char* u, const char* w) { P[n] = {v, u, w}; };
  // Static contact (seed-figures.yaml where given).
  set("R0", 0.299, "m", "unloaded radius (seed ch.3)");
  set("width", 0.120, "m", "tyre width 120/70ZR17");
  set("Fz0", 1300, "N", "nominal load FNOMIN");
  set("c_z0", 163000, "N/m", "radial law linear term (eq 3.1)");
  set("c_z1", 1.5e6, "N/m^2", "radial law quadratic term (eq 3.1)");
  set("c_y", 140000, "N/m", "axial carcass stiffness, cambered static test (seed 6.3)");
  set("b_s", 0.064, "m", "contour ellipse axial semi-axis (own choice, not in seed)");
  set("c_s", 0.056, "m", "contour ellipse radial semi-axis (own choice, not in seed)");
  set("c_cx", 210000, "N/m", "total longitudinal stiffness (own choice)");
  set("c_cpsi", 1800, "N m/rad", "total yaw stiffness (own choice)");
  set("BREFF", 9.0, "-", "effective rolling radius (own choice)");
  set("DREFF", 0.25, "-", "effective rolling radius (own choice)");
  set("FREFF", 0.06, "-", "effective rolling radius (own choice)");
  // Contact half-length a = q_a1*Fz + q_a2*sqrt(Fz), half-width b = q_b1*Fz + q_b2*Fz^(1/3),
  // fitted to the seed footprints through the equal-area rectangle 2a = L*sqrt(pi/4) (M§5).
  {
    std::vector<double> F = {700, 1300, 2000, 2600}, L = {86, 117, 144, 169}, W = {31, 44, 56, 66};
    std::vector<double> a, b;
    for (size_t i = 0; i < F.size(); ++i) {
      a.push_back(0.5e-3 * L[i] * std::sqrt(kPi / 4)); b.push_back(0.5e-3 * W[i] * std::sqrt(kPi / 4));
    }
    double qa1, qa2, qb1, qb2;
    Fit2(F, a, [](double f) { return f; }, [](double f) { return std::sqrt(f); }, qa1, qa2);
    Fit2(F, b, [](double f) { return f; }, [](double f) { return std::cbrt(f); }, qb1, qb2);
    set("q_a1", qa1, "m/N", "contact half-length law, linear term");
    set("q_a2", qa2, "m/N^0.5", "contact half-length law, sqrt term");
    set("q_b1", qb1, "m/N", "contact half-width law, linear term");
    set("q_b2", qb2, "m/N^(1/3)", "contact half-width law, cube-root term");
  }
  // camber_contact_length: a(g) = a(0)*(1 + q_ag1|g| + q_ag2 g^2); least squares to the seed's
  // +20 % at 30 deg and +27 % at 40 deg with q_ag1 = 0 (no change up to 10-15 deg).
  {
    double g30 = 30 * kPi / 180, g40 = 40 * kPi / 180;
    double q2 = (g30 * g30 * 0.20 + g40 * g40 * 0.27) / (std::pow(g30, 4) + std::pow(g40, 4));
    set("q_ag1", 0.0, "1/rad", "camber_contact_length linear");
    set("q_ag2", q2, "1/rad^2", "camber_contact_length quadratic");
  }
  set("p_ae", 1.8, "-", "tandem cam half-length / R0 (table 6.3)");
  set("p_be", 1.0, "-", "tandem cam height / R0");
  set("c_e", 1.34, "-", "tandem cam order");
  set("p_ls", 0.74, "-", "tandem length / contact length");
  set("PTY1", 0.45, "-", "lateral relaxation law (fitted to seed table 3.4, 5 deg); not used by the dynamics");
  set("PTY2", 1.63, "-", "lateral relaxation law; not used by the dynamics");
  set("p_tyg", 0.0, "1/rad", "camber_relaxation (not planted)");
  // Rigid ring: seed table 6.3 masses, frequencies/damping moved by a few percent.
  set("m_b", 3.5, "kg", "belt mass");
  set("I_bx", 0.10, "kg m^2", "belt inertia about x and z");
  set("I_by", 0.20, "kg m^2", "belt inertia about the spin axis");
  set("f_xz", 180, "Hz", "in-plane translation frequency");
  set("f_y", 56, "Hz", "axial translation frequency");
  set("f_gp", 105, "Hz", "camber/yaw rotation frequency");
  set("f_theta", 195, "Hz", "wind-up frequency");
  set("zeta_xz", 0.40, "-", "");
  set("zeta_y", 0.035, "-", "");
  set("zeta_gp", 0.045, "-", "");
  set("zeta_theta", 0.02, "-", "");
  set("q_bv", 0.0, "(s/rad)^0.5", "speed dependence of in-plane stiffness (eq 5.6), not planted");
  set("q_bvt", 0.0, "(s/rad)^0.5", "speed dependence of wind-up stiffness (eq 5.8), not planted");
  // Slip model: MF 6.1 pure-slip coefficients (written to base.tir), linearised in slip.
  set("PKX1", 24.0, "-", ""); set("PKX2", 0.0, "-", ""); set("PKX3", 0.3, "-", "");
  set("PCX1", 1.65, "-", ""); set("PDX1", 1.25, "-", ""); set("PDX2", -0.1, "-", "");
  set("PCY1", 1.0, "-", ""); set("PDY1", 1.2, "-", ""); set("PDY2", -0.1, "-", "");
  set("PDY3", 0.25, "-", ""); set("PEY1", -0.6, "-", ""); set("PEY2", 0.0, "-", "");
  set("PKY1", -13.0, "-", ""); set("PKY2", 1.6, "-", ""); set("PKY4", 2.0, "-", "");
  set("PKY6", -1.05, "-", ""); set("PKY7", 0.1, "-", "");
  // Simulation choices (documented in README.md).
  set("c_rs", 5e7, "N/m", "road (drum) surface stiffness on the contact body (5.40)");
  set("trail", 1.0 / 3.0, "-", "pneumatic trail / contact half-length for the aligning moment");
  set("camber_lag", 0, "-", "1: camber thrust follows Fz through the contact relaxation");
  set("drum_radius", 1.25, "m", "drum radius (0 = flat road)");
  set("cleat_height", 0.006, "m", ""); set("cleat_length", 0.025, "m", "");
  set("load", 1300, "N", "static load set on the rig");
  set("lead_in", 0.30, "m", "drum travel from t=0 until the cleat centre is under the axle");
  set("duration", 0.2, "s", ""); set("fs", 10000, "Hz", "output sample rate");
  set("dt", 5e-6, "s", "RK4 step");
  set("hub_f", 37, "Hz", "hub mode: mount frequency with the tyre removed");
  set("hub_zeta", 0.05, "-", ""); set("hub_mass", 5.0, "kg", "");
  set("obstacle_at_centre", 0, "-", "1: the obstacle's longitudinal push passes through the wheel centre (no wind-up)");
  set("hub_coupled", 0, "-", "1: the axle moves on the mount (two-way); 0: fx read through the mount only");
  set("wrong_start", 0.15, "-", "relative error of the ring values written to base.tir");
  return P;
}

// ---------------------------------------------------------------------------
// Magic Formula 6.1 pure slip, linearised in slip (M§8, appendix A), ISO signs:
// alpha_iso = atan(V_sy/V), kappa = -V_sx/V; camber thrust enters through SHy.
// ---------------------------------------------------------------------------
struct Slip { double Fy0, Ky, Kx; };  // Fy at zero slip, dFy/dalpha_iso (<0), dFx/dkappa
struct MF {
  double Fz0, PKX1, PKX2, PKX3, PKY1, PKY2, PKY4, PKY6, PKY7, PDY1, PDY2, PDY3, PCY1, PEY1, PEY2;
  MF() = default;
  explicit MF(const Params& P) {
    auto p = [&](const char* n) { return P.at(n).value; };
    Fz0 = p("Fz0"); PKX1 = p("PKX1"); PKX2 = p("PKX2"); PKX3 = p("PKX3"); PKY1 = p("PKY1");
    PKY2 = p("PKY2"); PKY4 = p("PKY4"); PKY6 = p("PKY6"); PKY7 = p("PKY7"); PDY1 = p("PDY1");
    PDY2 = p("PDY2"); PDY3 = p("PDY3"); PCY1 = p("PCY1"); PEY1 = p("PEY1"); PEY2 = p("PEY2");
  }
};
static Slip SlipModel(const MF& c, double Fz_in, double g) {
  Slip s{0, 0, 0};
  if (Fz_in <= 0) return s;
  // Beyond 3 Fz0 (never reached in a run; only in Newton trial points) scale linearly,
  // so the load-dependent coefficients cannot flip sign.
  double Fz = std::min(Fz_in, 3 * c.Fz0), scale = Fz_in / Fz;
  double Fz0 = c.Fz0, dfz = (Fz - Fz0) / Fz0;
  s.Kx = Fz * (c.PKX1 + c.PKX2 * dfz) * std::exp(c.PKX3 * dfz);
  double Kya = c.PKY1 * Fz0 * std::sin(c.PKY4 * std::atan(Fz / (c.PKY2 * Fz0)));
  double Kyg0 = Fz * (c.PKY6 + c.PKY7 * dfz);
  double SHy = Kyg0 * g / Kya;  // MF 6.1: SHy = (Kyg0*g - SVyg)/Kya with SVyg = 0
  double Dy = (c.PDY1 + c.PDY2 * dfz) * (1 - c.PDY3 * g * g) * Fz;
  double Cy = c.PCY1, Ey = c.PEY1 + c.PEY2 * dfz, By = Kya / (Cy * Dy);
  double Ba = By * SHy, Phi = Ba - Ey * (Ba - std::atan(Ba));
  double dPhi = By - Ey * (By - By / (1 + Ba * Ba));
  s.Fy0 = Dy * std::sin(Cy * std::atan(Phi));
  s.Ky = Dy * std::cos(Cy * std::atan(Phi)) * Cy / (1 + Phi * Phi) * dPhi;
  s.Fy0 *= scale; s.Ky *= scale; s.Kx *= scale;
  return s;
}

// ---------------------------------------------------------------------------
// Tandem of elliptical cams over a rectangular cleat on a drum (M§6, eqs 5.65-5.73).
// The road seen by the cams is the real drum circle plus the cleat (an annular sector
// of radial height H over arc length L), in a frame whose origin is the drum top.
// ---------------------------------------------------------------------------
struct Tandem {
  double Rd, H, L, a_e, b_e, c_e, ls;
  double ze(double x) const {  // cam profile below its centre (M§6)
    double u = std::fabs(x) / a_e;
    return u >= 1 ? 0 : b_e * std::pow(1 - std::pow(u, c_e), 1 / c_e);
  }
  double drum(double x) const {
    if (Rd <= 0) return 0;
    return std::fabs(x) >= Rd ? -Rd : std::sqrt(Rd * Rd - x * x) - Rd;
  }
  // Upper surface of the cleat at horizontal position x, cleat spanning arc angles [p0, p1].
  double cleat(double x, double p0, double p1) const {
    if (Rd <= 0) return (x >= p0 && x <= p1) ? H : -1e9;  // flat road: p0, p1 are x-limits
    double lo = Rd, hi = Rd + H;  // radii r with asin(x/r) in [p0, p1]
    double s0 = std::sin(p0), s1 = std::sin(p1);
    if (x > 0) { if (s1 <= 0) return -1e9; lo = std::max(lo, x / s1); if (s0 > 0) hi = std::min(hi, x / s0); }
    else if (x < 0) { if (s0 >= 0) return -1e9; lo = std::max(lo, x / s0); if (s1 < 0) hi = std::min(hi, x / s1); }
    else if (!(p0 <= 0 && p1 >= 0)) return -1e9;
    if (hi < lo) return -1e9;
    return std::sqrt(hi * hi - x * x) - Rd;
  }
  template <class F> static double GoldenMax(F f, double lo, double hi) {  // f concave on [lo,hi]
    const double r = 0.5 * (std::sqrt(5.0) - 1);
    double a = lo, b = hi, c = b - r * (b - a), d = a + r * (b - a), fc = f(c), fd = f(d);
    for (int i = 0; i < 70 && b - a > 1e-10; ++i) {
      if (fc > fd) { b = d; d = c; fd = fc; c = b - r * (b - a); fc = f(c); }
      else { a = c; c = d; fc = fd; d = a + r * (b - a); fd = f(d); }
    }
    return std::max({fc, fd, f(lo), f(hi)});
  }
  // Cam centre height Z(X) = max_x [h(X + x) + z_e(x)] (5.68-5.69), cleat centre at arc s_c.
  double Z(double X, double s_c) const {
    double Zd = GoldenMax([&](double x) { return drum(X + x) + ze(x); }, -a_e, a_e);
    double p0, p1, xl, xh;
    if (Rd > 0) {
      p0 = (s_c - L / 2) / Rd; p1 = (s_c + L / 2) / Rd;
      if (std::fabs(s_c / Rd) > 1.0) return Zd;
      xl = std::min(Rd * std::sin(p0), (Rd + H) * std::sin(p0));
      xh = std::max(Rd * std::sin(p1), (Rd + H) * std::sin(p1));
    } else { p0 = xl = s_c - L / 2; p1 = xh = s_c + L / 2; }
    double lo = std::max(xl - X, -a_e), hi = std::min(xh - X, a_e);
    if (hi <= lo) return Zd;
    double Zc = GoldenMax([&](double x) { return cleat(X + x, p0, p1) + ze(x); }, lo + 1e-12, hi - 1e-12);
    return std::max(Zd, Zc);
  }
};

// Table of the effective road: height change dw and slope s = tan(beta) (rising ahead > 0),
// w = (Zf + Zr)/2 - b_e and beta from (Zf - Zr)/ls (5.70-5.71; our beta has the physical
// sign: the road normal is (-sin beta, 0, cos beta)).
struct RoadTable {
  double dt = 2e-6; std::vector<double> w, s;
  void Eval(double t, double& wv, double& sv, double& wd, double& sd) const {
    double u = t / dt; long i = (long)std::floor(u);
    if (i < 0 || i + 1 >= (long)w.size()) { wv = sv = wd = sd = 0; return; }
    double f = u - i;
    wv = w[i] + f * (w[i + 1] - w[i]); sv = s[i] + f * (s[i + 1] - s[i]);
    wd = (w[i + 1] - w[i]) / dt; sd = (s[i + 1] - s[i]) / dt;
  }
};

// ---------------------------------------------------------------------------
// The model: rigid ring on a fixed (or hub-mounted) axle, massless contact body,
// cambered residual springs, contact-patch relaxation, road spring.
// State y: 0-2 belt translation (x, a, u) in the axle frame (e_x, e_a, e_u),
// 3-5 belt rotation (gamma, theta, psi) about (e_x, e_a, e_u), 6-11 their rates,
// 12 kappa', 13 alpha' (= -alpha_iso'), 14 lagged camber thrust, 15-16 hub x, xdot.
// ---------------------------------------------------------------------------
struct Model {
  Params P; MF mf; double cz0 = 0, cz1 = 0;
  double g = 0, V = 0, Omega = 0, re = 0, Ha = 0, load_rate = 0;
  bool hub = false, lag = false, thrust = true, coupled = true, push_at_centre = false;
  Vector3d ex{1, 0, 0}, ea, eu, ey{0, 1, 0}, ez{0, 0, 1}, r_att;
  double R0y = 0, R0z = 0, a = 0, sigma = 0, ls = 0, tp = 0;
  double m, Ix, Iy, cbx, cby, cbz, cbg, cbt, cbp, kbx, kby, kbz, kbg, kbt, kbp;
  double crx, cry, crp, crs, p_cy, mh = 0, kh = 0, ch = 0; Eigen::Matrix2d Cau;
  RoadTable road; bool use_road = false;
  mutable Vector3d pc{0, 0, 0};  // last contact-body solution (Newton start)

  double p(const char* n) const { return P.at(n).value; }
  // Total radial law F = c_z1 rho^2 + c_z0 rho (eq 3.1) and its inverse.
  double RhoTot(double F) const {
    double c0 = cz0, c1 = cz1;
    return (-c0 + std::sqrt(c0 * c0 + 4 * c1 * F)) / (2 * c1);
  }
  double dRhoTot(double F) const { return F < 0 ? 1 / cz0 : 1 / std::sqrt(cz0 * cz0 + 4 * cz1 * F); }
  double RhoTotExt(double F) const { return F < 0 ? F / cz0 : RhoTot(F); }  // linear below zero load
  // Residual springs between belt and contact body, cambered with the wheel (M§8).
  // The total tyre (M§3 cambered_carcass: rho_a = F_a/c_y, rho_r = rho_tot(F_r)) is the series
  // of ring, residual and road spring (eqs 4.1, 5.30-5.32). With the contact point offset R0y
  // on the contour, the ring's camber rotation couples axial and radial compliance, so the
  // residual (a,u) spring is the 2x2 remainder: Delta_res(F) = d_tot(F) - (C_ring + C_road) F.
  // Given the deformation Delta (W vector, contact body minus attachment point) this returns
  // the force F_b the spring puts on the belt (W vector) and K = dF_b/dDelta.
  mutable Eigen::Vector2d Fau{0, 0};
  void Residual(const Vector3d& dl, Vector3d& Fb, Matrix3d& K) const {
    Eigen::Vector2d d(dl.dot(ea), dl.dot(eu)), F = Fau;
    Eigen::Matrix2d Jr;
    for (int it = 0; it < 60; ++it) {
      Eigen::Vector2d r = Eigen::Vector2d(F[0] / p_cy, RhoTotExt(F[1])) - Cau * F - d;
      Jr << 1 / p_cy, 0, 0, dRhoTot(F[1]); Jr -= Cau;
      Eigen::Vector2d st = Jr.inverse() * r; F -= st;
      if (std::fabs(st[0]) + std::fabs(st[1]) < 1e-9) break;
    }
    Jr << 1 / p_cy, 0, 0, dRhoTot(F[1]); Jr -= Cau;
    Fau = F;
    Eigen::Matrix<double, 3, 2> E; E.col(0) = ea; E.col(1) = eu;
    Fb = crx * dl.dot(ex) * ex + E * F;
    K = crx * ex * ex.transpose() + E * Jr.inverse() * E.transpose();
  }

  void Setup(double camber_rad, double speed_ms, bool hub_mode) {
    g = camber_rad; V = speed_ms; hub = hub_mode; lag = p("camber_lag") > 0.5;
    mf = MF(P); cz0 = p("c_z0"); cz1 = p("c_z1");
    double cg = std::cos(g), sg = std::sin(g);
    ea = Vector3d(0, cg, sg); eu = Vector3d(0, -sg, cg);  // M "Units, frames, signs": e_r = -e_u
    // Elliptic contour (M§2, eqs 5.21-5.26): contact point on the cross-section ellipse.
    double R0 = p("R0"), bs = p("b_s"), cs = p("c_s");
    if (bs > 0 && cs > 0) {
      double ts = std::atan(-(bs / cs) * std::tan(g));
      R0z = R0 - cs + cs * std::cos(ts); R0y = bs * std::sin(ts);
    } else { R0z = R0; R0y = 0; }
    r_att = R0y * ea - R0z * eu;  // belt point carrying the residual springs (5.41, sec. 5.4)
    // Rigid ring (M§8): c = m (2 pi f)^2, k = 2 zeta sqrt(c m).
    m = p("m_b"); Ix = p("I_bx"); Iy = p("I_by");
    auto c_of = [](double mm, double f) { return mm * std::pow(2 * kPi * f, 2); };
    auto k_of = [](double mm, double c, double z) { return 2 * z * std::sqrt(c * mm); };
    cbx = cbz = c_of(m, p("f_xz")); cby = c_of(m, p("f_y"));
    cbg = cbp = c_of(Ix, p("f_gp")); cbt = c_of(Iy, p("f_theta"));
    kbx = kbz = k_of(m, cbx, p("zeta_xz")); kby = k_of(m, cby, p("zeta_y"));
    kbg = kbp = k_of(Ix, cbg, p("zeta_gp")); kbt = k_of(Iy, cbt, p("zeta_theta"));
    // Residual springs (5.30-5.32) with the lever arms (R0z, R0y) of our attachment point.
    crx = 1 / (1 / p("c_cx") - 1 / cbx - R0z * R0z / cbt - R0y * R0y / cbp);
    crp = 1 / (1 / p("c_cpsi") - 1 / cbp);
    crs = p("c_rs"); p_cy = p("c_y");
    Cau << 1 / cby + R0z * R0z / cbg, R0y * R0z / cbg, R0y * R0z / cbg, 1 / cbz + R0y * R0y / cbg;
    Cau += Eigen::Vector2d(sg, cg) * Eigen::Vector2d(sg, cg).transpose() / crs;  // road spring along z
    for (double F : {0.0, 3 * p("load")}) {
      Eigen::Matrix2d Jr; Jr << 1 / p_cy, 0, 0, dRhoTot(F); Jr -= Cau;
      if (Jr.determinant() <= 0 || Jr(0, 0) <= 0)
        throw std::runtime_error("ring stiffer than the total tyre: no positive residual (a,u) compliance");
    }
    cry = 1 / (1 / p_cy - Cau(0, 0));  // the axial diagonal, reported as c_ry (5.31)
    if (crx <= 0 || crp <= 0) throw std::runtime_error("ring stiffer than the total tyre: no positive residual stiffness");
    // Contact length (M§5) at the static load, camber growth, drum curvature (README).
    double Fz = p("load");
    double a_flat = p("q_a1") * Fz + p("q_a2") * std::sqrt(Fz);
    double Rd = p("drum_radius");
    double drum_factor = Rd > 0 ? std::sqrt(Rd / (R0 + Rd)) : 1.0;
    a = a_flat * (1 + p("q_ag1") * std::fabs(g) + p("q_ag2") * g * g) * drum_factor;
    sigma = std::max(a, 0.005);  // (5.58) with adhesion fraction m = 1 (small slip)
    ls = p("p_ls") * 2 * a; tp = p("trail") * a;
    // Effective rolling radius (M§4) at the static load; the spin is prescribed: Omega = V/r_e.
    double Cz = std::sqrt(std::pow(p("c_z0"), 2) + 4 * p("c_z1") * p("Fz0"));
    double rhoF = RhoTot(Fz) * Cz / p("Fz0");
    re = R0z - (p("Fz0") / Cz) * (p("DREFF") * std::atan(p("BREFF") * rhoF) + p("FREFF") * rhoF);
    Omega = V / re;
    push_at_centre = p("obstacle_at_centre") > 0.5;
    if (hub) {
      coupled = p("hub_coupled") > 0.5;
      mh = p("hub_mass"); kh = mh * std::pow(2 * kPi * p("hub_f"), 2);
      ch = 2 * p("hub_zeta") * std::sqrt(kh * mh);
    }
  }

  void BuildRoad(double T) {
    Tandem td{p("drum_radius"), p("cleat_height"), p("cleat_length"), p("p_ae") * p("R0"),
              p("p_be") * p("R0"), p("c_e"), ls};
    double far = 10.0;  // cleat far away: the static tandem values
    double Zf0 = td.Z(ls / 2, far), Zr0 = td.Z(-ls / 2, far);
    size_t n = (size_t)(T / road.dt) + 2;
    road.w.assign(n, 0); road.s.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
      double s_c = p("lead_in") - V * i * road.dt;  // drum surface moves backward (-x)
      if (std::fabs(s_c) > ls / 2 + 0.15 + p("cleat_length")) continue;  // cleat out of reach
      double Zf = td.Z(ls / 2, s_c), Zr = td.Z(-ls / 2, s_c);
      road.w[i] = 0.5 * (Zf + Zr) - 0.5 * (Zf0 + Zr0);
      road.s[i] = ((Zf - Zr) - (Zf0 - Zr0)) / ls;
    }
    use_road = true;
  }

  struct Out { Vector3d Fhub_W, Mhub_W; double Fn; Vector3d pc; };

  void Deriv(double t, const Vec& y, Vec& dy, Out* out = nullptr) const {
    dy.setZero();
    Vector3d D = y[0] * ex + y[1] * ea + y[2] * eu, Dd = y[6] * ex + y[7] * ea + y[8] * eu;
    Vector3d phin = y[3] * ex + y[5] * eu, phind = y[9] * ex + y[11] * eu;
    double xh = (hub && coupled) ? y[15] : 0, xhd = (hub && coupled) ? y[16] : 0;
    Vector3d arm = r_att + phin.cross(r_att);
    Vector3d patt = xh * ex + D + arm, pattd = xhd * ex + Dd + phind.cross(r_att);
    // Effective road (M§6): plane through (0, 0, -Ha + dw) with slope s.
    double dw = 0, s = 0, dwd = 0, sd = 0;
    if (use_road) road.Eval(t, dw, s, dwd, sd);
    double beta = std::atan(s), betad = sd / (1 + s * s);
    double zr = -(Ha - load_rate * t) + dw, zrd = load_rate + dwd;
    Vector3d tv(std::cos(beta), 0, std::sin(beta)), nv(-std::sin(beta), 0, std::cos(beta));
    double kap = y[12], alp = y[13];
    // Contact forces on the massless contact body as a function of its position pcv.
    struct CF { Vector3d G; Matrix3d Jres; Vector3d gn; double Fn, Fsx, Fsy, Cx, Ca, pen; Slip sl; };
    auto contact = [&](const Vector3d& pcv) {
      CF c; Vector3d Fb; Matrix3d K; Residual(pcv - patt, Fb, K);
      Vector3d Fres = -Fb;  // on the contact body
      c.Jres = -K;
      c.pen = pcv.x() * std::sin(beta) + (zr - pcv.z()) * std::cos(beta);
      c.Fn = c.pen > 0 ? crs * c.pen : 0;  // road spring (5.40)
      c.sl = SlipModel(mf, c.Fn, g);
      double Fyg = lag ? y[14] : (thrust ? c.sl.Fy0 : 0);
      if (c.Fn <= 0) Fyg = 0;
      c.Cx = c.sl.Kx; c.Ca = -c.sl.Ky;  // both > 0
      c.Fsx = c.Cx * kap; c.Fsy = c.Ca * alp + Fyg;  // linearised MF at the filtered slip (5.49-5.57)
      // d(slip forces)/dFn by a difference of the closed-form MF.
      Slip s2 = SlipModel(mf, c.Fn + 1e-3, g);
      double dFsx = (s2.Kx - c.sl.Kx) / 1e-3 * kap;
      double dFsy = (-(s2.Ky - c.sl.Ky)) / 1e-3 * alp + ((!lag && thrust) ? (s2.Fy0 - c.sl.Fy0) / 1e-3 : 0);
      c.gn = nv + dFsx * tv + dFsy * ey;
      c.G = Fres + c.Fn * nv + c.Fsx * tv + c.Fsy * ey;
      return c;
    };
    // Newton on the force balance of the contact body (massless, see README).
    Vector3d pcv = pc; CF c = contact(pcv);
    for (int it = 0; it < 50; ++it) {
      Matrix3d J = c.Jres; if (c.pen > 0) J -= crs * c.gn * nv.transpose();
      Vector3d step = J.fullPivLu().solve(c.G);
      pcv -= step; c = contact(pcv);
      if (step.norm() < 1e-14 || c.G.norm() < 1e-12 * (1e3 + Fau.norm() + c.Fn)) break;
      if (it == 49 && c.G.norm() > 1e-9 * (1e3 + Fau.norm() + c.Fn))
        throw std::runtime_error("contact Newton did not converge");
    }
    pc = pcv;
    // Slip velocities (5.41-5.47): tread velocity minus drum-surface velocity (-V e_x),
    // in the effective road plane. The tread flows back at (Omega + theta') r_e along the
    // heading of the contact body, turned by belt yaw psi_b and residual yaw psi_rc.
    double Mz = -tp * c.Ca * alp;          // aligning moment of the slip force (trail behind)
    double psi_rc = Mz / crp;              // (5.28, 5.32, 5.36) massless yaw of the contact body
    double roll = (Omega + y[10]) * re;
    Vector3d heading = ex + y[5] * ea + psi_rc * ey;  // belt yaw about e_u, residual yaw about z
    Vector3d vflow = -roll * heading + V * ex;        // tread flow + drum-surface motion
    double cxs = tv.dot(vflow), cys = ey.dot(vflow);
    double Vabs = std::fabs(V);
    // d/dt of the balance G = 0 gives the contact-body velocity (linear 3x3 system).
    Matrix3d A = c.Jres; if (c.pen > 0) A -= crs * c.gn * nv.transpose();
    A -= (c.Cx / sigma) * tv * tv.transpose() + (c.Ca / sigma) * ey * ey.transpose();
    Vector3d rhs = c.Jres * pattd + (c.Cx / sigma) * tv * (cxs + Vabs * kap) +
                   (c.Ca / sigma) * ey * (cys + Vabs * alp);
    if (c.pen > 0) {
      double dpen_dt = zrd * std::cos(beta) + (pcv.x() * std::cos(beta) - (zr - pcv.z()) * std::sin(beta)) * betad;
      rhs -= crs * dpen_dt * c.gn;
      rhs -= (-c.Fn * tv + c.Fsx * nv) * betad;  // rotation of n and t with beta
    }
    double Fgd = 0;
    if (lag) { Fgd = (Vabs / sigma) * ((thrust && c.Fn > 0 ? c.sl.Fy0 : 0) - y[14]); if (c.Fn > 0) rhs -= ey * Fgd; }
    Vector3d pcd = A.fullPivLu().solve(rhs);
    double Vsx = tv.dot(pcd) + cxs, Vsy = ey.dot(pcd) + cys;
    dy[12] = (-Vsx - Vabs * kap) / sigma;  // (5.56)
    dy[13] = (-Vsy - Vabs * alp) / sigma;  // (5.57) with alpha' = -alpha_iso'
    dy[14] = Fgd;
    // Rigid ring (5.12-5.19) in the non-rotating axle frame; spin Omega about e_a.
    double x = y[0], av = y[1], u = y[2], ga = y[3], th = y[4], ps = y[5];
    double xd = y[6], ad = y[7], ud = y[8], gad = y[9], thd = y[10], psd = y[11];
    double Fsx = -cbx * x - kbx * (xd - Omega * u);        // (5.12)
    double Fsa = -cby * av - kby * ad;                      // (5.13)
    double Fsu = -cbz * u - kbz * (ud + Omega * x);        // (5.14)
    double Msx = -cbg * ga - kbg * (gad - Omega * ps);     // (5.15)
    double Msa = -cbt * th - kbt * thd;                     // (5.16)
    double Msu = -cbp * ps - kbp * (psd + Omega * ga);     // (5.17)
    Vector3d Froad = c.Fn * nv + c.Fsx * tv + c.Fsy * ey;  // = force on belt through the springs
    Vector3d Fmoment = Froad;
    if (push_at_centre) Fmoment.x() -= c.Fn * nv.x();  // the normal force's x part through the centre
    Vector3d Mroad = arm.cross(Fmoment) + (c.Fn > 0 ? Mz : 0.0) * ez;
    double xhdd = 0;
    if (hub) xhdd = (-kh * y[15] - ch * y[16] - Fsx) / mh;  // belt pulls the hub by -Fsx
    for (int i = 0; i < 6; ++i) dy[i] = y[i + 6];
    dy[6] = (Fsx + Froad.dot(ex)) / m - (coupled ? xhdd : 0);
    dy[7] = (Fsa + Froad.dot(ea)) / m;
    dy[8] = (Fsu + Froad.dot(eu)) / m;
    dy[9] = (Msx + Mroad.dot(ex) + Iy * Omega * psd) / Ix;   // gyroscopic (5.18)
    dy[10] = (Msa + Mroad.dot(ea)) / Iy;
    dy[11] = (Msu + Mroad.dot(eu) - Iy * Omega * gad) / Ix;  // gyroscopic (5.19)
    if (hub) { dy[15] = y[16]; dy[16] = xhdd; }
    if (out) {
      // Force of the tyre on the hub = road force on the tyre at steady state; W axes.
      out->Fhub_W = -(Fsx * ex + Fsa * ea + Fsu * eu);
      if (hub && !coupled) out->Fhub_W.x() = kh * y[15] + ch * y[16];  // load cell in the mount
      out->Mhub_W = -(Msx * ex + Msa * ea + Msu * eu);  // sidewall moments on the rim, about the axle
      out->Fn = c.Fn; out->pc = pcv;
    }
  }

  Vector3d Hub(double t, const Vec& y, Vector3d* Mom = nullptr) const {
    Vec dy; Out o; Deriv(t, y, dy, &o); if (Mom) *Mom = o.Mhub_W; return o.Fhub_W;
  }

  // Rolling steady state with Fz = load: Newton on (positions, slips, Ha) with rates zero.
  Vec Equilibrium() {
    std::vector<int> idx = {0, 1, 2, 3, 4, 5, 12, 13};
    if (lag) idx.push_back(14);
    if (hub) idx.push_back(15);
    int n = idx.size() + 1;
    Vec y = Vec::Zero();
    double cg = std::cos(g);
    Ha = R0z * cg - R0y * std::sin(g) - RhoTot(p("load")) * 0.9;  // first touch minus a guess
    pc = Vector3d(r_att.x(), r_att.y(), -Ha); Fau.setZero();
    auto resid = [&](const Eigen::VectorXd& z) {
      Vec yy = Vec::Zero();
      for (size_t i = 0; i < idx.size(); ++i) yy[idx[i]] = z[i];
      Ha = z[n - 1];
      Vec dy; Out o; Deriv(0, yy, dy, &o);
      Eigen::VectorXd r(n);  // scaled to newtons / newton-metres
      for (size_t i = 0; i < idx.size(); ++i) {
        int k = idx[i];
        if (k < 3) r[i] = m * dy[k + 6];
        else if (k < 6) r[i] = (k == 4 ? Iy : Ix) * dy[k + 6] / 0.3;
        else if (k == 15) r[i] = mh * dy[16];
        else r[i] = (k == 14 ? 1.0 : 1e4) * dy[k] * sigma / std::max(std::fabs(V), 1e-3);
      }
      r[n - 1] = o.Fhub_W.z() - p("load");
      return r;
    };
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n); z[n - 1] = Ha;
    Vector3d pc_keep = pc; Eigen::Vector2d F_keep = Fau;
    for (int it = 0; it < 100; ++it) {
      Eigen::VectorXd r = resid(z);
      pc_keep = pc; F_keep = Fau;
      if (r.norm() < 1e-8) break;
      Eigen::MatrixXd J(n, n);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd z2 = z; double h = 1e-7 * std::max(1e-3, std::fabs(z[j])); z2[j] += h;
        J.col(j) = (resid(z2) - r) / h;
        pc = pc_keep; Fau = F_keep;
      }
      Eigen::VectorXd dz = J.fullPivLu().solve(r);
      double lam = 1;  // backtracking: the first steps at large camber overshoot
      for (int ls_it = 0; ls_it < 30; ++ls_it, lam *= 0.5) {
        bool ok = true; Eigen::VectorXd r2;
        try { r2 = resid(z - lam * dz); } catch (const std::exception&) { ok = false; }
        if (ok && r2.allFinite() && r2.norm() < r.norm()) break;
        pc = pc_keep; Fau = F_keep;
      }
      z -= lam * dz;
      if ((lam * dz).norm() < 1e-15) break;
    }
    if (resid(z).norm() > 1e-6) throw std::runtime_error("rolling equilibrium not found");
    resid(z);
    for (size_t i = 0; i < idx.size(); ++i) y[idx[i]] = z[i];
    Ha = z[n - 1];
    return y;
  }
};

static void RK4(const Model& M, double t, Vec& y, double h) {
  Vec k1, k2, k3, k4;
  M.Deriv(t, y, k1); M.Deriv(t + h / 2, y + h / 2 * k1, k2);
  M.Deriv(t + h / 2, y + h / 2 * k2, k3); M.Deriv(t + h, y + h * k3, k4);
  y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

struct RunResult { std::vector<double> t, fx, fy, fz, mx, my, mz; double Ha; Vector3d F0; };

// One drum run: equilibrium, then RK4 with output every 1/fs (noise-free).
static RunResult SimulateRun(const Params& P, double camber_deg, double speed_kmh, bool hub,
                             Model* keep = nullptr) {
  Model M; M.P = P;
  M.Setup(camber_deg * kPi / 180, speed_kmh / 3.6, hub);
  double T = P.at("duration").value, fs = P.at("fs").value, dt = P.at("dt").value;
  M.use_road = false;
  Vec y = M.Equilibrium();
  M.BuildRoad(T + 0.01);
  RunResult R; R.Ha = M.Ha; R.F0 = M.Hub(0, y);
  int sub = (int)std::lround(1.0 / (fs * dt));
  double h = 1.0 / (fs * sub);
  int N = (int)std::lround(T * fs);
  double t = 0;
  for (int k = 0; k <= N; ++k) {
    Vector3d Mo, F = M.Hub(t, y, &Mo);
    R.t.push_back(k / fs); R.fx.push_back(F.x()); R.fy.push_back(F.y()); R.fz.push_back(F.z());
    R.mx.push_back(Mo.x()); R.my.push_back(Mo.y()); R.mz.push_back(Mo.z());
    if (k == N) break;
    for (int j = 0; j < sub; ++j) { RK4(M, t, y, h); t += h; }
    t = (k + 1) / fs;
  }
  if (keep) *keep = M;
  return R;
}

// ---------------------------------------------------------------------------
// Output files: campaign.yaml, drum/*.csv, base.tir, truth.json (INTERFACES.md).
// ---------------------------------------------------------------------------
static std::string Num(double v) { std::ostringstream o; o.precision(10); o << v; return o.str(); }

static void WriteTir(const std::string& path, const Params& P, int seed) {
  auto p = [&](const char* n) { return P.at(n).value; };
  double R0 = p("R0"), Fz0 = p("Fz0"), W = p("width");
  double Cz = std::sqrt(std::pow(p("c_z0"), 2) + 4 * p("c_z1") * Fz0);
  double QFZ2 = p("c_z1") * R0 * R0 / Fz0;
  double QRA2 = p("q_a1") * Cz, QRA1 = p("q_a2") / std::sqrt(R0 / Cz);
  double QRB2 = p("q_b1") * Cz * R0 / W, QRB1 = p("q_b2") * std::cbrt(Cz * R0) / W;
  double e = p("wrong_start");
  std::ofstream f(path);
  auto kv = [&](const char* k, double v, const char* c = "") {
    char buf[200]; std::snprintf(buf, sizeof buf, "%-25s= %-16s", k, Num(v).c_str());
    f << buf << (c[0] ? std::string("$ ") + c : "") << "\n";
  };
  f << "[MDI_HEADER]\nFILE_TYPE                ='tir'\nFILE_VERSION             = 3.0\n"
       "FILE_FORMAT              ='ASCII'\n"
       "$ Written by tests/independent/drum_sim (seed " << seed << "): static contact at the planted\n"
       "$ truth, rigid-ring values DELIBERATELY WRONG by +-" << e * 100 << " % (the fit must move them).\n"
       "[UNITS]\nLENGTH                   ='meter'\nFORCE                    ='newton'\n"
       "ANGLE                    ='radian'\nMASS                     ='kg'\nTIME                     ='second'\n"
       "[MODEL]\nFITTYP                   = 61\nTYRESIDE                 ='LEFT'\n";
  f << "[DIMENSION]\n";
  kv("UNLOADED_RADIUS", R0); kv("WIDTH", W); kv("ASPECT_RATIO", 0.7); kv("RIM_RADIUS", 0.2159);
  kv("RIM_WIDTH", 0.0889);
  kv("MC_CONTOUR_A", p("b_s") / W, "axial semi-axis b_s / WIDTH");
  kv("MC_CONTOUR_B", p("c_s") / W, "radial semi-axis c_s / WIDTH");
  f << "[VERTICAL]\n";
  kv("FNOMIN", Fz0); kv("VERTICAL_STIFFNESS", Cz, "tangent at FNOMIN of 1.5 N/mm^2 rho^2 + 163 N/mm rho");
  kv("VERTICAL_DAMPING", 50); kv("Q_FZ2", QFZ2); kv("Q_FZ3", 0); kv("Q_V1", 0); kv("Q_V2", 0);
  kv("Q_FCX", 0); kv("Q_FCY", 0); kv("Q_RE0", 1.0);
  kv("BREFF", p("BREFF")); kv("DREFF", p("DREFF")); kv("FREFF", p("FREFF"));
  f << "[STRUCTURAL]\n";
  kv("LONGITUDINAL_STIFFNESS", p("c_cx")); kv("LATERAL_STIFFNESS", p("c_y"));
  kv("YAW_STIFFNESS", p("c_cpsi"));
  kv("FREQ_LONG", p("f_xz") * (1 + e), "WRONG start"); kv("FREQ_LAT", p("f_y") * (1 - e), "WRONG start");
  kv("FREQ_YAW", p("f_gp") * (1 + e), "WRONG start"); kv("FREQ_WINDUP", p("f_theta") * (1 - e), "WRONG start");
  kv("DAMP_LONG", p("zeta_xz") * (1 - e), "WRONG start"); kv("DAMP_LAT", p("zeta_y") * (1 + e), "WRONG start");
  kv("DAMP_YAW", p("zeta_gp") * (1 - e), "WRONG start");
  kv("DAMP_WINDUP", p("zeta_theta") * (1 + e), "WRONG start");
  kv("DAMP_RESIDUAL", 0); kv("DAMP_VLOW", 0); kv("Q_BVX", p("q_bv")); kv("Q_BVT", p("q_bvt"));
  kv("PCFX1", 0); kv("PCFX2", 0); kv("PCFX3", 0); kv("PCFY1", 0); kv("PCFY2", 0); kv("PCFY3", 0);
  kv("PCMZ1", 0);
  f << "[INERTIA]\n";
  kv("MASS", 9.0); kv("IXX", 0.25); kv("IYY", 0.45);
  kv("BELT_MASS", p("m_b") * (1 + e), "WRONG start"); kv("BELT_IXX", p("I_bx") * (1 - e), "WRONG start");
  kv("BELT_IYY", p("I_by") * (1 + e), "WRONG start"); kv("GRAVITY", -9.81);
  f << "[CONTACT_PATCH]\n";
  kv("Q_RA1", QRA1); kv("Q_RA2", QRA2); kv("Q_RB1", QRB1); kv("Q_RB2", QRB2);
  kv("ELLIPS_SHIFT", p("p_ls")); kv("ELLIPS_LENGTH", p("p_ae")); kv("ELLIPS_HEIGHT", p("p_be"));
  kv("ELLIPS_ORDER", p("c_e")); kv("ELLIPS_MAX_STEP", 0.025); kv("ELLIPS_NWIDTH", 1); kv("ELLIPS_NLENGTH", 2);
  f << "[LONGITUDINAL_COEFFICIENTS]\n";
  for (const char* k : {"PCX1", "PDX1", "PDX2"}) kv(k, p(k));
  kv("PDX3", 0); kv("PEX1", 0); kv("PEX2", 0); kv("PEX3", 0); kv("PEX4", 0);
  for (const char* k : {"PKX1", "PKX2", "PKX3"}) kv(k, p(k));
  kv("PHX1", 0); kv("PHX2", 0); kv("PVX1", 0); kv("PVX2", 0);
  f << "[LATERAL_COEFFICIENTS]\n";
  for (const char* k : {"PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2"}) kv(k, p(k));
  kv("PEY3", 0); kv("PEY4", 0); kv("PEY5", 0);
  kv("PKY1", p("PKY1")); kv("PKY2", p("PKY2")); kv("PKY3", 0); kv("PKY4", p("PKY4")); kv("PKY5", 0);
  kv("PKY6", p("PKY6")); kv("PKY7", p("PKY7"));
  kv("PHY1", 0); kv("PHY2", 0); kv("PVY1", 0); kv("PVY2", 0); kv("PVY3", 0); kv("PVY4", 0);
  kv("PTY1", p("PTY1")); kv("PTY2", p("PTY2"));
  f << "[SCALING_COEFFICIENTS]\n";
  for (const char* k : {"LFZO", "LCX", "LMUX", "LEX", "LKX", "LCY", "LMUY", "LEY", "LKY", "LKYC"}) kv(k, 1);
  f << "[MC_EXTENSIONS]\n$ fit.json names; SI units\n";
  for (const char* k : {"c_z0", "c_z1", "c_y", "b_s", "c_s", "q_ag1", "q_ag2", "p_tyg"}) kv(k, p(k));
}

static void Usage() {
  std::cerr << "usage: drum_sim --out DIR [--seed N] [--noise N] [--hub-mode] [--set NAME=VALUE ...]\n"
               "                [--cambers 0,5,10,15,30,40] [--speeds 30,50,70] [--moments]\n"
               "       drum_sim --selfcheck\n"
               "Writes DIR/campaign.yaml, DIR/drum/*.csv, DIR/base.tir, DIR/truth.json.\n"
               "NAME is any truth or option key of truth.json (SI units, Hz for f_*).\n";
}

static std::vector<double> ParseList(const std::string& s) {
  std::vector<double> v; std::stringstream ss(s); std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::stod(tok));
  return v;
}

int SelfCheck(const Params& P);

int main(int argc, char** argv) {
  Params P = DefaultParams();
  std::string out; int seed = 1; double noise = 3.0, mnoise = 0.3; bool hub = false, selfcheck = false, moments = false;
  std::vector<double> cambers = {0, 5, 10, 15, 30, 40}, speeds = {30, 50, 70};
  try {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      auto next = [&]() { if (i + 1 >= argc) throw std::runtime_error(a + " needs a value"); return std::string(argv[++i]); };
      if (a == "--out") out = next();
      else if (a == "--seed") seed = std::stoi(next());
      else if (a == "--noise") noise = std::stod(next());
      else if (a == "--hub-mode") hub = true;
      else if (a == "--moments") moments = true;
      else if (a == "--cambers") cambers = ParseList(next());
      else if (a == "--speeds") speeds = ParseList(next());
      else if (a == "--selfcheck") selfcheck = true;
      else if (a == "--set") {
        std::string kv = next(); auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::runtime_error("--set needs NAME=VALUE");
        std::string k = kv.substr(0, eq);
        if (!P.count(k)) throw std::runtime_error("--set: unknown name '" + k + "'");
        P[k].value = std::stod(kv.substr(eq + 1));
      } else if (a == "-h" || a == "--help") { Usage(); return 0; }
      else throw std::runtime_error("unknown option " + a);
    }
    if (selfcheck) return SelfCheck(P);
    if (out.empty()) { Usage(); return 1; }
    if (std::system(("mkdir -p '" + out + "/drum'").c_str()) != 0) throw std::runtime_error("cannot create " + out);

    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::ofstream yaml(out + "/campaign.yaml");
    yaml << "# Independent synthetic drum campaign written by tests/independent/drum_sim (seed " << seed
         << ", noise " << noise << " N" << (hub ? ", hub mode" : "") << ").\n# Truth in truth.json.\n"
         << "tire:\n  name: independent drum_sim 120/70ZR17 front (seed " << seed << ")\n"
         << "  unloaded_radius: " << Num(P["R0"].value) << " m\n  width: " << Num(P["width"].value) << " m\n"
         << "  pressure: 250 kPa\n  nominal_load: " << Num(P["Fz0"].value) << " N\n"
         << "  base_property_file: base.tir\nexperiments:\n";
    std::ostringstream runs_json;
    bool first = true;
    for (double gdeg : cambers) for (double v : speeds) {
      std::string id = "drum_" + Num(gdeg) + "_" + Num(v);
      Model M;
      RunResult R = SimulateRun(P, gdeg, v, hub, &M);
      std::ofstream csv(out + "/drum/" + id + ".csv");
      csv << "t[s],fx[N],fy[N],fz[N]" << (moments ? ",mx[Nm],my[Nm],mz[Nm]" : "") << "\n"; csv.precision(12);
      mnoise = noise * 0.1;  // 0.1 m lever: 3 N -> 0.3 N m
      for (size_t k = 0; k < R.t.size(); ++k) {
        csv << R.t[k] << "," << R.fx[k] + noise * gauss(rng) << "," << R.fy[k] + noise * gauss(rng) << ","
            << R.fz[k] + noise * gauss(rng);
        if (moments)
          csv << "," << R.mx[k] + mnoise * gauss(rng) << "," << R.my[k] + mnoise * gauss(rng) << ","
              << R.mz[k] + mnoise * gauss(rng);
        csv << "\n";
      }
      yaml << "  - id: " << id << "\n    type: drum_cleat\n    load: " << Num(P["load"].value) << " N\n"
           << "    camber: " << Num(gdeg) << " deg\n    speed: " << Num(v) << " km/h\n"
           << "    drum_radius: " << Num(P["drum_radius"].value) << " m\n"
           << "    cleat: {height: " << Num(P["cleat_height"].value * 1000) << " mm, length: "
           << Num(P["cleat_length"].value * 1000) << " mm}\n    data: drum/" << id << ".csv\n";
      runs_json << (first ? "" : ",\n") << "    {\"id\": \"" << id << "\", \"camber_deg\": " << Num(gdeg)
                << ", \"speed_kmh\": " << Num(v) << ", \"axle_height_m\": " << Num(R.Ha)
                << ", \"static_fx_N\": " << Num(R.F0.x()) << ", \"static_fy_N\": " << Num(R.F0.y())
                << ", \"static_fz_N\": " << Num(R.F0.z()) << ", \"a_drum_m\": " << Num(M.a)
                << ", \"sigma_c_m\": " << Num(M.sigma) << ", \"ls_m\": " << Num(M.ls)
                << ", \"R0y_m\": " << Num(M.R0y) << ", \"R0z_m\": " << Num(M.R0z) << ", \"r_e_m\": " << Num(M.re)
                << ", \"c_rx_N_per_m\": " << Num(M.crx) << ", \"c_ry_N_per_m\": " << Num(M.cry)
                << ", \"c_rpsi_Nm_per_rad\": " << Num(M.crp)
                << ", \"cleat_centre_under_axle_s\": " << Num(P["lead_in"].value / (v / 3.6)) << "}";
      first = false;
      std::cerr << "drum_sim: " << id << " written (axle height " << R.Ha * 1000 << " mm, static fy "
                << R.F0.y() << " N)\n";
    }
    WriteTir(out + "/base.tir", P, seed);
    std::ofstream js(out + "/truth.json");
    js << "{\n  \"generator\": \"tests/independent/drum_sim (independent of mcswift sources)\",\n"
       << "  \"seed\": " << seed << ",\n  \"extensions\": [\"elliptic_contour\", \"cambered_carcass\""
       << (P["q_ag1"].value != 0 || P["q_ag2"].value != 0 ? ", \"camber_contact_length\"" : "") << "],\n"
       << "  \"artefacts\": [" << (hub ? "\"rig_resonance\"" : "") << "],\n"
       << "  \"noise\": {\"fx_N\": " << noise << ", \"fy_N\": " << noise << ", \"fz_N\": " << noise << (moments ? ", \"m_Nm\": " + Num(noise * 0.1) : std::string()) << "},\n"
       << "  \"hub_mode\": " << (hub ? "true" : "false") << ",\n  \"parameters\": {\n";
    first = true;
    for (auto& kv : P) {
      js << (first ? "" : ",\n") << "    \"" << kv.first << "\": {\"value\": " << Num(kv.second.value)
         << ", \"unit\": \"" << kv.second.unit << "\"" << (kv.second.what[0] ? std::string(", \"note\": \"") + kv.second.what + "\"" : "") << "}";
      first = false;
    }
    double e = P["wrong_start"].value;
    js << "\n  },\n  \"base_tir_ring_start\": {\"f_xz\": " << Num(P["f_xz"].value * (1 + e)) << ", \"f_y\": "
       << Num(P["f_y"].value * (1 - e)) << ", \"f_gp\": " << Num(P["f_gp"].value * (1 + e)) << ", \"f_theta\": "
       << Num(P["f_theta"].value * (1 - e)) << ", \"zeta_xz\": " << Num(P["zeta_xz"].value * (1 - e))
       << ", \"zeta_y\": " << Num(P["zeta_y"].value * (1 + e)) << ", \"zeta_gp\": " << Num(P["zeta_gp"].value * (1 - e))
       << ", \"zeta_theta\": " << Num(P["zeta_theta"].value * (1 + e)) << ", \"m_b\": " << Num(P["m_b"].value * (1 + e))
       << ", \"I_bx\": " << Num(P["I_bx"].value * (1 - e)) << ", \"I_by\": " << Num(P["I_by"].value * (1 + e)) << "},\n"
       << "  \"runs\": [\n" << runs_json.str() << "\n  ]\n}\n";
    std::cerr << "drum_sim: campaign written to " << out << "/campaign.yaml (truth in truth.json)\n";
  } catch (const std::exception& ex) {
    std::cerr << "drum_sim: error: " << ex.what() << "\n";
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------------------
// Self-checks (results quoted in README.md).
// ---------------------------------------------------------------------------
int SelfCheck(const Params& P0) {
  int fails = 0;
  auto report = [&](const char* what, double got, double want, double tol) {
    bool ok = std::fabs(got - want) <= tol;
    std::printf("%-62s got %-14.6g want %-14.6g %s\n", what, got, want, ok ? "ok" : "FAIL");
    if (!ok) ++fails;
  };
  // 1. Ring without contact, undamped, spinning: energy conserved; Omega = 0: frequencies.
  {
    Params P = P0;
    for (const char* z : {"zeta_xz", "zeta_y", "zeta_gp", "zeta_theta"}) P[z].value = 0;
    Model M; M.P = P; M.Setup(30 * kPi / 180, 70 / 3.6, false);
    M.Ha = 1.0;  // road far below: no contact
    Vec y = Vec::Zero(); y[0] = 1e-3; y[1] = 2e-3; y[2] = -1e-3; y[3] = 0.01; y[4] = 0.005; y[5] = -0.01;
    auto energy = [&](const Vec& s) {
      return 0.5 * M.m * (s[6] * s[6] + s[7] * s[7] + s[8] * s[8]) + 0.5 * M.Ix * (s[9] * s[9] + s[11] * s[11]) +
             0.5 * M.Iy * s[10] * s[10] + 0.5 * (M.cbx * s[0] * s[0] + M.cby * s[1] * s[1] + M.cbz * s[2] * s[2] +
             M.cbg * s[3] * s[3] + M.cbt * s[4] * s[4] + M.cbp * s[5] * s[5]);
    };
    double E0 = energy(y), Emax = 0;
    for (int k = 0; k < 20000; ++k) { RK4(M, k * 1e-5, y, 1e-5); Emax = std::max(Emax, std::fabs(energy(y) - E0) / E0); }
    report("1a undamped ring, 70 km/h, 0.2 s: max |dE/E|", Emax, 0, 1e-6);
    M.Setup(0, 0, false); M.Omega = 0; M.Ha = 1.0;
    const char* names[] = {"f_xz", "f_y", "f_xz", "f_gp", "f_theta", "f_gp"};
    for (int d = 0; d < 6; ++d) {
      Vec s = Vec::Zero(); s[d] = 1e-3;
      int crossings = 0; double t_first = -1, t_last = 0, prev = s[d];
      for (int k = 1; k <= 50000; ++k) {
        RK4(M, 0, s, 1e-5);
        if ((prev > 0) != (s[d] > 0)) {
          double tc = (k - 1) * 1e-5 + 1e-5 * prev / (prev - s[d]);
          if (t_first < 0) t_first = tc; else { t_last = tc; } ++crossings;
        }
        prev = s[d];
      }
      double f = (crossings - 1) / (2 * (t_last - t_first));
      char buf[100]; std::snprintf(buf, sizeof buf, "1b free ring DOF %d frequency (Hz)", d);
      report(buf, f, P.at(names[d]).value, 1e-3 * P.at(names[d]).value);
    }
  }
  // 2. Standstill loading along the road normal (case Z) at camber: Fz(delta), Fy(delta).
  for (int stiff = 1; stiff >= 0; --stiff) for (double gdeg : {0.0, 15.0, 30.0, 40.0}) {
    Params P = P0;
    Model M; M.P = P; M.Setup(gdeg * kPi / 180, 0.0, false);
    M.thrust = false;                    // no camber thrust at standstill
    if (stiff) M.sigma *= 1e-4;          // contact patch elements 1e4 x stiffer: contact stuck
    double g = M.g, h0 = M.R0z * std::cos(g) - M.R0y * std::sin(g);
    M.Ha = h0; M.load_rate = 0.01;       // 10 mm/s from first touch
    M.pc = M.r_att; M.Fau.setZero();
    Vec y = Vec::Zero(); double t = 0, h = 2e-5;
    double target = M.RhoTot(P0.at("load").value) / std::cos(g);  // about nominal load
    std::vector<double> dl, fz, fy;
    while (t < target / 0.01 + 0.1) {
      Vector3d F = M.Hub(t, y); dl.push_back(0.01 * t); fz.push_back(F.z()); fy.push_back(F.y());
      for (int j = 0; j < 5; ++j) { RK4(M, t, y, h); t += h; }
    }
    // case Z of M§3 with the total springs: Fz = F_r(d cg) cg + c_y d sg^2, Fy = -F_r sg + c_y d sg cg
    auto Fr = [&](double r) { return P0.at("c_z1").value * r * r + P0.at("c_z0").value * r; };
    double cg = std::cos(g), sg = std::sin(g), cy = P0.at("c_y").value;
    size_t i = (size_t)(0.8 * dl.size());
    double d = dl[i];
    double Fz_a = Fr(d * cg) * cg + cy * d * sg * sg, Fy_a = -Fr(d * cg) * sg + cy * d * sg * cg;
    double kz_a = (2 * P0.at("c_z1").value * d * cg + P0.at("c_z0").value) * cg * cg + cy * sg * sg;
    double kz = (fz[i + 50] - fz[i - 50]) / (dl[i + 50] - dl[i - 50]);
    char b1[120], b2[120], b3[120];
    std::snprintf(b1, sizeof b1, "2 %s g=%2.0f: Fz at d=%.2f mm (N)", stiff ? "stuck" : "c_cp ", gdeg, d * 1e3);
    std::snprintf(b2, sizeof b2, "2 %s g=%2.0f: dFz/dd (N/mm)", stiff ? "stuck" : "c_cp ", gdeg);
    std::snprintf(b3, sizeof b3, "2 %s g=%2.0f: Fy (N)", stiff ? "stuck" : "c_cp ", gdeg);
    if (stiff) {
      report(b1, fz[i], Fz_a, 0.01 * Fz_a + 1);
      report(b2, kz / 1000, kz_a / 1000, 0.01 * kz_a / 1000);
      report(b3, fy[i], Fy_a, 0.02 * std::fabs(Fy_a) + 1);
    } else {  // information: the contact-patch elements (c_cp = C_F/sigma_c) are in series
      std::printf("%-62s got %-14.6g stuck-contact value %-10.6g (info)\n", b1, fz[i], Fz_a);
      std::printf("%-62s got %-14.6g stuck-contact value %-10.6g (info)\n", b3, fy[i], Fy_a);
    }
  }
  // 3. Rolling equilibrium: Fz = load; camber thrust toward the lean side (Fy < 0 at g > 0).
  for (double gdeg : {0.0, 30.0}) {
    Model M; M.P = P0; M.Setup(gdeg * kPi / 180, 50 / 3.6, false);
    Vec y = M.Equilibrium(); Vector3d F = M.Hub(0, y);
    Slip s = SlipModel(MF(P0), P0.at("load").value, M.g);
    char b[100]; std::snprintf(b, sizeof b, "3 rolling equilibrium g=%2.0f: Fz (N)", gdeg); report(b, F.z(), 1300, 1e-6);
    std::snprintf(b, sizeof b, "3 rolling equilibrium g=%2.0f: Fy = MF camber thrust (N)", gdeg);
    report(b, F.y(), s.Fy0, 0.05 * std::fabs(s.Fy0) + 1);
    Vec dy; M.Deriv(0, y, dy); std::snprintf(b, sizeof b, "3 rolling equilibrium g=%2.0f: |ydot|", gdeg);
    report(b, dy.norm(), 0, 1e-6);
  }
  // 4. Symmetry: no fy at 0 deg camber; 5. step halving.
  {
    RunResult R = SimulateRun(P0, 0, 50, false);
    double m = 0; for (double v : R.fy) m = std::max(m, std::fabs(v));
    report("4 cleat at 0 deg, 50 km/h: max |fy| (N)", m, 0, 1e-6);
    double mz = 0; for (double v : R.fz) mz = std::max(mz, v);
    std::printf("   (peak fz %.1f N, min fz %.1f N)\n", mz, *std::min_element(R.fz.begin(), R.fz.end()));
  }
  for (double gdeg : {0.0, 30.0, 40.0}) for (int hubm = 0; hubm <= 1; ++hubm) {
    Params P = P0; RunResult A = SimulateRun(P, gdeg, 70, hubm);
    P["dt"].value /= 2; RunResult B = SimulateRun(P, gdeg, 70, hubm);
    double d = 0; for (size_t k = 0; k < A.t.size(); ++k)
      d = std::max({d, std::fabs(A.fx[k] - B.fx[k]), std::fabs(A.fy[k] - B.fy[k]), std::fabs(A.fz[k] - B.fz[k])});
    char b[100]; std::snprintf(b, sizeof b, "5 step halving g=%2.0f 70 km/h%s: max |dF| (N)", gdeg, hubm ? " hub" : "");
    report(b, d, 0, 0.3);
  }
  // 6. Information: loaded rolling modes (eigenvalues of the linearised model at the equilibrium).
  for (double gdeg : {0.0, 30.0}) {
    Model M; M.P = P0; M.Setup(gdeg * kPi / 180, 50 / 3.6, false);
    Vec y0 = M.Equilibrium(), d0; M.Deriv(0, y0, d0);
    std::vector<int> act = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
    Eigen::MatrixXd J(act.size(), act.size());
    for (size_t j = 0; j < act.size(); ++j) {
      Vec y = y0; double h = 1e-8; y[act[j]] += h; Vec d; M.Deriv(0, y, d);
      for (size_t i = 0; i < act.size(); ++i) J(i, j) = (d[act[i]] - d0[act[i]]) / h;
    }
    Eigen::EigenSolver<Eigen::MatrixXd> es(J);
    std::printf("6 loaded modes at %2.0f deg, 50 km/h (f Hz / zeta):", gdeg);
    std::vector<std::pair<double, double>> modes;
    for (int i = 0; i < es.eigenvalues().size(); ++i) {
      auto l = es.eigenvalues()[i];
      if (l.imag() > 1) modes.push_back({std::abs(l) / (2 * kPi), -l.real() / std::abs(l)});
    }
    std::sort(modes.begin(), modes.end());
    for (auto& md : modes) std::printf("  %.1f/%.3f", md.first, md.second);
    std::printf("\n");
  }
  std::printf("%s (%d failure%s)\n", fails ? "SELF-CHECK FAILED" : "self-check passed", fails, fails == 1 ? "" : "s");
  return fails ? 1 : 0;
}
