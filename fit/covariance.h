// The covariance of one parameter block of a solved problem, as the small
// law fits (contact patch, tandem, relaxation) use it: dense SVD, so that
// directions the data do not constrain come back as zero rows instead of a
// failure (null_space_rank -1), row-major n x n, unscaled (the caller
// multiplies by its residual variance). Empty when Ceres cannot compute it.
#pragma once

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <vector>

namespace mcswift::fit {

inline std::vector<double> BlockCovariance(ceres::Problem& problem, const double* x, int n) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  const std::vector<std::pair<const double*, const double*>> blocks{{x, x}};
  if (!cov.Compute(blocks, &problem)) return {};
  std::vector<double> c(static_cast<std::size_t>(n * n));
  cov.GetCovarianceBlock(x, x, c.data());
  return c;
}

}  // namespace mcswift::fit
