#include "sim/drum.h"

#include "sim/integrate.h"

namespace mcswift::sim {

DrumRun SimulateDrumCleat(const model::RingParams<double>& ring, const model::RingContact& contact,
                          model::Tandem<double> tandem, const DrumCleat& d) {
  tandem.ls *= d.drum_factor;
  const model::Road road = model::Road::Cleat(d.cleat_height, d.cleat_length);
  // The axle's position over the road: the cleat approaches at V.
  const auto input = [&](double t) {
    const model::Envelope<double> e = model::TandemEnvelope(tandem, road, d.start + contact.speed * t);
    return model::RoadInput<double>{e.w, e.beta_y};
  };
  const Rhs f = [&](double t, const double* y, double* dy) {
    model::RingDerivative(ring, contact, y, input(t), dy);
  };
  const int samples = static_cast<int>(d.duration * d.fs) + 1;
  const Trajectory tr = Integrate(f, std::vector<double>(model::kRingStates, 0.0), 0.0, 1.0 / d.fs, samples);
  DrumRun out;
  out.ok = tr.ok;
  out.message = tr.message;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const auto a = model::AxleForces(ring, contact, tr.y[k].data());
    out.t.push_back(tr.t[k]);
    out.fx.push_back(a[0]);
    out.fy.push_back(a[1]);
    out.fz.push_back(a[2]);
    out.mx.push_back(a[3]);
    out.my.push_back(a[4]);
    out.mz.push_back(a[5]);
    out.w.push_back(input(tr.t[k]).w);
  }
  return out;
}

}  // namespace mcswift::sim
