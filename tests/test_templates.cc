// Every template of model/ instantiated for double and for ceres::Jet (a
// typed test): the Jet's value is the double's, and its derivatives match a
// central difference of the double version (to round-off: Jet arithmetic
// orders some operations differently). A template that does not compile
// for Jets, or that branches on a fitted value (a clamp, a max), fails here.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/contact_patch.h"
#include "model/magic_formula.h"
#include "model/relaxation.h"
#include "model/rigid_ring.h"
#include "model/static_contact.h"
#include "model/tandem.h"

namespace mcswift::model {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using Jet = ceres::Jet<double, static_cast<int>(kNumParams)>;

double ValueOf(double v) { return v; }
double ValueOf(const Jet& v) { return v.a; }

// Every model template's outputs at one point of the parameter vector.
template <class T>
std::vector<T> EveryTemplate(const std::array<T, kNumParams>& x) {
  const TireParams<T> p = Unpack(x.data());
  const Switches full = Switches::From(ExtensionSet::All()), base{};
  const T g(25 * kDeg), fz(1500.0);
  std::vector<T> out;
  for (const Switches& sw : {base, full}) {
    for (LoadCase lc : {LoadCase::Z, LoadCase::R, LoadCase::C}) {
      const T d = DeflectionFromAxleHeight(p, sw, lc, g, T(0.05), T(0.27));
      const StaticResponse<T> y = StaticLoad(p, sw, lc, g, T(0.05), d);
      out.insert(out.end(), {d, y.fz, y.fy, y.mx, y.axle_height, y.contact_y});
    }
    const FreeContour<T> c = Contour(p, sw, g);
    out.insert(out.end(), {c.h0, c.r0y, c.r0z, VerticalDeflection(p, sw, g, fz),
                           EffectiveRollingRadius(p, sw, g, fz, 1300.0), ContactHalfLength(p, sw, fz, g),
                           ContactHalfLength(p, sw, 1500.0, 25 * kDeg),
                           RelaxationLength(p, sw, 1500.0, 25 * kDeg, 1300.0)});
  }
  out.push_back(RadialForce(p, T(0.01)));
  out.push_back(NominalVerticalStiffness(p.c_z0, p.c_z1, 1300.0));
  out.push_back(ContactHalfWidth(p, fz));
  out.push_back(LateralStiffness(p, 25 * kDeg, T(0.01)));
  out.push_back(RelaxationFy(p.c_y * T(1e-3), p.c_z0 * T(-1e-3), T(0.01), p.PTY1 * p.R0, 0.05));
  // The tandem over a step and a cleat, and the fixed-axle responses.
  const Tandem<T> t = MakeTandem(p, ContactHalfLength(p, full, fz, g));
  const Road step = Road::Step(0.01), cleat = Road::Cleat(0.01, 0.02);
  for (double X : {-0.03, 0.0, 0.02}) {
    out.push_back(CamProfile(t, T(X)));
    out.push_back(CamHeight(t, step, T(X)));
    const Envelope<T> e = TandemEnvelope(t, cleat, X);
    out.insert(out.end(), {e.w, e.beta_y});
    out.push_back(StepAxleRise(p, t, step, X, 1500.0, 1300.0));
    const CleatForces<T> f = CleatResponse(p, t, cleat, X, 1300.0);
    out.insert(out.end(), {f.fz, f.fx});
  }
  out.push_back(RadialDeflection(p, fz));
  // Slip forces: the motorcycle Magic Formula, and the cornering stiffness law.
  const MagicFormula mf = TypicalMotorcycleFront();
  out.push_back(MagicFormulaFx(mf, p.q_a1 * T(1e4), fz, 20 * kDeg));
  out.push_back(MagicFormulaFy(mf, p.q_b1 * T(1e4), 20 * kDeg, fz));
  out.push_back(CorneringStiffness(p.PTY1 * T(-80), p.PTY2, 2.0, fz, 1300.0));
  // The rigid ring's springs and energy.
  const RingParams<T> ring = RingOf(x.data());
  const RingSprings<T> k = Springs(ring, 40.0);
  out.insert(out.end(), {k.c_x, k.c_y, k.c_g, k.c_th, k.k_x, k.k_y, k.k_g, k.k_th});
  std::array<T, kRingStates> s{};
  for (int i = 0; i < kRingStates; ++i) s[static_cast<std::size_t>(i)] = T(1e-3 * (i + 1));
  out.push_back(RingEnergy(ring, s.data()));
  return out;
}

template <class T>
class ModelTemplates : public ::testing::Test {};
using Scalars = ::testing::Types<double, Jet>;
TYPED_TEST_SUITE(ModelTemplates, Scalars);

TYPED_TEST(ModelTemplates, AgreeWithTheDoubleVersionAndItsDerivatives) {
  using T = TypeParam;
  const ParamVector x0 = DefaultParams();
  std::array<T, kNumParams> x;
  for (std::size_t i = 0; i < kNumParams; ++i) x[i] = T(x0[i]);
  if constexpr (std::is_same_v<T, Jet>)
    for (std::size_t i = 0; i < kNumParams; ++i) x[i].v[static_cast<int>(i)] = 1.0;
  const std::vector<T> y = EveryTemplate(x);
  const std::vector<double> y0 = EveryTemplate(x0);
  ASSERT_EQ(y.size(), y0.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    EXPECT_TRUE(std::isfinite(ValueOf(y[k]))) << "output " << k;
    EXPECT_NEAR(ValueOf(y[k]), y0[k], 1e-13 * std::abs(y0[k])) << "output " << k;  // Jet arithmetic rounds apart
  }
  if constexpr (std::is_same_v<T, Jet>) {
    for (std::size_t i = 0; i < kNumParams; ++i) {
      // A relative step (absolute for a zero default): the difference's
      // round-off is then about 1e-11 of the natural scale |y|/|x|, its
      // truncation error about 1e-10; the tolerance 1e-6 of that scale.
      const double scale_x = x0[i] != 0 ? std::abs(x0[i]) : 1.0, h = 1e-5 * scale_x;
      ParamVector xp = x0, xm = x0;
      xp[i] += h;
      xm[i] -= h;
      const std::vector<double> yp = EveryTemplate(xp), ym = EveryTemplate(xm);
      for (std::size_t k = 0; k < y.size(); ++k) {
        const double fd = (yp[k] - ym[k]) / (2 * h);
        EXPECT_NEAR(y[k].v[static_cast<int>(i)], fd, 1e-6 * (std::abs(fd) + std::abs(y0[k]) / scale_x))
            << "d output " << k << " / d " << kParamSpecs[i].name;
      }
    }
  }
}

}  // namespace
}  // namespace mcswift::model
