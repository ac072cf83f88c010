#include "fit/contact_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "fit/covariance.h"
#include "fit/residuals.h"

namespace mcswift::fit {

namespace {

using model::Idx;
using model::P;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

template <std::size_t N>
struct LawFit {
  std::array<double, N> value{}, std{};
  std::array<bool, N> identified{};
  Eigen::Matrix<double, int(N), int(N)> correlation = Eigen::Matrix<double, int(N), int(N)>::Constant(kNaN);
  double rms = kNaN;
};

// One law as its own least-squares problem: residuals in metres, unit
// weights, then the covariance scaled by the residual variance
// s^2 = 2 cost / (n - p) (the prints' scatter sets the noise level).
// make(f): the law's cost function for print f (fit/residuals.h).
template <std::size_t N, class MakeCost>
LawFit<N> SolveLaw(const std::vector<const FootprintSample*>& prints, MakeCost make, const std::array<P, N>& params,
                   const std::array<bool, N>& free, const model::ParamVector& start) {
  LawFit<N> out;
  for (int i = 0; i < int(N); ++i) out.value[std::size_t(i)] = start[Idx(params[std::size_t(i)])];
  out.std.fill(kNaN);
  int n_free = 0;
  for (bool f : free) n_free += f;
  const int n = static_cast<int>(prints.size());
  if (n_free == 0 || n == 0) return out;
  ceres::Problem problem;
  double* x = out.value.data();
  problem.AddParameterBlock(x, int(N));
  for (const FootprintSample* f : prints) problem.AddResidualBlock(make(*f), nullptr, x);
  std::vector<int> fixed;
  for (int i = 0; i < int(N); ++i) {
    if (!free[std::size_t(i)]) {
      fixed.push_back(i);
      continue;
    }
    const model::ParamSpec& s = model::Spec(params[std::size_t(i)]);
    problem.SetParameterLowerBound(x, i, s.lower);
    problem.SetParameterUpperBound(x, i, s.upper);
  }
  if (!fixed.empty()) problem.SetManifold(x, new ceres::SubsetManifold(int(N), fixed));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.rms = std::sqrt(2 * summary.final_cost / n);
  if (n <= n_free) return out;  // a law through its points: no scatter to scale by
  const double s2 = 2 * summary.final_cost / (n - n_free);
  const std::vector<double> cv = BlockCovariance(problem, x, int(N));
  if (cv.empty()) return out;
  Eigen::Matrix<double, int(N), int(N), Eigen::RowMajor> c =
      Eigen::Map<const Eigen::Matrix<double, int(N), int(N), Eigen::RowMajor>>(cv.data()) * s2;
  for (int i = 0; i < int(N); ++i)
    if (free[std::size_t(i)] && c(i, i) > 0) {
      out.std[std::size_t(i)] = std::sqrt(c(i, i));
      out.identified[std::size_t(i)] = true;
    }
  for (int i = 0; i < int(N); ++i)
    for (int j = 0; j < int(N); ++j)
      if (out.identified[std::size_t(i)] && out.identified[std::size_t(j)]) out.correlation(i, j) = c(i, j) / (out.std[std::size_t(i)] * out.std[std::size_t(j)]);
  return out;
}

// Adds a law's parameters and their correlations within the law to out.
template <std::size_t N>
void Store(const LawFit<N>& fit, const std::array<P, N>& params, const std::array<bool, N>& free,
           ContactLawFit& out) {
  for (int i = 0; i < int(N); ++i) {
    const std::size_t u = std::size_t(i);
    out.params.push_back({params[u], fit.value[u], fit.std[u], free[u], fit.identified[u]});
    for (int j = 0; j < int(N); ++j)
      out.correlations.push_back({params[u], params[std::size_t(j)], fit.correlation(i, j)});
  }
}

// Conditions of a print: load to 1 N and camber to 0.01 degree.
std::pair<long, long> Condition(const FootprintSample& f) {
  return {std::lround(f.fz), std::lround(f.camber * kRadToDeg * 100)};
}

// The footprint estimates of experiment e (with rep as the std of one
// print's a and b), and a pressure map's sum(p A) against the rig's load;
// the last print of an experiment gives them.
ExperimentFinding PrintFinding(const ExperimentData& e, std::size_t index, const Repeatability& rep) {
  ExperimentFinding out;
  out.index = index;
  for (const FootprintSample& f : e.footprint_samples) {
    const footprints::PrintMeasures& p = f.print;
    const double sa = rep.a, sb = rep.b;  // repeatability of one print, NaN if never repeated
    out.estimates = {{"length", p.length_m, sa / std::sqrt(3.14159265358979323846 / 4) * 2, "m"},
                     {"width", p.width_m, sb / std::sqrt(3.14159265358979323846 / 4) * 2, "m"},
                     {"a", p.a_m, sa, "m"},
                     {"b", p.b_m, sb, "m"},
                     {"gross_area", p.gross_area_m2, kNaN, "m^2"},
                     {"net_area", p.net_area_m2, kNaN, "m^2"},
                     {"void_ratio", p.void_ratio, kNaN, "-"},
                     {"centroid_offset", p.centroid_offset_m, kNaN, "m"},
                     {"heading", p.heading_deg, kNaN, "deg"}};
    if (p.load_n >= 0) {
      // A pressure map carries its own load: sum(p A) against the rig's.
      out.estimates.push_back({"pressure_load", p.load_n, kNaN, "N"});
      if (std::abs(p.load_n / f.fz - 1) > 0.1)
        out.note = "sum(p A) = " + std::to_string(static_cast<int>(std::lround(p.load_n))) + " N against a load of " +
                   std::to_string(static_cast<int>(std::lround(f.fz))) +
                   " N: check pressure_scale or the mat's calibration";
    }
  }
  return out;
}

}  // namespace

Repeatability FootprintRepeatability(const Measurements& m) {
  std::map<std::pair<long, long>, std::vector<const FootprintSample*>> groups;
  for (const ExperimentData& e : m.experiments)
    for (const FootprintSample& f : e.footprint_samples) groups[Condition(f)].push_back(&f);
  Repeatability out;
  double ssa = 0, ssb = 0;
  int dof = 0;
  for (const auto& [c, g] : groups) {
    if (g.size() < 2) continue;
    double ma = 0, mb = 0;
    for (const FootprintSample* f : g) ma += f->print.a_m, mb += f->print.b_m;
    ma /= static_cast<double>(g.size());
    mb /= static_cast<double>(g.size());
    for (const FootprintSample* f : g) {
      ssa += (f->print.a_m - ma) * (f->print.a_m - ma);
      ssb += (f->print.b_m - mb) * (f->print.b_m - mb);
    }
    dof += static_cast<int>(g.size()) - 1;
    ++out.conditions;
    out.prints += static_cast<int>(g.size());
  }
  out.a = dof ? std::sqrt(ssa / dof) : kNaN;
  out.b = dof ? std::sqrt(ssb / dof) : kNaN;
  return out;
}

ContactLawFit FitContactLaws(const Measurements& m, const ContactOptions& o, const ParameterState& state) {
  ContactLawFit out;
  const model::Switches sw = model::Switches::From(state.model);
  std::vector<const FootprintSample*> prints;
  std::set<long> loads, cambers;
  for (const ExperimentData& e : m.experiments) {
    if (e.holdout) continue;
    for (const FootprintSample& f : e.footprint_samples) {
      prints.push_back(&f);
      loads.insert(Condition(f).first);
      cambers.insert(std::abs(Condition(f).second));
    }
  }
  if (!prints.empty()) {
    const bool two_loads = loads.size() >= 2;
    const std::array<P, 4> lp{P::q_a1, P::q_a2, P::q_ag1, P::q_ag2};
    const std::array<bool, 4> lf{two_loads && !o.IsFixed(P::q_a1), two_loads && !o.IsFixed(P::q_a2),
                                 sw.camber_contact_length && cambers.size() >= 2 && !o.IsFixed(P::q_ag1),
                                 sw.camber_contact_length && cambers.size() >= 3 && !o.IsFixed(P::q_ag2)};
    const auto length = [&](const FootprintSample& f) { return ContactLengthResidual::Create(f, sw); };
    const LawFit<4> a = SolveLaw<4>(prints, length, lp, lf, state.value);
    Store(a, lp, lf, out);
    const std::array<P, 2> wp{P::q_b1, P::q_b2};
    const std::array<bool, 2> wf{two_loads && !o.IsFixed(P::q_b1), two_loads && !o.IsFixed(P::q_b2)};
    const LawFit<2> b = SolveLaw<2>(prints, ContactWidthResidual::Create, wp, wf, state.value);
    Store(b, wp, wf, out);
    if (o.progress)
      o.progress("fitted the contact-patch laws to " + std::to_string(prints.size()) + " footprints: a rms " +
                 std::to_string(a.rms * 1e3) + " mm, b rms " + std::to_string(b.rms * 1e3) + " mm" +
                 (two_loads ? "" : " (one load only: laws held)"));
  }
  out.repeatability = FootprintRepeatability(m);
  for (std::size_t i = 0; i < m.experiments.size(); ++i)
    if (!m.experiments[i].footprint_samples.empty())
      out.experiments.push_back(PrintFinding(m.experiments[i], i, out.repeatability));
  out.rescoring = StageOutput::Rescoring::before_findings;
  return out;
}

}  // namespace mcswift::fit
