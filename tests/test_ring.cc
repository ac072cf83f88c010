// Rigid-ring physics (MODEL.md section 8) through the CVODE integrator:
// each isolated, undamped DOF oscillates at its declared frequency; the
// undamped ring's energy is conserved, non-rotating and rotating (the
// gyroscopic terms do no work); camber 0 decouples in-plane from
// out-of-plane on the drum; the loaded vertical mode on the drum is not
// FREQ_Z (the contact spring adds to the belt's), as MODEL.md warns.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "model/magic_formula.h"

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

// The belt's equilibrium at standstill under a road input and a lateral
// anchor of the contact patch: the six accelerations zero (Newton on
// central differences; the ring's springs are linear, the contact nearly
// so). Returns the belt's state.
std::vector<double> StandstillEquilibrium(const model::RingParams<double>& p, const model::RingContact& c,
                                          const model::RoadInput<double>& road, double anchor,
                                          double anchor_x = 0) {
  std::vector<double> s(model::kRingStates, 0.0), ds(model::kRingStates);
  s[model::kAnchorY] = anchor;
  s[model::kAnchorX] = anchor_x;
  const model::ContactConstants<double> k0 = model::PrepareContact(p, c);
  const model::RingForces<double> f0 = model::StaticContactForces(c, k0);
  const auto acc = [&](const std::vector<double>& y) {
    model::RingDerivative(p, c, y.data(), road, ds.data(), k0, f0);
    return Eigen::Matrix<double, 6, 1>(ds.data() + model::kVx);
  };
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix<double, 6, 6> J;
    for (int j = 0; j < 6; ++j) {
      std::vector<double> up = s, down = s;
      const double h = 1e-7;
      up[j] += h;
      down[j] -= h;
      J.col(j) = (acc(up) - acc(down)) / (2 * h);
    }
    const Eigen::Matrix<double, 6, 1> step = J.fullPivLu().solve(-acc(s));
    for (int j = 0; j < 6; ++j) s[j] += step[j];
  }
  return s;
}

// MODEL.md sections 3 and 8, seed eqs. 4.1, 5.30-5.40: at standstill, with
// the contact-patch elements stiff (the stuck contact of the static
// model), the ring on its residual springs carries what the static model
// carries: for a road pushed towards the axle along the road's normal (case
// Z) and along the wheel's radial line (case R), from the static state at
// 1300 N, the axle forces in W axes are the static model's force changes,
// at every camber, with cambered_carcass and without, with the Magic
// Formula and with linear slip. The expected change is the static model's
// own force function (model::CarcassForce) at the displaced axle, not the
// tangent the contact is built from. Fails with the belt's camber lever
// left out of the series (case R's lateral force 8 % off at 15 deg) or
// with the anchor's sign flipped.
TEST(Ring, AtStandstillTheDrumContactCarriesTheStaticModelsForces) {
  const model::ParamVector x = model::DefaultParams();
  const model::TireParams<double> p = model::Unpack(x.data());
  model::Switches cambered;
  cambered.cambered_carcass = true;
  for (const model::Switches& sw : {model::Switches{}, cambered})
    for (double camber : {0.0, 0.26, 0.52, 0.70})
      for (bool with_mf : {false, true}) {
        const std::optional<model::MagicFormula> mf =
            with_mf ? std::optional<model::MagicFormula>(model::TypicalMotorcycleFront()) : std::nullopt;
        model::RingContact c = model::MakeDrumSetup(x, sw, 1300, camber, 0.0, mf).contact;
        c.sigma_c = 1e-9;  // contact-patch elements 1e13 N/m: stuck
        const double cg = std::cos(camber), sg = std::sin(camber);
        const double delta = model::TravelForLoad(p, sw, model::LoadCase::Z, camber, 1300);
        model::StaticResponse<double> at{}, moved{};
        model::CarcassForce(p, sw, cg, sg, 0.0, -delta, at);
        const double u = 2e-6;  // 2 um: the radial law's curvature is 2e-5 of the force change
        for (char load_case : {'Z', 'R'}) {
          // The road's displacement towards the axle (W axes): the axle's
          // relative to the road reversed (case R: along e_r = (sin g, -cos g)).
          const double ry = load_case == 'Z' ? 0.0 : -u * sg, rz = load_case == 'Z' ? u : u * cg;
          model::CarcassForce(p, sw, cg, sg, -ry, -delta - rz, moved);
          const model::RingParams<double> ring = model::SeedRing();
          // The road carries the contact body: its height by w, its lateral
          // place by the anchor (xi = -c_y when stuck).
          const std::vector<double> s = StandstillEquilibrium(ring, c, {rz, 0.0}, -ry);
          const std::array<double, 6> a = model::AxleForces(ring, c, s.data());
          const model::YZ<double> w = model::RoadFromWheel(a[1], a[2], camber);
          const double dfy = moved.fy - at.fy, dfz = moved.fz - at.fz;
          const double scale = std::hypot(dfy, dfz);
          EXPECT_NEAR(w.z, dfz, 1e-4 * scale) << load_case << " camber " << camber << " cc " << sw.cambered_carcass;
          EXPECT_NEAR(w.y, dfy, 1e-4 * scale) << load_case << " camber " << camber << " cc " << sw.cambered_carcass;
        }
      }
}

// Seed eq. 5.30: longitudinally, at standstill with the contact-patch
// elements stiff, the ring on its longitudinal residual spring has the
// tyre's static longitudinal stiffness (LONGITUDINAL_STIFFNESS) at every
// camber: the road moved forward under the stuck contact by u pulls the
// axle forward by k u. Without the residual spring the same tyre is
// several times stiffer, as the belt alone: checked too, so a residual
// spring left out (or its compliance's wind-up lever dropped: 6 % off at
// 40 deg with the seed's ring and 210 kN/m) fails. With the Magic Formula
// and with linear slip.
TEST(Ring, AtStandstillTheDrumContactHasTheLongitudinalStiffness) {
  const model::ParamVector x = model::DefaultParams();
  const double k_static_x = 210e3;  // N/m
  model::Switches cambered;
  cambered.cambered_carcass = true;
  for (double camber : {0.0, 0.26, 0.70})
    for (bool with_mf : {false, true}) {
      const std::optional<model::MagicFormula> mf =
          with_mf ? std::optional<model::MagicFormula>(model::TypicalMotorcycleFront()) : std::nullopt;
      model::RingContact c = model::MakeDrumSetup(x, cambered, 1300, camber, 0.0, mf, {}, 0, {k_static_x, 0}).contact;
      c.sigma_c = 1e-9;  // stuck
      const double u = 1e-6;
      const model::RingParams<double> ring = model::SeedRing();
      const std::vector<double> s = StandstillEquilibrium(ring, c, {}, 0.0, u);
      const double fx = model::AxleForces(ring, c, s.data())[0];
      EXPECT_NEAR(fx / u, k_static_x, 1e-4 * k_static_x) << "camber " << camber << " mf " << with_mf;
      if (with_mf) continue;
      c.k_static_structural.longitudinal = 0;  // no residual spring: the belt's own, far stiffer
      c.sigma_c = 1e-4;  // patch elements 2.6e8 N/m (1e-9 makes the solve's differences meaningless)
      const std::vector<double> rigid = StandstillEquilibrium(ring, c, {}, 0.0, u);
      EXPECT_GT(model::AxleForces(ring, c, rigid.data())[0] / u, 5 * k_static_x) << "camber " << camber;
    }
}

// The contact patch's kinematics (seed eq. 5.57; MODEL.md section 8): a
// belt yawed nose-left by psi rolls forward over the drum while its patch
// points left, so the road pushes it left, Fy > 0 in W axes (steering a
// wheel left turns it left). In the steady state of the patch (the lateral
// anchor's rate zero, the belt held), with linear slip and the aligning
// moment turning the contact body against the residual yaw spring (seed
// eqs. 5.32, 5.36): Fy = C psi / (1 + t C (1/c_cpsi - 1/c_bpsi)), t the
// trail, C the cornering stiffness. Fails with the heading's sign turned
// (Fy < 0: the sign before 2026-12-22) or the yaw spring's compliance left
// out of the heading (Fy = C psi, 14 % more here).
TEST(Ring, ABeltYawedLeftIsPushedLeftThroughTheYawSpring) {
  model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.0, 50 / 3.6, {}, {},
                                            0, {0, 1800});
  const model::RingContact& c = s.contact;
  const model::RingParams<double> ring = model::SeedRing();
  const model::ContactConstants<double> k0 = model::PrepareContact(ring, c);
  const model::RingForces<double> f0 = model::StaticContactForces(c, k0);
  const double psi = 0.002;
  std::vector<double> y(model::kRingStates, 0.0), ds(model::kRingStates);
  y[model::kPsi] = psi;
  // The anchor rate is linear in the anchor (linear slip): its root by one secant.
  const auto rate = [&](double anchor) {
    y[model::kAnchorY] = anchor;
    model::RingDerivative(ring, c, y.data(), model::RoadInput<double>{}, ds.data(), k0, f0);
    return ds[model::kAnchorY];
  };
  const double r0 = rate(0), r1 = rate(1e-4);
  y[model::kAnchorY] = -r0 * 1e-4 / (r1 - r0);
  const model::RingForces<double> f = model::ContactForces(c, y.data(), model::RoadInput<double>{}, k0);
  const double compliance = 1 / 1800.0 - 1 / model::Springs(ring).c_p;
  const double expected = c.c_alpha * psi / (1 + c.trail * c.c_alpha * compliance);
  EXPECT_GT(c.trail, 0.01);
  EXPECT_NEAR(f.fy - f0.fy, expected, 1e-6 * expected);
  EXPECT_GT(c.trail * c.c_alpha * compliance, 0.05);  // the yaw spring's share is not negligible
}

// Seed eq. 5.37: the obstacle's push, the normal force's longitudinal part
// on an effective road tilted by beta_y, acts on the contact body, which the
// longitudinal residual spring joins to the belt: it moves the body on the
// road, and the slip force that makes holds part of the push. With the
// belt and the patch's anchor at rest and linear slip, the axle's fx is
// Fz beta_y sigma_c / (sigma_c + C_kappa / K_rx). Without the residual
// spring, or with the push bypassing the contact body (as before
// 2026-12-22), it is Fz beta_y.
TEST(Ring, TheObstaclesPushActsOnTheContactBody) {
  model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.0, 50 / 3.6, {}, {},
                                            0, {210e3, 0});
  const model::RingContact& c = s.contact;
  const model::RingParams<double> ring = model::SeedRing();
  const model::ContactConstants<double> k0 = model::PrepareContact(ring, c);
  std::vector<double> y(model::kRingStates, 0.0);
  model::RoadInput<double> road;
  road.beta_y = -0.05;  // climbing
  const model::RingForces<double> f = model::ContactForces(c, y.data(), road, k0);
  const double push = f.fz_road * road.beta_y;
  const double expected = push * c.sigma_c / (c.sigma_c + c.c_kappa * k0.kx_compliance);
  EXPECT_GT(k0.kx_compliance, 0);
  EXPECT_NEAR(f.fx, expected, 1e-9 * std::abs(push));
  EXPECT_LT(std::abs(f.fx), 0.5 * std::abs(push));  // most of it held by the slip force
}

// Seed eqs. 5.15 and 5.17: the rotating dampers of the camber and yaw
// springs, on a fixed axle spinning at W: M_bx = c g + k (g' - W psi), M_bz
// = c psi + k (psi' + W g). A yawed belt at rest loads the axle in camber
// by -k W psi and a cambered one in yaw by k W g.
TEST(Ring, CamberAndYawHaveTheSeedsRotatingDampers) {
  model::RingContact c;
  c.speed = 50 / 3.6;
  c.radius = 0.29;
  const model::RingParams<double> ring = model::SeedRing();
  const model::RingSprings<double> k = model::Springs(ring);
  const double w = c.speed / c.radius;
  std::vector<double> y(model::kRingStates, 0.0);
  y[model::kPsi] = 1e-3;
  EXPECT_NEAR(model::AxleForces(ring, c, y.data())[3], -k.k_g * w * 1e-3, 1e-12);
  y[model::kPsi] = 0;
  y[model::kGamma] = 1e-3;
  EXPECT_NEAR(model::AxleForces(ring, c, y.data())[5], k.k_p * w * 1e-3, 1e-12);
  EXPECT_NEAR(model::AxleForces(ring, c, y.data())[3], k.c_g * 1e-3, 1e-9);
}

// A ring softer longitudinally than the static stiffness leaves no
// residual spring: the run fails with that reason, not a spring that
// pushes.
TEST(Ring, ABeltSofterThanTheLongitudinalStiffnessEndsTheRun) {
  model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.0, 50 / 3.6, {}, {},
                                            0, {210e3, 0});
  model::RingParams<double> soft = model::SeedRing();
  soft.f_xz = 20;  // c_x 55 kN/m
  sim::DrumCleat d;
  d.duration = 0.01;
  const sim::DrumRun run = sim::SimulateDrumCleatRk4(soft, s.contact, s.tandem, d, d.start);
  EXPECT_FALSE(run.ok);
  EXPECT_NE(run.message.find("no residual spring"), std::string::npos) << run.message;
  EXPECT_TRUE(sim::SimulateDrumCleatRk4(model::SeedRing(), s.contact, s.tandem, d, d.start).ok);
}

// MODEL.md section 8: with cambered_carcass the lateral force answers the
// cleat at camber through the stuck contact, and the seed's figures
// 6.15-6.17 show MC-Swift's lateral force and Mx on the drum differing
// from MF-Swift 6.0's at 30-40 deg. The axle's W-axis Fy and Mx peak to
// peak at 50 km/h, seed ring, Magic Formula slip: printed, and required to
// differ by more than 10 % at 30 and 40 deg; at 0 the two contacts are the
// same. Measured: Fy 368 / 437 N at 30 deg (+19 %), 419 / 588 N at 40 deg
// (+40 %); Mx 4 / 103 N m and 18 / 147 N m: the baseline's lateral spring,
// parallel to the road, takes no axial force from the cleat's vertical
// push, so its belt hardly rolls. With the residual springs of the two
// contacts swapped the test fails.
TEST(Ring, CamberedCarcassChangesTheDrumsLateralResponse) {
  const model::ParamVector x = model::DefaultParams();
  model::Switches cambered;
  cambered.cambered_carcass = true;
  const auto span = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  for (double deg : {0.0, 15.0, 30.0, 40.0}) {
    const double camber = deg * 3.14159265358979323846 / 180;
    const model::MagicFormula mf = model::TypicalMotorcycleFront();
    const model::DrumSetup base = model::MakeDrumSetup(x, model::Switches{}, 1300, camber, 50 / 3.6, mf);
    const model::DrumSetup cc = model::MakeDrumSetup(x, cambered, 1300, camber, 50 / 3.6, mf);
    const sim::DrumRun a = sim::SimulateDrumCleat(model::SeedRing(), base.contact, base.tandem, sim::DrumCleat{});
    const sim::DrumRun b = sim::SimulateDrumCleat(model::SeedRing(), cc.contact, cc.tandem, sim::DrumCleat{});
    ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
    std::printf("camber %2.0f deg: Fy p-p baseline %6.1f N, MC %6.1f N; Mx p-p baseline %5.1f N m, MC %5.1f N m; "
                "Fz p-p %6.1f / %6.1f N\n",
                deg, span(a.fy), span(b.fy), span(a.mx), span(b.mx), span(a.fz), span(b.fz));
    if (deg == 0) {
      EXPECT_NEAR(span(a.fz), span(b.fz), 1e-6 * span(a.fz));
    } else if (deg >= 30) {
      EXPECT_GT(std::abs(span(b.fy) / span(a.fy) - 1), 0.10) << deg;
      EXPECT_GT(std::abs(span(b.mx) / span(a.mx) - 1), 0.10) << deg;
    }
  }
}

// The drum run's default integrator (fixed-step RK4 at 20 kHz) against
// CVODE at tight tolerances: the same axle forces to 1e-6 of their size,
// at the slowest and fastest seed speeds, cambered, Magic Formula slip.
// MODEL.md section 8: rolling, the slip model's camber thrust points the
// way the static non-lagging force does, toward the lean side (-y for
// positive camber; seed figs. 6.7-6.8), with the Magic Formula and with the
// linear stiffnesses alike, and the static state in W axes is the load on
// the road's normal. Fails with the thrust's sign flipped in either.
TEST(Ring, CamberThrustPointsWithTheNonLaggingForce) {
  model::Switches cambered;
  cambered.cambered_carcass = true;
  const model::ParamVector x = model::DefaultParams();
  const model::TireParams<double> p = model::Unpack(x.data());
  for (double camber : {0.1, 0.3, 0.6, -0.3}) {
    const double d = model::TravelForLoad(p, cambered, model::LoadCase::Z, camber, 1300);
    const double fy_nl = model::StaticLoad(p, cambered, model::LoadCase::Z, camber, 0.0, d).fy;
    EXPECT_LT(fy_nl * camber, 0.0) << camber;
    for (bool with_mf : {true, false}) {
      const std::optional<model::MagicFormula> mf =
          with_mf ? std::optional<model::MagicFormula>(model::TypicalMotorcycleFront()) : std::nullopt;
      const model::DrumSetup s = model::MakeDrumSetup(x, cambered, 1300, camber, 50 / 3.6, mf);
      const model::RingForces<double> f0 = model::StaticContactForces(s.contact, model::SeedRing());
      const model::YZ<double> road = model::RoadFromWheel(f0.fy, f0.fz, camber);
      EXPECT_GT(road.y * fy_nl, 0.0) << camber << " " << with_mf;
      EXPECT_NEAR(road.z, 1300.0, 1e-9) << camber << " " << with_mf;
    }
  }
}

TEST(Ring, FixedStepRungeKuttaMatchesTightBdf) {
  for (double kmh : {30.0, 70.0}) {
    const model::DrumSetup s = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, 1300, 0.52, kmh / 3.6,
                                                    model::TypicalMotorcycleFront());
    sim::DrumCleat rk, fine, bdf;
    fine.integrator.max_fixed_step = 1.25e-5;
    bdf.integrator.method = sim::IntegrateOptions::Method::bdf;
    bdf.integrator.rtol = 1e-11;
    bdf.integrator.atol = 1e-14;
    const sim::DrumRun a = sim::SimulateDrumCleat(model::SeedRing(), s.contact, s.tandem, rk);
    const sim::DrumRun f = sim::SimulateDrumCleat(model::SeedRing(), s.contact, s.tandem, fine);
    const sim::DrumRun b = sim::SimulateDrumCleat(model::SeedRing(), s.contact, s.tandem, bdf);
    ASSERT_TRUE(a.ok && f.ok && b.ok) << a.message << b.message;
    ASSERT_EQ(a.fz.size(), b.fz.size());
    const auto rel = [](const std::vector<double>& x, const std::vector<double>& y) {
      double diff = 0, size = 0;
      for (std::size_t k = 0; k < x.size(); ++k) diff += std::pow(x[k] - y[k], 2), size += std::pow(y[k], 2);
      return std::sqrt(diff / size);
    };
    for (const auto& [x, xf, y] : {std::tuple{&a.fx, &f.fx, &b.fx}, {&a.fy, &f.fy, &b.fy}, {&a.fz, &f.fz, &b.fz}}) {
      // The tandem's road has kinks (cams meeting the cleat's edges) where
      // RK4 loses order: 1e-4 of the signal is 1/100 of the seed's noise.
      EXPECT_LT(rel(*x, *y), 1e-4) << kmh;
      EXPECT_LT(rel(*xf, *y), 0.25 * rel(*x, *y)) << kmh << ": a quarter of the step must converge";
    }
  }
}

// Seed eq. 5.6: spinning, the undamped in-plane DOFs ring at
// f sqrt(1 - q sqrt(W)); the out-of-plane ones do not change.
TEST(Ring, InPlaneStiffnessSoftensWithSpeed) {
  model::RingParams<double> p = Undamped();
  p.q_bv = 0.01;
  p.q_bvt = 0.02;
  model::RingContact c;
  c.speed = 19.4;  // 70 km/h
  c.radius = 0.3;
  const double root = std::sqrt(c.speed / c.radius);
  const struct {
    RingState dof;
    double f;
  } cases[] = {{model::kX, p.f_xz * std::sqrt(1 - p.q_bv * root)},
               {model::kTheta, p.f_theta * std::sqrt(1 - p.q_bvt * root)},
               {model::kY, p.f_y}};
  for (const auto& k : cases) {
    std::vector<double> y0(model::kRingStates, 0.0);
    y0[k.dof] = 1e-3;
    const sim::Trajectory tr = Free(p, c, y0, 20000, 4000);
    ASSERT_TRUE(tr.ok) << tr.message;
    std::vector<double> x;
    for (const auto& y : tr.y) x.push_back(y[k.dof]);
    const std::vector<fit::Mode> modes = fit::HarmonicInversion(x, 20000, 10, 500, 50);
    const fit::Mode* best = fit::StrongestMode(modes);
    ASSERT_NE(best, nullptr);
    EXPECT_NEAR(best->f / k.f, 1.0, 1e-4) << "dof " << k.dof;
  }
  EXPECT_LT(cases[0].f, 0.97 * p.f_xz);  // the law is felt: 4 % softer at 70 km/h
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
  const double loaded = std::sqrt((k.c_z + model::ResidualStiffness(p, c).zz) / p.m_b) / (2 * 3.14159265358979323846);
  // The belt is stiff against the contact (c_z = 4.7 MN/m, c_rz ~ 190 kN/m):
  // the shift is 3 %, and the estimate sits at the loaded value, not at FREQ_Z.
  EXPECT_NEAR(best->f / loaded, 1.0, 0.003) << best->f << " Hz vs " << loaded;
  EXPECT_GT(best->f, p.f_xz + 0.5 * (loaded - p.f_xz));
}

// MF 6.1's car form (a file without PCY2): the camber shifts the slip
// angle. Checked against another implementation's figures: the
// independent drum simulator (tests/independent/README.md, written from
// the MF 6.1 equations without this code) lists its file's camber thrust
// at 1300 N as -119 / -236 / -351 / -663 / -821 N at 5 / 10 / 15 / 30 /
// 40 deg, with g* = g (its choice); with sin(g) (FITTYP 61, as MF 6.1
// readers take it) the thrust at 40 deg is smaller. The cornering
// stiffness at zero camber is |PKY1| Fz0 sin(PKY4 atan(1/PKY2)) (15.2
// kN/rad there). Fails with the shift's sign flipped or D's camber factor
// taken as the motorcycle form's 1/(1 + PDY3 g^2) (-824 N at 40 deg).
TEST(MagicFormula, TheCarFormsCamberShiftsTheSlipAngle) {
  model::MagicFormula m;
  m.fnomin = 1300;
  m.pcx1 = 1.6, m.pdx1 = 1.2, m.pkx1 = 24, m.pkx3 = 0.3;
  m.pcy1 = 1.0, m.pdy1 = 1.2, m.pdy2 = -0.1, m.pdy3 = 0.25, m.pey1 = -0.6;
  m.pky1 = -13, m.pky2 = 1.6, m.pky4 = 2, m.pky6 = -1.05, m.pky7 = 0.1;
  m.camber_shift = true;
  const double deg = 3.14159265358979323846 / 180;
  const std::pair<double, double> published[] = {{5, -119}, {10, -236}, {15, -351}, {30, -663}, {40, -821}};
  for (const auto& [g, fy] : published)
    EXPECT_NEAR(model::MagicFormulaFy(m, 0.0, g * deg, 1300.0), fy, 1.0) << g << " deg";
  const double h = 1e-6;
  EXPECT_NEAR((model::MagicFormulaFy(m, h, 0.0, 1300.0) - model::MagicFormulaFy(m, -h, 0.0, 1300.0)) / (2 * h),
              13 * 1300 * std::sin(2 * std::atan(1 / 1.6)), 1.0);
  m.sin_camber = true;
  const double sin40 = model::MagicFormulaFy(m, 0.0, 40 * deg, 1300.0);
  EXPECT_GT(sin40, -821 + 20);
  EXPECT_LT(sin40, -700);
}

// The Magic Formula (seed appendix A): its slopes at zero slip are the
// stiffnesses it is built from, the same cornering stiffness the physical
// relaxation law uses.
TEST(MagicFormula, SlopesAtZeroSlipAreItsStiffnesses) {
  const model::MagicFormula mf = model::TypicalMotorcycleFront();
  for (double fz : {700.0, 1300.0, 2000.0}) {
    const double dfz = (fz - mf.fnomin) / mf.fnomin, h = 1e-7;
    const double kx = fz * (mf.pkx1 + mf.pkx2 * dfz) * std::exp(mf.pkx3 * dfz);
    const double slope_x = (model::MagicFormulaFx(mf, h, fz, 0.0) - model::MagicFormulaFx(mf, -h, fz, 0.0)) / (2 * h);
    EXPECT_NEAR(slope_x / kx, 1.0, 1e-6) << fz;
    const double ky = model::CorneringStiffness(mf.pky1, mf.pky2, mf.pky4, fz, mf.fnomin);
    const double slope_y = (model::MagicFormulaFy(mf, h, 0.0, fz) - model::MagicFormulaFy(mf, -h, 0.0, fz)) / (2 * h);
    EXPECT_NEAR(slope_y / ky, 1.0, 1e-6) << fz;
    const double kg = std::abs((mf.pky6 + mf.pky7 * dfz) * fz);
    const double slope_g = (model::MagicFormulaFy(mf, 0.0, h, fz) - model::MagicFormulaFy(mf, 0.0, -h, fz)) / (2 * h);
    EXPECT_NEAR(slope_g / kg, -1.0, 1e-6) << fz;  // toward the lean side: -y for positive camber
  }
  EXPECT_EQ(model::MagicFormulaFy(mf, 0.1, 0.3, 0.0), 0.0);  // no contact, no force
  EXPECT_EQ(model::MagicFormulaFx(mf, 0.1, -5.0, 0.0), 0.0);
}

TEST(MagicFormula, RespectsFrictionAndIsIndependentOfTheFilesAxisSigns) {
  const model::MagicFormula iso = model::TypicalMotorcycleFront();  // PKY1, PKY6 < 0 (ISO)
  model::MagicFormula sae = iso;
  sae.pky1 = -iso.pky1;
  sae.pky6 = -iso.pky6;
  sae.pky7 = -iso.pky7;
  const double fz = 1500, dfz = (fz - iso.fnomin) / iso.fnomin;
  double previous = 0;
  for (int g = 0; g <= 50; g += 5) {
    const double camber = g * 3.14159265358979323846 / 180;
    const double d = (iso.pdy1 + iso.pdy2 * dfz) / (1 + iso.pdy3 * camber * camber) * fz;
    for (int a = -30; a <= 30; ++a) {
      const double alpha = a * 0.01;
      const double fy = model::MagicFormulaFy(iso, alpha, camber, fz);
      EXPECT_LE(std::abs(fy), d * (1 + 1e-12)) << g << " " << alpha;
      EXPECT_EQ(fy, model::MagicFormulaFy(sae, alpha, camber, fz));
    }
    // The camber thrust grows with camber (this tyre does not saturate by 50 deg)
    // toward the lean side, -y for positive camber, and the sign of the camber
    // gives its direction.
    const double thrust = model::MagicFormulaFy(iso, 0.0, camber, fz);
    if (g > 0) {
      EXPECT_LT(thrust, previous) << g;
    }
    EXPECT_EQ(model::MagicFormulaFy(iso, 0.0, -camber, fz), -thrust);
    previous = thrust;
  }
}

TEST(MagicFormula, JetDerivativesMatchFiniteDifferences) {
  using J = ceres::Jet<double, 2>;
  const model::MagicFormula mf = model::TypicalMotorcycleFront();
  const double alpha = 0.03, fz = 1700, camber = 0.5, h = 1e-6;
  const J fy = model::MagicFormulaFy(mf, J(alpha, 0), camber, J(fz, 1));
  EXPECT_NEAR(fy.v[0],
              (model::MagicFormulaFy(mf, alpha + h, camber, fz) - model::MagicFormulaFy(mf, alpha - h, camber, fz)) /
                  (2 * h),
              1e-5 * std::abs(fy.v[0]));
  EXPECT_NEAR(fy.v[1],
              (model::MagicFormulaFy(mf, alpha, camber, fz + h) - model::MagicFormulaFy(mf, alpha, camber, fz - h)) /
                  (2 * h),
              1e-5 * std::abs(fy.v[1]));
  const J fx = model::MagicFormulaFx(mf, J(0.02, 0), J(fz, 1), camber);
  EXPECT_NEAR(fx.v[1],
              (model::MagicFormulaFx(mf, 0.02, fz + h, camber) - model::MagicFormulaFx(mf, 0.02, fz - h, camber)) /
                  (2 * h),
              1e-5 * std::abs(fx.v[1]));
}

// On the drum at camber, the ring with the Magic Formula and the ring with
// the linear stiffnesses of its tangent at the static state give the same
// response to a small cleat: the slip forces enter through the one contact.
TEST(Ring, MagicFormulaDrumRunLinearisesToTheLinearOne) {
  const model::MagicFormula mf = model::TypicalMotorcycleFront();
  const double camber = 0.35, fz0 = 1300, h = 1e-6;
  model::DrumSetup with_mf = model::MakeDrumSetup(model::DefaultParams(), model::Switches{}, fz0, camber, 50 / 3.6, mf);
  model::DrumSetup linear = with_mf;
  linear.contact.mf.reset();
  linear.contact.c_kappa = (model::MagicFormulaFx(mf, h, fz0, camber) - model::MagicFormulaFx(mf, -h, fz0, camber)) / (2 * h);
  linear.contact.c_alpha = (model::MagicFormulaFy(mf, h, camber, fz0) - model::MagicFormulaFy(mf, -h, camber, fz0)) / (2 * h);
  // The linear camber thrust -c_gamma g Fz/Fz0: its load slope is the MF's.
  const double dfy_dfz =
      (model::MagicFormulaFy(mf, 0.0, camber, fz0 + 1) - model::MagicFormulaFy(mf, 0.0, camber, fz0 - 1)) / 2;
  linear.contact.c_gamma = -dfy_dfz * fz0 / camber;
  EXPECT_GT(linear.contact.c_gamma, 0.0);  // a stiffness: the thrust's sign is the law's
  sim::DrumCleat d;
  d.cleat_height = 0.0005;  // small: second-order terms of the MF stay below the comparison
  d.duration = 0.1;
  const sim::DrumRun a = sim::SimulateDrumCleat(model::SeedRing(), with_mf.contact, with_mf.tandem, d);
  const sim::DrumRun b = sim::SimulateDrumCleat(model::SeedRing(), linear.contact, linear.tandem, d);
  ASSERT_TRUE(a.ok && b.ok);
  for (const auto& [name, x, y] : {std::tuple<const char*, const std::vector<double>*, const std::vector<double>*>{
                                       "fx", &a.fx, &b.fx},
                                   {"fy", &a.fy, &b.fy},
                                   {"fz", &a.fz, &b.fz}}) {
    double diff = 0, size = 0;
    for (std::size_t k = 0; k < x->size(); ++k) {
      diff += ((*x)[k] - (*y)[k]) * ((*x)[k] - (*y)[k]);
      size += (*y)[k] * (*y)[k];
    }
    EXPECT_GT(size, 0.0) << name;
    EXPECT_LT(std::sqrt(diff / size), 0.02) << name;
  }
  // and a different slip model gives a different response (the test can
  // fail). In W axes the camber thrust's load dependence is most of fy's
  // response at this camber (half the cornering stiffness moves fy by 1.6 %).
  linear.contact.c_gamma *= 0.5;
  const sim::DrumRun c = sim::SimulateDrumCleat(model::SeedRing(), linear.contact, linear.tandem, d);
  double diff = 0, size = 0;
  for (std::size_t k = 0; k < c.fy.size(); ++k) diff += (a.fy[k] - c.fy[k]) * (a.fy[k] - c.fy[k]), size += a.fy[k] * a.fy[k];
  EXPECT_GT(std::sqrt(diff / size), 0.05);
}

}  // namespace
}  // namespace mcswift
