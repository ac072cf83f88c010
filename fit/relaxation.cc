#include "fit/relaxation.h"

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "fit/covariance.h"
#include "fit/relaxation_residuals.h"
#include "fit/static_fit.h"
#include "model/relaxation.h"

namespace mcswift::fit {

namespace {

using model::Idx;
using model::P;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunFit {
  double fy_ss = 0, fy_nl = 0, x0 = 0, sigma = 0;
  double std[4] = {kNaN, kNaN, kNaN, kNaN};
  double rms = kNaN;
  bool identifiable = false;
  std::string why;
};

// Whether a run's fit identifies its sigma_y, and why not.
void Judge(const RelaxationRun& run, RunFit& out) {
  out.identifiable = false;
  out.why.clear();
  if (run.x.back() - out.x0 < 1.5 * out.sigma)
    out.why = "sigma not identifiable: the run ends " + std::to_string(run.x.back() - out.x0) +
              " m after the start of rolling, less than 1.5 sigma_y (" + std::to_string(out.sigma) + " m)";
  else if (!(out.std[3] < 0.3 * out.sigma))
    out.why = "sigma not identifiable: its standard deviation exceeds 30 %";
  else
    out.identifiable = true;
}

RunFit FitRun(const RelaxationRun& run) {
  RunFit out;
  const std::size_t n = run.x.size();
  const double span = run.x.back() - run.x.front();
  if (n < 8 || !(span > 0)) {
    out.why = "sigma not identifiable: too few samples";
    return out;
  }
  // Start: Fy_nl from the first 2 %, Fy_ss from the last 10 % of the travel,
  // x0 at the start, sigma a fifth of the travel.
  double a = 0, b = 0;
  int na = 0, nb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (run.x[i] <= run.x.front() + 0.02 * span) a += run.fy[i], ++na;
    if (run.x[i] >= run.x.back() - 0.1 * span) b += run.fy[i], ++nb;
  }
  double q[4] = {b / nb, a / na, run.x.front(), 0.2 * span};
  ceres::Problem problem;
  problem.AddResidualBlock(RelaxationRunResidual::Create(run), nullptr, q);
  problem.SetParameterLowerBound(q, 2, run.x.front() - 0.1 * span);
  problem.SetParameterUpperBound(q, 2, run.x.back());
  problem.SetParameterLowerBound(q, 3, 1e-4);
  problem.SetParameterUpperBound(q, 3, 10 * span);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.fy_ss = q[0], out.fy_nl = q[1], out.x0 = q[2], out.sigma = q[3];
  out.rms = std::sqrt(2 * summary.final_cost / static_cast<double>(n));
  const std::vector<double> c = summary.IsSolutionUsable() ? BlockCovariance(problem, q, 4) : std::vector<double>{};
  if (!c.empty()) {
    const double s2 = 2 * summary.final_cost / static_cast<double>(n - 4);
    for (int i = 0; i < 4; ++i) out.std[i] = c[i * 5] > 0 ? std::sqrt(c[i * 5] * s2) : kNaN;
  }
  Judge(run, out);
  return out;
}

// ---- plank_unevenness: the runs' exponentials and the plank's disturbance, jointly.

struct PlankJoint {
  PlankProfile profile;
  std::vector<RunFit> runs;  // the runs' estimates beside the disturbance, in the order given
  // The correlation of the runs' sigma_y estimates (in that order): they
  // share the disturbance they were fitted beside.
  Eigen::MatrixXd sigma_corr;
  double bic = std::numeric_limits<double>::infinity();
  bool usable = false;
};

// The stretch of the plank that at least `min_runs` of the runs cross
// (empty, lo >= hi, when they do not overlap that much).
std::pair<double, double> CoveredBy(const std::vector<const RelaxationRun*>& runs, std::size_t min_runs) {
  std::vector<double> starts, ends;
  for (const RelaxationRun* r : runs) starts.push_back(r->x.front()), ends.push_back(r->x.back());
  std::sort(starts.begin(), starts.end());
  std::sort(ends.begin(), ends.end(), std::greater<>());
  return {starts[min_runs - 1], ends[min_runs - 1]};
}

// The rows of the B-spline basis at the points x (points x coefficients).
Eigen::MatrixXd BasisAt(const model::PlankGrid& grid, const std::vector<double>& x) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(x.size()), grid.size);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const model::PlankGrid::Span s = grid.At(x[i]);
    for (int m = 0; m < 4; ++m) b(static_cast<Eigen::Index>(i), s.i + m) = s.w[m];
  }
  return b;
}

// The disturbance sampled along its stretch, and its rms about its mean
// over [lo, hi] with standard deviations from the coefficients' covariance
// C. The mean square over n points of the stretch is the quadratic form
// c^T Q c, Q = B^T (I - 11^T/n) B / n, and RmsOfQuadraticForm takes out
// its bias and counts its second-order variance. Not the delta method:
// along the joint fit's weak direction (a disturbance shaped like the
// runs' common exponential, traded against their Fy_nl) the rms is curved
// and its gradient small where the estimate sits low. Seen on 30 seeds of
// one planted plank (10 N rms, 3 N noise): the delta method's stds ranged
// 0.04-2.6 N, the smallest where the estimate was lowest, against a spread
// of 0.88 N and a mean of 10.29 N (docs/discovery.md).
void Summarise(const Eigen::MatrixXd& cov_c, PlankProfile& p) {
  const Eigen::Map<const Eigen::VectorXd> c(p.coefficients.data(), p.grid.size);
  const int samples = 2 * p.grid.size;
  p.x.clear();
  for (int i = 0; i <= samples; ++i) p.x.push_back(p.grid.lo + (p.grid.hi() - p.grid.lo) * i / samples);
  const Eigen::MatrixXd at = BasisAt(p.grid, p.x);
  const Eigen::VectorXd d_at = at * c;
  p.fy.assign(d_at.data(), d_at.data() + d_at.size());
  p.fy_std.clear();
  for (Eigen::Index i = 0; i < at.rows(); ++i)
    p.fy_std.push_back(std::sqrt(std::max(0.0, at.row(i).dot(cov_c * at.row(i).transpose()))));
  constexpr int kPoints = 400;
  std::vector<double> xs;
  for (int i = 0; i < kPoints; ++i) xs.push_back(p.lo + (p.hi - p.lo) * (i + 0.5) / kPoints);
  const Eigen::MatrixXd basis = BasisAt(p.grid, xs);
  const Eigen::MatrixXd centred = basis.rowwise() - basis.colwise().mean();  // (I - 11^T/n) B
  const RmsEstimate rms = RmsOfQuadraticForm(centred.transpose() * centred / kPoints, c, cov_c);
  p.rms = rms.rms;
  p.rms_std = rms.std;
}

// One joint fit at a given resolution: per sample, the run's exponential
// plus the disturbance; the coefficients' mean held at zero. Covariance
// from the Jacobian at the solution, scaled by the residual variance.
PlankJoint FitPlankOn(const std::vector<const RelaxationRun*>& runs, const std::vector<RunFit>& start,
                      const model::PlankGrid& grid, double lo, double hi) {
  PlankJoint out;
  const std::size_t nr = runs.size(), k = static_cast<std::size_t>(grid.size);
  std::vector<std::array<double, 4>> q(nr);
  std::vector<double> c(k, 0.0);
  ceres::Problem problem;
  int n = 0;
  for (std::size_t r = 0; r < nr; ++r) {
    const RelaxationRun& run = *runs[r];
    q[r] = {start[r].fy_ss, start[r].fy_nl, start[r].x0, start[r].sigma};
    for (std::size_t i = 0; i < run.x.size(); ++i) {
      const model::PlankGrid::Span at = grid.At(run.x[i]);
      double* ci = &c[static_cast<std::size_t>(at.i)];
      problem.AddResidualBlock(PlankSampleResidual::Create(run.x[i], run.fy[i], at.w), nullptr, q[r].data(), ci,
                               ci + 1, ci + 2, ci + 3);
      ++n;
    }
    const double span = run.x.back() - run.x.front();
    problem.SetParameterLowerBound(q[r].data(), 2, run.x.front() - 0.1 * span);
    problem.SetParameterUpperBound(q[r].data(), 2, run.x.back());
    problem.SetParameterLowerBound(q[r].data(), 3, 1e-4);
    problem.SetParameterUpperBound(q[r].data(), 3, 10 * span);
  }
  std::vector<double*> coefficients;
  for (double& v : c) coefficients.push_back(&v);
  problem.AddResidualBlock(new PlankMeanResidual(grid.size, std::sqrt(static_cast<double>(n))), nullptr,
                           coefficients);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                                  ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
                              ? ceres::SPARSE_NORMAL_CHOLESKY
                              : ceres::DENSE_QR;
  so.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return out;
  // Jacobian in the order runs' q, then coefficients.
  ceres::Problem::EvaluateOptions eo;
  for (auto& qr : q) eo.parameter_blocks.push_back(qr.data());
  for (double* v : coefficients) eo.parameter_blocks.push_back(v);
  double cost = 0;
  ceres::CRSMatrix jac;
  if (!problem.Evaluate(eo, &cost, nullptr, nullptr, &jac)) return out;
  const int dof = static_cast<int>(4 * nr + k) - 1;  // the mean is held
  const double rss = 2 * cost;
  if (n <= dof + 1) return out;
  const double s2 = rss / (n - dof);
  // Inverted after Jacobi scaling (ScaledPseudoInverse): x0's columns are
  // 1e4 times sigma's, and this problem has a weak direction (a disturbance
  // shaped like the runs' common exponential, traded against their Fy_nl).
  const Eigen::MatrixXd inv = ScaledPseudoInverse(NormalMatrix(jac));
  if (inv.size() == 0) return out;
  const Eigen::MatrixXd cov = s2 * inv;
  for (std::size_t r = 0; r < nr; ++r) {
    RunFit f;
    f.fy_ss = q[r][0], f.fy_nl = q[r][1], f.x0 = q[r][2], f.sigma = q[r][3];
    for (int i = 0; i < 4; ++i) {
      const double v = cov(static_cast<int>(4 * r) + i, static_cast<int>(4 * r) + i);
      f.std[i] = v > 0 ? std::sqrt(v) : kNaN;
    }
    double acc = 0;
    for (std::size_t i = 0; i < runs[r]->x.size(); ++i) {
      const double e = model::RelaxationFy(f.fy_ss, f.fy_nl, f.x0, f.sigma, runs[r]->x[i]) +
                       model::PlankDisturbance(grid, c.data(), runs[r]->x[i]) - runs[r]->fy[i];
      acc += e * e;
    }
    f.rms = std::sqrt(acc / static_cast<double>(runs[r]->x.size()));
    Judge(*runs[r], f);
    out.runs.push_back(f);
  }
  out.sigma_corr = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(nr), static_cast<Eigen::Index>(nr));
  for (std::size_t a = 0; a < nr; ++a)
    for (std::size_t b = 0; b < nr; ++b) {
      const auto ia = static_cast<Eigen::Index>(4 * a + 3), ib = static_cast<Eigen::Index>(4 * b + 3);
      const double v = cov(ia, ia) * cov(ib, ib);
      if (a != b && v > 0) out.sigma_corr(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = cov(ia, ib) / std::sqrt(v);
    }
  PlankProfile& p = out.profile;
  p.grid = grid;
  p.coefficients = c;
  p.lo = lo, p.hi = hi;
  p.dof = grid.size - 1;
  p.runs = static_cast<int>(nr);
  const int off = static_cast<int>(4 * nr);
  Summarise(cov.block(off, off, static_cast<int>(k), static_cast<int>(k)), p);
  out.bic = n * std::log(rss / n) + dof * std::log(static_cast<double>(n));
  out.usable = true;
  return out;
}

// The disturbance over the whole stretch the runs cross (a disturbance
// left unmodelled where only a few long runs reach biases every run's
// sigma_y through the profile they share), at the resolution (8 to 128
// coefficients, intervals never shorter than two sample spacings) of least
// BIC; its rms over [lo, hi], the stretch every run crosses.
PlankJoint FitPlank(const std::vector<const RelaxationRun*>& runs, const std::vector<RunFit>& start, double lo,
                    double hi) {
  PlankJoint best;
  if (runs.size() < 3) return best;
  const auto [s_lo, s_hi] = CoveredBy(runs, 1);
  if (!(s_hi > s_lo)) return best;
  std::vector<double> dx;
  for (const RelaxationRun* r : runs)
    for (std::size_t i = 1; i < r->x.size(); ++i) dx.push_back(r->x[i] - r->x[i - 1]);
  std::nth_element(dx.begin(), dx.begin() + static_cast<std::ptrdiff_t>(dx.size() / 2), dx.end());
  const double spacing = dx[dx.size() / 2];
  if (!(hi > lo)) lo = s_lo, hi = s_hi;
  for (int size : {8, 16, 32, 64, 128}) {
    const model::PlankGrid grid{s_lo, (s_hi - s_lo) / (size - 3), size};
    if (grid.h < 2 * spacing) break;
    PlankJoint j = FitPlankOn(runs, start, grid, std::max(lo, s_lo), std::min(hi, s_hi));
    if (j.usable && j.bic < best.bic) best = std::move(j);
  }
  return best;
}

// Static Fy at the run's load and camber (load case Z), for the cross-check.
double StaticFy(const model::ParamVector& x, const model::Switches& sw, double fz, double camber) {
  const model::TireParams<double> p = model::Unpack(x.data());
  return model::StaticLoad(p, sw, model::LoadCase::Z, camber, 0.0,
                           model::TravelForLoad(p, sw, model::LoadCase::Z, camber, fz)).fy;
}

// Mean of v over the samples whose x lies in [lo, hi].
double MeanOver(const RelaxationRun& run, const std::vector<double>& v, double lo, double hi) {
  double acc = 0;
  int n = 0;
  for (std::size_t i = 0; i < run.x.size(); ++i)
    if (run.x[i] >= lo && run.x[i] <= hi) acc += v[i], ++n;
  return n ? acc / n : kNaN;
}

// What the length laws see of a run and its fit.
RelaxationLengthSample LengthSample(const RelaxationRun& run, const RunFit& fit) {
  return {run.fz, run.camber, fit.sigma, fit.std[3]};
}

struct LawFit {
  double q[3] = {0, 0, 0}, std[3] = {kNaN, kNaN, kNaN};
  double bic = kNaN;
  bool usable = false;
};

// The rows and columns `keep` of the square matrix m.
Eigen::MatrixXd Submatrix(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& keep) {
  const auto n = static_cast<Eigen::Index>(keep.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b)
      out(a, b) = m(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
  return out;
}

// corr: the correlation of the runs' sigma_y estimates (in the order of
// runs), which the law's covariance counts.
LawFit FitLaw(const std::vector<std::pair<const RelaxationRun*, RunFit>>& runs, const model::ParamVector& x,
              bool camber, double fz0, const Eigen::MatrixXd& corr) {
  LawFit out;
  out.q[0] = x[Idx(P::PTY1)], out.q[1] = x[Idx(P::PTY2)], out.q[2] = camber ? x[Idx(P::p_tyg)] : 0.0;
  model::Switches sw;
  sw.camber_relaxation = camber;
  ceres::Problem problem;
  int n = 0;
  std::vector<Eigen::Index> used;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const auto& [run, fit] = runs[j];
    if (!fit.identifiable) continue;
    problem.AddResidualBlock(RelaxationLawResidual::Create(LengthSample(*run, fit), fz0, x, sw), nullptr, out.q);
    used.push_back(static_cast<Eigen::Index>(j));
    ++n;
  }
  const int k = camber ? 3 : 2;
  if (n <= k) return out;
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(out.q, i, model::Spec(i == 0 ? P::PTY1 : i == 1 ? P::PTY2 : P::p_tyg).lower);
    problem.SetParameterUpperBound(out.q, i, model::Spec(i == 0 ? P::PTY1 : i == 1 ? P::PTY2 : P::p_tyg).upper);
  }
  if (!camber) problem.SetManifold(out.q, new ceres::SubsetManifold(3, {2}));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  // Residuals weighted by each run's standard deviation: chi^2 and, for
  // Gaussian errors of known variance, BIC = chi^2 + k ln n.
  const double chi2 = 2 * summary.final_cost;
  out.bic = chi2 + k * std::log(static_cast<double>(n));
  out.usable = summary.IsSolutionUsable();
  // With correlated runs (an uneven plank's shared disturbance), the
  // weighted least squares' sandwich B^-1 J^T C J B^-1: a disturbance that
  // moves every run's sigma_y the same way moves the law, which the
  // independent-run covariance B^-1 does not see (seen: PTY1 and p_tyg at
  // an rms z of 1.9 over the calibration's plank seeds).
  const std::vector<double> c =
      out.usable ? CorrelatedResidualCovariance(problem, {out.q}, Submatrix(corr, used)) : std::vector<double>{};
  if (!c.empty()) {
    // The runs' own standard deviations set the scale unless the law misses
    // them by more (chi^2 per degree of freedom above one).
    const double s2 = std::max(1.0, chi2 / (n - k));
    for (int i = 0; i < k; ++i) out.std[i] = c[i * 4] > 0 ? std::sqrt(c[i * 4] * s2) : kNaN;
  }
  return out;
}

struct PhysicalLawFit {
  double pky1 = kNaN, pky2 = kNaN, bic = kNaN;
  bool fitted = false;  // PKY1, PKY2 fitted (no base property file)
};

PhysicalLawFit FitPhysicalLaw(const std::vector<std::pair<const RelaxationRun*, RunFit>>& runs,
                              const model::ParamVector& x, const model::Switches& sw,
                              const std::optional<model::CorneringStiffnessLaw>& known, double fz0) {
  PhysicalLawFit out;
  const model::TireParams<double> p = model::Unpack(x.data());
  const model::CorneringStiffnessLaw law = known.value_or(model::CorneringStiffnessLaw{0, 2, 2, fz0});
  std::vector<std::pair<RelaxationLengthSample, double>> rs;  // each identifiable run with its c_ch
  std::vector<double> k_guess;
  for (const auto& [run, fit] : runs) {
    if (!fit.identifiable) continue;
    const double delta = model::TravelForLoad(p, sw, model::LoadCase::Z, run->camber, run->fz);
    const double c_ch = model::LateralStiffness(p, run->camber, delta);
    rs.emplace_back(LengthSample(*run, fit), c_ch);
    k_guess.push_back(fit.sigma * c_ch / model::CorneringStiffness(1.0, law.pky2, law.pky4, run->fz, law.fz0));
  }
  const int n = static_cast<int>(rs.size());
  out.fitted = !known;
  const int k = out.fitted ? 2 : 0;
  if (n <= k) return out;
  double q[2] = {law.pky1, law.pky2};
  if (out.fitted) {
    std::nth_element(k_guess.begin(), k_guess.begin() + n / 2, k_guess.end());
    q[0] = k_guess[n / 2];
    ceres::Problem problem;
    for (const auto& [s, c_ch] : rs) problem.AddResidualBlock(PhysicalLawResidual::Create(s, c_ch, law), nullptr, q);
    using Law = model::CorneringStiffnessLaw;
    problem.SetParameterLowerBound(q, 0, Law::kPky1Lower);
    problem.SetParameterUpperBound(q, 0, Law::kPky1Upper);
    problem.SetParameterLowerBound(q, 1, Law::kPky2Lower);
    problem.SetParameterUpperBound(q, 1, Law::kPky2Upper);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 200;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable()) return out;
  }
  double chi2 = 0;
  for (const auto& [s, c_ch] : rs) {
    double e;
    PhysicalLawResidual(s, c_ch, law)(q, &e);
    chi2 += e * e;
  }
  out.pky1 = q[0], out.pky2 = q[1];
  out.bic = chi2 + k * std::log(static_cast<double>(n));
  return out;
}

using RunFits = std::vector<std::pair<const RelaxationRun*, RunFit>>;

// The report of the three length laws fitted to the runs not held out.
RelaxationReport LawReport(std::size_t runs, const RunFits& fitted, const LawFit& base, const LawFit& cam,
                           const PhysicalLawFit& phys) {
  RelaxationReport rep;
  rep.runs = static_cast<int>(runs);
  rep.usable = static_cast<int>(std::count_if(fitted.begin(), fitted.end(), [](const auto& f) {
    return f.second.identifiable;
  }));
  rep.bic_baseline = base.bic;
  rep.bic_camber = cam.bic;
  rep.bic_physical = phys.bic;
  rep.physical_pky1 = phys.pky1;
  rep.physical_pky2 = phys.pky2;
  rep.physical_source = phys.fitted ? "PKY1, PKY2 fitted" : "base property file";
  rep.preferred.clear();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [name, bic] : {std::pair<const char*, double>{"baseline", base.bic}, {"camber_relaxation", cam.bic},
                                  {"physical", phys.bic}})
    if (std::isfinite(bic) && bic < best) best = bic, rep.preferred = name;
  return rep;
}

// Into the run's finding: its estimates, the cross-check with the static
// model, and the score of the law: the run with its own Fy_ss, Fy_nl, x0
// and the law's sigma_y (x: the parameters with the chosen law).
void RunFinding(const RelaxationRun& run, const RunFit& f, const std::vector<double>& disturbance,
                const model::ParamVector& x, const model::Switches& sw, double fz0, bool holdout,
                ExperimentFinding& s) {
  const model::TireParams<double> p = model::Unpack(x.data());
  const double fy_static = StaticFy(x, sw, run.fz, run.camber);
  s.estimates = {{"sigma_y", f.sigma, f.std[3], "m"},
                 {"fy_ss", f.fy_ss, f.std[0], "N"},
                 {"fy_nl", f.fy_nl, f.std[1], "N"},
                 {"x0", f.x0, f.std[2], "m"},
                 {"fy_nl_static", fy_static, kNaN, "N"}};
  if (!f.identifiable) s.note = f.why;
  if (!run.fz_measured.empty()) {
    // Fz at the fixed axle from standstill to the end of the run: measured
    // (first 2 cm against the last 10 % of the travel) and as the model
    // predicts it from the fitted Fy curve.
    const double span = run.x.back() - run.x.front();
    const double measured = MeanOver(run, run.fz_measured, run.x.back() - 0.1 * span, run.x.back()) -
                            MeanOver(run, run.fz_measured, run.x.front(), run.x.front() + 0.02);
    const double delta = model::TravelForLoad(p, sw, model::LoadCase::Z, run.camber, run.fz);
    const double fy_end = model::RelaxationFy(f.fy_ss, f.fy_nl, f.x0, f.sigma, run.x.back());
    const double predicted =
        model::FixedAxleFz(p, sw, run.camber, delta, fy_end) - model::FixedAxleFz(p, sw, run.camber, delta, f.fy_nl);
    s.estimates.push_back({"fz_change", measured, kNaN, "N"});
    s.estimates.push_back({"fz_change_model", predicted, kNaN, "N"});
  }
  const double tol = 3 * (std::isfinite(f.std[1]) ? f.std[1] : 0) + 0.1 * std::max(std::abs(fy_static), 10.0);
  if (std::abs(f.fy_nl - fy_static) > tol) {
    const std::string msg = "Fy_nl " + std::to_string(static_cast<int>(std::lround(f.fy_nl))) +
                            " N disagrees with the static model's " +
                            std::to_string(static_cast<int>(std::lround(fy_static))) + " N at this load and camber";
    s.note = s.note.empty() ? msg : s.note + "; " + msg;
  }
  const double sigma_law = model::RelaxationLength(p, sw, run.fz, run.camber, fz0);
  std::vector<double> res;
  for (std::size_t i = 0; i < run.x.size(); ++i)
    res.push_back(model::RelaxationFy(f.fy_ss, f.fy_nl, f.x0, sigma_law, run.x[i]) +
                  (disturbance.empty() ? 0.0 : disturbance[i]) - run.fy[i]);
  const ChannelScore c = MakeChannel("fy", res, run.fy, run.x, "x");
  ExperimentScore score;
  score.channels = {c};
  score.rms = c.rms;
  score.rms_unit = "N";
  score.nrmse = c.nrmse;
  score.n = c.n;
  score.fitted = !holdout && f.identifiable;
  s.score = score;
}

}  // namespace

RelaxationFit FitRelaxation(const Measurements& m, const RelaxationOptions& o, const ParameterState& state) {
  RelaxationFit out;
  const model::Switches sw = model::Switches::From(state.model);
  RunFits fits;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < m.experiments.size(); ++i)
    for (const RelaxationRun& run : m.experiments[i].relaxation_runs) {
      fits.emplace_back(&run, FitRun(run));
      index.push_back(i);
    }
  if (fits.empty()) return out;
  const double fz0 = m.nominal_load > 0 ? m.nominal_load : 1300.0;
  // An uneven plank: estimated over the fitted runs, then every run is seen
  // without it (the held-out ones refitted on their data less it).
  std::vector<std::vector<double>> disturbance(fits.size());
  PlankProfile plank;
  // The runs' sigma_y correlation (identity but where the joint plank fit correlates them).
  Eigen::MatrixXd corr = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(fits.size()),
                                                   static_cast<Eigen::Index>(fits.size()));
  if (sw.plank_unevenness) {
    std::vector<const RelaxationRun*> all, informing;
    std::vector<RunFit> start;
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < fits.size(); ++k) {
      all.push_back(fits[k].first);
      if (m.experiments[index[k]].holdout || fits[k].first->x.size() < 8) continue;
      informing.push_back(fits[k].first);
      start.push_back(fits[k].second);
      which.push_back(k);
    }
    const auto [lo, hi] = CoveredBy(all, all.size());
    const PlankJoint joint = FitPlank(informing, start, lo, hi);
    if (joint.usable) {
      plank = joint.profile;
      std::vector<bool> done(fits.size(), false);
      for (std::size_t r = 0; r < which.size(); ++r) fits[which[r]].second = joint.runs[r], done[which[r]] = true;
      for (std::size_t a = 0; a < which.size(); ++a)
        for (std::size_t b = 0; b < which.size(); ++b)
          corr(static_cast<Eigen::Index>(which[a]), static_cast<Eigen::Index>(which[b])) =
              joint.sigma_corr(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      for (std::size_t k = 0; k < fits.size(); ++k) {
        const RelaxationRun& run = *fits[k].first;
        for (double xi : run.x)
          disturbance[k].push_back(model::PlankDisturbance(joint.profile.grid, joint.profile.coefficients.data(), xi));
        if (done[k]) continue;
        RelaxationRun less = run;
        for (std::size_t i = 0; i < less.fy.size(); ++i) less.fy[i] -= disturbance[k][i];
        fits[k].second = FitRun(less);
      }
      const bool known = std::isfinite(joint.profile.rms_std);
      out.params.push_back({P::plank_unevenness, joint.profile.rms, joint.profile.rms_std, true, known});
    }
  }
  // Laws over the runs that are not held out.
  RunFits fitted;
  std::vector<Eigen::Index> kept;
  for (std::size_t k = 0; k < fits.size(); ++k)
    if (!m.experiments[index[k]].holdout) fitted.push_back(fits[k]), kept.push_back(static_cast<Eigen::Index>(k));
  const Eigen::MatrixXd fitted_corr = Submatrix(corr, kept);
  const LawFit base = FitLaw(fitted, state.value, false, fz0, fitted_corr);
  const LawFit cam = FitLaw(fitted, state.value, true, fz0, fitted_corr);
  const PhysicalLawFit phys = FitPhysicalLaw(fitted, state.value, sw, m.cornering, fz0);
  out.report = LawReport(fits.size(), fitted, base, cam, phys);
  out.report.plank = std::move(plank);
  const LawFit& chosen = sw.camber_relaxation ? cam : base;
  const P law[3] = {P::PTY1, P::PTY2, P::p_tyg};
  model::ParamVector x = state.value;  // with the chosen law
  for (int i = 0; i < (sw.camber_relaxation ? 3 : 2); ++i) {
    if (!chosen.usable || o.hold_tyre) break;
    out.params.push_back({law[i], chosen.q[i], chosen.std[i], true, std::isfinite(chosen.std[i])});
    x[Idx(law[i])] = chosen.q[i];
  }
  if (o.progress)
    o.progress("fitted " + std::to_string(out.report.usable) + " of " + std::to_string(out.report.runs) +
               " relaxation runs; BIC baseline law " + std::to_string(base.bic) + ", camber_relaxation " +
               std::to_string(cam.bic) + ", physical C_Falpha/c_ch " + std::to_string(phys.bic));
  for (std::size_t k = 0; k < fits.size(); ++k)
    RunFinding(*fits[k].first, fits[k].second, disturbance[k], x, sw, fz0, m.experiments[index[k]].holdout,
               FindingOf(out.experiments, index[k]));
  out.rescoring = StageOutput::Rescoring::after_findings;
  return out;
}

}  // namespace mcswift::fit
