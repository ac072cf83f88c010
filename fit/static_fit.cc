#include "fit/static_fit.h"

#include "fit/covariance.h"
#include "fit/manifold.h"
#include "fit/modal.h"
#include "model/contact_patch.h"
#include "model/tandem.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

namespace mcswift::fit {

namespace {

using model::Idx;
using model::kNumParams;
using model::kNumStaticParams;
using model::P;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Fitted(const ExperimentData& e) {
  return e.supported && !e.holdout &&
         (!e.static_samples.empty() || !e.rolling_samples.empty() || !e.footprint_samples.empty() ||
          !e.envelope_runs.empty() || !e.relaxation_runs.empty());
}

ceres::LossFunction* MakeLoss(Loss loss) {
  switch (loss) {
    case Loss::huber: return new ceres::HuberLoss(1.0);
    case Loss::cauchy: return new ceres::CauchyLoss(1.0);
    case Loss::none: break;
  }
  return nullptr;
}

// Static samples per residual block in a fit without a robust loss: large
// enough that Ceres's per-block work is small beside the samples', small
// enough that a run is shared among the threads.
constexpr std::size_t kStaticBatch = 64;

// Adds every fitted sample to the problem; returns the number of residuals
// that carry a measurement (mx residuals count only when mx was measured).
// lanes: the derivatives the batched blocks compute (the free ones).
// thin_to > 0 keeps at most that many static samples of each experiment,
// evenly spaced over its record (the probe of what the data can see).
int AddResiduals(ceres::Problem& problem, double* x, double* e_pos, const Measurements& m,
                 const model::Switches& sw, const ChannelScales& w, Loss loss, const StaticLanes& lanes,
                 std::size_t thin_to = 0) {
  int n = 0;
  for (const ExperimentData& e : m.experiments) {
    if (!Fitted(e)) continue;
    const std::size_t stride =
        thin_to > 0 && e.static_samples.size() > thin_to ? (e.static_samples.size() + thin_to - 1) / thin_to : 1;
    std::vector<StaticSample> thinned;
    for (std::size_t i = 0; stride > 1 && i < e.static_samples.size(); i += stride)
      thinned.push_back(e.static_samples[i]);
    const std::vector<StaticSample>& kept = stride > 1 ? thinned : e.static_samples;
    if (loss == Loss::none) {
      // Batches of consecutive samples (StaticBatchResidual): the same
      // residuals in the same order, so the sandwich's groups of
      // consecutive residuals are unchanged.
      for (std::size_t at = 0; at < kept.size(); at += kStaticBatch) {
        const auto first = kept.begin() + static_cast<std::ptrdiff_t>(at);
        const auto last = kept.begin() + static_cast<std::ptrdiff_t>(std::min(kept.size(), at + kStaticBatch));
        problem.AddResidualBlock(MakeStaticBatch({first, last}, sw, w, m.num_positions, lanes), nullptr, x, e_pos);
      }
    } else {
      for (const StaticSample& s : kept)
        problem.AddResidualBlock(StaticLoadResidual::Create(s, sw, w, m.num_positions), MakeLoss(loss), x, e_pos);
    }
    for (const StaticSample& s : kept) n += s.has_mx ? 3 : 2;
    for (const RollingSample& s : e.rolling_samples) {
      problem.AddResidualBlock(RollingRadiusResidual::Create(s, sw, w, m.nominal_load),
                               MakeLoss(loss), x);
      n += 1;
    }
  }
  return n;
}

// Columns of the Jacobian at x that are identically zero: no fitted
// experiment depends on that parameter under this model.
std::array<bool, kNumParams> Influential(ceres::Problem& problem) {
  std::array<bool, kNumParams> used{};
  ceres::CRSMatrix jac;
  double cost = 0;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &jac))
    return used;
  std::array<double, kNumStaticParams> norm{};
  for (std::size_t k = 0; k < jac.values.size(); ++k)
    if (jac.cols[k] < static_cast<int>(kNumStaticParams))
      norm[static_cast<std::size_t>(jac.cols[k])] += jac.values[k] * jac.values[k];
  const double top = *std::max_element(norm.begin(), norm.end());
  for (std::size_t k = 0; k < kNumStaticParams; ++k)
    used[Idx(model::kStaticParams[k])] = norm[k] > 1e-20 * top && norm[k] > 0;
  return used;
}

struct Solved {
  ceres::Solver::Summary summary;
  int n = 0;
};

Solved SolveOnce(const Measurements& m, const StaticOptions& o, const model::Switches& sw,
                 const ChannelScales& w, const std::array<bool, kNumParams>& free, double* x,
                 double* e_pos, ceres::Problem* problem) {
  Solved out;
  const StaticLanes lanes =
      StaticLanes::Of([&](P p) { return free[Idx(p)]; }, std::max(0, m.num_positions - 1));
  out.n = AddResiduals(*problem, x, e_pos, m, sw, w, o.loss, lanes);
  if (problem->HasParameterBlock(e_pos)) {
    // Offsets beyond the campaign's positions do not exist: hold them.
    if (m.num_positions <= 1) {
      problem->SetParameterBlockConstant(e_pos);
    } else {
      std::vector<int> unused;
      for (int q = m.num_positions - 1; q < kPositionBlock; ++q) unused.push_back(q);
      if (!unused.empty()) problem->SetManifold(e_pos, new ceres::SubsetManifold(kPositionBlock, unused));
      for (int q = 0; q < m.num_positions - 1; ++q) {
        problem->SetParameterLowerBound(e_pos, q, -0.3);
        problem->SetParameterUpperBound(e_pos, q, 0.3);
      }
    }
  }
  if (std::none_of(free.begin(), free.end(), [](bool f) { return f; })) {
    problem->SetParameterBlockConstant(x);
  } else {
    problem->SetManifold(x, new ScaledSubsetManifold(free, ParamScales()));
    for (std::size_t k = 0; k < kNumStaticParams; ++k) {
      const model::ParamSpec& spec = model::Spec(model::kStaticParams[k]);
      if (!free[Idx(model::kStaticParams[k])]) continue;
      problem->SetParameterLowerBound(x, static_cast<int>(k), spec.lower);
      problem->SetParameterUpperBound(x, static_cast<int>(k), spec.upper);
    }
  }
  ceres::Solver::Options so;
  // The normal equations of a tall Jacobian of a few columns (tens of
  // thousands of rows, 5-21 columns): forming J^T J is half the flops of
  // Householder QR on J, and Ceres scales J's columns first, so
  // their squared conditioning stays far from double's limit (fitted values
  // within 1e-11 of their std of DENSE_QR's on 83 136 rows).
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = std::max(1, o.threads);
  // Every free parameter has bounds, so Ceres would run its projected line
  // search after each trust-region step: a residual and gradient evaluation
  // (the full autodiff Jacobian) more per iteration, for a step Ceres itself
  // calls "not terribly effective" (its source's TODO). Without it the step
  // is still projected onto the bounds (ParameterBlock::Plus).
  so.max_num_line_search_step_size_iterations = 0;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  // Solver progress goes through the caller's progress sink (stderr in the
  // command line), never to stdout where the results are printed.
  struct Progress final : ceres::IterationCallback {
    const std::function<void(const std::string&)>* sink;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      (*sink)("  iteration " + std::to_string(it.iteration) + ": cost " + std::to_string(it.cost) +
              ", |gradient| " + std::to_string(it.gradient_max_norm) + ", step " +
              std::to_string(it.step_norm));
      return ceres::SOLVER_CONTINUE;
    }
  } progress;
  progress.sink = &o.progress;
  if (o.verbose && o.progress) so.callbacks.push_back(&progress);
  ceres::Solve(so, problem, &out.summary);
  return out;
}

double Rms(const std::vector<double>& r) {
  if (r.empty()) return 0;
  double s = 0;
  for (double v : r) s += v * v;
  return std::sqrt(s / static_cast<double>(r.size()));
}

double Range(const std::vector<double>& v) {
  if (v.empty()) return 0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

// Fills s with the static samples' fz, fy (and mx) channels against axle height or deflection.
void ScoreStatic(const ExperimentData& e, const model::TireParams<double>& p, const model::Switches& sw,
                 const std::vector<double>& position_factors, ExperimentScore& s) {
  std::vector<double> rz, ry, rmx, mz, my, mmx, forces, ax, axmx;
  for (const StaticSample& ss : e.static_samples) {
    const double k = ss.position < static_cast<int>(position_factors.size())
                         ? position_factors[static_cast<std::size_t>(ss.position)]
                         : 1.0;
    const model::StaticResponse<double> y = Predict(p, sw, ss, k);
    rz.push_back(y.fz - ss.fz);
    ry.push_back(y.fy - ss.fy);
    mz.push_back(ss.fz);
    my.push_back(ss.fy);
    ax.push_back(ss.axle_height_or_deflection);
    if (ss.has_mx) {
      rmx.push_back(y.mx - ss.mx);
      mmx.push_back(ss.mx);
      axmx.push_back(ss.axle_height_or_deflection);
    }
  }
  const std::string an = e.static_samples[0].from_axle_height ? "axle_height" : "deflection";
  s.channels.push_back(MakeChannel("fz", rz, mz, ax, an));
  s.channels.push_back(MakeChannel("fy", ry, my, ax, an));
  if (!rmx.empty()) s.channels.push_back(MakeChannel("mx", rmx, mmx, axmx, an));
  forces = rz;
  forces.insert(forces.end(), ry.begin(), ry.end());
  s.rms = Rms(forces);
  s.rms_unit = "N";
  s.n = static_cast<int>(e.static_samples.size());
}

// Fills s with the rolling samples' re channel against load.
void ScoreRolling(const ExperimentData& e, const model::TireParams<double>& p, const model::Switches& sw,
                  double nominal_load, ExperimentScore& s) {
  std::vector<double> r, meas, load;
  for (const RollingSample& rs : e.rolling_samples) {
    r.push_back(Predict(p, sw, rs, nominal_load) - rs.re);
    meas.push_back(rs.re);
    load.push_back(rs.fz);
  }
  s.channels.push_back(MakeChannel("re", r, meas, load, "fz"));
  s.rms = Rms(r);
  s.rms_unit = "m";
  s.n = static_cast<int>(e.rolling_samples.size());
}

// Fills s with the run's channels against x: the cleat's fz (and fx), or the step's axle rise.
void ScoreEnvelopeRun(const EnvelopeRun& run, const model::TireParams<double>& p, const model::Switches& sw,
                      ExperimentScore& s) {
  const model::Tandem<double> t = model::MakeTandem(p, model::ContactHalfLength(p, sw, run.fz0, run.camber));
  std::vector<double> r1, m1, r2, m2, r3, m3, xs;
  for (const EnvelopeSample& es : run.samples) {
    xs.push_back(es.x);
    if (run.fixed_axle) {
      const model::CleatForces<double> f = model::CleatResponse(p, t, run.road, es.x, run.fz0);
      r1.push_back(f.fz - es.fz);
      m1.push_back(es.fz);
      if (run.has_fx) r2.push_back(f.fx - es.fx), m2.push_back(es.fx);
    } else {
      r3.push_back(model::StepAxleRise(p, t, run.road, es.x, es.fz, run.fz0) - es.rise);
      m3.push_back(es.rise);
    }
  }
  if (run.fixed_axle) {
    s.channels.push_back(MakeChannel("fz", r1, m1, xs, "x"));
    if (run.has_fx) s.channels.push_back(MakeChannel("fx", r2, m2, xs, "x"));
    r1.insert(r1.end(), r2.begin(), r2.end());
    s.rms = Rms(r1);
    s.rms_unit = "N";
  } else {
    s.channels.push_back(MakeChannel("rise", r3, m3, xs, "x"));
    s.rms = Rms(r3);
    s.rms_unit = "m";
  }
  s.n = static_cast<int>(run.samples.size());
}

// Sets s's channels to the footprints' a and b against load (nrmse against the campaign's ranges).
void ScoreFootprints(const ExperimentData& e, const model::TireParams<double>& p, const model::Switches& sw,
                     double range_a, double range_b, ExperimentScore& s) {
  std::vector<double> ra, rb, ma, mb, load;
  for (const FootprintSample& f : e.footprint_samples) {
    ra.push_back(model::ContactHalfLength(p, sw, f.fz, f.camber) - f.print.a_m);
    rb.push_back(model::ContactHalfWidth(p, f.fz) - f.print.b_m);
    ma.push_back(f.print.a_m);
    mb.push_back(f.print.b_m);
    load.push_back(f.fz);
  }
  s.channels = {MakeChannel("a", ra, ma, load, "fz", range_a), MakeChannel("b", rb, mb, load, "fz", range_b)};
  ra.insert(ra.end(), rb.begin(), rb.end());
  s.rms = Rms(ra);
  s.rms_unit = "m";
  s.n = static_cast<int>(e.footprint_samples.size());
}

// The requested free set: everything but R0, adjusted by the options.
std::array<bool, kNumParams> RequestedFree(const StaticOptions& o) {
  std::array<bool, kNumParams> requested{};
  requested.fill(true);
  requested[Idx(P::R0)] = false;
  for (P p : o.also_free) requested[Idx(p)] = true;
  for (P p : o.fixed) requested[Idx(p)] = false;
  return requested;
}

// Which parameters the data can see at all under this model; nullopt when no experiment can be fitted.
std::optional<std::array<bool, kNumParams>> Visible(const Measurements& m, const model::Switches& sw,
                                                    const model::ParamVector& x) {
  ceres::Problem probe;
  StaticBlock xp = GatherStatic(x);
  std::array<double, kPositionBlock> ep{};
  // Whether a parameter acts at all: a few hundred samples of each
  // experiment, over its whole record, say it as well as all of them.
  constexpr std::size_t kProbeSamples = 256;
  if (AddResiduals(probe, xp.data(), ep.data(), m, sw, ChannelScales{}, Loss::none, StaticLanes::All(),
                   kProbeSamples) == 0)
    return std::nullopt;
  return Influential(probe);
}

// The load factor of every measuring position for the offsets e_pos.
std::vector<double> PositionFactors(const std::array<double, kPositionBlock>& e_pos, int num_positions) {
  std::vector<double> f;
  for (int q = 0; q < num_positions; ++q) f.push_back(PositionFactor(e_pos.data(), q, num_positions));
  return f;
}

// w with each channel's pooled residual RMS over the fitted experiments at x (floored; w's own if none).
ChannelScales PooledScales(const Measurements& m, const StaticOptions& o, const model::ParamVector& x,
                           const std::vector<double>& factors, ChannelScales w) {
  std::map<std::string, std::pair<double, int>> sum;  // channel -> (sum of squares, n)
  for (const ExperimentScore& e : Score(m, x, o.model, factors)) {
    if (!e.fitted) continue;
    for (const ChannelScore& c : e.channels) {
      sum[c.channel].first += c.rms * c.rms * c.n;
      sum[c.channel].second += c.n;
    }
  }
  const auto pooled = [&](const char* channel, double fallback, double floor) {
    const auto it = sum.find(channel);
    if (it == sum.end() || it->second.second == 0) return fallback;
    return std::max(std::sqrt(it->second.first / it->second.second), floor);
  };
  w.fz = pooled("fz", w.fz, 1e-3);
  w.fy = pooled("fy", w.fy, 1e-3);
  w.mx = pooled("mx", w.mx, 1e-5);
  w.re = pooled("re", w.re, 1e-8);
  return w;
}

// The two-pass solve's state: Ceres holds pointers into block and e_pos, and
// the covariance is taken from the last problem (it orders the blocks by
// address: e_pos below block, as on the stack before this struct).
struct TwoPass {
  ChannelScales w;
  std::array<double, kPositionBlock> e_pos{};
  StaticBlock block{};
  std::unique_ptr<ceres::Problem> problem;
  Solved solved;
};

// Pass 1's initial cost; s holds the last pass's problem, solution and scales, x its parameters.
// Pass 1 with nominal channel scales, pass 2 with the scales estimated
// from the pass-1 residuals, so channels weigh by their real noise.
double SolveTwoPasses(const Measurements& m, const StaticOptions& o, const model::Switches& sw,
                      const std::array<bool, kNumParams>& free, model::ParamVector& x, TwoPass& s) {
  double initial_cost = kNaN;
  for (int pass = 0; pass < 2; ++pass) {
    s.problem = std::make_unique<ceres::Problem>();
    s.solved = SolveOnce(m, o, sw, s.w, free, s.block.data(), s.e_pos.data(), s.problem.get());
    ScatterStatic(s.block, x);
    if (pass == 0) initial_cost = s.solved.summary.initial_cost;
    if (!s.solved.summary.IsSolutionUsable()) break;
    if (pass == 0) s.w = PooledScales(m, o, x, PositionFactors(s.e_pos, m.num_positions), s.w);
  }
  return initial_cost;
}

// Residuals per group of the static fit's sandwich covariance: 24 samples
// of three channels, a branch of synth's loops, over which the misfit of a
// loop's shape (the rig's own hysteresis, say) stays of one sign.
constexpr int kStaticSandwichGroup = 72;

// Fills s's std, identified and correlation from the covariance scaled by
// sigma_scale^2, or says in message why not. Each std is the larger of
// that and the block sandwich's (over groups of kStaticSandwichGroup
// residuals, the position factors e_pos marginalised), the correlations the
// sandwich's when it has them. Both come from one evaluation of the
// residuals and the Jacobian at the solution: the model's covariance is
// (J^T J)^-1 over the free parameters and offsets, refused as
// rank-deficient below a reciprocal condition number of 1e-14 of J^T J
// (WellConditioned: the test of Ceres's DENSE_SVD covariance, which took a
// dense SVD of the whole tall Jacobian for it).
void StaticCovariance(ceres::Problem& problem, StaticBlock& block, double* e_pos, double sigma_scale,
                      ParameterState& s, std::string& message) {
  constexpr double kMinReciprocalCondition = 1e-14;
  const std::optional<Evaluation> ev = EvaluateOver(problem, {block.data(), e_pos});
  if (!ev) {
    message += "; covariance could not be evaluated at the solution";
    return;
  }
  const Eigen::MatrixXd h = NormalMatrix(ev->jacobian);
  if (!WellConditioned(h, kMinReciprocalCondition)) {
    message += "; covariance rank-deficient: the free parameters are not separately "
               "identifiable from these experiments";
    return;
  }
  // Every direction kept (the columns of held blocks, all zero, aside).
  const Eigen::MatrixXd bi = ScaledPseudoInverse(h, 0.5 * kMinReciprocalCondition);
  const int t = problem.ParameterBlockTangentSize(block.data());
  std::vector<double> model_based =
      bi.size() ? TangentToAmbient(problem, block.data(), bi.topLeftCorner(t, t)) : std::vector<double>{};
  if (model_based.size() != kNumStaticParams * kNumStaticParams) {
    message += "; covariance could not be formed";
    return;
  }
  for (double& v : model_based) v *= sigma_scale * sigma_scale;
  const Eigen::MatrixXd meat = GroupMeat(*ev, Chunks(problem, kStaticSandwichGroup));
  const std::vector<double> merged =
      LargerOfTheTwo(model_based,
                     meat.size() ? SandwichOnFirstBlock(problem, block.data(), bi, meat) : std::vector<double>{},
                     kNumStaticParams);
  Eigen::Matrix<double, kNumStaticParams, kNumStaticParams, Eigen::RowMajor> c;
  std::copy(merged.begin(), merged.end(), c.data());
  const auto at = [](std::size_t k) { return Idx(model::kStaticParams[k]); };
  for (std::size_t k = 0; k < kNumStaticParams; ++k) {
    const std::size_t i = at(k);
    if (!s.free[i] || !(c(k, k) > 0)) continue;
    s.std[i] = std::sqrt(c(k, k));
    s.identified[i] = true;
  }
  for (std::size_t k = 0; k < kNumStaticParams; ++k)
    for (std::size_t l = 0; l < kNumStaticParams; ++l)
      if (s.identified[at(k)] && s.identified[at(l)])
        s.correlation(at(k), at(l)) = c(k, l) / (s.std[at(k)] * s.std[at(l)]);
}

// The pooled lag-1 autocorrelation of the residuals of the fitted static
// runs, channel by channel in recorded order (0 when there are none).
double LagOneAutocorrelation(const std::vector<ExperimentScore>& experiments) {
  double sum = 0;  // of each channel's lag-1 products over its variance
  std::size_t n = 0;
  for (const ExperimentScore& e : experiments) {
    if (!e.fitted || e.type != model::ExperimentType::static_load) continue;
    for (const ChannelScore& c : e.channels) {
      const std::vector<double>& r = c.residual;
      if (r.size() < 3) continue;
      const double mean = std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size());
      double var = 0, lag = 0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        var += (r[i] - mean) * (r[i] - mean);
        if (i + 1 < r.size()) lag += (r[i] - mean) * (r[i + 1] - mean);
      }
      if (!(var > 0)) continue;
      sum += lag / var * static_cast<double>(r.size());
      n += r.size();
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// The mean nrmse of the fitted experiments the static fit scores (NaN if none), each one reported.
double StaticNrmse(const std::vector<ExperimentScore>& experiments, const StaticOptions& o) {
  double acc = 0;
  int k = 0;
  for (const ExperimentScore& e : experiments) {
    // Footprints, steps and cleats are fitted (and reported) by their own fits.
    using model::ExperimentType;
    if (!e.fitted || !std::isfinite(e.nrmse) || e.type == ExperimentType::footprint || e.type == ExperimentType::step ||
        e.type == ExperimentType::cleat_fixed_axle || e.type == ExperimentType::relaxation)
      continue;
    acc += e.nrmse;
    ++k;
    if (o.progress)
      o.progress("fitted " + e.id + " (" + std::string(model::TypeName(e.type)) + "): rms " + std::to_string(e.rms) +
                 " " + e.rms_unit + ", nrmse " + std::to_string(e.nrmse));
  }
  return k ? acc / k : kNaN;
}

}  // namespace

std::vector<ExperimentScore> Score(const Measurements& m, const model::ParamVector& x,
                                   const model::ExtensionSet& ext,
                                   const std::vector<double>& position_factors) {
  const model::Switches sw = model::Switches::From(ext);
  const model::TireParams<double> p = model::Unpack(x.data());
  std::vector<ExperimentScore> out;
  // The footprint channels' ranges: every print's a and b (one print has none).
  std::vector<double> all_a, all_b;
  for (const ExperimentData& e : m.experiments)
    for (const FootprintSample& f : e.footprint_samples) {
      all_a.push_back(f.print.a_m);
      all_b.push_back(f.print.b_m);
    }
  const double range_a = Range(all_a), range_b = Range(all_b);
  for (const ExperimentData& e : m.experiments) {
    ExperimentScore s;
    s.id = e.id;
    s.type = e.type;
    s.holdout = e.holdout;
    s.fitted = Fitted(e);
    s.camber = e.camber;
    if (!e.supported) {
      s.note = "not used: no model for this experiment type in this version";
      out.push_back(s);
      continue;
    }
    if (e.holdout) s.note = "held out: scored, never fitted";
    if (!e.static_samples.empty()) ScoreStatic(e, p, sw, position_factors, s);
    if (!e.rolling_samples.empty()) ScoreRolling(e, p, sw, m.nominal_load, s);
    for (const EnvelopeRun& run : e.envelope_runs) ScoreEnvelopeRun(run, p, sw, s);
    if (!e.footprint_samples.empty()) ScoreFootprints(e, p, sw, range_a, range_b, s);
    s.nrmse = CombinedNrmse(s.channels);
    out.push_back(s);
  }
  return out;
}

ChannelScore MakeChannel(const std::string& name, const std::vector<double>& residual,
                         const std::vector<double>& measured, const std::vector<double>& abscissa,
                         const std::string& abscissa_name, double range) {
  ChannelScore c;
  c.channel = name;
  c.residual = residual;
  c.measured = measured;
  c.abscissa = abscissa;
  c.abscissa_name = abscissa_name;
  c.n = static_cast<int>(residual.size());
  c.rms = Rms(residual);
  if (std::isnan(range)) range = Range(measured);
  c.nrmse = range > 0 ? c.rms / range : kNaN;
  return c;
}

namespace {

// The root mean square of the finite nrmse of the channels `keep` accepts (NaN if none).
double RmsOfNrmse(const std::vector<ChannelScore>& channels, bool (*keep)(const ChannelScore&)) {
  double acc = 0;
  int k = 0;
  for (const ChannelScore& c : channels)
    if (std::isfinite(c.nrmse) && keep(c)) acc += c.nrmse * c.nrmse, ++k;
  return k ? std::sqrt(acc / k) : kNaN;
}

}  // namespace

bool CarriesSignal(const ChannelScore& c) {
  const double noise = RobustNoise(c.measured);
  if (!std::isfinite(noise)) return true;
  const double n = static_cast<double>(c.measured.size());
  const double mean = std::accumulate(c.measured.begin(), c.measured.end(), 0.0) / n;
  double var = 0;
  for (double v : c.measured) var += (v - mean) * (v - mean);
  return std::sqrt(var / n) > kSignalToNoise * noise;
}

double CombinedNrmse(const std::vector<ChannelScore>& channels) {
  return RmsOfNrmse(channels, [](const ChannelScore&) { return true; });
}

double SignalNrmse(const std::vector<ChannelScore>& channels) { return RmsOfNrmse(channels, CarriesSignal); }

StaticFit FitStatic(const Measurements& m, const StaticOptions& o) {
  StaticFit res;
  ParameterState& st = res.state;
  StaticReport& rep = res.report;
  st.model = o.model;
  st.std.fill(kNaN);
  st.correlation = Eigen::MatrixXd::Constant(kNumParams, kNumParams, kNaN);
  const model::Switches sw = model::Switches::From(o.model);

  model::ParamVector x = o.start ? *o.start : model::DefaultParams();
  if (!o.start && m.unloaded_radius) x[Idx(P::R0)] = *m.unloaded_radius;

  const std::array<bool, kNumParams> requested = RequestedFree(o);
  // Probed where every switched-on mechanism acts (its planted parameters
  // at their nominal size when they start at zero).
  const std::optional<std::array<bool, kNumParams>> used = Visible(m, sw, model::WithNominalPlants(o.model, x));
  if (!used) {
    // Nothing to fit is not a failure: the later stages fit what the
    // campaign informs on these values (a campaign of relaxation runs, of
    // footprints, ...), and fit.json marks the static parameters held.
    rep.converged = rep.usable = true;
    rep.message = o.start ? "no static experiment: the static parameters are held at their start values"
                          : "no static experiment: the static parameters are held at their defaults";
    res.experiments = Score(m, x, o.model, {});
    st.value = x;
    return res;
  }
  for (std::size_t i = 0; i < kNumParams; ++i) st.free[i] = requested[i] && (*used)[i];

  TwoPass s;
  s.block = GatherStatic(x);
  rep.initial_cost = SolveTwoPasses(m, o, sw, st.free, x, s);
  const ceres::Solver::Summary& sum = s.solved.summary;
  rep.scales = s.w;
  st.value = x;
  rep.final_cost = sum.final_cost;
  rep.iterations = static_cast<int>(sum.iterations.size());
  rep.num_residuals = s.solved.n;
  rep.converged = sum.termination_type == ceres::CONVERGENCE;
  rep.usable = sum.IsSolutionUsable();
  rep.message = sum.message;

  rep.position_factors = PositionFactors(s.e_pos, m.num_positions);
  rep.position_values = m.position_values;
  const int p_free = static_cast<int>(std::count(st.free.begin(), st.free.end(), true)) +
                     std::max(0, m.num_positions - 1);
  const int dof = s.solved.n - p_free;
  rep.sigma_scale = dof > 0 ? std::sqrt(2.0 * sum.final_cost / dof) : kNaN;
  res.experiments = Score(m, x, o.model, rep.position_factors);
  rep.residual_autocorrelation = LagOneAutocorrelation(res.experiments);
  const double rho = std::max(0.0, rep.residual_autocorrelation);
  rep.std_inflation = std::sqrt((1 + rho) / (1 - std::min(rho, 0.99)));
  if (rep.usable && p_free > 0 && dof > 0)
    StaticCovariance(*s.problem, s.block, s.e_pos.data(), rep.sigma_scale * rep.std_inflation, st, rep.message);

  res.nrmse = StaticNrmse(res.experiments, o);
  return res;
}

}  // namespace mcswift::fit
