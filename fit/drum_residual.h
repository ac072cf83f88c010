// The drum cleat run's residual functor (MODEL.md section 8, STYLE.md item 5).
// Unlike the other functors it is double only: each evaluation integrates the
// rigid ring over the run (sim::SimulateDrumCleat), so Ceres differentiates it
// numerically (central differences). Also here: which ring parameters the
// drum runs fit, and one run simulated with a given ring, which the fit's
// scoring shares.
#pragma once

#include <ceres/ceres.h>

#include <cstddef>

#include "fit/residuals.h"
#include "fit/ring_fit.h"
#include "model/drum_contact.h"
#include "model/rigid_ring.h"
#include "sim/drum.h"

namespace mcswift::fit {

// A ring parameter the drum runs identify, with its registry entry.
struct RingField {
  double model::RingParams<double>::*field;
  model::P param;
};

// The ring parameters the drum runs identify, in the order of the fit's block.
inline constexpr RingField kRingFitted[8] = {
    {&model::RingParams<double>::f_xz, model::P::f_xz},       {&model::RingParams<double>::f_y, model::P::f_y},
    {&model::RingParams<double>::f_gp, model::P::f_gp},       {&model::RingParams<double>::f_theta, model::P::f_theta},
    {&model::RingParams<double>::zeta_xz, model::P::zeta_xz}, {&model::RingParams<double>::zeta_y, model::P::zeta_y},
    {&model::RingParams<double>::zeta_gp, model::P::zeta_gp}, {&model::RingParams<double>::zeta_theta, model::P::zeta_theta}};

inline model::RingParams<double> WithRingQ(model::RingParams<double> p, const double* q) {
  for (int k = 0; k < 8; ++k) p.*kRingFitted[k].field = q[k];
  return p;
}

// The belt's mass and inertias: held unless asked, a block of their own.
inline constexpr RingField kRingMasses[3] = {{&model::RingParams<double>::m_b, model::P::m_b},
                                             {&model::RingParams<double>::I_bx, model::P::I_bx},
                                             {&model::RingParams<double>::I_by, model::P::I_by}};

inline model::RingParams<double> WithRingMasses(model::RingParams<double> p, const double* mass) {
  for (int k = 0; k < 3; ++k) p.*kRingMasses[k].field = mass[k];
  return p;
}

// One run simulated with a ring and the cleat's position at t = 0; the
// residual spring follows the ring's f_xz when the run carries c_total.
// law (q_ag1, q_ag2), when given: the contact built again with it.
inline sim::DrumRun SimulateDrumRun(const DrumMeasurement& run, const model::RingParams<double>& ring, double start,
                                    const double* law = nullptr) {
  sim::DrumCleat cleat = run.cleat;
  cleat.start = start;
  model::RingContact contact = run.contact;
  model::Tandem<double> tandem = run.tandem;
  double c_total = run.c_total;
  if (law) {
    model::ParamVector x = run.source.x;
    x[model::Idx(model::P::q_ag1)] = law[0];
    x[model::Idx(model::P::q_ag2)] = law[1];
    const model::DrumSetup setup = model::MakeDrumSetup(x, run.source.sw, run.source.fz0, run.contact.camber,
                                                        run.source.speed, run.source.mf, {}, run.source.fz_nominal);
    contact = setup.contact;
    tandem = setup.tandem;
    c_total = setup.c_total;
  }
  if (c_total > 0) contact.c_rz = model::ResidualVerticalStiffness(c_total, ring);
  return sim::SimulateDrumCleat(ring, contact, tandem, cleat);
}

// Channel weights of a run.
struct DrumWeights {
  double fx = 1, fy = 1, fz = 1;  // 1 / noise
};

// Residuals of one run: (simulated - measured) / noise for fx, fz and, with
// use_fy (a cambered run), fy, sample by sample. A simulation that fails, or
// ends before the record, costs 1e3 per residual (in units of the noise):
// the evaluation stays finite and a ring that cannot be simulated loses on
// its cost. Parameter
// blocks: q (kRingFitted), the cleat's start, the masses (kRingMasses) and
// the contact length's camber law (q_ag1, q_ag2; used with law_free only).
class DrumResidual {
 public:
  DrumResidual(const DrumMeasurement& run, const model::RingParams<double>& base, const DrumWeights& w, bool use_fy,
               bool law_free)
      : run_(run), base_(base), w_(w), use_fy_(use_fy), law_free_(law_free) {}

  bool operator()(const double* q, const double* start, const double* mass, const double* law, double* r) const {
    const sim::DrumRun s =
        SimulateDrumRun(run_, WithRingMasses(WithRingQ(base_, q), mass), start[0], law_free_ ? law : nullptr);
    const std::size_t n = run_.fz.size();
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool have = s.ok && i < s.fz.size();
      r[k++] = have ? (s.fx[i] - run_.fx[i]) * w_.fx : 1e3;
      r[k++] = have ? (s.fz[i] - run_.fz[i]) * w_.fz : 1e3;
      if (use_fy_) r[k++] = have ? (s.fy[i] - run_.fy[i]) * w_.fy : 1e3;
    }
    return AllFinite(r, NumResiduals(run_, use_fy_));
  }

  static int NumResiduals(const DrumMeasurement& run, bool use_fy) {
    return static_cast<int>(run.fz.size()) * (use_fy ? 3 : 2);
  }

  // Central differences with a relative step of 1e-4 through the simulation.
  static ceres::CostFunction* Create(const DrumMeasurement& run, const model::RingParams<double>& base,
                                     const DrumWeights& w, bool use_fy, bool law_free) {
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = 1e-4;
    using Cost = ceres::NumericDiffCostFunction<DrumResidual, ceres::CENTRAL, ceres::DYNAMIC, 8, 1, 3, 2>;
    return new Cost(new DrumResidual(run, base, w, use_fy, law_free), ceres::TAKE_OWNERSHIP,
                    NumResiduals(run, use_fy), nd);
  }

 private:
  const DrumMeasurement run_;
  const model::RingParams<double> base_;
  const DrumWeights w_;
  const bool use_fy_;
  const bool law_free_;  // the contact length's camber law is fitted: build the contact from it
};

}  // namespace mcswift::fit
