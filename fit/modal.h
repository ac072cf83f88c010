// Modal estimates from free decays and spectra (MODEL.md section 8): the
// first step of the rigid-ring identification, before the full-model fit.
//
// - HarmonicInversion: harminv (filter diagonalisation, libharminv-dev) on a
//   real record, band-limited; modes as natural frequency and damping ratio.
// - StableModes: the modes that persist across several basis sizes (a
//   stabilisation check over model orders: spurious poles move, physical
//   ones stay).
// - RefineModes: a Ceres least-squares fit of the sum of damped sinusoids,
//   started at the harminv modes. For white Gaussian noise this is the
//   maximum-likelihood estimate, whose spread reaches the Cramer-Rao bound.
// - CramerRaoBound: the bound for one damped mode, from the Fisher matrix.
// - WelchPsd: one-sided power spectral density (Hann windows, FFTW).
//
// A mode is x(t) = b exp(-zeta w t) cos(w sqrt(1 - zeta^2) t + phi), w = 2 pi f.
#pragma once

#include <vector>

namespace mcswift::fit {

struct Mode {
  double f = 0;      // natural frequency, Hz
  double zeta = 0;   // damping ratio
  double amplitude = 0, phase = 0;
  double f_std = 0, zeta_std = 0;  // from RefineModes' covariance (0 before)
};

// Modes of y (sampled at fs) with damped frequency in [fmin, fmax] Hz, nf
// basis functions. Growing or undamped poles are dropped.
std::vector<Mode> HarmonicInversion(const std::vector<double>& y, double fs, double fmin, double fmax, int nf = 100);

// Modes found, within rel_f in frequency and rel_zeta in damping ratio, at
// every basis size of `orders`; reported at the largest.
std::vector<Mode> StableModes(const std::vector<double>& y, double fs, double fmin, double fmax,
                              const std::vector<int>& orders = {60, 120, 240}, double rel_f = 0.02,
                              double rel_zeta = 0.3);

// The mode of largest amplitude; null for none.
const Mode* StrongestMode(const std::vector<Mode>& modes);

// Least-squares refinement of the modes (and a constant offset) on y, with
// standard deviations from the covariance scaled by the residual variance.
std::vector<Mode> RefineModes(const std::vector<double>& y, double fs, std::vector<Mode> start);

struct ModeBound {
  double sigma_f = 0, sigma_zeta = 0;
};
// Cramer-Rao bound of f and zeta for one mode of the given amplitude in white
// noise of std `noise`, n samples at fs (phase, amplitude unknown too).
ModeBound CramerRaoBound(double f, double zeta, double amplitude, double noise, double fs, int n, double phase = 0);

// Noise of a sampled channel from its robust second differences: for white
// noise of std s, y[i+1] - 2 y[i] + y[i-1] has std s sqrt(6); the median of
// |d| / 0.6745 ignores the smooth signal and the few samples at turning
// points and edges. NaN below 8 samples.
double RobustNoise(const std::vector<double>& y);

// The noise of a channel's residual when its abscissa (axle height,
// deflection, travelled distance, load) is measured with noise too (errors
// in variables, MODEL.md "Rig and measurement artefacts"): the model is
// evaluated at the measured abscissa, so the residual holds the channel's
// own noise and the abscissa's through the model's slope,
//   sigma^2 = RobustNoise(measured)^2 + s^2 RobustNoise(abscissa)^2,
// s^2 the median over the samples of the squared local slope of the
// prediction (measured + residual) against the abscissa. Equals
// RobustNoise(measured) without an abscissa (or one without noise: time).
double NoiseWithAbscissa(const std::vector<double>& measured, const std::vector<double>& residual,
                         const std::vector<double>& abscissa);

// The obstacle filter's first notch (MODEL.md section 8): averaging the road
// at two points ls apart has zeros at f = (2k + 1) V / (2 ls). The deepest
// local minimum of the zero-padded amplitude spectrum of a cleat response
// within [0.6, 1.6] f_expected, refined by a parabola through the three
// bins; NaN when there is none.
double ObstacleNotch(const std::vector<double>& y, double fs, double f_expected);

struct Psd {
  std::vector<double> f, p;  // Hz, units^2/Hz
};
// Welch: segments of `segment` samples, 50 % overlap, Hann window, mean removed.
Psd WelchPsd(const std::vector<double>& y, double fs, int segment);

}  // namespace mcswift::fit
