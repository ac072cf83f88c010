// The tandem's residual functor (MODEL.md section 6, STYLE.md item 5): one
// step or fixed-axle cleat run against the cam model, for the four tandem
// parameters q = {p_ae, p_be, c_e, p_ls} and the contact length's camber
// law q_ag1, q_ag2 (kTandemBlockParams). The weighted residuals of a run
// (RunResiduals) are shared by the Ceres polish (EnvelopeRunResidual, smooth
// max) and the derivative-free global search (double, exact max, thinned).
#pragma once

#include <ceres/ceres.h>

#include <cmath>
#include <cstddef>

#include "fit/measurements.h"
#include "fit/residuals.h"
#include "model/contact_patch.h"
#include "model/tandem.h"

namespace mcswift::fit {

// Standard deviations weighting each channel of the runs.
struct EnvelopeWeights {
  double rise = 5e-5, fz = 5.0, fx = 5.0;  // m, N, N: nominal, then re-estimated
};

// The parameters of the tandem fit's block q: the tandem's four and the
// contact length's camber law (q_ag1, q_ag2; with camber_contact_length on,
// ls = p_ls 2 a(Fz, 0) (1 + q_ag1 |g| + q_ag2 g^2)), which the fit frees
// where nothing before it identified them (no footprints) and holds at x's
// values otherwise.
inline constexpr int kTandemBlock = 6;
inline constexpr model::P kTandemBlockParams[kTandemBlock] = {model::P::p_ae, model::P::p_be,  model::P::c_e,
                                                              model::P::p_ls, model::P::q_ag1, model::P::q_ag2};

// The tandem at run `run` for the block q (the other parameters from x).
template <class T>
model::Tandem<T> TandemOf(const T* q, const model::ParamVector& x, const model::Switches& sw,
                          const EnvelopeRun& run) {
  const model::TireParams<double> p = model::Unpack(x.data());
  model::Switches at_zero = sw;  // the contact length without its camber law
  at_zero.camber_contact_length = false;
  const double a0 = model::ContactHalfLength(p, at_zero, run.fz0, 0.0);
  const double g = std::abs(run.camber);
  const T law = sw.camber_contact_length ? T(1) + q[4] * g + q[5] * (g * g) : T(1);
  return {q[0] * p.R0, q[1] * p.R0, q[2], q[3] * T(2 * a0) * law};
}

// All residuals of one run, weighted: the step's axle rise, or the cleat's Fz
// (and Fx when measured). `stride` thins the samples for the global stage.
template <class T>
void RunResiduals(const T* q, const model::ParamVector& x, const model::Switches& sw, const EnvelopeRun& run,
                  const EnvelopeWeights& w, double tau, int stride, T* r) {
  const model::TireParams<double> pd = model::Unpack(x.data());
  model::TireParams<T> p{};
  p.R0 = T(pd.R0);
  p.c_z0 = T(pd.c_z0);
  p.c_z1 = T(pd.c_z1);
  const model::Tandem<T> t = TandemOf(q, x, sw, run);
  int k = 0;
  for (std::size_t i = 0; i < run.samples.size(); i += static_cast<std::size_t>(stride)) {
    const EnvelopeSample& s = run.samples[i];
    if (run.fixed_axle) {
      const model::CleatForces<T> f = model::CleatResponse(p, t, run.road, s.x, run.fz0, tau);
      r[k++] = (f.fz - s.fz) / w.fz;
      if (run.has_fx) r[k++] = (f.fx - s.fx) / w.fx;
    } else {
      r[k++] = (model::StepAxleRise(p, t, run.road, s.x, s.fz, run.fz0, tau) - s.rise) / w.rise;
    }
  }
}

// The number of residuals RunResiduals writes for `run` at `stride`.
inline int NumResiduals(const EnvelopeRun& run, int stride) {
  const int n = static_cast<int>((run.samples.size() + static_cast<std::size_t>(stride) - 1) /
                                 static_cast<std::size_t>(stride));
  return run.fixed_axle && run.has_fx ? 2 * n : n;
}

// One run, every sample: tau > 0 the smooth max of the cam model (log-sum-exp
// of width tau, m), which the polish needs for its derivatives; tau = 0 the
// exact max. x: the other parameters (the radial law, and the contact-length
// law that sets ls = p_ls 2a).
class EnvelopeRunResidual {
 public:
  static constexpr int kParams = kTandemBlock;
  EnvelopeRunResidual(const EnvelopeRun& run, const model::ParamVector& x, const model::Switches& sw,
                      const EnvelopeWeights& w, double tau)
      : run_(run), x_(x), sw_(sw), w_(w), tau_(tau) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    RunResiduals(q, x_, sw_, run_, w_, tau_, 1, r);
    return AllFinite(r, NumResiduals(run_, 1));
  }

  // A dynamic number of residuals: NumResiduals(run, 1).
  static ceres::CostFunction* Create(const EnvelopeRun& run, const model::ParamVector& x, const model::Switches& sw,
                                     const EnvelopeWeights& w, double tau) {
    return new ceres::AutoDiffCostFunction<EnvelopeRunResidual, ceres::DYNAMIC, kParams>(
        new EnvelopeRunResidual(run, x, sw, w, tau), NumResiduals(run, 1));
  }

 private:
  const EnvelopeRun run_;
  const model::ParamVector x_;
  const model::Switches sw_;
  const EnvelopeWeights w_;
  const double tau_;
};

}  // namespace mcswift::fit
