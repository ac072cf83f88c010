// Residual functors of the relaxation fit (MODEL.md section 7, STYLE.md
// item 5): one run's exponential approach of Fy, and the two laws of the
// relaxation length fitted over the runs' sigma_y.
#pragma once

#include <ceres/ceres.h>

#include <vector>

#include "fit/measurements.h"
#include "fit/residuals.h"
#include "model/relaxation.h"

namespace mcswift::fit {

// One run against Fy(x) = Fy_ss + (Fy_nl - Fy_ss) exp(-(x - x0)/sigma_y);
// q = {Fy_ss, Fy_nl, x0, sigma_y}. Residuals in N, one per sample.
class RelaxationRunResidual {
 public:
  static constexpr int kParams = 4;
  explicit RelaxationRunResidual(const RelaxationRun& run) : x_(run.x), fy_(run.fy) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    for (std::size_t i = 0; i < x_.size(); ++i) r[i] = model::RelaxationFy(q[0], q[1], q[2], q[3], x_[i]) - T(fy_[i]);
    return AllFinite(r, static_cast<int>(x_.size()));
  }

  // A dynamic number of residuals: one per sample of the run.
  static ceres::CostFunction* Create(const RelaxationRun& run) {
    return new ceres::AutoDiffCostFunction<RelaxationRunResidual, ceres::DYNAMIC, kParams>(
        new RelaxationRunResidual(run), static_cast<int>(run.x.size()));
  }

 private:
  const std::vector<double> x_, fy_;  // m, N
};

// What the length laws see of a run: its load and camber and its fitted
// sigma_y with that fit's standard deviation.
struct RelaxationLengthSample {
  double fz = 0, camber = 0;        // N, rad
  double sigma = 0, sigma_std = 0;  // m
};

// The PTY1/PTY2 law (with camber_relaxation, p_tyg) against one run's sigma_y,
// weighted by its standard deviation; q = {PTY1, PTY2, p_tyg}. x gives R0.
class RelaxationLawResidual {
 public:
  static constexpr int kResiduals = 1;
  static constexpr int kParams = 3;
  RelaxationLawResidual(const RelaxationLengthSample& s, double fz0, const model::ParamVector& x,
                        const model::Switches& sw)
      : s_(s), fz0_(fz0), r0_(x[model::Idx(model::P::R0)]), sw_(sw) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    model::TireParams<T> p{};
    p.R0 = T(r0_);
    p.PTY1 = q[0];
    p.PTY2 = q[1];
    p.p_tyg = q[2];
    r[0] = (model::RelaxationLength(p, sw_, s_.fz, s_.camber, fz0_) - T(s_.sigma)) / T(s_.sigma_std);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const RelaxationLengthSample& s, double fz0, const model::ParamVector& x,
                                     const model::Switches& sw) {
    return new ceres::AutoDiffCostFunction<RelaxationLawResidual, kResiduals, kParams>(
        new RelaxationLawResidual(s, fz0, x, sw));
  }

 private:
  const RelaxationLengthSample s_;
  const double fz0_, r0_;
  const model::Switches sw_;
};

// The physical law sigma_y = C_Falpha(Fz)/c_ch(g): with the base property
// file's C_Falpha nothing is free (k = 0); without one, PKY1 and PKY2 are
// fitted (k = 2) and only the camber dependence through c_ch sets it apart
// from the PTY1/PTY2 law. q = {PKY1, PKY2}; c_ch: the lateral stiffness at the
// run's load and camber; law: PKY4 and FNOMIN.
class PhysicalLawResidual {
 public:
  static constexpr int kResiduals = 1;
  static constexpr int kParams = 2;
  PhysicalLawResidual(const RelaxationLengthSample& s, double c_ch, const model::CorneringStiffnessLaw& law)
      : s_(s), c_ch_(c_ch), fz0_(law.fz0), pky4_(law.pky4) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    r[0] = (model::CorneringStiffness(q[0], q[1], pky4_, s_.fz, fz0_) / T(c_ch_) - T(s_.sigma)) / T(s_.sigma_std);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const RelaxationLengthSample& s, double c_ch,
                                     const model::CorneringStiffnessLaw& law) {
    return new ceres::AutoDiffCostFunction<PhysicalLawResidual, kResiduals, kParams>(
        new PhysicalLawResidual(s, c_ch, law));
  }

 private:
  const RelaxationLengthSample s_;
  const double c_ch_, fz0_, pky4_;
};

}  // namespace mcswift::fit
