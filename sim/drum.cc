#include "sim/drum.h"

#include <vector>

#include "sim/integrate.h"

namespace mcswift::sim {

DrumRun SimulateDrumCleat(const model::RingParams<double>& ring, const model::RingContact& flat,
                          model::Tandem<double> tandem, const DrumCleat& d) {
  if (d.integrator.method == IntegrateOptions::Method::rk4)
    return SimulateDrumCleatRk4(ring, flat, tandem, d, d.start);
  // CVODE (BDF), the same road and outputs.
  const model::RingContact contact = ContactOnDrum(flat, d);
  const drum_detail::DrumRoad<double> road(tandem, d, contact.speed, d.start);
  const model::ContactConstants<double> k0 = model::PrepareContact(ring, contact);
  if (DrumRun out; drum_detail::NoResidualSpring(k0, out)) return out;
  const model::RingForces<double> f0 = model::StaticContactForces(contact, k0);
  const Rhs f = [&](double t, const double* y, double* dy) {
    model::RingDerivative(ring, contact, y, road(t), dy, k0, f0);
  };
  const int samples = static_cast<int>(d.duration * d.fs) + 1;
  const int pre = PrerollSamples(d);
  const Trajectory tr = Integrate(f, std::vector<double>(model::kRingStates, 0.0), -pre / d.fs, 1.0 / d.fs,
                                  samples + pre, d.integrator);
  DrumRun out;
  out.ok = tr.ok;
  out.message = tr.message;
  out.steps = tr.steps;
  out.rhs_evals = tr.rhs_evals;
  for (std::size_t k = static_cast<std::size_t>(pre); k < tr.t.size(); ++k)
    drum_detail::Sample(ring, contact, road, static_cast<double>(k - static_cast<std::size_t>(pre)) / d.fs,
                        tr.y[k].data(), out);
  return out;
}

}  // namespace mcswift::sim
