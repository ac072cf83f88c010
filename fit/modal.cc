#include "fit/modal.h"

#include <ceres/ceres.h>
#include <fftw3.h>
#include <harminv.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <mutex>

#include "fit/covariance.h"

namespace mcswift::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One mode at sample index n (time n/fs), in the (b, phi, f, zeta) form.
template <class T>
T ModeValue(const T& b, const T& phi, const T& f, const T& zeta, double t) {
  using std::cos;
  using std::exp;
  using std::sqrt;
  const T w = T(2 * kPi) * f;
  return b * exp(-zeta * w * T(t)) * cos(w * sqrt(T(1) - zeta * zeta) * T(t) + phi);
}

struct SumOfModes {
  const std::vector<double>* y;
  double fs;
  int modes;
  template <class T>
  bool operator()(T const* const* p, T* r) const {
    const T* q = p[0];
    for (std::size_t n = 0; n < y->size(); ++n) {
      T v = q[4 * modes];  // offset
      for (int k = 0; k < modes; ++k)
        v += ModeValue(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3], static_cast<double>(n) / fs);
      r[n] = v - T((*y)[n]);
    }
    return true;
  }
};

// A real-to-complex FFT of n points: fill input(), Run(), read the bins.
// FFTW's planner is not thread-safe (executing a plan is): plans are made
// and destroyed under one lock.
class RealFft {
 public:
  explicit RealFft(int n) : n_(n), in_(static_cast<std::size_t>(n), 0.0), out_(fftw_alloc_complex(Bins(n))) {
    const std::lock_guard<std::mutex> lock(Planner());
    plan_ = fftw_plan_dft_r2c_1d(n, in_.data(), out_, FFTW_ESTIMATE);
  }
  ~RealFft() {
    {
      const std::lock_guard<std::mutex> lock(Planner());
      fftw_destroy_plan(plan_);
    }
    fftw_free(out_);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  int bins() const { return static_cast<int>(Bins(n_)); }
  std::vector<double>& input() { return in_; }
  void Run() { fftw_execute(plan_); }
  double Power(int b) const { return out_[b][0] * out_[b][0] + out_[b][1] * out_[b][1]; }
  double Amplitude(int b) const { return std::hypot(out_[b][0], out_[b][1]); }

 private:
  static std::size_t Bins(int n) { return static_cast<std::size_t>(n / 2 + 1); }
  static std::mutex& Planner() {
    static std::mutex m;
    return m;
  }
  int n_;
  std::vector<double> in_;
  fftw_complex* out_;
  fftw_plan plan_;
};

}  // namespace

std::vector<Mode> HarmonicInversion(const std::vector<double>& y, double fs, double fmin, double fmax, int nf) {
  std::vector<Mode> out;
  if (y.size() < 16 || !(fs > 0)) return out;
  std::vector<harminv_complex> s(y.begin(), y.end());
  const std::unique_ptr<harminv_data_struct, void (*)(harminv_data)> d(
      harminv_data_create(static_cast<int>(s.size()), s.data(), fmin / fs, fmax / fs, nf), harminv_data_destroy);
  harminv_solve(d.get());
  for (int k = 0; k < harminv_get_num_freqs(d.get()); ++k) {
    const double wd = 2 * kPi * harminv_get_freq(d.get(), k);  // rad per sample
    const double alpha = harminv_get_decay(d.get(), k);         // 1 per sample
    if (!(wd > 0) || !(alpha > 0)) continue;
    harminv_complex a;
    harminv_get_amplitude(&a, d.get(), k);
    const double wn = std::hypot(wd, alpha);
    Mode m;
    m.f = wn * fs / (2 * kPi);
    m.zeta = alpha / wn;
    // harminv's convention is sum a exp(-i w t): b cos(w t + phi) has a = b/2 exp(-i phi).
    m.amplitude = 2 * std::abs(a);
    m.phase = -std::arg(a);
    out.push_back(m);
  }
  return out;
}

std::vector<Mode> StableModes(const std::vector<double>& y, double fs, double fmin, double fmax,
                              const std::vector<int>& orders, double rel_f, double rel_zeta) {
  if (orders.empty()) return {};
  std::vector<std::vector<Mode>> all;
  for (int nf : orders) all.push_back(HarmonicInversion(y, fs, fmin, fmax, nf));
  std::vector<Mode> out;
  for (const Mode& m : all.back()) {
    bool stable = true;
    for (std::size_t i = 0; i + 1 < all.size() && stable; ++i) {
      bool seen = false;
      for (const Mode& o : all[i])
        seen = seen || (std::abs(o.f - m.f) < rel_f * m.f && std::abs(o.zeta - m.zeta) < rel_zeta * m.zeta);
      stable = seen;
    }
    if (stable) out.push_back(m);
  }
  return out;
}

const Mode* StrongestMode(const std::vector<Mode>& modes) {
  const Mode* best = nullptr;
  for (const Mode& m : modes)
    if (!best || m.amplitude > best->amplitude) best = &m;
  return best;
}

std::vector<Mode> RefineModes(const std::vector<double>& y, double fs, std::vector<Mode> start) {
  const int k = static_cast<int>(start.size());
  if (k == 0 || y.size() < static_cast<std::size_t>(4 * k + 2)) return start;
  std::vector<double> q(4 * static_cast<std::size_t>(k) + 1, 0.0);
  for (int i = 0; i < k; ++i) {
    q[4 * i] = start[i].amplitude;
    q[4 * i + 1] = start[i].phase;
    q[4 * i + 2] = start[i].f;
    q[4 * i + 3] = start[i].zeta;
  }
  auto* cost = new ceres::DynamicAutoDiffCostFunction<SumOfModes, 8>(new SumOfModes{&y, fs, k});
  cost->AddParameterBlock(static_cast<int>(q.size()));
  cost->SetNumResiduals(static_cast<int>(y.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, q.data());
  for (int i = 0; i < k; ++i) {
    problem.SetParameterLowerBound(q.data(), 4 * i + 2, 0.5 * start[i].f);
    problem.SetParameterUpperBound(q.data(), 4 * i + 2, 2.0 * start[i].f);
    problem.SetParameterLowerBound(q.data(), 4 * i + 3, 1e-6);
    problem.SetParameterUpperBound(q.data(), 4 * i + 3, 0.99);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return start;
  const int p = static_cast<int>(q.size());
  const std::vector<double> c = BlockCovariance(problem, q.data(), p);
  const double s2 = 2 * summary.final_cost / static_cast<double>(static_cast<int>(y.size()) - p);
  for (int i = 0; i < k; ++i) {
    Mode& m = start[i];
    m.amplitude = q[4 * i];
    m.phase = q[4 * i + 1];
    m.f = q[4 * i + 2];
    m.zeta = q[4 * i + 3];
    if (!c.empty()) {
      m.f_std = std::sqrt(c[(4 * i + 2) * p + 4 * i + 2] * s2);
      m.zeta_std = std::sqrt(c[(4 * i + 3) * p + 4 * i + 3] * s2);
    }
  }
  return start;
}

ModeBound CramerRaoBound(double f, double zeta, double amplitude, double noise, double fs, int n, double phase) {
  // Fisher matrix of (b, phi, f, zeta) for white noise: J^T J / noise^2,
  // J by central differences of the mode itself.
  const double theta[4] = {amplitude, phase, f, zeta};
  const double h[4] = {1e-6 * amplitude, 1e-6, 1e-6 * f, 1e-6 * zeta};
  Eigen::MatrixXd J(n, 4);
  for (int j = 0; j < 4; ++j) {
    double up[4], dn[4];
    std::copy(theta, theta + 4, up);
    std::copy(theta, theta + 4, dn);
    up[j] += h[j];
    dn[j] -= h[j];
    for (int i = 0; i < n; ++i) {
      const double t = i / fs;
      J(i, j) = (ModeValue(up[0], up[1], up[2], up[3], t) - ModeValue(dn[0], dn[1], dn[2], dn[3], t)) / (2 * h[j]);
    }
  }
  const Eigen::Matrix4d fisher = J.transpose() * J / (noise * noise);
  const Eigen::Matrix4d cov = fisher.inverse();
  return {std::sqrt(cov(2, 2)), std::sqrt(cov(3, 3))};
}

double RobustNoise(const std::vector<double>& y) {
  if (y.size() < 8) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> d;
  d.reserve(y.size() - 2);
  for (std::size_t i = 1; i + 1 < y.size(); ++i) d.push_back(std::abs(y[i + 1] - 2 * y[i] + y[i - 1]));
  const std::size_t k = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  return d[k] / 0.6745 / std::sqrt(6.0);
}

double NoiseWithAbscissa(const std::vector<double>& measured, const std::vector<double>& residual,
                         const std::vector<double>& abscissa) {
  const double sy = RobustNoise(measured);
  const std::size_t n = measured.size();
  if (abscissa.size() != n || residual.size() != n || !std::isfinite(sy)) return sy;
  const double sx = RobustNoise(abscissa);
  if (!(sx > 0)) return sy;
  std::vector<double> slope2;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double dx = abscissa[i + 1] - abscissa[i - 1];
    // Only where the abscissa moves well beyond its noise (not at turning points).
    if (!(std::abs(dx) > 4 * sx)) continue;
    const double dp = (measured[i + 1] + residual[i + 1]) - (measured[i - 1] + residual[i - 1]);
    slope2.push_back((dp / dx) * (dp / dx));
  }
  if (slope2.size() < 4) return sy;
  const std::size_t k = slope2.size() / 2;
  std::nth_element(slope2.begin(), slope2.begin() + static_cast<std::ptrdiff_t>(k), slope2.end());
  return std::sqrt(sy * sy + slope2[k] * sx * sx);
}

double ObstacleNotch(const std::vector<double>& y, double fs, double f_expected) {
  const int n = 1 << 16;
  if (y.empty() || static_cast<int>(y.size()) > n || !(f_expected > 0)) return std::numeric_limits<double>::quiet_NaN();
  RealFft fft(n);
  std::copy(y.begin(), y.end(), fft.input().begin());
  fft.Run();
  const int bins = fft.bins();
  std::vector<double> a(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) a[b] = fft.Amplitude(b);
  const double df = fs / n;
  const int lo = std::max(1, static_cast<int>(0.6 * f_expected / df)), hi = std::min(bins - 2, static_cast<int>(1.6 * f_expected / df));
  int best = -1;
  for (int b = lo; b <= hi; ++b)
    if (a[b] < a[b - 1] && a[b] < a[b + 1] && (best < 0 || a[b] < a[best])) best = b;
  if (best < 0) return std::numeric_limits<double>::quiet_NaN();
  const double den = a[best - 1] - 2 * a[best] + a[best + 1];
  const double shift = den > 0 ? 0.5 * (a[best - 1] - a[best + 1]) / den : 0.0;
  return (best + shift) * df;
}

Psd WelchPsd(const std::vector<double>& y, double fs, int segment) {
  Psd out;
  if (segment < 8 || static_cast<int>(y.size()) < segment) return out;
  const int bins = segment / 2 + 1;
  std::vector<double> w(static_cast<std::size_t>(segment));
  double w2 = 0;
  for (int i = 0; i < segment; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * kPi * i / segment);  // periodic Hann
    w2 += w[i] * w[i];
  }
  RealFft fft(segment);
  std::vector<double>& in = fft.input();
  out.f.resize(static_cast<std::size_t>(bins));
  out.p.assign(static_cast<std::size_t>(bins), 0.0);
  int count = 0;
  for (std::size_t start = 0; start + static_cast<std::size_t>(segment) <= y.size(); start += segment / 2) {
    double mean = 0;
    for (int i = 0; i < segment; ++i) mean += y[start + i];
    mean /= segment;
    for (int i = 0; i < segment; ++i) in[i] = (y[start + i] - mean) * w[i];
    fft.Run();
    for (int b = 0; b < bins; ++b) out.p[b] += fft.Power(b);
    ++count;
  }
  for (int b = 0; b < bins; ++b) {
    out.f[b] = b * fs / segment;
    const double one_sided = (b == 0 || (segment % 2 == 0 && b == bins - 1)) ? 1.0 : 2.0;
    out.p[b] *= one_sided / (fs * w2 * count);
  }
  return out;
}

}  // namespace mcswift::fit
