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

// One sample of a run crossing an uneven plank (plank_unevenness): the run's
// exponential plus the disturbance of the four B-spline coefficients acting
// at the sample (model::PlankGrid), Fy = RelaxationFy(q, x) + sum w_m c_m;
// blocks q = {Fy_ss, Fy_nl, x0, sigma_y}, c_i .. c_i+3. Residual in N.
class PlankSampleResidual {
 public:
  static constexpr int kResiduals = 1;
  PlankSampleResidual(double x, double fy, const double (&w)[4]) : x_(x), fy_(fy), w_{w[0], w[1], w[2], w[3]} {}

  template <class T>
  bool operator()(const T* q, const T* c0, const T* c1, const T* c2, const T* c3, T* r) const {
    r[0] = model::RelaxationFy(q[0], q[1], q[2], q[3], x_) + c0[0] * T(w_[0]) + c1[0] * T(w_[1]) +
           c2[0] * T(w_[2]) + c3[0] * T(w_[3]) - T(fy_);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(double x, double fy, const double (&w)[4]) {
    return new ceres::AutoDiffCostFunction<PlankSampleResidual, kResiduals, 4, 1, 1, 1, 1>(
        new PlankSampleResidual(x, fy, w));
  }

 private:
  const double x_, fy_;  // m, N
  const double w_[4];
};

// The plank's coefficients held at zero mean, weight * sum(c_j) / K: a constant
// disturbance is indistinguishable from the runs' own Fy_ss and Fy_nl.
// Linear, one block of size 1 per knot.
class PlankMeanResidual : public ceres::CostFunction {
 public:
  PlankMeanResidual(int knots, double weight) : scale_(weight / knots) {
    set_num_residuals(1);
    for (int j = 0; j < knots; ++j) mutable_parameter_block_sizes()->push_back(1);
  }
  bool Evaluate(double const* const* c, double* r, double** jacobians) const override {
    const std::size_t k = parameter_block_sizes().size();
    r[0] = 0;
    for (std::size_t j = 0; j < k; ++j) r[0] += scale_ * c[j][0];
    if (jacobians)
      for (std::size_t j = 0; j < k; ++j)
        if (jacobians[j]) jacobians[j][0] = scale_;
    return true;
  }

 private:
  double scale_;
};

}  // namespace mcswift::fit
