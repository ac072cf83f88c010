// The tangent space the fits work in: free model parameters only, each
// scaled by its typical magnitude.
#pragma once

#include <ceres/manifold.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "model/params.h"

namespace mcswift::fit {

using model::kNumStaticParams;
using model::kStaticParams;

// The static fit's parameter block: the static_contact group of the
// registry, gathered from the model vector in declaration order.
using StaticBlock = std::array<double, kNumStaticParams>;
inline StaticBlock GatherStatic(const model::ParamVector& x) {
  StaticBlock b{};
  for (std::size_t k = 0; k < kNumStaticParams; ++k) b[k] = x[model::Idx(kStaticParams[k])];
  return b;
}
inline void ScatterStatic(const StaticBlock& b, model::ParamVector& x) {
  for (std::size_t k = 0; k < kNumStaticParams; ++k) x[model::Idx(kStaticParams[k])] = b[k];
}

// A subset manifold that also scales: x = x0 + S*delta over the free
// coordinates only. The tangent space is then dimensionless and well
// conditioned (c_z1 ~ 1e6 N/m^2 sits beside BREFF ~ 10), which serves both the
// trust-region steps and ceres::Covariance, whose ambient covariance comes
// back as S C_tangent S^T in SI.
class ScaledSubsetManifold final : public ceres::Manifold {
 public:
  // Over the static fit's block (free and scale are indexed by parameter).
  ScaledSubsetManifold(const std::array<bool, model::kNumParams>& free, const model::ParamVector& scale) {
    for (std::size_t k = 0; k < kNumStaticParams; ++k) {
      const std::size_t i = model::Idx(kStaticParams[k]);
      if (free[i]) index_.push_back(k), scale_.push_back(scale[i]);
    }
  }
  int AmbientSize() const override { return static_cast<int>(kNumStaticParams); }
  int TangentSize() const override { return static_cast<int>(index_.size()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    std::copy(x, x + kNumStaticParams, x_plus_delta);
    for (std::size_t k = 0; k < index_.size(); ++k) x_plus_delta[index_[k]] += scale_[k] * delta[k];
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    const std::size_t t = index_.size();
    std::fill(jacobian, jacobian + kNumStaticParams * t, 0.0);
    for (std::size_t k = 0; k < t; ++k) jacobian[index_[k] * t + k] = scale_[k];
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    for (std::size_t k = 0; k < index_.size(); ++k)
      y_minus_x[k] = (y[index_[k]] - x[index_[k]]) / scale_[k];
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    const std::size_t t = index_.size();
    std::fill(jacobian, jacobian + kNumStaticParams * t, 0.0);
    for (std::size_t k = 0; k < t; ++k) jacobian[k * kNumStaticParams + index_[k]] = 1.0 / scale_[k];
    return true;
  }

 private:
  std::vector<std::size_t> index_;
  std::vector<double> scale_;
};

// Typical magnitude of each parameter: its default, or a fraction of its
// bound span when the default is zero.
inline model::ParamVector ParamScales() {
  model::ParamVector s{};
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    const model::ParamSpec& p = model::kParamSpecs[i];
    s[i] = std::max(std::abs(p.default_value), 1e-3 * (p.upper - p.lower));
  }
  return s;
}

}  // namespace mcswift::fit
