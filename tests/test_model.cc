// Physics facts of the static contact model (MODEL.md sections 1-4) and the
// templates instantiated for double and ceres::Jet.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "model/extensions.h"
#include "model/params.h"
#include "model/rig_mode.h"
#include "model/static_contact.h"

namespace mcswift::model {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TireParams<double> Seed() {
  const ParamVector x = DefaultParams();
  return Unpack(x.data());
}

const Switches kBaseline = Switches::From(ExtensionSet::Baseline());
const Switches kFull = Switches::From(ExtensionSet::All());
const Switches kCarcass = Switches::From(ExtensionSet::Parse("cambered_carcass"));

// The registry walked whole (model/params.def): every parameter's name,
// lookup, bounds, and the field Unpack puts it in.
TEST(Params, EveryParameterIsDeclaredOnceAndUnpacksToItsField) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const ParamSpec& s = kParamSpecs[i];
    EXPECT_TRUE(names.insert(s.name).second) << "declared twice: " << s.name;
    EXPECT_EQ(ParamByName(s.name), std::optional<P>(static_cast<P>(i))) << s.name;
    EXPECT_LT(s.lower, s.default_value) << s.name;
    EXPECT_GT(s.upper, s.default_value) << s.name;
    EXPECT_FALSE(s.informed_by.Empty()) << s.name << ": no experiment can inform it";
    EXPECT_GT(s.display.factor, 0) << s.name;
    // Unpack puts x[i] in this parameter's field and nowhere else (the
    // ring's have none: RingOf unpacks them).
    EXPECT_EQ(kFieldOf<double>[i] == nullptr, s.group == ParamGroup::ring) << s.name;
    ParamVector x{};
    x[i] = 1.0;
    const TireParams<double> p = Unpack(x.data());
    for (std::size_t j = 0; j < kNumParams; ++j)
      if (kFieldOf<double>[j] != nullptr) {
        EXPECT_EQ(p.*kFieldOf<double>[j], i == j ? 1.0 : 0.0) << s.name << " vs " << kParamSpecs[j].name;
      }
  }
  EXPECT_EQ(names.size(), kNumParams);
  EXPECT_EQ(Spec(P::FREFF).name, "FREFF");
  EXPECT_FALSE(ParamByName("nonsense").has_value());
}

// The static fit's block is the static_contact group, wherever its members
// sit in the vector: UnpackStatic of the gathered block is Unpack on them and
// zero elsewhere.
TEST(Params, StaticBlockIsTheStaticGroup) {
  ParamVector x{};
  for (std::size_t i = 0; i < kNumParams; ++i) x[i] = 1.0 + static_cast<double>(i);
  std::array<double, kNumStaticParams> block{};
  for (std::size_t k = 0; k < kNumStaticParams; ++k) block[k] = x[Idx(kStaticParams[k])];
  const TireParams<double> full = Unpack(x.data()), part = UnpackStatic(block.data());
  std::size_t in_group = 0;
  for (std::size_t i = 0; i < kNumParams; ++i) {
    const bool member = kParamSpecs[i].group == ParamGroup::static_contact;
    in_group += member;
    if (kFieldOf<double>[i] != nullptr) {
      EXPECT_EQ(part.*kFieldOf<double>[i], member ? full.*kFieldOf<double>[i] : 0.0) << kParamSpecs[i].name;
    }
  }
  EXPECT_EQ(in_group, kNumStaticParams);
}

// Every mechanism (model/mechanisms.def): a name that parses, experiments
// that reveal it, plants inside its parameters' bounds, and parameters
// owned by it.
TEST(Extensions, EveryMechanismIsDeclaredWhole) {
  for (std::size_t k = 0; k < kNumExtensions; ++k) {
    const Extension e = static_cast<Extension>(k);
    const ExtensionSpec& spec = Spec(e);
    EXPECT_EQ(ExtensionByName(spec.name), std::optional<Extension>(e));
    if (spec.kind == MechanismKind::parameter_variation) {  // a law needs its parameter and condition
      EXPECT_THROW(ExtensionSet::Parse(std::string(spec.name)), std::invalid_argument);
      EXPECT_TRUE(ExtensionSet().With(Variation{}).Has(e));
      EXPECT_FALSE(ExtensionSet().With(Variation{}).Without(e).variation());
    } else {
      EXPECT_TRUE(ExtensionSet::Parse(std::string(spec.name)).Has(e));
    }
    EXPECT_FALSE(spec.revealed_by.Empty()) << spec.name;
    EXPECT_FALSE(spec.mechanism.empty()) << spec.name;
    EXPECT_FALSE(spec.plants.empty()) << spec.name << ": synth cannot plant it";
    for (const Plant& plant : spec.plants) {
      const ParamSpec& ps = Spec(plant.param);
      EXPECT_LE(ps.lower, plant.lower) << spec.name;
      EXPECT_LT(plant.lower, plant.upper) << spec.name;
      EXPECT_LE(plant.upper, ps.upper) << spec.name;
      EXPECT_TRUE(plant.lower <= plant.nominal && plant.nominal <= plant.upper) << spec.name;
    }
    for (P p : spec.params) EXPECT_EQ(ExtensionOf(p), std::optional<Extension>(e)) << spec.name;
  }
  for (std::size_t i = 0; i < kNumParams; ++i)
    if (const auto owner = kParamSpecs[i].owner) {
      const auto& params = Spec(*owner).params;
      EXPECT_NE(std::find(params.begin(), params.end(), static_cast<P>(i)), params.end()) << kParamSpecs[i].name;
    }
}

TEST(Extensions, ParseNamesAndErrors) {
  EXPECT_TRUE(ExtensionSet::Parse("baseline").Empty());
  EXPECT_EQ(ExtensionSet::Parse("mcswift"), ExtensionSet::All());
  const ExtensionSet s = ExtensionSet::Parse("cambered_carcass");
  EXPECT_TRUE(s.Has(Extension::cambered_carcass));
  EXPECT_FALSE(s.Has(Extension::elliptic_contour));
  EXPECT_EQ(ExtensionSet::Parse("elliptic_contour,cambered_carcass,camber_contact_length,camber_relaxation"),
            ExtensionSet::All());
  EXPECT_FALSE(ExtensionSet::Parse("elliptic_contour,cambered_carcass") == ExtensionSet::All());
  // "mcswift" is the tyre's mechanisms; a rig artefact is added by name.
  EXPECT_FALSE(ExtensionSet::All().Has(Extension::camber_offset));
  EXPECT_EQ(ExtensionSet::Parse("mcswift,camber_offset"), ExtensionSet::All().With(Extension::camber_offset));
  try {
    ExtensionSet::Parse("cambered_carcas");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown model extension 'cambered_carcas'"),
              std::string::npos);
  }
}

// Seed eq. 3.1 golden values: 1.5 N/mm^2 rho^2 + 163 N/mm rho.
TEST(Carcass, RadialLawGolden) {
  const TireParams<double> p = Seed();
  EXPECT_NEAR(RadialForce(p, 0.010), 1.5 * 100 + 163 * 10, 1e-9);
  EXPECT_NEAR(RadialForce(p, 0.0), 0.0, 0.0);
  EXPECT_EQ(RadialForce(p, -0.001), 0.0);  // no tension
}

TEST(Contour, CamberZeroGivesR0) {
  for (const Switches& sw : {kBaseline, kFull}) {
    const FreeContour<double> c = Contour(Seed(), sw, 0.0);
    EXPECT_DOUBLE_EQ(c.h0, 0.299);
    EXPECT_DOUBLE_EQ(c.r0z, 0.299);
    EXPECT_DOUBLE_EQ(c.r0y, 0.0);
  }
}

TEST(Contour, CircleWhenSemiAxesEqual) {
  TireParams<double> p = Seed();
  p.b_s = p.c_s = 0.065;
  for (double g : {5.0, 15.0, 30.0, 45.0, 60.0}) {
    const FreeContour<double> c = Contour(p, kFull, g * kDeg);
    // A circular crown of radius c_s: h0 = (R0 - c_s) cos g + c_s, the contact
    // point at angle -g on the circle.
    EXPECT_NEAR(c.h0, (p.R0 - p.c_s) * std::cos(g * kDeg) + p.c_s, 1e-14) << g;
    EXPECT_NEAR(c.r0y, -p.c_s * std::sin(g * kDeg), 1e-14);
    EXPECT_NEAR(c.r0z, p.R0 - p.c_s + p.c_s * std::cos(g * kDeg), 1e-14);
  }
}

// The contact point is the lowest point of the ellipse: check against a brute
// force search over the ellipse parameter, independent of the closed form.
TEST(Contour, LowestPointOfEllipse) {
  const TireParams<double> p = Seed();
  for (double g : {3.0, 10.0, 25.0, 40.0, 55.0}) {
    const double gr = g * kDeg;
    double best = 1e9, best_t = 0;
    for (int i = -200000; i <= 200000; ++i) {
      const double t = i * 1e-5;
      const double a = p.b_s * std::sin(t), r = p.R0 - p.c_s + p.c_s * std::cos(t);
      const double z = a * std::sin(gr) - r * std::cos(gr);  // road-frame height
      if (z < best) best = z, best_t = t;
    }
    const FreeContour<double> c = Contour(p, kFull, gr);
    EXPECT_NEAR(c.h0, -best, 1e-9) << g;
    EXPECT_NEAR(c.r0y, p.b_s * std::sin(best_t), 1e-6) << g;
    EXPECT_NEAR(std::tan(best_t), -(p.b_s / p.c_s) * std::tan(gr), 1e-4) << g;
  }
}

TEST(StaticLoad, CamberZeroExtensionsVanish) {
  const TireParams<double> p = Seed();
  for (LoadCase lc : {LoadCase::Z, LoadCase::R, LoadCase::C}) {
    for (double d : {0.002, 0.01, 0.02}) {
      const StaticResponse<double> b = StaticLoad(p, kBaseline, lc, 0.0, 0.05, d);
      const StaticResponse<double> f = StaticLoad(p, kFull, lc, 0.0, 0.05, d);
      EXPECT_DOUBLE_EQ(b.fz, f.fz);
      EXPECT_DOUBLE_EQ(b.axle_height, f.axle_height);
      EXPECT_EQ(b.fy, 0.0);
      EXPECT_EQ(f.fy, 0.0);
      EXPECT_NEAR(f.mx, 0.0, 1e-12);
      EXPECT_NEAR(f.fz, RadialForce(p, d), 1e-9);
    }
  }
}

// Case R in the cambered model: the force stays on the radial line.
TEST(StaticLoad, CaseRCamberedFyOverFzIsMinusTan) {
  const TireParams<double> p = Seed();
  for (double g : {5.0, 15.0, 30.0, 45.0}) {
    const StaticResponse<double> y = StaticLoad(p, kFull, LoadCase::R, g * kDeg, 0.0, 0.012);
    EXPECT_NEAR(y.fy / y.fz, -std::tan(g * kDeg), 1e-12) << g;
  }
}

// Baseline case Z: Fy = -Fz tan g, the over-prediction the seed reports.
TEST(StaticLoad, BaselineCaseZFyIsMinusFzTan) {
  const TireParams<double> p = Seed();
  for (double g : {5.0, 15.0, 45.0}) {
    const StaticResponse<double> y = StaticLoad(p, kBaseline, LoadCase::Z, g * kDeg, 0.0, 0.01);
    EXPECT_NEAR(y.fy, -y.fz * std::tan(g * kDeg), 1e-9);
  }
}

// The non-lagging force of the cambered carcass: negative for positive camber
// (c_y < radial stiffness), much smaller than the baseline's, and the closed
// forms of MODEL.md section 3.
TEST(StaticLoad, NonLaggingForceCaseZ) {
  const TireParams<double> p = Seed();
  for (double g : {5.0, 10.0, 15.0, 30.0}) {
    const double gr = g * kDeg, d = 0.012;
    const StaticResponse<double> y = StaticLoad(p, kCarcass, LoadCase::Z, gr, 0.0, d);
    const double fr = RadialForce(p, d * std::cos(gr));
    EXPECT_NEAR(y.fz, fr * std::cos(gr) + p.c_y * d * std::sin(gr) * std::sin(gr), 1e-9);
    EXPECT_NEAR(y.fy, -fr * std::sin(gr) + p.c_y * d * std::sin(gr) * std::cos(gr), 1e-9);
    EXPECT_LT(y.fy, 0.0);
    const StaticResponse<double> b = StaticLoad(p, kBaseline, LoadCase::Z, gr, 0.0, d);
    EXPECT_LT(std::abs(y.fy), 0.5 * std::abs(b.fy));
  }
}

TEST(StaticLoad, SymmetricInCamber) {
  const TireParams<double> p = Seed();
  for (LoadCase lc : {LoadCase::Z, LoadCase::R, LoadCase::C})
    for (double g : {5.0, 20.0, 40.0}) {
      const StaticResponse<double> a = StaticLoad(p, kFull, lc, g * kDeg, 0.05, 0.01);
      const StaticResponse<double> b = StaticLoad(p, kFull, lc, -g * kDeg, 0.05, 0.01);
      EXPECT_NEAR(a.fz, b.fz, 1e-9);
      EXPECT_NEAR(a.fy, -b.fy, 1e-9);
      EXPECT_NEAR(a.mx, -b.mx, 1e-9);
      EXPECT_NEAR(a.axle_height, b.axle_height, 1e-12);
    }
}

// Small-deflection vertical stiffness falls with camber as c_r cos^2 g + c_y sin^2 g.
TEST(StaticLoad, VerticalStiffnessWithCamber) {
  TireParams<double> p = Seed();
  p.c_z1 = 0.0;
  for (double g : {10.0, 30.0, 45.0}) {
    const double gr = g * kDeg, d = 1e-4;
    const double kz = StaticLoad(p, kCarcass, LoadCase::Z, gr, 0.0, d).fz / d;
    const double c2 = std::cos(gr) * std::cos(gr), s2 = std::sin(gr) * std::sin(gr);
    EXPECT_NEAR(kz, p.c_z0 * c2 + p.c_y * s2, 1e-6 * kz);
    EXPECT_LT(kz, p.c_z0);
  }
}

TEST(StaticLoad, AxleHeightRoundTrip) {
  const TireParams<double> p = Seed();
  for (const Switches& sw : {kBaseline, kFull})
    for (LoadCase lc : {LoadCase::Z, LoadCase::R, LoadCase::C})
      for (double g : {0.0, 10.0, 45.0}) {
        const double d = 0.0137;
        const StaticResponse<double> y = StaticLoad(p, sw, lc, g * kDeg, 0.04, d);
        EXPECT_NEAR(DeflectionFromAxleHeight(p, sw, lc, g * kDeg, 0.04, y.axle_height), d, 1e-12);
      }
  // Case Z: h_a = h0(g) - delta, case R: h0(g) - delta cos g (MODEL.md section 3).
  const double g = 20 * kDeg;
  EXPECT_NEAR(StaticLoad(p, kFull, LoadCase::Z, g, 0.0, 0.01).axle_height,
              Contour(p, kFull, g).h0 - 0.01, 1e-14);
  EXPECT_NEAR(StaticLoad(p, kFull, LoadCase::R, g, 0.0, 0.01).axle_height,
              Contour(p, kFull, g).h0 - 0.01 * std::cos(g), 1e-14);
}

// Case C: loading at camber 0 then cambering about a hub rotation point at the
// contact point (h_H = 0) displaces the first-touch point radially only.
TEST(StaticLoad, CaseCAboutContactPointIsRadial) {
  const TireParams<double> p = Seed();
  const double g = 12 * kDeg, d = 0.011;
  const StaticResponse<double> c = StaticLoad(p, kFull, LoadCase::C, g, 0.0, d);
  EXPECT_NEAR(c.rho_r, d, 1e-14);
  EXPECT_NEAR(c.rho_a, 0.0, 1e-14);
  // A rotation point h_H above the road carries the first-touch point along a
  // circle: rho_a = h_H sin g, rho_r = delta + h_H (1 - cos g).
  const double hh = 0.05;
  const StaticResponse<double> h = StaticLoad(p, kFull, LoadCase::C, g, hh, d);
  EXPECT_NEAR(h.rho_a, hh * std::sin(g), 1e-14);
  EXPECT_NEAR(h.rho_r, d + hh * (1 - std::cos(g)), 1e-14);
}

TEST(RollingRadius, LimitsAndInverse) {
  const TireParams<double> p = Seed();
  const double fz0 = 1300;
  EXPECT_NEAR(EffectiveRollingRadius(p, kBaseline, 0.0, 0.0, fz0), p.R0, 1e-15);
  EXPECT_NEAR(EffectiveRollingRadius(p, kFull, 30 * kDeg, 0.0, fz0),
              Contour(p, kFull, 30 * kDeg).r0z, 1e-15);
  for (const Switches& sw : {kBaseline, kFull})
    for (double g : {0.0, 15.0, 40.0}) {
      const double d = VerticalDeflection(p, sw, g * kDeg, 1800.0);
      EXPECT_NEAR(StaticLoad(p, sw, LoadCase::Z, g * kDeg, 0.0, d).fz, 1800.0, 1e-8);
    }
  // r_e falls with load.
  EXPECT_LT(EffectiveRollingRadius(p, kFull, 0.0, 2000.0, fz0),
            EffectiveRollingRadius(p, kFull, 0.0, 1000.0, fz0));
}

// Every template compiles for ceres::Jet and its derivative matches a central
// difference of the double version.
TEST(Templates, JetMatchesFiniteDifference) {
  using J = ceres::Jet<double, static_cast<int>(kNumParams)>;
  const ParamVector x0 = DefaultParams();
  std::array<J, kNumParams> xj;
  for (std::size_t i = 0; i < kNumParams; ++i) xj[i] = J(x0[i], static_cast<int>(i));
  const TireParams<J> pj = Unpack(xj.data());
  const double g = 25 * kDeg;
  const auto eval = [&](const auto& p) {
    using T = std::decay_t<decltype(p.R0)>;
    const T d = DeflectionFromAxleHeight(p, kFull, LoadCase::Z, T(g), T(0.0), T(0.27));
    const StaticResponse<T> y = StaticLoad(p, kFull, LoadCase::Z, T(g), T(0.0), d);
    return std::array<T, 4>{y.fz, y.fy, y.mx,
                            EffectiveRollingRadius(p, kFull, T(g), T(1500.0), 1300.0)};
  };
  const auto yj = eval(pj);
  for (std::size_t i = 0; i < kNumParams; ++i) {
    ParamVector xp = x0, xm = x0;
    const double h = 1e-6 * std::max(1.0, std::abs(x0[i]));
    xp[i] += h;
    xm[i] -= h;
    const auto yp = eval(Unpack(xp.data()));
    const auto ym = eval(Unpack(xm.data()));
    for (int k = 0; k < 4; ++k) {
      const double fd = (yp[k] - ym[k]) / (2 * h);
      EXPECT_NEAR(yj[k].v[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "param " << i << " out " << k;
    }
  }
}

// The rig's mode (model::RigModeResponse, exact over each sample interval
// with F linear between samples) against a second integration of the same
// ODE, u'' + 2 zeta w u' + w^2 u = w^2 F, by classical RK4 at 64 steps per
// sample on the same piecewise-linear F: agreement to 1e-6 of the force's
// range, for a lightly and a heavily damped mode and a signal with a step
// and a chirp. The mode holds a constant force (gain 1 at rest), and a zero
// gain reads F as it is. Broken (the hold's lag 2 zeta r / w dropped) it
// misses by 2 % (37 Hz) and 9 % (180 Hz) of the range.
TEST(RigMode, ExactIntervalsMatchAFineRk4OfTheSameMode) {
  const double fs = 5000;
  std::vector<double> f;
  for (int i = 0; i < 1500; ++i) {
    const double t = i / fs;
    f.push_back((t > 0.02 ? 800.0 : 0.0) + 300 * std::sin(2 * M_PI * (20 + 400 * t) * t));
  }
  for (auto [hz, zeta] : {std::pair{37.0, 0.05}, std::pair{180.0, 0.6}}) {
    const double gain = 0.3, w = 2 * M_PI * hz;
    const std::vector<double> exact = RigModeResponse(f, fs, hz, zeta, gain);
    ASSERT_EQ(exact.size(), f.size());
    const int sub = 64;
    const double h = 1 / fs / sub;
    double u = f[0], v = 0, worst = 0;
    for (std::size_t k = 0; k + 1 < f.size(); ++k) {
      const auto force = [&](double s) { return f[k] + (f[k + 1] - f[k]) * s * fs; };
      const auto rhs = [&](double s, double uu, double vv, double* du, double* dv) {
        *du = vv;
        *dv = w * w * (force(s) - uu) - 2 * zeta * w * vv;
      };
      for (int j = 0; j < sub; ++j) {
        const double s = j * h;
        double k1u, k1v, k2u, k2v, k3u, k3v, k4u, k4v;
        rhs(s, u, v, &k1u, &k1v);
        rhs(s + h / 2, u + h / 2 * k1u, v + h / 2 * k1v, &k2u, &k2v);
        rhs(s + h / 2, u + h / 2 * k2u, v + h / 2 * k2v, &k3u, &k3v);
        rhs(s + h, u + h * k3u, v + h * k3v, &k4u, &k4v);
        u += h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
      worst = std::max(worst, std::abs(f[k + 1] + gain * (u - f[k + 1]) - exact[k + 1]));
    }
    EXPECT_LT(worst, 1e-6 * 1400) << hz << " Hz";
  }
  const std::vector<double> flat(200, 500.0);
  for (double y : RigModeResponse(flat, fs, 37.0, 0.05, 0.4)) ASSERT_NEAR(y, 500.0, 1e-9);
  const std::vector<double> off = RigModeResponse(f, fs, 37.0, 0.05, 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) ASSERT_EQ(off[i], f[i]);
}

}  // namespace
}  // namespace mcswift::model
