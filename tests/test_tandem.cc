// The tandem of elliptical cams (MODEL.md section 6): limits and exact
// values over steps and cleats, the smooth max against the exact one, the
// derivatives of the smooth version, and the step/cleat test responses.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "model/params.h"
#include "model/tandem.h"

namespace mcswift::model {
namespace {

Tandem<double> Seed() {
  // Seed table 6.3, motorcycle: p_ae 1.8, p_be 1.0, c_e 1.34, p_ls 0.74, R0 0.299 m, 2a 0.12 m.
  return {1.8 * 0.299, 1.0 * 0.299, 1.34, 0.74 * 0.12};
}

TEST(Tandem, CamProfileAndLimits) {
  const Tandem<double> t = Seed();
  EXPECT_DOUBLE_EQ(CamProfile(t, 0.0), t.b_e);
  const double x = 0.5 * t.a_e;
  EXPECT_NEAR(CamProfile(t, x), t.b_e * std::pow(1 - std::pow(0.5, 1.34), 1 / 1.34), 1e-15);
  EXPECT_DOUBLE_EQ(CamProfile(t, -x), CamProfile(t, x));
  const Road flat{{}, {}};
  EXPECT_DOUBLE_EQ(TandemEnvelope(t, flat, 0.3).w, 0.0);
  const Road step = Road::Step(0.02);
  // Far before the step the tyre feels nothing; far after it, all of it.
  EXPECT_DOUBLE_EQ(TandemEnvelope(t, step, -(t.a_e + t.ls)).w, 0.0);
  EXPECT_NEAR(TandemEnvelope(t, step, t.a_e + t.ls).w, 0.02, 1e-15);
  // In between: monotonic, and the slope is negative (front higher).
  double prev = -1;
  for (double X = -0.6; X <= 0.6; X += 0.005) {
    const Envelope<double> e = TandemEnvelope(t, step, X);
    EXPECT_GE(e.w, prev - 1e-15) << X;
    EXPECT_LE(e.beta_y, 1e-15) << X;
    prev = e.w;
  }
}

TEST(Tandem, ExactCamHeightOverAStep) {
  const Tandem<double> t = Seed();
  const Road step = Road::Step(0.02);
  // Centre a_e/2 before the edge: the step's nearest point is x = a_e/2.
  const double X = -0.5 * t.a_e;
  EXPECT_NEAR(CamHeight(t, step, X), std::max(t.b_e, 0.02 + CamProfile(t, 0.5 * t.a_e)), 1e-15);
  // A cleat of 25 mm: the same as a step until the cam passes its end.
  const Road cleat = Road::Cleat(0.01, 0.025);
  EXPECT_NEAR(CamHeight(t, cleat, -0.1), CamHeight(t, Road::Step(0.01), -0.1), 1e-15);
  EXPECT_NEAR(CamHeight(t, cleat, 0.0125), 0.01 + t.b_e, 1e-15);
  EXPECT_NEAR(CamHeight(t, cleat, 0.2), std::max(t.b_e, 0.01 + CamProfile(t, -(0.2 - 0.025))), 1e-15);
}

// The exact max prunes segments by a bound before the pow; against a plain
// max over every segment's closest point, on random roads and cams (c_e on
// both sides of the bound's range), it must give the same number.
TEST(Tandem, PrunedExactMaxEqualsThePlainOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Tandem<double> t{0.2 + 0.4 * u(rng), 0.1 + 0.3 * u(rng), 0.6 + 9.0 * u(rng), 0.1};
    Road road;
    double x = -0.3;
    for (int k = 0; k < 6; ++k) {
      road.start.push_back(x += 0.1 * u(rng));
      road.height.push_back(0.04 * (u(rng) - 0.3));
    }
    for (double X = -0.6; X <= 0.6; X += 0.01) {
      double plain = -1e9;
      for (std::size_t i = 0; i <= road.start.size(); ++i) {
        const double lo = i == 0 ? -1e9 : road.start[i - 1], hi = i == road.start.size() ? 1e9 : road.start[i];
        const double xs = std::clamp(X, lo, hi) - X;
        if (std::abs(xs) < t.a_e) plain = std::max(plain, (i == 0 ? 0.0 : road.height[i - 1]) + CamProfile(t, xs));
      }
      ASSERT_EQ(CamHeight(t, road, X), plain) << trial << " " << X << " c_e " << t.c_e;
    }
  }
}

TEST(Tandem, SmoothMaxBoundsTheExactOne) {
  const Tandem<double> t = Seed();
  const Road cleat = Road::Cleat(0.01, 0.025);
  const double tau = 1e-4;
  for (double X = -0.4; X <= 0.4; X += 0.01) {
    const double exact = CamHeight(t, cleat, X), smooth = CamHeight(t, cleat, X, tau);
    EXPECT_GE(smooth, exact - 1e-15);
    EXPECT_LE(smooth, exact + tau * std::log(3.0) + 1e-15);
  }
}

TEST(Tandem, DerivativesOfTheSmoothEnvelope) {
  using J = ceres::Jet<double, 4>;
  const Road step = Road::Step(0.02);
  const double R0 = 0.299, a = 0.06;
  const double p[4] = {1.8, 1.0, 1.34, 0.74};
  const auto w = [&](const double* q, double X) {
    const Tandem<double> t{q[0] * R0, q[1] * R0, q[2], q[3] * 2 * a};
    return TandemEnvelope(t, step, X, 1e-4).w;
  };
  for (double X : {-0.35, -0.2, -0.1, -0.03, 0.02, 0.08}) {
    const Tandem<J> tj{J(p[0], 0) * R0, J(p[1], 1) * R0, J(p[2], 2), J(p[3], 3) * (2 * a)};
    const J wj = TandemEnvelope(tj, step, X, 1e-4).w;
    EXPECT_NEAR(wj.a, w(p, X), 1e-15);
    for (int k = 0; k < 4; ++k) {
      double qp[4] = {p[0], p[1], p[2], p[3]}, qm[4] = {p[0], p[1], p[2], p[3]};
      const double h = 1e-7 * p[k];
      qp[k] += h;
      qm[k] -= h;
      EXPECT_NEAR(wj.v[k], (w(qp, X) - w(qm, X)) / (2 * h), 1e-6 + 1e-5 * std::abs(wj.v[k]))
          << "X " << X << " parameter " << k;
    }
  }
}

TEST(Tandem, StepAndCleatResponses) {
  ParamVector x = DefaultParams();
  const TireParams<double> p = Unpack(x.data());
  // The radial deflection inverts the radial law.
  for (double fz : {300.0, 1300.0, 3000.0})
    EXPECT_NEAR(RadialForce(p, RadialDeflection(p, fz)), fz, 1e-9 * fz);
  const Tandem<double> t = MakeTandem(p, 0.06);
  EXPECT_NEAR(t.ls, 0.74 * 0.12, 1e-15);
  // Constant load over a step: the axle rises by w.
  const Road step = Road::Step(0.02);
  EXPECT_NEAR(StepAxleRise(p, t, step, 0.0, 1300, 1300), TandemEnvelope(t, step, 0.0).w, 1e-15);
  // A load rise sinks the axle by the extra deflection.
  EXPECT_NEAR(StepAxleRise(p, t, step, 0.5, 1400, 1300),
              0.02 - (RadialDeflection(p, 1400.0) - RadialDeflection(p, 1300.0)), 1e-12);
  // Fixed axle over a cleat: Fz grows by the radial law over w, Fx retards.
  const Road cleat = Road::Cleat(0.01, 0.025);
  const CleatForces<double> before = CleatResponse(p, t, cleat, -0.5, 1300);
  EXPECT_NEAR(before.fz, 1300, 1e-9);
  EXPECT_DOUBLE_EQ(before.fx, 0.0);
  const CleatForces<double> on = CleatResponse(p, t, cleat, -0.02, 1300);
  EXPECT_GT(on.fz, 1300);
  EXPECT_LT(on.fx, 0);
  EXPECT_NEAR(on.fx, on.fz * std::tan(TandemEnvelope(t, cleat, -0.02).beta_y), 1e-12);
}

// 3D: a road the same across the width gives the 2D tandem (n_c = 2) and no
// roll; a cleat under the left half only gives half the height and a roll.
TEST(Tandem, ThreeDimensionalTandem) {
  const Tandem<double> t = Seed();
  const Road cleat = Road::Cleat(0.01, 0.025), flat{{}, {}};
  const auto same = [&](double) -> const Road& { return cleat; };
  const auto left = [&](double y) -> const Road& { return y > 0 ? cleat : flat; };
  for (double X : {-0.2, -0.05, 0.0, 0.03, 0.1}) {
    const Envelope<double> e2 = TandemEnvelope(t, cleat, X);
    const Envelope3D<double> e3 = TandemEnvelope3D(t, 0.02, 4, 2, same, X);
    EXPECT_NEAR(e3.w, e2.w, 1e-15) << X;
    EXPECT_NEAR(e3.beta_y, e2.beta_y, 1e-15) << X;
    EXPECT_DOUBLE_EQ(e3.beta_x, 0.0);
    const Envelope3D<double> half = TandemEnvelope3D(t, 0.02, 4, 2, left, X);
    EXPECT_NEAR(half.w, 0.5 * e2.w, 1e-15) << X;
    if (e2.w > 1e-6) {
      EXPECT_GT(half.beta_x, 0.0) << X;
    }
  }
  // Five cams per tandem: a cleat shorter than the tandem lifts it less than
  // its height, and nothing far from it.
  const double w5 = TandemEnvelope3D(t, 0.02, 3, 5, same, 0.0125).w;
  EXPECT_GT(w5, 0.0);
  EXPECT_LT(w5, 0.01);
  EXPECT_DOUBLE_EQ(TandemEnvelope3D(t, 0.02, 3, 5, same, -1.0).w, 0.0);
}

// On a drum (TandemEnvelopeOnDrum) the cams rest on the drum's circle and
// on the cleat's top, an arc h_c further out. Against a brute-force max
// over a fine grid of both arcs (a second evaluation of the same
// geometry, no search): the golden-section max is never below the grid's
// and at most its grid error above. On a drum as flat as a road it is the
// flat road's envelope; its derivative in X is the central difference's;
// and the cleat, below the contact point's tangent as it approaches,
// reaches the front cam later than on a flat road.
TEST(Tandem, OnADrumTheCamsRestOnItsCircleAndTheCleat) {
  const Tandem<double> t = Seed();
  const DrumCleatGeometry drum{1.25, 0.006, 0.025};
  const DrumCams<double> bare = MakeDrumCams(t, drum);
  const double rd = drum.drum_radius, rt = rd + drum.cleat_height;
  const auto grid_cam = [&](double c, double X) {
    double bare_max = -1, cleat_max = -1;
    for (double s = c - 0.1; s <= c + 0.1; s += 2e-6)
      bare_max = std::max(bare_max, rd * std::cos(s / rd) - rd + CamProfile(t, rd * std::sin(s / rd) - c));
    for (int i = 0; i <= 25000; ++i) {
      const double u = drum.cleat_length * i / 25000.0, x = rt * std::sin((u - X) / rd) - c;
      if (std::abs(x) < t.a_e) cleat_max = std::max(cleat_max, rt * std::cos((u - X) / rd) - rd + CamProfile(t, x));
    }
    return std::array<double, 2>{bare_max, std::max(bare_max, cleat_max)};
  };
  for (double X = -0.12; X <= 0.14; X += 0.0065) {
    const Envelope<double> e = TandemEnvelopeOnDrum(t, drum, bare, X);
    const std::array<double, 2> f = grid_cam(0.5 * t.ls, X), r = grid_cam(-0.5 * t.ls, X);
    const double zf = f[1] - f[0], zr = r[1] - r[0];
    EXPECT_NEAR(e.w, 0.5 * (zf + zr), 2e-7) << X;
    EXPECT_NEAR(e.beta_y, -std::atan((zf - zr) / t.ls), 5e-6) << X;
  }
  EXPECT_GE(bare.front.bare, grid_cam(0.5 * t.ls, 0)[0] - 1e-12);
  EXPECT_LE(bare.front.bare, grid_cam(0.5 * t.ls, 0)[0] + 1e-7);
  // A drum as flat as a road.
  const DrumCleatGeometry flat{1e7, 0.006, 0.025};
  const Road cleat = Road::Cleat(0.006, 0.025);
  for (double X = -0.2; X <= 0.2; X += 0.0037) {
    const Envelope<double> d = TandemEnvelopeOnDrum(t, flat, MakeDrumCams(t, flat), X);
    const Envelope<double> e = TandemEnvelope(t, cleat, X);
    EXPECT_NEAR(d.w, e.w, 1e-8) << X;
    EXPECT_NEAR(d.beta_y, e.beta_y, 1e-6) << X;
  }
  // The derivative in X (the drum fit's timing nuisance) through the envelope theorem.
  using J = ceres::Jet<double, 1>;
  const Tandem<J> tj{J(t.a_e), J(t.b_e), J(t.c_e), J(t.ls)};
  const DrumCams<J> bare_j = MakeDrumCams(tj, drum);
  for (double X : {-0.06, -0.03, -0.01, 0.0, 0.02, 0.05}) {
    const Envelope<J> e = TandemEnvelopeOnDrum(tj, drum, bare_j, J(X, 0));
    const double h = 1e-7;
    const double dw = (TandemEnvelopeOnDrum(t, drum, bare, X + h).w - TandemEnvelopeOnDrum(t, drum, bare, X - h).w) / (2 * h);
    EXPECT_NEAR(e.w.v[0], dw, 1e-6 * std::max(1.0, std::abs(dw))) << X;
    EXPECT_NEAR(e.w.a, TandemEnvelopeOnDrum(t, drum, bare, X).w, 1e-15) << X;
  }
  // The cleat touches later on the drum: where the flat road's w first
  // exceeds 0.1 mm, the drum's is still below it.
  double X = -0.3;
  while (TandemEnvelope(t, cleat, X).w <= 1e-4) X += 1e-4;
  EXPECT_LT(TandemEnvelopeOnDrum(t, drum, bare, X).w, 0.5e-4) << X;
}

}  // namespace
}  // namespace mcswift::model
