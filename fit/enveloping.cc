#include "fit/enveloping.h"

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "fit/covariance.h"
#include "fit/enveloping_residual.h"
#include "model/contact_patch.h"
#include "model/tandem.h"

namespace mcswift::fit {

namespace {

using model::Idx;
using model::P;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<P, 4> kTandem{P::p_ae, P::p_be, P::c_e, P::p_ls};

struct Global {
  const std::vector<const EnvelopeRun*>* runs;
  const model::ParamVector* x;
  model::Switches sw;
  EnvelopeWeights w;
  int stride;
  int evaluations = 0;
};

double GlobalCost(const std::vector<double>& q, std::vector<double>& grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  Global& g = *static_cast<Global*>(data);
  ++g.evaluations;
  double cost = 0;
  std::vector<double> r;
  for (const EnvelopeRun* run : *g.runs) {
    r.assign(static_cast<std::size_t>(NumResiduals(*run, g.stride)), 0.0);
    RunResiduals(q.data(), *g.x, g.sw, *run, g.w, 0.0, g.stride, r.data());
    for (double v : r) cost += v * v;
  }
  return std::isfinite(cost) ? 0.5 * cost : 1e300;
}

nlopt::algorithm Algorithm(const std::string& name) {
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "esch") return nlopt::GN_ESCH;
  throw std::invalid_argument("unknown enveloping search algorithm '" + name + "' (crs2, direct, isres, esch)");
}

// Pooled rms per channel of the weighted residuals, as new weights.
EnvelopeWeights Reestimate(const std::vector<const EnvelopeRun*>& runs, const double* q,
                           const model::ParamVector& x, const model::Switches& sw, const EnvelopeWeights& w,
                           double tau) {
  double ss[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  for (const EnvelopeRun* run : runs) {
    std::vector<double> r(static_cast<std::size_t>(NumResiduals(*run, 1)));
    RunResiduals(q, x, sw, *run, w, tau, 1, r.data());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const int c = !run->fixed_axle ? 0 : (run->has_fx && i % 2 ? 2 : 1);
      ss[c] += r[i] * r[i];
      ++n[c];
    }
  }
  EnvelopeWeights out = w;
  if (n[0]) out.rise *= std::sqrt(ss[0] / n[0]);
  if (n[1]) out.fz *= std::sqrt(ss[1] / n[1]);
  if (n[2]) out.fx *= std::sqrt(ss[2] / n[2]);
  return out;
}

// The envelope runs of the experiments not held out.
std::vector<const EnvelopeRun*> FittedRuns(const Measurements& m) {
  std::vector<const EnvelopeRun*> runs;
  for (const ExperimentData& e : m.experiments)
    if (!e.holdout)
      for (const EnvelopeRun& run : e.envelope_runs) runs.push_back(&run);
  return runs;
}

// The search domain of the tandem parameters; a fixed one spans only its value.
struct TandemDomain {
  std::array<double, 4> lo{}, hi{};
  std::array<bool, 4> free{};
};

// The domain from the options (the parameters' bounds where none is given), fixed ones at x.
TandemDomain SearchDomain(const EnvelopingOptions& o, const model::ParamVector& x) {
  TandemDomain d;
  d.lo = o.search.lower;
  d.hi = o.search.upper;
  for (std::size_t i = 0; i < 4; ++i) {
    const model::ParamSpec& s = model::Spec(kTandem[i]);
    if (d.lo[i] == 0 && d.hi[i] == 0) d.lo[i] = s.lower, d.hi[i] = s.upper;
    d.free[i] = !o.IsFixed(kTandem[i]);
    if (!d.free[i]) d.lo[i] = d.hi[i] = x[Idx(kTandem[i])];
  }
  return d;
}

// The global stage's best point (with no algorithm, x's clamped to the domain); its report into rep.
// Global stage: NLopt over the domain, the exact max, thinned samples.
std::vector<double> GlobalSearch(const std::vector<const EnvelopeRun*>& runs, const model::ParamVector& x,
                                 const model::Switches& sw, const EnvelopingSearch& es, const TandemDomain& d,
                                 EnvelopingReport& rep) {
  Global g{&runs, &x, sw, EnvelopeWeights{}, std::max(1, es.subsample)};
  std::vector<double> q(4);
  for (std::size_t i = 0; i < 4; ++i) q[i] = std::clamp(x[Idx(kTandem[i])], d.lo[i], d.hi[i]);
  const auto t0 = std::chrono::steady_clock::now();
  if (es.algorithm != "none") {
    nlopt::srand(es.seed);
    nlopt::opt opt(Algorithm(es.algorithm), 4);
    opt.set_lower_bounds(std::vector<double>(d.lo.begin(), d.lo.end()));
    opt.set_upper_bounds(std::vector<double>(d.hi.begin(), d.hi.end()));
    opt.set_min_objective(GlobalCost, &g);
    opt.set_maxeval(es.max_evaluations);
    opt.set_ftol_rel(1e-10);
    double best = 0;
    try {
      opt.optimize(q, best);
    } catch (const std::exception& e) {
      rep.message = std::string("global search stopped: ") + e.what();  // q holds its best point
    }
  }
  for (std::size_t i = 0; i < 4; ++i) rep.global_point[i] = q[i];
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.evaluations = g.evaluations;
  return q;
}

// Residuals per block of the sandwich covariance: a tenth of a synth run
// (651 samples, two channels), about the obstacle's response along it.
constexpr int kSandwichBlock = 128;

// The polish's state: Ceres holds a pointer into qv, and the covariance is
// taken from the last pass's problem.
struct Polish {
  double qv[4];
  ceres::Solver::Summary summary;
  std::unique_ptr<ceres::Problem> problem;
  int n_res = 0;
  EnvelopeWeights w;  // the last pass's channel weights
};

// Fills p with the last pass's problem, summary, residual count and point, started from p.qv.
// Polish: Ceres on every sample with the smooth max, twice (channel
// weights re-estimated from the first), bounds = the search domain.
void PolishTandem(const std::vector<const EnvelopeRun*>& runs, const model::ParamVector& x, const model::Switches& sw,
                  const TandemDomain& d, double tau, int threads, Polish& p) {
  EnvelopeWeights w;
  for (int pass = 0; pass < 2; ++pass) {
    p.problem = std::make_unique<ceres::Problem>();
    p.n_res = 0;
    for (const EnvelopeRun* run : runs) {
      p.n_res += NumResiduals(*run, 1);
      p.problem->AddResidualBlock(EnvelopeRunResidual::Create(*run, x, sw, w, tau), nullptr, p.qv);
    }
    std::vector<int> fixed;
    for (int i = 0; i < 4; ++i) {
      if (!d.free[static_cast<std::size_t>(i)]) {
        fixed.push_back(i);
        continue;
      }
      p.problem->SetParameterLowerBound(p.qv, i, d.lo[static_cast<std::size_t>(i)]);
      p.problem->SetParameterUpperBound(p.qv, i, d.hi[static_cast<std::size_t>(i)]);
    }
    if (fixed.size() == 4) p.problem->SetParameterBlockConstant(p.qv);
    else if (!fixed.empty()) p.problem->SetManifold(p.qv, new ceres::SubsetManifold(4, fixed));
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 100;
    so.num_threads = std::max(1, threads);
    ceres::Solve(so, p.problem.get(), &p.summary);
    p.w = w;
    if (pass == 0) w = Reestimate(runs, p.qv, x, sw, w, tau);
  }
}

// Every run's weighted residuals (as the polish has them) at tandem q with the other parameters x.
Eigen::VectorXd AllResiduals(const std::vector<const EnvelopeRun*>& runs, const double* q, const model::ParamVector& x,
                             const model::Switches& sw, const EnvelopeWeights& w, double tau) {
  std::vector<double> r;
  for (const EnvelopeRun* run : runs) {
    std::vector<double> v(static_cast<std::size_t>(NumResiduals(*run, 1)));
    EnvelopeRunResidual(*run, x, sw, w, tau)(q, v.data());
    r.insert(r.end(), v.begin(), v.end());
  }
  return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

// The tandem's covariance c (4 x 4 row-major) with the uncertainty of what
// the enveloping fit holds at the earlier stages' values (the radial law,
// the contact length's laws, R0, ...: every identified parameter of the
// state the runs' residuals depend on), by two-step estimation: c += S
// Sigma_h S^T, S = -(J_q^T J_q)^-1 J_q^T J_h over the free tandem
// parameters, the residuals' sensitivities J_q, J_h by central differences
// (steps of a tenth of each std), Sigma_h the state's covariance. The
// tandem otherwise claims the precision of a fit whose contact and
// stiffness were known (calibration: p_ae, p_be, c_e at an rms z of 1.3).
void AddHeldUncertainty(const std::vector<const EnvelopeRun*>& runs, const ParameterState& state,
                        const model::Switches& sw, const TandemDomain& d, const Polish& p, double tau,
                        std::vector<double>& c) {
  std::vector<std::size_t> q_free, held;
  for (std::size_t i = 0; i < 4; ++i)
    if (d.free[i]) q_free.push_back(i);
  const auto column = [&](const auto& perturbed, double step) -> Eigen::VectorXd {
    return (perturbed(step) - perturbed(-step)) / (2 * step);
  };
  std::vector<Eigen::VectorXd> jh;
  for (std::size_t k = 0; k < model::kNumParams; ++k) {
    const bool tandem = std::find(std::begin(kTandem), std::end(kTandem), static_cast<P>(k)) != std::end(kTandem);
    if (!state.identified[k] || !(state.std[k] > 0) || tandem) continue;
    const Eigen::VectorXd col = column(
        [&](double h) {
          model::ParamVector x = state.value;
          x[k] += h;
          return AllResiduals(runs, p.qv, x, sw, p.w, tau);
        },
        0.1 * state.std[k]);
    if (col.squaredNorm() == 0 || !col.allFinite()) continue;
    held.push_back(k);
    jh.push_back(col);
  }
  if (held.empty() || q_free.empty()) return;
  const Eigen::Index m = jh.front().size();
  Eigen::MatrixXd jq(m, static_cast<Eigen::Index>(q_free.size()));
  for (std::size_t a = 0; a < q_free.size(); ++a)
    jq.col(static_cast<Eigen::Index>(a)) = column(
        [&](double h) {
          double q[4] = {p.qv[0], p.qv[1], p.qv[2], p.qv[3]};
          q[q_free[a]] += h;
          return AllResiduals(runs, q, state.value, sw, p.w, tau);
        },
        1e-6 * std::max(1.0, std::abs(p.qv[q_free[a]])));
  Eigen::MatrixXd jhm(m, static_cast<Eigen::Index>(held.size()));
  for (std::size_t b = 0; b < held.size(); ++b) jhm.col(static_cast<Eigen::Index>(b)) = jh[b];
  const Eigen::MatrixXd s_mat = -(jq.transpose() * jq).ldlt().solve(jq.transpose() * jhm);
  Eigen::MatrixXd sigma(static_cast<Eigen::Index>(held.size()), static_cast<Eigen::Index>(held.size()));
  for (std::size_t a = 0; a < held.size(); ++a)
    for (std::size_t b = 0; b < held.size(); ++b) {
      double rho = a == b ? 1.0 : state.correlation(static_cast<Eigen::Index>(held[a]), static_cast<Eigen::Index>(held[b]));
      if (!std::isfinite(rho)) rho = 0;
      sigma(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = rho * state.std[held[a]] * state.std[held[b]];
    }
  const Eigen::MatrixXd add = s_mat * sigma * s_mat.transpose();
  if (!add.allFinite()) return;
  for (std::size_t a = 0; a < q_free.size(); ++a)
    for (std::size_t b = 0; b < q_free.size(); ++b)
      c[q_free[a] * 4 + q_free[b]] += add(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
}

// Fills out with the polished tandem, its stds and correlations (where the
// covariance has them, with the held parameters' uncertainty), at_bound.
void StoreTandem(const std::vector<const EnvelopeRun*>& runs, const ParameterState& state, const model::Switches& sw,
                 double tau, Polish& p, const TandemDomain& d, EnvelopingFit& out) {
  const int n_free = static_cast<int>(std::count(d.free.begin(), d.free.end(), true));
  for (std::size_t i = 0; i < 4; ++i) {
    out.params.push_back({kTandem[i], p.qv[i], kNaN, d.free[i], false});
    const double span = d.hi[i] - d.lo[i];
    if (d.free[i] && (p.qv[i] - d.lo[i] < 1e-3 * span || d.hi[i] - p.qv[i] < 1e-3 * span)) out.report.at_bound = true;
  }
  if (!(p.summary.IsSolutionUsable() && n_free > 0 && p.n_res > n_free)) return;
  std::vector<double> model_based = BlockCovariance(*p.problem, p.qv, 4);
  if (model_based.empty()) return;
  const double s2 = 2 * p.summary.final_cost / (p.n_res - n_free);
  for (double& v : model_based) v *= s2;
  // The residual along a run is smooth where the cam model misses the
  // profile (and the channel weights are estimates): the block sandwich
  // counts that correlation, J^T J s^2 does not (calibration over 50 seeds:
  // z of p_ae, p_be, c_e spread 2.0-2.4, docs/discovery.md). Each std is the
  // larger of the two, the correlations the sandwich's.
  std::vector<double> c =
      LargerOfTheTwo(model_based, BlockSandwichCovariance(*p.problem, {p.qv}, kSandwichBlock), 4);
  AddHeldUncertainty(runs, state, sw, d, p, tau, c);
  std::vector<ParamEstimate>& e = out.params;
  for (std::size_t i = 0; i < 4; ++i) {
    const double v = c[i * 4 + i];
    if (!d.free[i] || !(v > 0)) continue;
    e[i].std = std::sqrt(v);
    e[i].identified = true;
  }
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      if (e[i].identified && e[j].identified)
        out.correlations.push_back({kTandem[i], kTandem[j], c[i * 4 + j] / (e[i].std * e[j].std)});
}

}  // namespace

EnvelopingFit FitEnveloping(const Measurements& m, const EnvelopingOptions& o, const ParameterState& state) {
  EnvelopingFit out;
  const std::vector<const EnvelopeRun*> runs = FittedRuns(m);
  if (runs.empty()) return out;
  const model::Switches sw = model::Switches::From(state.model);
  const EnvelopingSearch& es = o.search;
  const TandemDomain d = SearchDomain(o, state.value);
  EnvelopingReport& rep = out.report;
  rep.fitted = true;
  rep.algorithm = es.algorithm;
  const std::vector<double> q = GlobalSearch(runs, state.value, sw, es, d, rep);
  Polish p;
  for (std::size_t i = 0; i < 4; ++i) p.qv[i] = q[i];
  PolishTandem(runs, state.value, sw, d, es.tau, o.threads, p);
  if (rep.message.empty()) rep.message = p.summary.BriefReport();
  StoreTandem(runs, state, sw, es.tau, p, d, out);
  if (o.progress)
    o.progress("fitted the tandem to " + std::to_string(runs.size()) + " step/cleat runs: " + es.algorithm + " " +
               std::to_string(rep.evaluations) + " evaluations in " + std::to_string(rep.seconds) +
               " s, then Ceres" + (rep.at_bound ? " (a parameter is at the edge of the search domain)" : ""));
  out.rescoring = StageOutput::Rescoring::after_findings;
  return out;
}

}  // namespace mcswift::fit
