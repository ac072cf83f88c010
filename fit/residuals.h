// One residual functor per measurement type (STYLE.md item 5). Each holds one
// measured sample and the channel scales, calls the shared model in a templated
// operator() and returns false on a non-finite prediction.
#pragma once

#include <ceres/ceres.h>

#include <cmath>

#include "fit/measurements.h"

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
    const model::StaticResponse<T> y =
        Predict(model::UnpackStatic(x), sw_, s_, PositionFactor(e, s_.position, num_positions_));
    r[0] = (y.fz - s_.fz) / w_.fz;
    r[1] = (y.fy - s_.fy) / w_.fy;
    r[2] = s_.has_mx ? (y.mx - s_.mx) / w_.mx : T(0);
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

}  // namespace mcswift::fit
