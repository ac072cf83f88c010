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
#include <optional>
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

  // The same on parameters already unpacked, with the sample's camber terms
  // when the caller has them (StaticBatchResidual's path).
  template <class T>
  static bool Residuals(const StaticSample& s, const model::Switches& sw, const ChannelScales& w, int num_positions,
                        const model::TireParams<T>& p, const T* e, T* r,
                        const model::CamberTerms<T>* terms = nullptr) {
    const model::StaticResponse<T> y = Predict(p, sw, s, PositionFactor(e, s.position, num_positions), terms);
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

// Which derivatives a static residual block computes: the Jet lane of each
// static parameter and of each position offset, -1 for one the fit holds
// (its Jacobian column is written as zero: the fit's manifold or a constant
// block drops it). Jets as wide as the free parameters, not as the whole
// static block: a fit of the contour and the carcass frees 5 of 21.
struct StaticLanes {
  static constexpr int kX = static_cast<int>(model::kNumStaticParams);
  std::array<int, kX> x{};
  std::array<int, kPositionBlock> e{};
  int count = 0;

  // Every parameter and offset free (the probe of what the data can see).
  static StaticLanes All() {
    StaticLanes l;
    for (int& lane : l.x) lane = l.count++;
    for (int& lane : l.e) lane = l.count++;
    return l;
  }
  // The parameters free_param says are free (indexed by the model vector)
  // and the first free_positions offsets.
  template <class FreeParam>
  static StaticLanes Of(const FreeParam& free_param, int free_positions) {
    StaticLanes l;
    for (std::size_t k = 0; k < model::kNumStaticParams; ++k)
      l.x[k] = free_param(model::kStaticParams[k]) ? l.count++ : -1;
    for (int q = 0; q < kPositionBlock; ++q) l.e[static_cast<std::size_t>(q)] = q < free_positions ? l.count++ : -1;
    return l;
  }
};

// Consecutive static samples in one residual block, with StaticLoadResidual's
// residuals in the samples' order (3 each) and its Jacobian columns of the
// free lanes, bit for bit (the held ones zero): the parameters' Jets are
// formed and unpacked once per evaluation instead of once per sample, they
// carry N >= lanes.count derivatives, and Ceres's per-block work (scratch,
// validity checks) is done once per batch. Only for a fit without a robust
// loss, which would act on a block's whole squared norm instead of each
// sample's. MakeStaticBatch picks N.
template <int N>
class StaticBatchResidual final : public ceres::CostFunction {
 public:
  static constexpr int kPerSample = StaticLoadResidual::kResiduals;
  static constexpr int kX = StaticLanes::kX;
  using Jet = ceres::Jet<double, N>;

  StaticBatchResidual(std::vector<StaticSample> samples, const model::Switches& sw, const ChannelScales& w,
                      int num_positions, const StaticLanes& lanes)
      : s_(std::move(samples)), sw_(sw), w_(w), num_positions_(num_positions), lanes_(lanes) {
    set_num_residuals(kPerSample * static_cast<int>(s_.size()));
    mutable_parameter_block_sizes()->push_back(kX);
    mutable_parameter_block_sizes()->push_back(kPositionBlock);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const double* e = parameters[1];
    if (jacobians == nullptr || (jacobians[0] == nullptr && jacobians[1] == nullptr)) {
      const model::TireParams<double> p = model::UnpackStatic(x);
      RunTerms<double> terms;
      for (std::size_t i = 0; i < s_.size(); ++i)
        if (!StaticLoadResidual::Residuals(s_[i], sw_, w_, num_positions_, p, e, residuals + kPerSample * i,
                                           &terms.Of(p, sw_, s_[i])))
          return false;
      return true;
    }
    const auto seed = [](double v, int lane) { return lane < 0 ? Jet(v) : Jet(v, lane); };
    std::array<Jet, kX> xj;
    std::array<Jet, kPositionBlock> ej;
    for (std::size_t k = 0; k < kX; ++k) xj[k] = seed(x[k], lanes_.x[k]);
    for (std::size_t k = 0; k < kPositionBlock; ++k) ej[k] = seed(e[k], lanes_.e[k]);
    const model::TireParams<Jet> p = model::UnpackStatic(xj.data());
    const auto write = [](double* jac, int width, std::size_t row, const auto& lanes, const Jet& r) {
      if (jac == nullptr) return;
      for (int k = 0; k < width; ++k) {
        const int lane = lanes[static_cast<std::size_t>(k)];
        jac[row * static_cast<std::size_t>(width) + static_cast<std::size_t>(k)] = lane < 0 ? 0.0 : r.v[lane];
      }
    };
    Jet r[kPerSample];
    RunTerms<Jet> terms;
    for (std::size_t i = 0; i < s_.size(); ++i) {
      if (!StaticLoadResidual::Residuals(s_[i], sw_, w_, num_positions_, p, ej.data(), r, &terms.Of(p, sw_, s_[i])))
        return false;
      for (int c = 0; c < kPerSample; ++c) {
        const std::size_t row = kPerSample * i + static_cast<std::size_t>(c);
        residuals[row] = r[c].a;
        write(jacobians[0], kX, row, lanes_.x, r[c]);
        write(jacobians[1], kPositionBlock, row, lanes_.e, r[c]);
      }
    }
    return true;
  }

 private:
  // The camber terms of the last load case and recorded camber seen: a
  // run's samples share them.
  template <class T>
  struct RunTerms {
    const model::CamberTerms<T>& Of(const model::TireParams<T>& p, const model::Switches& sw, const StaticSample& s) {
      if (!terms || s.load_case != load_case || s.camber != camber) {
        terms = SampleCamberTerms(p, sw, s);
        load_case = s.load_case;
        camber = s.camber;
      }
      return *terms;
    }
    std::optional<model::CamberTerms<T>> terms;
    model::LoadCase load_case = model::LoadCase::Z;
    double camber = 0;
  };

  const std::vector<StaticSample> s_;
  const model::Switches sw_;
  const ChannelScales w_;
  const int num_positions_;
  const StaticLanes lanes_;
};

// A StaticBatchResidual whose Jets are the narrowest of 4, 8, 12, 16 and 21
// lanes that holds lanes.count (Eigen's fixed sizes: wider than needed by at
// most 4 zero derivatives).
inline ceres::CostFunction* MakeStaticBatch(std::vector<StaticSample> samples, const model::Switches& sw,
                                            const ChannelScales& w, int num_positions, const StaticLanes& lanes) {
  constexpr int kAll = StaticLanes::kX + kPositionBlock;
  const int n = lanes.count;
  if (n <= 4) return new StaticBatchResidual<4>(std::move(samples), sw, w, num_positions, lanes);
  if (n <= 8) return new StaticBatchResidual<8>(std::move(samples), sw, w, num_positions, lanes);
  if (n <= 12) return new StaticBatchResidual<12>(std::move(samples), sw, w, num_positions, lanes);
  if (n <= 16) return new StaticBatchResidual<16>(std::move(samples), sw, w, num_positions, lanes);
  return new StaticBatchResidual<kAll>(std::move(samples), sw, w, num_positions, lanes);
}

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
