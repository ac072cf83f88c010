// The gradient check every residual functor's test uses (test_fit.cc,
// test_residuals.cc).
#pragma once

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace mcswift::testing {

// A cost function's Jacobians against GradientChecker's numeric ones:
// Ridders' extrapolation from a relative step of 1e-4 (its default 1e-2
// straddles kinks of the laws, the radial law's no-tension kink at small
// deflections among them), and each column scaled by its parameter's
// magnitude, since the checker's own verdict divides by the larger entry and
// flags round-off on entries that are zero by construction (residuals are
// normalised, so an entry is the residual change per relative parameter
// change).
inline void ExpectJacobiansAgree(const ceres::CostFunction& cf, const std::vector<const double*>& params,
                                 const std::string& what) {
  SCOPED_TRACE(what);
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 1e-4;
  ceres::GradientChecker checker(&cf, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(params.data(), 1e-6, &results);
  ASSERT_TRUE(results.return_value);
  for (std::size_t b = 0; b < params.size(); ++b) {
    const Eigen::MatrixXd& ja = results.jacobians[b];
    const Eigen::MatrixXd& jn = results.numeric_jacobians[b];
    for (Eigen::Index i = 0; i < ja.rows(); ++i)
      for (Eigen::Index j = 0; j < ja.cols(); ++j) {
        const double scale = std::max(std::abs(params[b][j]), 1e-2);
        EXPECT_NEAR(ja(i, j) * scale, jn(i, j) * scale, 1e-7 + 1e-6 * std::abs(jn(i, j) * scale))
            << what << ": block " << b << " residual " << i << " parameter " << j;
      }
  }
}

}  // namespace mcswift::testing
