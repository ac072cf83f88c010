// The property file means to an MF 6.1/6.2 reader what the fit means: an
// independent evaluation of the published formulas (data/mf_reader.h,
// written from the sources without the writer's conversions) applied to the
// tire.tir that reports::TirFile writes, against the fitted model itself
// (MODEL.md sections 1, 4, 5 and 8; issue "property files every MF reader
// reads right").
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "data/mf_reader.h"
#include "data/tir.h"
#include "model/contact_patch.h"
#include "reports/results.h"
#include "test_util.h"

namespace mcswift {
namespace {

using model::Idx;
using model::P;

constexpr double kPi = 3.14159265358979323846;

// A fit result with every parameter identified at `value`.
pipeline::CampaignFit ResultAt(const model::ParamVector& value) {
  pipeline::CampaignFit r;
  r.model = model::ExtensionSet::All();
  r.value = value;
  r.std.fill(std::nan(""));
  r.identified.fill(true);
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, std::nan(""));
  return r;
}

// Seeded tyres around the seed's: the radial law's quadratic term from 0 to
// twice the seed's (the 15.6 % error of a c_z0-as-Cz file grows with it).
model::ParamVector Perturbed(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.8, 1.25);
  model::ParamVector v = model::DefaultParams();
  for (P p : {P::R0, P::c_z0, P::c_y, P::b_s, P::c_s, P::BREFF, P::DREFF, P::FREFF, P::q_a1, P::q_a2,
              P::q_b1, P::q_b2, P::f_xz, P::f_y, P::f_gp, P::f_theta, P::m_b, P::I_bx, P::I_by})
    v[Idx(p)] *= u(rng);
  v[Idx(P::c_z1)] = std::uniform_real_distribution<double>(0.0, 3.0e6)(rng);
  return v;
}

struct Tolerances {
  double fz = 0.005, patch = 0.01;  // the 0.5 % and 1 %
};

// The reader's numbers against the model's over 300-3000 N at camber 0,
// where the MF 6.x laws and the MC-Swift model describe the same tyre.
void ExpectReaderAgrees(const std::string& tir_text, const model::ParamVector& v, double model_fz0,
                        const std::string& what) {
  SCOPED_TRACE(what);
  const data::MfReader reader(data::TirFile::Parse(tir_text, "tire.tir").SiNumbers());
  const model::TireParams<double> p = model::Unpack(v.data());
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  const Tolerances tol;
  for (double fz = 300; fz <= 3000; fz += 270) {
    // Vertical force at the fitted deflection, and the deflection at the load.
    const double rho = model::VerticalDeflection(p, sw, 0.0, fz);
    EXPECT_NEAR(reader.VerticalForce(rho), fz, tol.fz * fz) << fz;
    EXPECT_NEAR(reader.Deflection(fz), rho, tol.fz * rho) << fz;
    const double a = model::ContactHalfLength(p, sw, fz, 0.0), b = model::ContactHalfWidth(p, fz);
    EXPECT_NEAR(reader.ContactHalfLength(fz), a, tol.patch * a) << fz;
    EXPECT_NEAR(reader.ContactHalfWidth(fz), b, tol.patch * b) << fz;
    // Effective and loaded radius: to 0.01 mm (the rolling-radius runs'
    // noise is 0.5 mm).
    EXPECT_NEAR(reader.EffectiveRollingRadius(fz), model::EffectiveRollingRadius(p, sw, 0.0, fz, model_fz0), 1e-5)
        << fz;
    EXPECT_NEAR(reader.LoadedRadius(fz), p.R0 - rho, 1e-5) << fz;
  }
  // The ring: FREQ_* and BELT_* give back the fitted stiffnesses c = m (2 pi f)^2.
  for (const data::RingMode& m : reader.RingModes()) {
    const P f = m.frequency_key == "FREQ_LONG"  ? P::f_xz
                : m.frequency_key == "FREQ_LAT" ? P::f_y
                : m.frequency_key == "FREQ_YAW" ? P::f_gp
                                                : P::f_theta;
    const P i = m.inertia_key == "BELT_MASS" ? P::m_b : m.inertia_key == "BELT_IXX" ? P::I_bx : P::I_by;
    const double w = 2 * kPi * v[Idx(f)];
    EXPECT_NEAR(m.stiffness, v[Idx(i)] * w * w, 1e-9 * v[Idx(i)] * w * w) << m.name;
  }
}

TEST(PropertyFile, AnMfReaderOfAFreshFileComputesTheFittedTyre) {
  std::mt19937 rng(20261216);
  for (int k = 0; k < 8; ++k) {
    const model::ParamVector v = Perturbed(rng);
    const std::string tir = reports::TirFile(ResultAt(v), {"c.yaml", "t", 1300, 0.12});
    ExpectReaderAgrees(tir, v, 1300, "fresh file, tyre " + std::to_string(k));
  }
}

// A base file in mm, kN and with another FNOMIN (2000 N against the
// campaign's 1300 N): VERTICAL_STIFFNESS, Q_FZ2, BREFF/DREFF/FREFF and the
// patch keys are written in its normalisation, so a reader still computes the
// fitted tyre.
TEST(PropertyFile, AnMfReaderOfAMergedFileWithAnotherFnominComputesTheFittedTyre) {
  const auto dir = testing::ScratchDir("m");
  const std::string base =
      "[MDI_HEADER]\nFILE_TYPE='tir'\n[UNITS]\nLENGTH='mm'\nFORCE='kN'\nANGLE='deg'\nMASS='kg'\nTIME='second'\n"
      "[MODEL]\nFITTYP=62\n[DIMENSION]\nUNLOADED_RADIUS=300\nWIDTH=120\n[VERTICAL]\nFNOMIN=2.0\n"
      "VERTICAL_STIFFNESS=170\nQ_FZ1=20\nQ_FZ2=10\nBREFF=8\nDREFF=0.25\nFREFF=0.01\n[STRUCTURAL]\n"
      "[CONTACT_PATCH]\nQ_RA1=0.7\nQ_RA2=0.7\nQ_RB1=1\nQ_RB2=-1\n";
  testing::WriteFile(dir / "base.tir", base);
  std::mt19937 rng(7);
  for (int k = 0; k < 4; ++k) {
    const model::ParamVector v = Perturbed(rng);
    const std::string tir = reports::TirFile(ResultAt(v), {"c.yaml", "t", 1300, 0.12}, (dir / "base.tir").string());
    ExpectReaderAgrees(tir, v, 1300, "merged file, tyre " + std::to_string(k));
    // The base's Q_FZ1 (read by readers that take it as given) is that of
    // the same law: c_z0 R0 / FNOMIN.
    const data::TirFile t = data::TirFile::Parse(tir, "tire.tir");
    EXPECT_NEAR(*t.Si("VERTICAL", "Q_FZ1"), v[Idx(P::c_z0)] * v[Idx(P::R0)] / 2000, 1e-9);
  }
}

// A law beyond the catalogue that MF 6.x has, the lateral stiffness growing
// with the load (the diagnosis's c_y ~ fz), is written as its PCFY1, PCFY2:
// an MF reader computes c_y(Fz) of the fit over 300-3000 N, in a fresh file
// and in a merge with another FNOMIN (the law re-normalised). A fit without
// the law that identified c_y zeroes a base's PCFY1 (the constant stiffness
// it fitted). Without WriteLateralStiffnessLaw the reader's stiffness is
// constant (or the base's law) and every check fails.
TEST(PropertyFile, AKeptLawOfTheLateralStiffnessIsMfsPcfy) {
  const auto dir = testing::ScratchDir("pcfy");
  testing::WriteFile(dir / "base.tir",
                     "[MDI_HEADER]\nFILE_TYPE='tir'\n[UNITS]\nLENGTH='mm'\nFORCE='kN'\nANGLE='deg'\nMASS='kg'\n"
                     "TIME='second'\n[MODEL]\nFITTYP=62\n[DIMENSION]\nUNLOADED_RADIUS=300\nWIDTH=120\n[VERTICAL]\n"
                     "FNOMIN=2.0\nVERTICAL_STIFFNESS=170\n[STRUCTURAL]\nLATERAL_STIFFNESS=150\nPCFY1=0.5\n");
  model::ParamVector v = model::DefaultParams();
  v[Idx(P::var_k1)] = 0.3;
  v[Idx(P::var_k2)] = -0.1;
  pipeline::CampaignFit r = ResultAt(v);
  r.model = model::ExtensionSet::All().With(model::Variation{P::c_y, model::Condition::load, 2, 1300.0});
  for (const std::string& base : {std::string(), (dir / "base.tir").string()}) {
    SCOPED_TRACE(base.empty() ? "fresh file" : "merged file, FNOMIN 2 kN");
    const data::MfReader reader(
        data::TirFile::Parse(reports::TirFile(r, {"c.yaml", "t", 1300, 0.12}, base), "tire.tir").SiNumbers());
    for (double fz = 300; fz <= 3000; fz += 270) {
      const double u = (fz - 1300) / 1300;
      const double c_y = v[Idx(P::c_y)] * (1 + 0.3 * u - 0.1 * u * u);
      EXPECT_NEAR(reader.LateralStiffness(fz), c_y, 1e-9 * c_y) << fz;
    }
  }
  pipeline::CampaignFit constant = ResultAt(v);
  const data::MfReader reader(data::TirFile::Parse(
      reports::TirFile(constant, {"c.yaml", "t", 1300, 0.12}, (dir / "base.tir").string()), "tire.tir").SiNumbers());
  for (double fz : {500.0, 2500.0}) EXPECT_NEAR(reader.LateralStiffness(fz), v[Idx(P::c_y)], 1e-6 * v[Idx(P::c_y)]);
}

// What the old writer did (VERTICAL_STIFFNESS = c_z0) is caught: at the
// seed's law the reader's force is 11-15 % low, far outside 0.5 %.
TEST(PropertyFile, ZeroDeflectionSlopeAsCzIsCaught) {
  const model::ParamVector v = model::DefaultParams();
  data::TirFile t = data::TirFile::Parse(reports::TirFile(ResultAt(v), {"c.yaml", "t", 1300, 0.12}), "t.tir");
  t.SetSi("VERTICAL", "VERTICAL_STIFFNESS", v[Idx(P::c_z0)]);
  const data::MfReader reader(t.SiNumbers());
  const model::TireParams<double> p = model::Unpack(v.data());
  const model::Switches sw = model::Switches::From(model::ExtensionSet::All());
  const double rho = model::VerticalDeflection(p, sw, 0.0, 3000.0);
  EXPECT_LT(reader.VerticalForce(rho), 0.9 * 3000.0);
}

}  // namespace
}  // namespace mcswift
