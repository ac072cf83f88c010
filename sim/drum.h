// The drum cleat test (MODEL.md section 8, INTERFACES.md `drum_cleat`):
// axle fixed, the drum's surface at speed V carries a cleat under the tyre;
// the effective road is the tandem of section 6 resting on the drum's
// circle and the cleat on it (model::TandemEnvelopeOnDrum), its length
// shortened by the drum's curvature (DrumCleat::TandemFactor). Integrated by
// fixed-step RK4 (the default) or CVODE; axle forces sampled at fs. The
// RK4 path is templated on the scalar (header only): with ceres::Jet it
// carries derivatives through the whole run, which the drum fit's
// Jacobian takes (fit/drum_residual.h); in double it is the run.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "model/rigid_ring.h"
#include "model/tandem.h"
#include "sim/integrate.h"

namespace mcswift::sim {

struct DrumCleat {
  double cleat_height = 0.006, cleat_length = 0.025;  // m
  double start = -0.25;       // cleat's leading edge ahead of the contact centre at t = 0 (m, negative ahead)
  double duration = 0.2;      // s
  double fs = 10000;          // Hz
  double drum_radius = 1.25;  // m (the campaign's drum_radius)
  double tyre_radius = 0.3;   // R0, m
  // The tandem's length on the drum against a flat road's: the contact
  // length of two cylinders pressed together by a deflection d against a
  // cylinder on a plane, to the first order in d (a^2 = 2 d R0 R_d /
  // (R0 + R_d) against 2 d R0): sqrt(R_d / (R_d + R0)), 0.898 for the
  // seed's 1.25 m drum and 0.3 m tyre (the seed took 0.85). A flat road is
  // R_d -> infinity.
  double TandemFactor() const { return std::sqrt(drum_radius / (drum_radius + tyre_radius)); }
  // Drum unevenness: sinusoids (amplitude m, wavelength m, phase rad) of the
  // drum's surface against the road coordinate (the cleat at 0), long
  // enough for the tandem to pass them unfiltered; added to the effective
  // height and slope. Empty: a true drum.
  struct Wave {
    double amplitude, wavelength, phase;
  };
  std::vector<Wave> unevenness;
  // With unevenness: the run starts this long before t = 0 (rounded to a
  // sample), the ring at rest, the waves faded in over it by a raised
  // cosine, so that at t = 0 the ring rolls in the waves' steady state, as
  // on a drum that has been turning (the record's samples from t = 0 only).
  double preroll = 0;  // s
  // The ring on the drum is not stiff: RK4 at 20 kHz (see IntegrateOptions).
  IntegrateOptions integrator{IntegrateOptions::Method::rk4};
};

// A run's record, the forces in the scalar T (the times are data).
template <class T>
struct DrumRunT {
  std::vector<double> t;                  // s
  // Axle forces and moments (N, N m) about the static state, in the road's
  // W axes (TYDEX FXW, FYW, FZW; MODEL.md section 8), as rigs report them:
  // the ring's wheel-frame (C) forces rotated by the camber. The moments are
  // oriented as W at the wheel centre (not carried to the contact point).
  std::vector<T> fx, fy, fz, mx, my, mz;
  std::vector<T> w;                       // effective road height (m)
  bool ok = true;
  std::string message;
  long steps = 0, rhs_evals = 0;  // the integrator's work
};

using DrumRun = DrumRunT<double>;

// By d.integrator: RK4 is SimulateDrumCleatRk4 in double, BDF CVODE.
DrumRun SimulateDrumCleat(const model::RingParams<double>& ring, const model::RingContact& contact,
                          model::Tandem<double> tandem, const DrumCleat& d);

// The drum's unevenness h = {c_1, s_1, c_2, s_2, ...} (m; radius R_d +
// sum c_k cos(k theta) + s_k sin(k theta), theta = x / R_d from the cleat)
// as waves of DrumCleat (the parameters drum_h*_cos, drum_h*_sin).
inline std::vector<DrumCleat::Wave> DrumHarmonics(const double* h, int harmonics, double drum_radius) {
  constexpr double kPi = 3.14159265358979323846;
  std::vector<DrumCleat::Wave> w;
  for (int k = 1; k <= harmonics; ++k) {
    const double wavelength = 2 * kPi * drum_radius / k;
    w.push_back({h[2 * k - 2], wavelength, kPi / 2});  // cos
    w.push_back({h[2 * k - 1], wavelength, 0.0});      // sin
  }
  return w;
}

// Samples of the pre-roll before t = 0 (none without unevenness).
inline int PrerollSamples(const DrumCleat& d) {
  return d.unevenness.empty() ? 0 : static_cast<int>(std::lround(d.preroll * d.fs));
}

namespace drum_detail {

// The road under the tyre at time t: the tandem's envelope over the cleat
// on the drum's circle (model::TandemEnvelopeOnDrum) with the contact point
// at the cleat's arc coordinate x = start + V t (the cleat approaches at V), plus the
// drum's unevenness. start in T: the fit's timing nuisance.
template <class T>
class DrumRoad {
 public:
  DrumRoad(const model::Tandem<double>& tandem, const DrumCleat& d, double speed, const T& start)
      : tandem_{T(tandem.a_e), T(tandem.b_e), T(tandem.c_e), T(tandem.ls * d.TandemFactor())},
        drum_{d.drum_radius, d.cleat_height, d.cleat_length},
        cams_(model::MakeDrumCams(tandem_, drum_)),
        unevenness_(d.unevenness),
        speed_(speed),
        start_(start),
        preroll_(PrerollSamples(d) / d.fs) {}

  model::RoadInput<T> operator()(double t) const {
    using std::cos;
    using std::sin;
    constexpr double kPi = 3.14159265358979323846;
    const T x = start_ + T(speed_ * t);
    const model::Envelope<T> e = model::TandemEnvelopeOnDrum(tandem_, drum_, cams_, x);
    model::RoadInput<T> in{e.w, e.beta_y};
    // The waves' fade over the pre-roll (t < 0): a raised cosine, whose
    // rate is zero at both ends.
    const double fade = t >= 0 || preroll_ <= 0 ? 1.0
                        : t <= -preroll_        ? 0.0
                                                : 0.5 * (1 - cos(kPi * (t / preroll_ + 1)));
    for (const DrumCleat::Wave& u : unevenness_) {
      const double k = 2 * kPi / u.wavelength;
      in.w += fade * u.amplitude * sin(k * x + u.phase);
      in.beta_y -= fade * u.amplitude * k * cos(k * x + u.phase);  // negative when the front is higher
    }
    return in;
  }

 private:
  model::Tandem<T> tandem_;
  model::DrumCleatGeometry drum_;
  model::DrumCams<T> cams_;
  const std::vector<DrumCleat::Wave>& unevenness_;
  double speed_;
  T start_;
  double preroll_;
};

// A ring softer than the static contact leaves no residual spring
// (model::ResidualStiffness): then out ends there, with the reason.
template <class T>
bool NoResidualSpring(const model::ContactConstants<T>& k0, DrumRunT<T>& out) {
  using std::isfinite;
  if (isfinite(k0.k.yy) && isfinite(k0.kx_compliance)) return false;
  out.ok = false;
  out.message = "the ring is softer than the static contact at this camber: no residual spring is left";
  return true;
}

// Appends the outputs at time t, state y, to out.
template <class T>
void Sample(const model::RingParams<T>& ring, const model::RingContact& contact, const DrumRoad<T>& road, double t,
            const T* y, DrumRunT<T>& out) {
  const std::array<T, 6> a = model::AxleForces(ring, contact, y);  // C axes
  const model::YZ<T> force = model::RoadFromWheel(a[1], a[2], contact.camber);
  const model::YZ<T> moment = model::RoadFromWheel(a[4], a[5], contact.camber);
  out.t.push_back(t);
  out.fx.push_back(a[0]);
  out.fy.push_back(force.y);
  out.fz.push_back(force.z);
  out.mx.push_back(a[3]);
  out.my.push_back(moment.y);
  out.mz.push_back(moment.z);
  out.w.push_back(road(t).w);
}

}  // namespace drum_detail

// The contact on the drum: shorter than on a flat road by the curvature,
// as the tandem is (DrumCleat::TandemFactor, two cylinders at the same
// deflection), and with it the contact-patch relaxation length and the
// trail, which scale with the contact's length.
inline model::RingContact ContactOnDrum(model::RingContact c, const DrumCleat& d) {
  const double k = d.TandemFactor();
  c.sigma_c *= k;
  c.trail *= k;
  return c;
}

// The run by fixed-step RK4 (at most d.integrator.max_fixed_step, dividing
// 1 / fs; d.integrator.method is not read) in the scalar T, with the
// cleat's position at t = 0 start in place of d.start: a fit
// differentiates the run in it and in the ring's parameters (the residual
// springs follow the ring, model::PrepareContact). A state that leaves the
// finite numbers (in a ceres::Jet, its derivatives too) ends the run: ok
// false; so does a ring softer than the static contact, which leaves no
// residual spring.
template <class T>
DrumRunT<T> SimulateDrumCleatRk4(const model::RingParams<T>& ring, const model::RingContact& flat,
                                 const model::Tandem<double>& tandem, const DrumCleat& d, const T& start) {
  using std::isfinite;
  const model::RingContact contact = ContactOnDrum(flat, d);
  constexpr int n = model::kRingStates;
  const drum_detail::DrumRoad<T> road(tandem, d, contact.speed, start);
  const model::ContactConstants<T> k0 = model::PrepareContact(ring, contact);
  DrumRunT<T> out;
  if (drum_detail::NoResidualSpring(k0, out)) return out;
  const model::RingForces<T> f0 = model::StaticContactForces(contact, k0);
  const auto f = [&](double t, const T* y, T* dy) { model::RingDerivative(ring, contact, y, road(t), dy, k0, f0); };
  const int samples = static_cast<int>(d.duration * d.fs) + 1;
  const double dt = 1.0 / d.fs;
  const int substeps = Rk4Substeps(dt, d.integrator.max_fixed_step);
  const double h = dt / substeps;
  std::array<T, n> y;
  std::array<T, 5 * n> work;
  y.fill(T(0));
  const int pre = PrerollSamples(d);
  for (int k = -pre; k < 0; ++k)
    for (int s = 0; s < substeps; ++s) Rk4Step(f, k * dt + s * h, h, n, y.data(), work.data());
  out.steps += static_cast<long>(pre) * substeps;
  drum_detail::Sample(ring, contact, road, 0.0, y.data(), out);
  for (int k = 1; k < samples; ++k) {
    for (int s = 0; s < substeps; ++s) Rk4Step(f, (k - 1) * dt + s * h, h, n, y.data(), work.data());
    out.steps += substeps;
    bool finite = true;
    for (const T& v : y) finite = finite && isfinite(v);
    if (!finite) {
      out.ok = false;
      out.message = Rk4LeftTheFiniteNumbers(k * dt, h);
      break;
    }
    drum_detail::Sample(ring, contact, road, k * dt, y.data(), out);
  }
  out.rhs_evals = 4 * out.steps;
  return out;
}

}  // namespace mcswift::sim
