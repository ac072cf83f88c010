// The drum cleat run's residual functor (MODEL.md section 8, STYLE.md item 5).
// Each evaluation integrates the rigid ring over the run. The residuals are
// evaluated in double (sim::SimulateDrumCleat); the Jacobian of the ring's
// frequencies and damping ratios, the run's timing and the belt's masses
// comes from one run in ceres::Jet, forward-mode automatic differentiation
// through the fixed-step RK4 integration (sim::SimulateDrumCleatRk4), and
// the contact length's camber law's from central differences in double (the
// contact is built again by model::MakeDrumSetup, in double only). Also
// here: which ring parameters the drum runs fit, and one run simulated with
// a given ring, which the fit's scoring shares.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include "fit/residuals.h"
#include "fit/ring_fit.h"
#include "model/drum_contact.h"
#include "model/rig_mode.h"
#include "model/rigid_ring.h"
#include "sim/drum.h"

namespace mcswift::fit {

// A ring parameter the drum runs identify, with its registry entry.
template <class T>
struct RingFieldOf {
  T model::RingParams<T>::*field;
  model::P param;
};
using RingField = RingFieldOf<double>;

// The ring parameters the drum runs identify, in the order of the fit's block.
template <class T>
inline constexpr RingFieldOf<T> kRingFittedOf[8] = {
    {&model::RingParams<T>::f_xz, model::P::f_xz},       {&model::RingParams<T>::f_y, model::P::f_y},
    {&model::RingParams<T>::f_gp, model::P::f_gp},       {&model::RingParams<T>::f_theta, model::P::f_theta},
    {&model::RingParams<T>::zeta_xz, model::P::zeta_xz}, {&model::RingParams<T>::zeta_y, model::P::zeta_y},
    {&model::RingParams<T>::zeta_gp, model::P::zeta_gp}, {&model::RingParams<T>::zeta_theta, model::P::zeta_theta}};
inline constexpr auto& kRingFitted = kRingFittedOf<double>;

template <class T>
model::RingParams<T> WithRingQ(model::RingParams<T> p, const T* q) {
  for (int k = 0; k < 8; ++k) p.*kRingFittedOf<T>[k].field = q[k];
  return p;
}

// The belt's mass and inertias: held unless asked, a block of their own.
template <class T>
inline constexpr RingFieldOf<T> kRingMassesOf[3] = {{&model::RingParams<T>::m_b, model::P::m_b},
                                                    {&model::RingParams<T>::I_bx, model::P::I_bx},
                                                    {&model::RingParams<T>::I_by, model::P::I_by}};
inline constexpr auto& kRingMasses = kRingMassesOf<double>;

template <class T>
model::RingParams<T> WithRingMasses(model::RingParams<T> p, const T* mass) {
  for (int k = 0; k < 3; ++k) p.*kRingMassesOf<T>[k].field = mass[k];
  return p;
}

// A run's contact and tandem built from x at the run's operating
// point (its source's switches, load, speed and slip model).
inline model::DrumSetup DrumSetupFrom(const DrumMeasurement& run, const model::ParamVector& x) {
  return model::MakeDrumSetup(x, run.source.sw, run.source.fz0, run.contact.camber, run.source.speed, run.source.mf,
                              {}, run.source.fz_nominal, run.source.structural);
}

// A run's contact and tandem; law (q_ag1, q_ag2), when given: the
// contact built again with it.
inline model::DrumSetup DrumSetupOf(const DrumMeasurement& run, const double* law) {
  if (!law) return {run.contact, run.tandem};
  model::ParamVector x = run.source.x;
  x[model::Idx(model::P::q_ag1)] = law[0];
  x[model::Idx(model::P::q_ag2)] = law[1];
  return DrumSetupFrom(run, x);
}

// The rig artefact drum_unevenness's block, in this order (sim::DrumHarmonics).
inline constexpr auto& kDrumUnevennessParams = model::kDrumHarmonicParams;
// The pre-roll of a run on an uneven drum (sim::DrumCleat::preroll): the
// ring's start from rest decays by then, the drum's waves being slow.
inline constexpr double kUnevennessPreroll = 0.1;  // s

// A run's cleat on a drum with unevenness h (kDrumUnevennessParams), with the pre-roll.
inline sim::DrumCleat UnevenCleat(sim::DrumCleat cleat, const double* h) {
  cleat.unevenness = sim::DrumHarmonics(h, 2, cleat.drum_radius);
  cleat.preroll = kUnevennessPreroll;
  return cleat;
}

// One run simulated with a ring and the cleat's position at t = 0; the
// residual springs follow the ring (model::ResidualStiffness; in T their
// derivatives reach the contact). In double by the
// run's integrator; in a ceres::Jet by RK4. uneven: the drum's unevenness
// in place of the run's (kDrumUnevennessParams).
template <class T>
sim::DrumRunT<T> SimulateDrumRun(const DrumMeasurement& run, const model::RingParams<T>& ring, const T& start,
                                 const double* law = nullptr, const double* uneven = nullptr) {
  model::DrumSetup s = DrumSetupOf(run, law);
  sim::DrumCleat cleat = uneven ? UnevenCleat(run.cleat, uneven) : run.cleat;
  if constexpr (std::is_same_v<T, double>) {
    cleat.start = start;
    return sim::SimulateDrumCleat(ring, s.contact, s.tandem, cleat);
  } else {
    return sim::SimulateDrumCleatRk4(ring, s.contact, s.tandem, cleat, start);
  }
}

// On an uneven drum the record's static level is not the model's: the
// campaign's reader takes it from the record's head, where the drum's
// swell already is (and the head's noise with it, an offset of the whole
// record). Each simulated channel is then shifted to the record's mean
// over the record, which leaves the level out of the fit (one degree of
// freedom per channel); a run that ended early is left as it is.
template <class T>
void MatchRecordLevels(const DrumMeasurement& run, sim::DrumRunT<T>& s) {
  if (!s.ok || s.fz.size() < run.fz.size()) return;
  using Pair = std::pair<std::vector<T>*, const std::vector<double>*>;
  for (const auto& [simv, meas] : {Pair{&s.fx, &run.fx}, Pair{&s.fy, &run.fy}, Pair{&s.fz, &run.fz},
                                   Pair{&s.mx, &run.mx}, Pair{&s.my, &run.my}, Pair{&s.mz, &run.mz}}) {
    const std::size_t n = std::min(simv->size(), meas->size());
    if (n == 0) continue;
    T shift(0);
    for (std::size_t i = 0; i < n; ++i) shift += (*meas)[i] - (*simv)[i];
    shift /= static_cast<double>(n);
    for (T& v : *simv) v += shift;
  }
}

// Channel weights of a run.
struct DrumWeights {
  double fx = 1, fy = 1, fz = 1;  // 1 / noise
  double mx = 1, my = 1, mz = 1;
};

// The moments a run's residuals take, when recorded over the whole run:
// my (the wind-up's) always, mx and mz with fy (a cambered run: at camber
// 0 a symmetric tyre's camber and yaw modes stay still, as its fy does).
struct DrumMoments {
  bool mx = false, my = false, mz = false;
  int Count() const { return int{mx} + int{my} + int{mz}; }
};

inline DrumMoments MomentsUsed(const DrumMeasurement& run, bool use_fy) {
  const auto whole = [&](const std::vector<double>& v) { return !v.empty() && v.size() == run.fz.size(); };
  return {use_fy && whole(run.mx), whole(run.my), use_fy && whole(run.mz)};
}

// The rig artefact rig_resonance's block, in this order (model::RigModeResponse).
inline constexpr model::P kRigModeParams[5] = {model::P::rig_hz, model::P::rig_zeta, model::P::rig_gain_fx,
                                               model::P::rig_gain_fy, model::P::rig_gain_fz};

// A simulated run's force channels as the load cell reads them through the
// rig's mode rig = {hz, zeta, gain_fx, gain_fy, gain_fz} (nullptr: no mode).
template <class T>
void ThroughRigMode(const double* rig, double fs, sim::DrumRunT<T>& s) {
  if (!rig || !s.ok) return;
  s.fx = model::RigModeResponse(s.fx, fs, rig[0], rig[1], rig[2]);
  s.fy = model::RigModeResponse(s.fy, fs, rig[0], rig[1], rig[3]);
  s.fz = model::RigModeResponse(s.fz, fs, rig[0], rig[1], rig[4]);
}

// A simulated run as the campaign has it: read through the rig's mode
// (ThroughRigMode; rig nullptr: none) and, on an uneven drum, at the
// record's levels (MatchRecordLevels).
template <class T>
void AsRecorded(const DrumMeasurement& run, const double* rig, bool uneven, sim::DrumRunT<T>& s) {
  ThroughRigMode(rig, run.cleat.fs, s);
  if (uneven) MatchRecordLevels(run, s);
}

// Residuals of one run: (simulated - measured) / noise for fx, fz and, with
// use_fy (a cambered run), fy, then the recorded moments (MomentsUsed),
// sample by sample. A simulation that fails, or
// ends before the record, costs 1e3 per residual (in units of the noise),
// with a zero Jacobian: the evaluation stays finite and a ring that cannot
// be simulated loses on its cost. A non-finite residual (a NaN in the
// record) fails the evaluation. Parameter blocks: q (kRingFitted), the
// cleat's start, the masses (kRingMasses) and the contact length's camber
// law (q_ag1, q_ag2; used with law_free only), then with rig_mode the rig's
// mode (kRigModeParams), through which the simulated channels are read
// (ThroughRigMode), and with unevenness the drum's (kDrumUnevennessParams,
// in place of the run's). Jacobians: q, start and the masses from one run
// in ceres::Jet (12 derivatives with the masses', 9 without, 1 for the
// start alone, as in the timing pass; the rig's mode is linear in the
// forces, so the Jets pass through it), the law and the unevenness by
// central differences (2 double runs per parameter), the rig's mode by
// central differences of the mode alone on one double run. A run
// integrated by CVODE (not the drum's default) gets every Jacobian by
// central differences.
class DrumResidual : public ceres::CostFunction {
 public:
  // The central differences' relative step (the numeric cost function's before the Jet).
  static constexpr double kRelativeStep = 1e-4;

  DrumResidual(const DrumMeasurement& run, const model::RingParams<double>& base, const DrumWeights& w, bool use_fy,
               bool law_free, bool rig_mode = false, bool unevenness = false)
      : run_(run),
        base_(base),
        w_(w),
        use_fy_(use_fy),
        moments_(MomentsUsed(run, use_fy)),
        law_free_(law_free),
        rig_(rig_mode ? 4 : -1),
        uneven_(unevenness ? 4 + rig_mode : -1) {
    set_num_residuals(NumResiduals(run, use_fy));
    *mutable_parameter_block_sizes() = {8, 1, 3, 2};
    if (rig_mode) mutable_parameter_block_sizes()->push_back(5);
    if (unevenness) mutable_parameter_block_sizes()->push_back(4);
  }

  // The residuals in double (rig: the rig's mode, with rig_mode only;
  // uneven: the drum's unevenness, with unevenness only).
  bool operator()(const double* q, const double* start, const double* mass, const double* law, double* r,
                  const double* rig = nullptr, const double* uneven = nullptr) const {
    Assemble(Simulate(WithRingMasses(WithRingQ(base_, q), mass), start[0], law, rig, uneven), r);
    return AllFinite(r, num_residuals());
  }

  bool Evaluate(double const* const* x, double* r, double** jacobians) const override {
    if (!jacobians) return Residuals(x, r);
    double** J = jacobians;
    bool ok = false;
    if (run_.cleat.integrator.method != sim::IntegrateOptions::Method::rk4) {
      ok = Residuals(x, r);
      for (int b = 0; b < 3 && ok; ++b) ok = !J[b] || CentralJacobian(x, b, J[b]);
    } else if (J[2]) {
      ok = EvaluateJet<12>(x, r, J);
    } else if (J[0]) {
      ok = EvaluateJet<9>(x, r, J);
    } else if (J[1]) {
      ok = EvaluateJet<1>(x, r, J);
    } else {
      ok = Residuals(x, r);
    }
    if (ok && rig_ >= 0 && J[rig_]) ok = RigModeJacobian(x, J[rig_]);
    if (ok && uneven_ >= 0 && J[uneven_]) ok = CentralJacobian(x, uneven_, J[uneven_]);
    if (!ok || !J[3]) return ok;
    if (law_free_) return CentralJacobian(x, 3, J[3]);
    std::fill(J[3], J[3] + 2 * num_residuals(), 0.0);  // the law is not read
    return true;
  }

  static int NumResiduals(const DrumMeasurement& run, bool use_fy) {
    return static_cast<int>(run.fz.size()) * ((use_fy ? 3 : 2) + MomentsUsed(run, use_fy).Count());
  }

  static ceres::CostFunction* Create(const DrumMeasurement& run, const model::RingParams<double>& base,
                                     const DrumWeights& w, bool use_fy, bool law_free, bool rig_mode = false,
                                     bool unevenness = false) {
    return new DrumResidual(run, base, w, use_fy, law_free, rig_mode, unevenness);
  }

 private:
  const double* Rig(double const* const* x) const { return rig_ >= 0 ? x[rig_] : nullptr; }
  const double* Uneven(double const* const* x) const { return uneven_ >= 0 ? x[uneven_] : nullptr; }

  bool Residuals(double const* const* x, double* r) const {
    return (*this)(x[0], x[1], x[2], x[3], r, Rig(x), Uneven(x));
  }

  template <class T>
  void Assemble(const sim::DrumRunT<T>& s, T* r) const {
    const std::size_t n = run_.fz.size();
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool have = s.ok && i < s.fz.size();
      r[k++] = have ? (s.fx[i] - run_.fx[i]) * w_.fx : T(1e3);
      r[k++] = have ? (s.fz[i] - run_.fz[i]) * w_.fz : T(1e3);
      if (use_fy_) r[k++] = have ? (s.fy[i] - run_.fy[i]) * w_.fy : T(1e3);
      if (moments_.mx) r[k++] = have ? (s.mx[i] - run_.mx[i]) * w_.mx : T(1e3);
      if (moments_.my) r[k++] = have ? (s.my[i] - run_.my[i]) * w_.my : T(1e3);
      if (moments_.mz) r[k++] = have ? (s.mz[i] - run_.mz[i]) * w_.mz : T(1e3);
    }
  }

  // The residuals and the Jacobians of q, start and mass from one run in
  // ceres::Jet<double, N>: N = 12 q (derivatives 0-7), start (8), mass
  // (9-11); N = 9 q and start; N = 1 the start alone.
  template <int N>
  bool EvaluateJet(double const* const* x, double* r, double** J) const {
    using Jet = ceres::Jet<double, N>;
    constexpr int kStart = N == 1 ? 0 : 8;
    Jet q[8], mass[3], start(x[1][0], kStart);
    for (int k = 0; k < 8; ++k) q[k] = Jet(x[0][k]);
    for (int k = 0; k < 3; ++k) mass[k] = Jet(x[2][k]);
    if constexpr (N >= 9)
      for (int k = 0; k < 8; ++k) q[k].v[k] = 1;
    if constexpr (N == 12)
      for (int k = 0; k < 3; ++k) mass[k].v[9 + k] = 1;
    const model::RingParams<Jet> ring = WithRingMasses(WithRingQ(model::LiftRing<Jet>(base_), q), mass);
    const int m = num_residuals();
    std::vector<Jet> rj(static_cast<std::size_t>(m));
    Assemble(Simulate(ring, start, x[3], Rig(x), Uneven(x)), rj.data());
    for (int i = 0; i < m; ++i) {
      const Jet& v = rj[static_cast<std::size_t>(i)];
      r[i] = v.a;
      if (J[1]) J[1][i] = v.v[kStart];
      if constexpr (N >= 9)
        if (J[0])
          for (int k = 0; k < 8; ++k) J[0][8 * i + k] = v.v[k];
      if constexpr (N == 12)
        for (int k = 0; k < 3; ++k) J[2][3 * i + k] = v.v[9 + k];
    }
    return AllFinite(r, m);
  }

  // The run with a ring (in T) as the cell reads it: the contact law used
  // with law_free only, the rig's mode and the drum's unevenness when given.
  template <class T>
  sim::DrumRunT<T> Simulate(const model::RingParams<T>& ring, const T& start, const double* law, const double* rig,
                            const double* uneven) const {
    sim::DrumRunT<T> s = SimulateDrumRun(run_, ring, start, law_free_ ? law : nullptr, uneven);
    AsRecorded(run_, rig, uneven != nullptr, s);
    return s;
  }

  // The rig mode's block by central differences of the mode alone on the
  // run simulated once in double (the ring's response does not depend on
  // the mode); a failed run, a zero block, as the other blocks get.
  bool RigModeJacobian(double const* const* x, double* J) const {
    const int m = num_residuals();
    const sim::DrumRun base = SimulateDrumRun(run_, WithRingMasses(WithRingQ(base_, x[0]), x[2]), x[1][0],
                                              law_free_ ? x[3] : nullptr, Uneven(x));
    if (!base.ok) {
      std::fill(J, J + 5 * m, 0.0);
      return true;
    }
    std::vector<double> plus(static_cast<std::size_t>(m)), minus(plus);
    double rig[5];
    std::copy(x[4], x[4] + 5, rig);
    for (int j = 0; j < 5; ++j) {
      const double delta =
          std::max(std::sqrt(std::numeric_limits<double>::epsilon()), std::abs(x[4][j]) * kRelativeStep);
      for (auto [value, out] : {std::pair{x[4][j] + delta, &plus}, std::pair{x[4][j] - delta, &minus}}) {
        rig[j] = value;
        sim::DrumRun s = base;
        AsRecorded(run_, rig, uneven_ >= 0, s);
        Assemble(s, out->data());
      }
      rig[j] = x[4][j];
      for (int i = 0; i < m; ++i)
        J[i * 5 + j] = (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / (2 * delta);
    }
    return AllFinite(J, 5 * m);
  }

  // Block b's Jacobian by central differences of the double residuals, as
  // ceres::NumericDiffCostFunction<..., CENTRAL, ...> forms it (step
  // max(sqrt(eps), kRelativeStep |x|)); false when an evaluation fails.
  bool CentralJacobian(double const* const* x, int b, double* J) const {
    const int m = num_residuals(), n = parameter_block_sizes()[static_cast<std::size_t>(b)];
    std::vector<double> xb(x[b], x[b] + n), plus(static_cast<std::size_t>(m)), minus(plus);
    std::vector<const double*> p(x, x + parameter_block_sizes().size());
    p[static_cast<std::size_t>(b)] = xb.data();
    for (int j = 0; j < n; ++j) {
      // The unevenness's amplitudes are zero at its start: an absolute step (1 um).
      const double floor = b == uneven_ ? 1e-6 : std::sqrt(std::numeric_limits<double>::epsilon());
      const double delta = std::max(floor, std::abs(x[b][j]) * kRelativeStep);
      xb[static_cast<std::size_t>(j)] = x[b][j] + delta;
      if (!Residuals(p.data(), plus.data())) return false;
      xb[static_cast<std::size_t>(j)] = x[b][j] - delta;
      if (!Residuals(p.data(), minus.data())) return false;
      xb[static_cast<std::size_t>(j)] = x[b][j];
      double one_over_delta = 1.0 / delta;
      one_over_delta /= 2;
      for (int i = 0; i < m; ++i)
        J[i * n + j] = (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) * one_over_delta;
    }
    return true;
  }

  const DrumMeasurement run_;
  const model::RingParams<double> base_;
  const DrumWeights w_;
  const bool use_fy_;
  const DrumMoments moments_;
  const bool law_free_;  // the contact length's camber law is fitted: build the contact from it
  const int rig_;        // the rig mode's block (-1: none)
  const int uneven_;     // the drum unevenness's block (-1: none)
};

}  // namespace mcswift::fit
