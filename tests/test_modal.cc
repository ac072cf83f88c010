// Modal estimation against its accuracy limit: the Cramer-Rao bound of
// MODEL.md section 8, a Monte Carlo of single damped modes in white noise
// (harminv seeds, least-squares refinement), and the Welch PSD's scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fit/modal.h"

namespace mcswift::fit {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> DampedMode(double f, double zeta, double b, double phi, double fs, int n) {
  std::vector<double> y(static_cast<std::size_t>(n));
  const double w = 2 * kPi * f, wd = w * std::sqrt(1 - zeta * zeta);
  for (int i = 0; i < n; ++i) {
    const double t = i / fs;
    y[static_cast<std::size_t>(i)] = b * std::exp(-zeta * w * t) * std::cos(wd * t + phi);
  }
  return y;
}

// MODEL.md's figures: fs 10 kHz, amplitude/noise 30.
// Errors in variables: a static loop's force against a noisy axle height.
// The residual of the true law evaluated at the measured abscissa has the
// force's noise and the abscissa's through the slope (185 N/mm x 0.05 mm =
// 9.25 N beside 3 N); NoiseWithAbscissa must say so from the data alone,
// and without abscissa noise it must be the force's own.
TEST(Noise, AbscissaNoiseEntersThroughTheSlope) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const double sy = 3.0, sx = 0.05e-3, k = 185e3;
  for (const double noise_x : {sx, 0.0}) {
    std::vector<double> measured, residual, abscissa, direct;
    for (int loop = 0; loop < 3; ++loop)
      for (int i = 0; i < 120; ++i) {
        const double s = i < 60 ? i / 60.0 : (120 - i) / 60.0;  // up and down a 30 mm ramp
        const double x = 0.030 * s, f = k * x + 5e6 * x * x;     // progressive, as a tyre
        const double xm = x + noise_x * g(rng), fm = f + sy * g(rng);
        measured.push_back(fm);
        abscissa.push_back(xm);
        residual.push_back(k * xm + 5e6 * xm * xm - fm);  // the true law at the measured abscissa
      }
    // What the residual's scatter really is, against the estimate.
    double sq = 0;
    for (double r : residual) sq += r * r;
    const double truth = std::sqrt(sq / static_cast<double>(residual.size()));
    const double est = fit::NoiseWithAbscissa(measured, residual, abscissa);
    EXPECT_NEAR(est / truth, 1.0, 0.15) << "abscissa noise " << noise_x << ": " << est << " vs " << truth;
    if (noise_x > 0) EXPECT_GT(est, 2.5 * fit::RobustNoise(measured));
    else EXPECT_NEAR(est, fit::RobustNoise(measured), 1e-12);
  }
}

TEST(Modal, CramerRaoBoundMatchesModelMd) {
  const ModeBound a = CramerRaoBound(200, 0.05, 30, 1, 1e4, 4000);
  EXPECT_NEAR(a.sigma_f, 0.10, 0.015);
  EXPECT_NEAR(a.sigma_zeta, 0.00053, 0.00008);
  const ModeBound b = CramerRaoBound(188, 0.45, 30, 1, 1e4, 4000);
  EXPECT_NEAR(b.sigma_f, 3.5, 0.6);
  EXPECT_NEAR(b.sigma_zeta, 0.014, 0.003);
  const ModeBound c = CramerRaoBound(55, 0.015, 30, 1, 1e4, 40000);
  EXPECT_NEAR(c.sigma_f, 0.003, 0.0006);
  EXPECT_NEAR(c.sigma_zeta / 0.015, 0.0033, 0.0007);
}

// 120 records of one mode (random phase) in white noise: harminv's stable
// modes, refined by least squares, scatter within 1.5 times the bound.
TEST(Modal, SingleModesInWhiteNoiseReachTheBound) {
  const double f = 200, zeta = 0.05, b = 30, fs = 1e4;
  const int n = 2000, trials = 120;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> phase(-kPi, kPi);
  double se_f = 0, se_z = 0, bias_f = 0;
  int found = 0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> y = DampedMode(f, zeta, b, phase(rng), fs, n);
    for (double& v : y) v += noise(rng);
    std::vector<Mode> modes = StableModes(y, fs, 100, 300);
    if (modes.empty()) continue;
    const Mode* best = StrongestMode(modes);
    const Mode r = RefineModes(y, fs, {*best})[0];
    ++found;
    se_f += (r.f - f) * (r.f - f);
    se_z += (r.zeta - zeta) * (r.zeta - zeta);
    bias_f += r.f - f;
  }
  EXPECT_GE(found, trials - 2);
  const ModeBound crb = CramerRaoBound(f, zeta, b, 1, fs, n);
  const double rms_f = std::sqrt(se_f / found), rms_z = std::sqrt(se_z / found);
  std::printf("Monte Carlo over %d records: rms f %.4f Hz (bound %.4f), rms zeta %.6f (bound %.6f)\n", found, rms_f,
              crb.sigma_f, rms_z, crb.sigma_zeta);
  EXPECT_LT(rms_f, 1.5 * crb.sigma_f) << rms_f << " vs bound " << crb.sigma_f;
  EXPECT_LT(rms_z, 1.5 * crb.sigma_zeta) << rms_z << " vs bound " << crb.sigma_zeta;
  EXPECT_LT(std::abs(bias_f / found), 3 * crb.sigma_f / std::sqrt(found));
}

TEST(Modal, TwoModesAreSeparatedAndRefined) {
  const double fs = 1e4;
  std::vector<double> y = DampedMode(55, 0.03, 10, 0.3, fs, 6000);
  const std::vector<double> y2 = DampedMode(185, 0.08, 20, -1.0, fs, 6000);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 0.3);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += y2[i] + noise(rng);
  std::vector<Mode> modes = StableModes(y, fs, 20, 400);
  ASSERT_GE(modes.size(), 2u);
  modes = RefineModes(y, fs, modes);
  int seen = 0;
  for (const Mode& m : modes) {
    if (std::abs(m.f - 55) < 0.5) {
      ++seen;
      EXPECT_NEAR(m.zeta, 0.03, 5 * m.zeta_std + 1e-4);
    }
    if (std::abs(m.f - 185) < 1.5) {
      ++seen;
      EXPECT_NEAR(m.zeta, 0.08, 5 * m.zeta_std + 1e-3);
    }
  }
  EXPECT_EQ(seen, 2);
}

TEST(Modal, WelchPsdScaling) {
  const double fs = 2000, s = 0.5, a = 2.0, f0 = 125;
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, s);
  std::vector<double> y(1 << 16);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = a * std::sin(2 * kPi * f0 * static_cast<double>(i) / fs) + noise(rng);
  const Psd p = WelchPsd(y, fs, 1024);
  // White noise: one-sided density 2 s^2 / fs away from the line; the line
  // carries a^2/2 of power.
  double level = 0, power = 0;
  int k = 0;
  for (std::size_t b = 1; b + 1 < p.f.size(); ++b) {
    if (std::abs(p.f[b] - f0) > 20) level += p.p[b], ++k;
    if (std::abs(p.f[b] - f0) <= 20) power += (p.p[b] - 2 * s * s / fs) * (p.f[1] - p.f[0]);
  }
  EXPECT_NEAR(level / k, 2 * s * s / fs, 0.03 * 2 * s * s / fs);
  EXPECT_NEAR(power, a * a / 2, 0.03 * a * a / 2);
}

}  // namespace
}  // namespace mcswift::fit
