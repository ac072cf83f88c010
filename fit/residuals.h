// One residual functor per measurement type (STYLE.md item 5). Each holds one
// measured sample and the channel scales, calls the shared model in a templated
// operator() and returns false on a non-finite prediction. The static and
// contact-patch functors are here; the tandem's is in enveloping_residual.h,
// the relaxation runs' and laws' in relaxation_residuals.h and the drum's
// (a ceres::CostFunction of its own: a ceres::Jet run through the simulation
// for the Jacobian) in drum_residual.h.
#pragma once

#include <ceres/ceres.h>

#include <cmath>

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
