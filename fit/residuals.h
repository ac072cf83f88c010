// One residual functor per measurement type (STYLE.md item 5). Each holds one
// measured sample and the channel scales, calls the shared model in a templated
// operator() and returns false on a non-finite prediction. The static and
// contact-patch functors are here; the tandem's is in enveloping_residual.h,
// the relaxation runs' and laws' in relaxation_residuals.h and the drum's
// (a ceres::CostFunction of its own: a ceres::Jet run through the simulation
// for the Jacobian) in drum_residual.h.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "fit/measurements.h"
#include "model/contact_patch.h"

namespace mcswift::fit {

// Standard deviations used to weight each channel (estimated from the data by
// the fit; see StaticFit).
struct ChannelScales {
  double fz = 10.0, fy = 10.0, mx = 1.0;  // N, N, Nm
  double re = 5e-4;                       // m
};

template <class T>
bool AllFinite(const T* r, int n) {
  using std::isfinite;
  for (int i = 0; i < n; ++i)
    if (!isfinite(r[i])) return false;
  return true;
}

// Static Flatplank sample: residuals on fz, fy and (when measured) mx; the
// loading coordinate comes from the measured axle height or deflection.
class StaticLoadResidual {
 public:
  static constexpr int kResiduals = 3;
  StaticLoadResidual(const StaticSample& s, const model::Switches& sw, const ChannelScales& w,
                     int num_positions)
      : s_(s), sw_(sw), w_(w), num_positions_(num_positions) {}

  // x: the static slice of the model parameters; e: the circumferential
  // position offsets.
  template <class T>
  bool operator()(const T* x, const T* e, T* r) const {
    return Residuals(s_, sw_, w_, num_positions_, model::UnpackStatic(x), e, r);
  }

  // The same on parameters already unpacked (StaticBatchResidual's path).
  template <class T>
  static bool Residuals(const StaticSample& s, const model::Switches& sw, const ChannelScales& w, int num_positions,
                        const model::TireParams<T>& p, const T* e, T* r) {
    const model::StaticResponse<T> y = Predict(p, sw, s, PositionFactor(e, s.position, num_positions));
    r[0] = (y.fz - s.fz) / w.fz;
    r[1] = (y.fy - s.fy) / w.fy;
    r[2] = s.has_mx ? (y.mx - s.mx) / w.mx : T(0);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const StaticSample& s, const model::Switches& sw,
                                     const ChannelScales& w, int num_positions) {
    return new ceres::AutoDiffCostFunction<StaticLoadResidual, kResiduals,
                                           static_cast<int>(model::kNumStaticParams), kPositionBlock>(
        new StaticLoadResidual(s, sw, w, num_positions));
  }

 private:
  const StaticSample s_;
  const model::Switches sw_;
  const ChannelScales w_;
  const int num_positions_;
};

// Consecutive static samples in one residual block, with StaticLoadResidual's
// residuals in the samples' order (3 each) and its Jacobian, bit for bit:
// the parameters' Jets are formed and unpacked once per evaluation instead
// of once per sample, and Ceres's per-block work (scratch, validity checks)
// is done once per batch. Only for a fit without a robust loss, which would
// act on a block's whole squared norm instead of each sample's.
class StaticBatchResidual final : public ceres::CostFunction {
 public:
  static constexpr int kPerSample = StaticLoadResidual::kResiduals;
  static constexpr int kX = static_cast<int>(model::kNumStaticParams);
  using Jet = ceres::Jet<double, kX + kPositionBlock>;

  StaticBatchResidual(std::vector<StaticSample> samples, const model::Switches& sw, const ChannelScales& w,
                      int num_positions)
      : s_(std::move(samples)), sw_(sw), w_(w), num_positions_(num_positions) {
    set_num_residuals(kPerSample * static_cast<int>(s_.size()));
    mutable_parameter_block_sizes()->push_back(kX);
    mutable_parameter_block_sizes()->push_back(kPositionBlock);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const double* e = parameters[1];
    if (jacobians == nullptr || (jacobians[0] == nullptr && jacobians[1] == nullptr)) {
      const model::TireParams<double> p = model::UnpackStatic(x);
      for (std::size_t i = 0; i < s_.size(); ++i)
        if (!StaticLoadResidual::Residuals(s_[i], sw_, w_, num_positions_, p, e, residuals + kPerSample * i))
          return false;
      return true;
    }
    std::array<Jet, kX> xj;
    std::array<Jet, kPositionBlock> ej;
    for (int k = 0; k < kX; ++k) xj[static_cast<std::size_t>(k)] = Jet(x[k], k);
    for (int k = 0; k < kPositionBlock; ++k) ej[static_cast<std::size_t>(k)] = Jet(e[k], kX + k);
    const model::TireParams<Jet> p = model::UnpackStatic(xj.data());
    Jet r[kPerSample];
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (!StaticLoadResidual::Residuals(s_[i], sw_, w_, num_positions_, p, ej.data(), r)) return false;
      for (int c = 0; c < kPerSample; ++c) {
        const std::size_t row = kPerSample * i + static_cast<std::size_t>(c);
        residuals[row] = r[c].a;
        if (jacobians[0] != nullptr)
          for (int k = 0; k < kX; ++k) jacobians[0][row * kX + static_cast<std::size_t>(k)] = r[c].v[k];
        if (jacobians[1] != nullptr)
          for (int k = 0; k < kPositionBlock; ++k)
            jacobians[1][row * kPositionBlock + static_cast<std::size_t>(k)] = r[c].v[kX + k];
      }
    }
    return true;
  }

 private:
  const std::vector<StaticSample> s_;
  const model::Switches sw_;
  const ChannelScales w_;
  const int num_positions_;
};

// Free-rolling effective radius sample (MODEL.md section 4).
class RollingRadiusResidual {
 public:
  static constexpr int kResiduals = 1;
  RollingRadiusResidual(const RollingSample& s, const model::Switches& sw,
                        const ChannelScales& w, double fz0)
      : s_(s), sw_(sw), w_(w), fz0_(fz0) {}

  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = (Predict(model::UnpackStatic(x), sw_, s_, fz0_) - s_.re) / w_.re;
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const RollingSample& s, const model::Switches& sw,
                                     const ChannelScales& w, double fz0) {
    return new ceres::AutoDiffCostFunction<RollingRadiusResidual, kResiduals,
                                           static_cast<int>(model::kNumStaticParams)>(
        new RollingRadiusResidual(s, sw, w, fz0));
  }

 private:
  const RollingSample s_;
  const model::Switches sw_;
  const ChannelScales w_;
  const double fz0_;
};

// One footprint against the contact half-length law (MODEL.md section 5);
// q = {q_a1, q_a2, q_ag1, q_ag2}. Residual in metres, unit weight (the law's
// fit scales the covariance by the prints' scatter).
class ContactLengthResidual {
 public:
  static constexpr int kResiduals = 1;
  static constexpr int kParams = 4;
  ContactLengthResidual(const FootprintSample& f, const model::Switches& sw)
      : fz_n_(f.fz), camber_rad_(f.camber), a_m_(f.print.a_m), sw_(sw) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    model::TireParams<T> p{};
    p.q_a1 = q[0];
    p.q_a2 = q[1];
    p.q_ag1 = q[2];
    p.q_ag2 = q[3];
    r[0] = model::ContactHalfLength(p, sw_, fz_n_, camber_rad_) - T(a_m_);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const FootprintSample& f, const model::Switches& sw) {
    return new ceres::AutoDiffCostFunction<ContactLengthResidual, kResiduals, kParams>(
        new ContactLengthResidual(f, sw));
  }

 private:
  const double fz_n_, camber_rad_, a_m_;
  const model::Switches sw_;
};

// One footprint against the contact half-width law; q = {q_b1, q_b2}.
class ContactWidthResidual {
 public:
  static constexpr int kResiduals = 1;
  static constexpr int kParams = 2;
  explicit ContactWidthResidual(const FootprintSample& f) : fz_n_(f.fz), b_m_(f.print.b_m) {}

  template <class T>
  bool operator()(const T* q, T* r) const {
    model::TireParams<T> p{};
    p.q_b1 = q[0];
    p.q_b2 = q[1];
    r[0] = model::ContactHalfWidth(p, fz_n_) - T(b_m_);
    return AllFinite(r, kResiduals);
  }

  static ceres::CostFunction* Create(const FootprintSample& f) {
    return new ceres::AutoDiffCostFunction<ContactWidthResidual, kResiduals, kParams>(new ContactWidthResidual(f));
  }

 private:
  const double fz_n_, b_m_;
};

}  // namespace mcswift::fit
