// Rigid-ring physics (MODEL.md section 8) through the CVODE integrator:
// each isolated, undamped DOF oscillates at its declared frequency; the
// undamped ring's energy is conserved, non-rotating and rotating (the
// gyroscopic terms do no work); camber 0 decouples in-plane from
// out-of-plane on the drum; the loaded vertical mode on the drum is not
// FREQ_Z (the contact spring adds to the belt's), as MODEL.md warns.
#include <gtest/gtest.h>

#include <cmath>

#include "fit/modal.h"
#include "model/drum_contact.h"
#include "model/rigid_ring.h"
#include "sim/drum.h"
#include "sim/integrate.h"

namespace mcswift {
namespace {

using model::RingState;

model::RingParams<double> Undamped() {
  model::RingParams<double> p = model::SeedRing();
  p.zeta_xz = p.zeta_y = p.zeta_gp = p.zeta_theta = 0;
  return p;
}

sim::Trajectory Free(const model::RingParams<double>& p, const model::RingContact& c, std::vector<double> y0,
                     double fs, int n) {
  sim::IntegrateOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  return sim::Integrate(
      [&](double, const double* y, double* dy) { model::RingDerivative(p, c, y, model::RoadInput<double>{}, dy); }, y0,
      0.0, 1.0 / fs, n, o);
}

TEST(Ring, EachIsolatedDofOscillatesAtItsDeclaredFrequency) {
  const model::RingParams<double> p = Undamped();
  const model::RingContact off{};  // no contact springs, at rest
  const struct {
    RingState dof;
    double f;
  } cases[] = {{model::kX, p.f_xz}, {model::kZ, p.f_xz},     {model::kY, p.f_y},
               {model::kGamma, p.f_gp}, {model::kPsi, p.f_gp}, {model::kTheta, p.f_theta}};
  const double fs = 20000;
  for (const auto& c : cases) {
    std::vector<double> y0(model::kRingStates, 0.0);
    y0[c.dof] = 1e-3;
    const sim::Trajectory tr = Free(p, off, y0, fs, 4000);
    ASSERT_TRUE(tr.ok) << tr.message;
    std::vector<double> x;
    for (const auto& y : tr.y) x.push_back(y[c.dof]);
    const std::vector<fit::Mode> modes = fit::HarmonicInversion(x, fs, 10, 500, 50);
    ASSERT_FALSE(modes.empty()) << c.dof;
    const fit::Mode* best = fit::StrongestMode(modes);
    EXPECT_NEAR(best->f / c.f, 1.0, 1e-4) << "dof " << c.dof;
    // The other DOFs stay at rest.
    for (int k = 0; k < 6; ++k)
      if (k != c.dof) {
        EXPECT_EQ(tr.y.back()[k], 0.0) << c.dof << " moved " << k;
      }
  }
}

TEST(Ring, UndampedEnergyIsConservedWithAndWithoutSpin) {
  const model::RingParams<double> p = Undamped();
  for (double speed : {0.0, 19.4}) {  // at rest, and 70 km/h
    model::RingContact c;
    c.speed = speed;
    std::vector<double> y0{1e-3, -2e-3, 0.5e-3, 0.01, -0.02, 0.015, 0.1, 0.0, -0.2, 0.5, 0.0, -1.0, 0, 0};
    const sim::Trajectory tr = Free(p, c, y0, 20000, 4000);
    ASSERT_TRUE(tr.ok) << tr.message;
    const double e0 = model::RingEnergy(p, tr.y.front().data());
    double worst = 0;
    for (const auto& y : tr.y) worst = std::max(worst, std::abs(model::RingEnergy(p, y.data()) / e0 - 1));
    EXPECT_LT(worst, 1e-5) << "speed " << speed;
    if (speed > 0) {  // the gyroscopic terms couple camber and yaw
      std::vector<double> g0(model::kRingStates, 0.0);
      g0[model::kWgamma] = 1.0;
      EXPECT_GT(std::abs(Free(p, c, g0, 20000, 200).y.back()[model::kPsi]), 1e-6);
    }
  }
}

// The seed tyre on the drum at 1300 N and 50 km/h (contact from the defaults).
model::DrumSetup Drum(double camber) {
  return model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, camber, 50 / 3.6);
}

TEST(Ring, CamberZeroDecouplesInPlaneFromOutOfPlane) {
  const sim::DrumRun flat = sim::SimulateDrumCleat(model::SeedRing(), Drum(0).contact, Drum(0).tandem, sim::DrumCleat{});
  ASSERT_TRUE(flat.ok) << flat.message;
  double fz = 0, fy = 0, mx = 0, mz = 0;
  for (std::size_t k = 0; k < flat.t.size(); ++k) {
    fz = std::max(fz, std::abs(flat.fz[k]));
    fy = std::max(fy, std::abs(flat.fy[k]));
    mx = std::max(mx, std::abs(flat.mx[k]));
    mz = std::max(mz, std::abs(flat.mz[k]));
  }
  EXPECT_GT(fz, 100);  // the cleat is felt
  EXPECT_EQ(fy, 0.0);
  EXPECT_EQ(mx, 0.0);
  EXPECT_EQ(mz, 0.0);
  const sim::DrumRun cambered =
      sim::SimulateDrumCleat(model::SeedRing(), Drum(0.1745).contact, Drum(0.1745).tandem, sim::DrumCleat{});
  double fy10 = 0;
  for (double v : cambered.fy) fy10 = std::max(fy10, std::abs(v));
  EXPECT_GT(fy10, 0.05 * fz);
}

// After the cleat the loaded belt rings at sqrt((c_z + c_rz)/m)/(2 pi), the
// belt spring and the contact in parallel for the belt mass, above FREQ_Z:
// equating the peak with FREQ_Z would be wrong by that much.
TEST(Ring, LoadedVerticalModeIsNotFreqZ) {
  model::RingParams<double> p = model::SeedRing();
  p.zeta_xz = 0.05;
  const model::RingContact c = Drum(0).contact;
  sim::DrumCleat d;
  d.duration = 0.1;
  const sim::DrumRun run = sim::SimulateDrumCleat(p, c, Drum(0).tandem, d);
  ASSERT_TRUE(run.ok) << run.message;
  // The free decay: after the road is flat again.
  std::vector<double> tail;
  for (std::size_t k = 0; k < run.t.size(); ++k)
    if (run.w[k] == 0.0 && run.t[k] > 0.03) tail.push_back(run.fz[k]);
  ASSERT_GT(tail.size(), 200u);
  const std::vector<fit::Mode> modes = fit::StableModes(tail, d.fs, 100, 400);
  ASSERT_FALSE(modes.empty());
  const fit::Mode* best = fit::StrongestMode(modes);
  const model::RingSprings<double> k = model::Springs(p);
  const double loaded = std::sqrt((k.c_z + c.c_rz) / p.m_b) / (2 * 3.14159265358979323846);
  // The belt is stiff against the contact (c_z = 4.7 MN/m, c_rz ~ 190 kN/m):
  // the shift is 3 %, and the estimate sits at the loaded value, not at FREQ_Z.
  EXPECT_NEAR(best->f / loaded, 1.0, 0.003) << best->f << " Hz vs " << loaded;
  EXPECT_GT(best->f, p.f_xz + 0.5 * (loaded - p.f_xz));
}

}  // namespace
}  // namespace mcswift
