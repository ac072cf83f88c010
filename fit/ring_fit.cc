#include "fit/ring_fit.h"

#include <ceres/ceres.h>

#include <cmath>

#include "fit/covariance.h"
#include "fit/modal.h"

namespace mcswift::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

model::RingParams<double> WithQ(model::RingParams<double> p, const double* q) {
  p.f_xz = q[0];
  p.f_y = q[1];
  p.f_gp = q[2];
  p.f_theta = q[3];
  p.zeta_xz = q[4];
  p.zeta_y = q[5];
  p.zeta_gp = q[6];
  p.zeta_theta = q[7];
  return p;
}

struct Weights {
  double fx = 1, fy = 1, fz = 1;  // 1 / noise
};

// Residuals of one run: (simulated - measured) / noise for fx, fy, fz.
struct DrumResidual {
  const DrumMeasurement* run;
  model::RingParams<double> base;
  Weights w;
  bool use_fy;
  bool operator()(const double* q, double* r) const {
    const sim::DrumRun s = sim::SimulateDrumCleat(WithQ(base, q), run->contact, run->tandem, run->cleat);
    const std::size_t n = run->fz.size();
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool have = s.ok && i < s.fz.size();
      r[k++] = have ? (s.fx[i] - run->fx[i]) * w.fx : 1e3;
      r[k++] = have ? (s.fz[i] - run->fz[i]) * w.fz : 1e3;
      if (use_fy) r[k++] = have ? (s.fy[i] - run->fy[i]) * w.fy : 1e3;
    }
    return true;
  }
};

bool Cambered(const DrumMeasurement& r) { return std::abs(r.contact.camber) > 1e-3; }

}  // namespace

RingFit FitRing(const std::vector<DrumMeasurement>& runs, model::RingParams<double> start, int threads) {
  RingFit out;
  out.value = start;
  if (runs.empty()) {
    out.message = "no drum runs";
    return out;
  }
  // Modal estimates of the free decays: the belt's vertical mode on the drum
  // (belt spring and contact in parallel for the belt mass) is looked for
  // within 25 % of where the start puts it; found, it moves the start of
  // f_xz. The strongest mode of fz need not be that one (slip and lateral
  // modes show in fz at camber).
  const double c_rz = runs[0].contact.c_rz;
  const double predicted = std::sqrt(std::pow(2 * kPi * start.f_xz, 2) + c_rz / start.m_b) / (2 * kPi);
  double f_loaded = 0;
  int seen = 0;
  for (const DrumMeasurement& r : runs) {
    const std::size_t tail = r.fz.size() / 2;
    const std::vector<double> decay(r.fz.begin() + static_cast<std::ptrdiff_t>(tail), r.fz.end());
    const Mode* best = nullptr;
    const std::vector<Mode> modes = StableModes(decay, r.cleat.fs, 0.75 * predicted, 1.25 * predicted);
    for (const Mode& m : modes)
      if (!best || m.amplitude > best->amplitude) best = &m;
    if (best) f_loaded += best->f, ++seen;
  }
  if (seen) {
    f_loaded /= seen;
    out.loaded_f[0] = f_loaded;
    const double w2 = std::pow(2 * kPi * f_loaded, 2) - c_rz / start.m_b;
    if (w2 > 0) start.f_xz = std::sqrt(w2) / (2 * kPi);
  }
  double q[8] = {start.f_xz, start.f_y, start.f_gp, start.f_theta,
                 start.zeta_xz, start.zeta_y, start.zeta_gp, start.zeta_theta};
  ceres::Problem problem;
  int n_res = 0;
  for (const DrumMeasurement& r : runs) {
    Weights w;
    w.fx = 1 / std::max(RobustNoise(r.fx), 1e-6);
    w.fz = 1 / std::max(RobustNoise(r.fz), 1e-6);
    w.fy = 1 / std::max(RobustNoise(r.fy), 1e-6);
    const bool use_fy = Cambered(r);
    const int m = static_cast<int>(r.fz.size()) * (use_fy ? 3 : 2);
    n_res += m;
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = 1e-4;
    problem.AddResidualBlock(new ceres::NumericDiffCostFunction<DrumResidual, ceres::CENTRAL, ceres::DYNAMIC, 8>(
                                 new DrumResidual{&r, start, w, use_fy}, ceres::TAKE_OWNERSHIP, m, nd),
                             nullptr, q);
  }
  for (int i = 0; i < 4; ++i) {
    problem.SetParameterLowerBound(q, i, 0.3 * q[i]);
    problem.SetParameterUpperBound(q, i, 3.0 * q[i]);
    problem.SetParameterLowerBound(q, 4 + i, 1e-4);
    problem.SetParameterUpperBound(q, 4 + i, 0.95);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.num_threads = threads;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.message = summary.message;
  out.value = WithQ(start, q);
  const std::vector<double> c = summary.IsSolutionUsable() ? BlockCovariance(problem, q, 8) : std::vector<double>{};
  const double s2 = std::max(1.0, 2 * summary.final_cost / std::max(1, n_res - 8));
  for (int i = 0; i < 8; ++i) out.std[static_cast<std::size_t>(i)] = c.empty() ? NAN : std::sqrt(c[i * 9] * s2);
  out.rms = std::sqrt(2 * summary.final_cost / std::max(1, n_res));  // in units of the noise
  return out;
}

}  // namespace mcswift::fit
