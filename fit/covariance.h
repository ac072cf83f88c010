// The covariance of one parameter block of a solved problem, as the small
// law fits (contact patch, tandem, relaxation) use it: dense SVD, so that
// directions the data do not constrain come back as zero rows instead of a
// failure (null_space_rank -1), row-major n x n, unscaled (the caller
// multiplies by its residual variance). Empty when Ceres cannot compute it.
#pragma once

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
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

// The pseudo-inverse of a symmetric positive semi-definite matrix after
// Jacobi scaling: parameters of very different scales (a start position in
// m beside a length in m whose column is 1e4 times smaller) would otherwise
// put a weak but real direction below a tolerance on the unscaled spectrum
// and report it certain. Eigenvalues below rtol of the largest (scaled)
// are taken as a null space.
inline Eigen::MatrixXd ScaledPseudoInverse(const Eigen::MatrixXd& h, double rtol = 1e-12) {
  const Eigen::VectorXd scale = h.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd hs = scale.asDiagonal() * h * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hs);
  if (eig.info() != Eigen::Success) return {};
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double tol = rtol * ev.cwiseAbs().maxCoeff();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(ev.size());
  for (Eigen::Index i = 0; i < ev.size(); ++i) inv(i) = ev(i) > tol ? 1 / ev(i) : 0;
  return scale.asDiagonal() * eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() *
         scale.asDiagonal();
}

// A Jacobian from Problem::Evaluate as a dense matrix.
inline Eigen::MatrixXd DenseOf(const ceres::CRSMatrix& jac) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int row = 0; row < jac.num_rows; ++row)
    for (int a = jac.rows[row]; a < jac.rows[row + 1]; ++a) j(row, jac.cols[a]) = jac.values[a];
  return j;
}

// Two-step estimation: the fitted parameters' linearised response to
// parameters a fit held at earlier stages' values, S = -(J_q^T J_q)^-1
// J_q^T J_h (J_q the residuals' Jacobian in what the fit frees, J_h in
// what it holds); their uncertainty adds S Sigma_h S^T to its covariance.
inline Eigen::MatrixXd TwoStepSensitivity(const Eigen::MatrixXd& jq, const Eigen::MatrixXd& jh) {
  return -(jq.transpose() * jq).ldlt().solve(jq.transpose() * jh);
}

// J^T J of a Jacobian evaluated by ceres::Problem::Evaluate.
inline Eigen::MatrixXd NormalMatrix(const ceres::CRSMatrix& jac) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(jac.num_cols, jac.num_cols);
  for (int row = 0; row < jac.num_rows; ++row)
    for (int a = jac.rows[row]; a < jac.rows[row + 1]; ++a)
      for (int c = jac.rows[row]; c < jac.rows[row + 1]; ++c) h(jac.cols[a], jac.cols[c]) += jac.values[a] * jac.values[c];
  return h;
}

// A t x t matrix on the first block's tangent space mapped to its ambient
// coordinates, P tangent P^T with P = d Plus(x, delta)/d delta at delta = 0
// (n x t): row-major n x n, empty when the manifold cannot say P.
inline std::vector<double> TangentToAmbient(ceres::Problem& problem, double* first, const Eigen::MatrixXd& tangent) {
  const int n = problem.ParameterBlockSize(first);
  const int t = problem.ParameterBlockTangentSize(first);
  if (tangent.rows() != t || tangent.cols() != t) return {};
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plus =
      Eigen::MatrixXd::Identity(n, t);
  if (const ceres::Manifold* manifold = problem.GetManifold(first))
    if (!manifold->PlusJacobian(first, plus.data())) return {};
  const Eigen::MatrixXd ambient = plus * tangent * plus.transpose();
  std::vector<double> out(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out[static_cast<std::size_t>(i * n + j)] = ambient(i, j);
  return out;
}

// B^-1 m B^-1 on the first block `first` (bi = B^-1, B = J^T J over the
// tangent spaces of the blocks the Jacobian was evaluated for, first's
// first), mapped to its ambient coordinates: row-major n x n, empty when
// it cannot be formed.
inline std::vector<double> SandwichOnFirstBlock(ceres::Problem& problem, double* first, const Eigen::MatrixXd& bi,
                                                const Eigen::MatrixXd& m) {
  const int t = problem.ParameterBlockTangentSize(first);
  if (bi.size() == 0 || t == 0 || t > bi.cols() || m.rows() != bi.rows()) return {};
  return TangentToAmbient(problem, first, (bi * m * bi).topLeftCorner(t, t));
}

// The same with B formed from jac and inverted by ScaledPseudoInverse.
inline std::vector<double> SandwichOnFirstBlock(ceres::Problem& problem, double* first, const ceres::CRSMatrix& jac,
                                                const Eigen::MatrixXd& m) {
  if (jac.num_cols == 0) return {};
  return SandwichOnFirstBlock(problem, first, ScaledPseudoInverse(NormalMatrix(jac)), m);
}

// The residuals and Jacobian of a problem over the parameter blocks
// `blocks` (the others held), at the values the blocks hold.
struct Evaluation {
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
};

inline std::optional<Evaluation> EvaluateOver(ceres::Problem& problem, const std::vector<double*>& blocks) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  double cost = 0;
  Evaluation e;
  if (blocks.empty() || !problem.Evaluate(eo, &cost, &e.residuals, nullptr, &e.jacobian)) return std::nullopt;
  return e;
}

// The cluster-sandwich meat M = G/(G-1) sum_g (J_g^T r_g)(J_g^T r_g)^T over
// the G groups g of consecutive residuals whose sizes `groups` lists (the
// last group takes what is left); empty with fewer than two groups.
inline Eigen::MatrixXd GroupMeat(const Evaluation& e, const std::vector<int>& groups) {
  const ceres::CRSMatrix& jac = e.jacobian;
  const int k = jac.num_cols;
  if (k == 0 || groups.empty()) return {};
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd score = Eigen::VectorXd::Zero(k);
  std::size_t group = 0;
  int in_group = 0, formed = 0;
  for (int row = 0; row < jac.num_rows; ++row) {
    for (int a = jac.rows[row]; a < jac.rows[row + 1]; ++a)
      score(jac.cols[a]) += jac.values[a] * e.residuals[static_cast<std::size_t>(row)];
    const bool last_group = group + 1 >= groups.size();
    if ((!last_group && ++in_group == groups[group]) || row + 1 == jac.num_rows) {
      m += score * score.transpose();
      score.setZero();
      in_group = 0;
      ++group;
      ++formed;
    }
  }
  if (formed < 2) return {};
  return m * (static_cast<double>(formed) / (formed - 1));
}

// The cluster-sandwich covariance of the first of the parameter blocks
// `blocks` (the others are nuisances it is marginalised over) of a solved
// problem whose residuals are unit-weighted: B^-1 M B^-1 on the blocks'
// tangent spaces, B = J^T J, M the GroupMeat of the groups of consecutive
// residuals (in the order they were added) whose sizes `groups` lists,
// mapped to the first block's ambient coordinates through its manifold's
// PlusJacobian. Residuals correlated within a group (a smooth misfit along
// a run or a loop branch) and of unequal variance count as they are, where
// J^T J s^2 assumes them independent and equal. Row-major n x n (n the
// first block's size); empty when it cannot be formed (fewer than two
// groups).
inline std::vector<double> GroupSandwichCovariance(ceres::Problem& problem, const std::vector<double*>& blocks,
                                                   const std::vector<int>& groups) {
  const std::optional<Evaluation> e = EvaluateOver(problem, blocks);
  if (!e) return {};
  const Eigen::MatrixXd m = GroupMeat(*e, groups);
  if (m.size() == 0) return {};
  return SandwichOnFirstBlock(problem, blocks[0], e->jacobian, m);
}

// Groups of `chunk` consecutive residuals over all of a problem's.
inline std::vector<int> Chunks(ceres::Problem& problem, int chunk) {
  return std::vector<int>(static_cast<std::size_t>(problem.NumResiduals() / chunk + 1), chunk);
}

// Whether the normal matrix h = J^T J has a reciprocal condition number of
// at least min_rcond over the columns that carry anything (a block held in
// the evaluation leaves zero columns): the test Ceres's DENSE_SVD
// covariance makes on J, its singular values against sqrt(min_rcond), in
// the same coordinates (the tangent spaces'). The eigenvalues of h resolve
// a ratio of 1e-14 to a few percent.
inline bool WellConditioned(const Eigen::MatrixXd& h, double min_rcond) {
  std::vector<Eigen::Index> live;
  for (Eigen::Index i = 0; i < h.rows(); ++i)
    if (h(i, i) > 0) live.push_back(i);
  if (live.empty()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(h(live, live)), Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::VectorXd& ev = eig.eigenvalues();  // ascending
  return ev(0) > 0 && ev(0) >= min_rcond * ev(ev.size() - 1);
}

// GroupSandwichCovariance over groups of `chunk` consecutive residuals.
inline std::vector<double> BlockSandwichCovariance(ceres::Problem& problem, const std::vector<double*>& blocks,
                                                   int chunk) {
  if (chunk < 1) return {};
  return GroupSandwichCovariance(problem, blocks, Chunks(problem, chunk));
}

// The covariance of the first of the parameter blocks `blocks` of a solved
// problem whose residuals are unit-weighted but correlated as `corr` (the
// residuals' correlation matrix, in the order they were added): B^-1 J^T
// C J B^-1, B = J^T J, in the first block's ambient coordinates. With C =
// I it is B^-1. Row-major n x n; empty when it cannot be formed or corr
// is not the residuals' size.
inline std::vector<double> CorrelatedResidualCovariance(ceres::Problem& problem, const std::vector<double*>& blocks,
                                                        const Eigen::MatrixXd& corr) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  double cost = 0;
  ceres::CRSMatrix jac;
  if (blocks.empty() || !problem.Evaluate(eo, &cost, nullptr, nullptr, &jac)) return {};
  if (corr.rows() != jac.num_rows || corr.cols() != jac.num_rows) return {};
  const Eigen::MatrixXd j = DenseOf(jac);
  return SandwichOnFirstBlock(problem, blocks[0], jac, j.transpose() * corr * j);
}

// The covariance a fit reports from its model-based one c and the block
// sandwich's `robust` (row-major n x n; robust empty: c as it is): each
// variance the larger of the two, each correlation the sandwich's where it
// has both variances, else c's (0 where neither has one).
inline std::vector<double> LargerOfTheTwo(const std::vector<double>& c, const std::vector<double>& robust,
                                          std::size_t n) {
  if (robust.size() != n * n) return c;
  std::vector<double> out(n * n);
  const auto sd = [n](const std::vector<double>& v, std::size_t i) { return std::sqrt(std::max(0.0, v[i * n + i])); };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const bool sandwich = sd(robust, i) > 0 && sd(robust, j) > 0;
      const std::vector<double>& v = sandwich ? robust : c;
      double rho = i == j ? 1.0 : v[i * n + j] / (sd(v, i) * sd(v, j));
      if (!std::isfinite(rho)) rho = 0;
      out[i * n + j] = rho * std::max(sd(c, i), sd(robust, i)) * std::max(sd(c, j), sd(robust, j));
    }
  return out;
}

// The rms sqrt(c^T Q c) of a quantity quadratic in estimated coefficients
// c (Q symmetric positive semi-definite; an rms about a mean, say) whose
// covariance is cov. For Gaussian errors, c^T Q c is biased up by tr(Q
// cov) and has the variance 4 c^T Q cov Q c + 2 tr(Q cov Q cov) (the
// moments of a Gaussian quadratic form), estimated without the bias of its
// first term at the estimate. The rms is sqrt(c^T Q c - tr(Q
// cov)), floored at zero, and its std sd / (2 rms) while rms^2 stands
// clear of sd, the square's standard deviation, sqrt(sd) within it (the
// scale of an rms indistinguishable from zero); NaN without a variance.
// The delta method keeps the first term of the variance alone, which
// vanishes where the gradient Q c does: along a poorly determined
// direction in which the estimate sits at the bottom of the square.
struct RmsEstimate {
  double rms = 0, std = 0;
  double square = 0, square_std = 0;  // the mean square's estimate (not floored) and std
};
inline RmsEstimate RmsOfQuadraticForm(const Eigen::MatrixXd& q, const Eigen::VectorXd& c, const Eigen::MatrixXd& cov) {
  const Eigen::MatrixXd qc = q * cov;
  const double square = c.dot(q * c) - qc.trace();
  // 4 c^T QCQ c at the estimate reads 4 tr(QCQC) high on average: taken
  // out, the variance is floored at 2 tr(QCQC), its least at any c.
  const double second = 2 * (qc * qc).trace();
  const double variance = std::max(4 * c.dot(qc * q * c) - second, second);
  RmsEstimate out;
  out.square = square;
  out.rms = std::sqrt(std::max(0.0, square));
  if (!(variance > 0)) {
    out.std = out.square_std = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const double sd = std::sqrt(variance);
  out.square_std = sd;
  out.std = out.rms * out.rms > sd ? sd / (2 * out.rms) : std::sqrt(sd);
  return out;
}

}  // namespace mcswift::fit
