// The rig artefact rig_resonance (MODEL.md "Rig and measurement
// artefacts"): a mode of the hub or the rig's structure between the tyre
// and the load cell. The cell reads the tyre's force F through it,
//   F_read = F + g (u - F),   u'' + 2 zeta w u' + w^2 u = w^2 F,
// u the mode's displacement in force units, w = 2 pi f: a second-order
// low-pass of F blended into the channel by the gain g (0: no mode in that
// channel, 1: the cell behind the mode alone). Its frequency does not move
// with the tyre's load, camber or speed, as the ring's loaded modes do; the
// gain is the channel's own (a hub mode shows in fx more than in fz).
//
// F is sampled at fs; between samples it is taken linear (first-order
// hold) and the mode integrated exactly over each interval, so the
// response does not depend on a time step of its own. The mode starts at
// rest on F's first sample. Templated on the signal's scalar T (a
// ceres::Jet carries the ring's derivatives through the filter, which is
// linear in F) and on the parameters' S (double, or T itself).
#pragma once

#include <cmath>
#include <vector>

namespace mcswift::model {

template <class T, class S>
std::vector<T> RigModeResponse(const std::vector<T>& f, double fs, const S& hz, const S& zeta, const S& gain) {
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  std::vector<T> out;
  out.reserve(f.size());
  if (f.empty()) return out;
  const double dt = 1 / fs;
  const S w = kTwoPi * hz;
  const S sigma = zeta * w;
  const S wd = w * sqrt(S(1) - zeta * zeta);  // under-damped: zeta < 1 (the registry's bounds)
  const S decay = exp(-sigma * dt), c = cos(wd * dt), s = sin(wd * dt);
  // The free motion over one interval: [e, e'] -> Phi [e, e'].
  const S p11 = decay * (c + sigma / wd * s), p12 = decay * s / wd;
  const S p21 = -decay * (w * w / wd) * s, p22 = decay * (c - sigma / wd * s);
  T u = f[0], v = T(0) * f[0];
  out.push_back(f[0]);
  for (std::size_t k = 0; k + 1 < f.size(); ++k) {
    // F = F_k + r t on the interval; the particular solution F_k + r t - 2 zeta r / w.
    const T r = (f[k + 1] - f[k]) * fs;
    const T lag = r * (2.0 * zeta / w);
    const T e = u - (f[k] - lag), de = v - r;
    const T e1 = p11 * e + p12 * de, de1 = p21 * e + p22 * de;
    u = f[k + 1] - lag + e1;
    v = de1 + r;
    out.push_back(f[k + 1] + gain * (u - f[k + 1]));
  }
  return out;
}

}  // namespace mcswift::model
