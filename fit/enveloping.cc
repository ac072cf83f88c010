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

// The contact-length law's parameters (MODEL.md section 5).
constexpr P kContactLength[4] = {P::q_a1, P::q_a2, P::q_ag1, P::q_ag2};
using HalfLength = ceres::Jet<double, 4>;

// The contact half-length at a run's load and camber and its gradient with
// respect to kContactLength, through the model's own law (autodiff), so the
// tandem's uncertainty follows whatever that law is.
HalfLength HalfLengthWithGradient(const model::ParamVector& x, const model::Switches& sw, double fz, double camber) {
  std::array<HalfLength, model::kNumParams> xj;
  for (std::size_t i = 0; i < model::kNumParams; ++i) xj[i] = HalfLength(x[i]);
  for (int k = 0; k < 4; ++k) xj[Idx(kContactLength[k])].v[k] = 1.0;
  return model::ContactHalfLength(model::Unpack(xj.data()), sw, HalfLength(fz), HalfLength(camber));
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
    if (pass == 0) w = Reestimate(runs, p.qv, x, sw, w, tau);
  }
}

// Fills out with the polished tandem, its stds and correlations (where the covariance has them), at_bound.
void StoreTandem(Polish& p, const TandemDomain& d, EnvelopingFit& out) {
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
  const std::vector<double> c =
      LargerOfTheTwo(model_based, BlockSandwichCovariance(*p.problem, {p.qv}, kSandwichBlock), 4);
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

// p_ls's std in s with the contact length's own relative uncertainty added.
// Only ls = p_ls 2a enters the model: the contact length's own
// uncertainty (from the footprint laws, when they were identified) adds to
// p_ls's, in relative terms, as the RMS over the runs.
double WithContactLengthUncertainty(const std::vector<const EnvelopeRun*>& runs, const model::Switches& sw,
                                    const ParameterState& s) {
  double acc = 0;
  for (const EnvelopeRun* run : runs) {
    const HalfLength a = HalfLengthWithGradient(s.value, sw, run->fz0, run->camber);
    double var = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const std::size_t ki = Idx(kContactLength[i]), kj = Idx(kContactLength[j]);
        if (!s.identified[ki] || !s.identified[kj]) continue;
        const double rho = ki == kj ? 1.0 : s.correlation(static_cast<Eigen::Index>(ki), static_cast<Eigen::Index>(kj));
        if (std::isfinite(rho)) var += a.v[i] * a.v[j] * rho * s.std[ki] * s.std[kj];
      }
    acc += var / (a.a * a.a);
  }
  const double rel_a = std::sqrt(acc / static_cast<double>(runs.size()));
  const std::size_t k = Idx(P::p_ls);
  return std::sqrt(s.std[k] * s.std[k] + s.value[k] * s.value[k] * rel_a * rel_a);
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
  StoreTandem(p, d, out);
  if (out.params[3].identified) {  // p_ls
    ParameterState s = state;
    Write(out.params, out.correlations, s);
    out.params[3].std = WithContactLengthUncertainty(runs, sw, s);
  }
  if (o.progress)
    o.progress("fitted the tandem to " + std::to_string(runs.size()) + " step/cleat runs: " + es.algorithm + " " +
               std::to_string(rep.evaluations) + " evaluations in " + std::to_string(rep.seconds) +
               " s, then Ceres" + (rep.at_bound ? " (a parameter is at the edge of the search domain)" : ""));
  out.rescoring = StageOutput::Rescoring::after_findings;
  return out;
}

}  // namespace mcswift::fit
