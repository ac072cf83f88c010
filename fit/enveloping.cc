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
constexpr std::size_t kBlock = kTandemBlock;  // the tandem's four and the contact length's camber law
constexpr std::size_t kOwn = 4;               // the tandem's own four, first in kTandemBlockParams

// The block q of the tandem fit from its four tandem values and the law's.
std::array<double, kBlock> BlockOf(const double* tandem, const double* law) {
  return {tandem[0], tandem[1], tandem[2], tandem[3], law[0], law[1]};
}

struct Global {
  const std::vector<const EnvelopeRun*>* runs;
  const model::ParamVector* x;
  model::Switches sw;
  double law[2];  // q_ag1, q_ag2: held at their start in the global stage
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
  const std::array<double, kBlock> block = BlockOf(q.data(), g.law);
  for (const EnvelopeRun* run : *g.runs) {
    r.assign(static_cast<std::size_t>(NumResiduals(*run, g.stride)), 0.0);
    RunResiduals(block.data(), *g.x, g.sw, *run, g.w, 0.0, g.stride, r.data());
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

// The search domain of the block's parameters; a fixed one spans only its value.
struct TandemDomain {
  std::array<double, kBlock> lo{}, hi{};
  std::array<bool, kBlock> free{};
};

// How many distinct |camber| (to 0.1 deg) the runs are at.
int DistinctCambers(const std::vector<const EnvelopeRun*>& runs) {
  std::vector<long> seen;
  for (const EnvelopeRun* run : runs) {
    const long g = std::lround(std::abs(run->camber) * 1800 / 3.14159265358979323846);
    if (std::find(seen.begin(), seen.end(), g) == seen.end()) seen.push_back(g);
  }
  return static_cast<int>(seen.size());
}

// The domain from the options (the parameters' bounds where none is given),
// fixed ones at the state's values. The contact length's camber law is free
// when camber_contact_length is on, nothing before identified it (no
// footprints) and the runs are at enough cambers: q_ag1 at two or more
// distinct |camber| (p_ls and q_ag1), q_ag2 at three or more (as the
// footprint fit, fit/contact_fit.cc); else held.
TandemDomain SearchDomain(const EnvelopingOptions& o, const ParameterState& state,
                          const std::vector<const EnvelopeRun*>& runs) {
  TandemDomain d;
  const bool on = state.model.Has(model::Extension::camber_contact_length);
  const int cambers = DistinctCambers(runs);
  for (std::size_t i = 0; i < kBlock; ++i) {
    const P q = kTandemBlockParams[i];
    const model::ParamSpec& s = model::Spec(q);
    d.lo[i] = i < kOwn ? o.search.lower[i] : 0.0;
    d.hi[i] = i < kOwn ? o.search.upper[i] : 0.0;
    if (d.lo[i] == 0 && d.hi[i] == 0) d.lo[i] = s.lower, d.hi[i] = s.upper;
    const bool law = on && cambers >= static_cast<int>(i) - 2;  // i = 4: two cambers, i = 5: three
    d.free[i] = !o.IsFixed(q) && (i < kOwn || (law && !state.identified[Idx(q)]));
    if (!d.free[i]) d.lo[i] = d.hi[i] = state.value[Idx(q)];
  }
  return d;
}

// The global stage's best point (with no algorithm, x's clamped to the domain); its report into rep.
// Global stage: NLopt over the domain, the exact max, thinned samples.
std::vector<double> GlobalSearch(const std::vector<const EnvelopeRun*>& runs, const model::ParamVector& x,
                                 const model::Switches& sw, const EnvelopingSearch& es, const TandemDomain& d,
                                 EnvelopingReport& rep) {
  Global g{&runs, &x, sw, {x[Idx(P::q_ag1)], x[Idx(P::q_ag2)]}, EnvelopeWeights{}, std::max(1, es.subsample)};
  std::vector<double> q(kOwn);
  for (std::size_t i = 0; i < kOwn; ++i) q[i] = std::clamp(x[Idx(kTandemBlockParams[i])], d.lo[i], d.hi[i]);
  const auto t0 = std::chrono::steady_clock::now();
  if (es.algorithm != "none") {
    nlopt::srand(es.seed);
    nlopt::opt opt(Algorithm(es.algorithm), kOwn);
    opt.set_lower_bounds(std::vector<double>(d.lo.begin(), d.lo.begin() + kOwn));
    opt.set_upper_bounds(std::vector<double>(d.hi.begin(), d.hi.begin() + kOwn));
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
  for (std::size_t i = 0; i < kOwn; ++i) rep.global_point[i] = q[i];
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
  double qv[kBlock];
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
    for (int i = 0; i < static_cast<int>(kBlock); ++i) {
      if (!d.free[static_cast<std::size_t>(i)]) {
        fixed.push_back(i);
        continue;
      }
      p.problem->SetParameterLowerBound(p.qv, i, d.lo[static_cast<std::size_t>(i)]);
      p.problem->SetParameterUpperBound(p.qv, i, d.hi[static_cast<std::size_t>(i)]);
    }
    if (fixed.size() == kBlock) p.problem->SetParameterBlockConstant(p.qv);
    else if (!fixed.empty()) p.problem->SetManifold(p.qv, new ceres::SubsetManifold(kBlock, fixed));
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

// The block's covariance c (kBlock x kBlock row-major) with the uncertainty of what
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
  for (std::size_t i = 0; i < kBlock; ++i)
    if (d.free[i]) q_free.push_back(i);
  const auto column = [&](const auto& perturbed, double step) -> Eigen::VectorXd {
    return (perturbed(step) - perturbed(-step)) / (2 * step);
  };
  std::vector<Eigen::VectorXd> jh;
  for (std::size_t k = 0; k < model::kNumParams; ++k) {
    // The block's parameters are fitted here, not held (the law's where it is free).
    bool fitted = false;
    for (std::size_t i = 0; i < kBlock; ++i)
      fitted = fitted || ((i < kOwn || d.free[i]) && Idx(kTandemBlockParams[i]) == k);
    if (!state.identified[k] || !(state.std[k] > 0) || fitted) continue;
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
          std::array<double, kBlock> q;
          std::copy(std::begin(p.qv), std::end(p.qv), q.begin());
          q[q_free[a]] += h;
          return AllResiduals(runs, q.data(), state.value, sw, p.w, tau);
        },
        1e-6 * std::max(1.0, std::abs(p.qv[q_free[a]])));
  Eigen::MatrixXd jhm(m, static_cast<Eigen::Index>(held.size()));
  for (std::size_t b = 0; b < held.size(); ++b) jhm.col(static_cast<Eigen::Index>(b)) = jh[b];
  const Eigen::MatrixXd s_mat = TwoStepSensitivity(jq, jhm);
  const Eigen::MatrixXd add = s_mat * HeldCovariance(state, held) * s_mat.transpose();
  if (!add.allFinite()) return;
  for (std::size_t a = 0; a < q_free.size(); ++a)
    for (std::size_t b = 0; b < q_free.size(); ++b)
      c[q_free[a] * kBlock + q_free[b]] += add(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
}

// Fills out with the polished tandem (and the contact length's camber law
// where it was free), its stds and correlations (where the covariance has
// them, with the held parameters' uncertainty), at_bound.
void StoreTandem(const std::vector<const EnvelopeRun*>& runs, const ParameterState& state, const model::Switches& sw,
                 double tau, Polish& p, const TandemDomain& d, EnvelopingFit& out) {
  const int n_free = static_cast<int>(std::count(d.free.begin(), d.free.end(), true));
  std::vector<std::size_t> slots;  // block index of each entry of out.params
  for (std::size_t i = 0; i < kBlock; ++i) {
    if (i >= kOwn && !d.free[i]) continue;  // a held law stays the earlier stages'
    slots.push_back(i);
    out.params.push_back({kTandemBlockParams[i], p.qv[i], kNaN, d.free[i], false});
    const double span = d.hi[i] - d.lo[i];
    if (d.free[i] && (p.qv[i] - d.lo[i] < 1e-3 * span || d.hi[i] - p.qv[i] < 1e-3 * span)) out.report.at_bound = true;
  }
  if (!(p.summary.IsSolutionUsable() && n_free > 0 && p.n_res > n_free)) return;
  std::vector<double> model_based = BlockCovariance(*p.problem, p.qv, kBlock);
  if (model_based.empty()) return;
  const double s2 = 2 * p.summary.final_cost / (p.n_res - n_free);
  for (double& v : model_based) v *= s2;
  // The residual along a run is smooth where the cam model misses the
  // profile (and the channel weights are estimates): the block sandwich
  // counts that correlation, J^T J s^2 does not (calibration over 50 seeds:
  // z of p_ae, p_be, c_e spread 2.0-2.4, docs/discovery.md). Each std is the
  // larger of the two, the correlations the sandwich's.
  std::vector<double> c =
      LargerOfTheTwo(model_based, BlockSandwichCovariance(*p.problem, {p.qv}, kSandwichBlock), kBlock);
  AddHeldUncertainty(runs, state, sw, d, p, tau, c);
  std::vector<ParamEstimate>& e = out.params;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const double v = c[slots[k] * kBlock + slots[k]];
    if (!d.free[slots[k]] || !(v > 0)) continue;
    e[k].std = std::sqrt(v);
    e[k].identified = true;
  }
  for (std::size_t a = 0; a < slots.size(); ++a)
    for (std::size_t b = 0; b < slots.size(); ++b)
      if (e[a].identified && e[b].identified)
        out.correlations.push_back(
            {e[a].param, e[b].param, c[slots[a] * kBlock + slots[b]] / (e[a].std * e[b].std)});
}

}  // namespace

EnvelopingFit FitEnveloping(const Measurements& m, const EnvelopingOptions& o, const ParameterState& state) {
  EnvelopingFit out;
  const std::vector<const EnvelopeRun*> runs = FittedRuns(m);
  if (runs.empty()) return out;
  const model::Switches sw = model::Switches::From(state.model);
  const EnvelopingSearch& es = o.search;
  const TandemDomain d = SearchDomain(o, state, runs);
  EnvelopingReport& rep = out.report;
  rep.fitted = true;
  rep.algorithm = es.algorithm;
  const std::vector<double> q = GlobalSearch(runs, state.value, sw, es, d, rep);
  Polish p;
  for (std::size_t i = 0; i < kBlock; ++i) p.qv[i] = i < kOwn ? q[i] : std::clamp(state.value[Idx(kTandemBlockParams[i])], d.lo[i], d.hi[i]);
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
