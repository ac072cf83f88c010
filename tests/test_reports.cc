// Result files: property-file conversions both ways, exact numbers, fit.json shape.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "reports/html_report.h"
#include "reports/results.h"

namespace mcswift::reports {
namespace {

TEST(Conversions, VerticalLawBothWays) {
  // Seed eq. 3.1 in MF 6.2 terms: Q_FZ2 = c_z1 R0^2 / Fz0 = 1.5e6 * 0.299^2 / 1300.
  const double q = QFz2FromCz1(1.5e6, 0.299, 1300);
  EXPECT_NEAR(q, 1.5e6 * 0.299 * 0.299 / 1300, 1e-12);
  EXPECT_NEAR(q, 103.155, 1e-3);
  EXPECT_NEAR(Cz1FromQFz2(q, 0.299, 1300), 1.5e6, 1e-6);
  // VERTICAL_STIFFNESS is the tangent at FNOMIN: by hand, sqrt(163e3^2 + 4 *
  // 1.5e6 * 1300) = sqrt(2.6569e10 + 7.8e9) = sqrt(3.4369e10) = 185388.8 N/m,
  // 13.7 % above the zero-deflection slope c_z0.
  const double c_z0 = 163e3, c_z1 = 1.5e6, r0 = 0.299, fz0 = 1300;
  const double cz = VerticalStiffnessFromLaw(c_z0, c_z1, fz0);
  EXPECT_NEAR(cz, 185388.8, 0.1);
  EXPECT_NEAR(Cz0FromVerticalStiffness(cz, c_z1, fz0), c_z0, 1e-9);
  // What an MF 6.1/6.2 reader does with the file: Q_FZ1 derived from Cz and
  // Q_FZ2, then Fz = Fz0 (Q_FZ1 r + Q_FZ2 r^2), r = rho/R0: the radial law.
  const double q_fz1 = std::sqrt((cz * r0 / fz0) * (cz * r0 / fz0) - 4 * q);
  EXPECT_NEAR(q_fz1, QFz1FromCz0(c_z0, r0, fz0), 1e-12);
  for (double rho : {0.002, 0.007, 0.012}) {
    const double mf = fz0 * (q_fz1 * rho / r0 + q * (rho / r0) * (rho / r0));
    EXPECT_NEAR(mf, c_z1 * rho * rho + c_z0 * rho, 1e-9) << rho;
  }
}

// A base file with another FNOMIN (and so another Cz) carries the same laws
// renormalised: the effective rolling radius as MF readers evaluate it,
// r_e = R - (Fz0/Cz)(D atan(B Fz/Fz0) + F Fz/Fz0), and sigma_y = PTY1 R0
// sin(2 atan(Fz/(PTY2 Fz0))), are unchanged at every load.
TEST(Conversions, RenormalisedReffAndPty2KeepTheLaws) {
  const ReffKeys k{8.4, 0.27, 0.07};
  const Normalisation n{1300, 185e3}, n2{2000, 190e3};
  const ReffKeys k2 = RenormaliseReff(k, n, n2);
  const auto drop = [](ReffKeys q, Normalisation m, double fz) {
    return (m.fz0 / m.cz) * (q.dreff * std::atan(q.breff * fz / m.fz0) + q.freff * fz / m.fz0);
  };
  for (double fz : {300.0, 1300.0, 3000.0}) EXPECT_NEAR(drop(k2, n2, fz), drop(k, n, fz), 1e-15) << fz;
  const double p2 = RenormalisePty2(1.2, 1300, 2000);
  for (double fz : {300.0, 1300.0, 3000.0})
    EXPECT_NEAR(std::sin(2 * std::atan(fz / (p2 * 2000))), std::sin(2 * std::atan(fz / (1.2 * 1300))), 1e-15);
}

TEST(Conversions, ContourFractionsBothWays) {
  EXPECT_DOUBLE_EQ(ContourFraction(0.06, 0.12), 0.5);
  EXPECT_DOUBLE_EQ(SemiAxisFromFraction(ContourFraction(0.0713, 0.12), 0.12), 0.0713);
}

// MODEL.md section 5: a public MF-Swift 6.2 car file (R0 0.3135 m, Cz
// 209651.5 N/m, WIDTH 0.205 m, Q_RA1 0.6715, Q_RA2 0.7308, Q_RB1 1.0588,
// Q_RB2 -1.1863) gives 2a = 87.4 / 131.8 / 169.0 mm and 2b = 120.7 / 141.2 /
// 151.1 mm at 2 / 4 / 6 kN. The golden numbers are given to 0.1 mm.
TEST(Conversions, ContactPatchLawsMatchTheGoldenFileAndInvert) {
  const double r0 = 0.3135, cz = 209651.5, width = 0.205;
  const LengthLaw a = HalfLengthLaw({0.6715, 0.7308}, r0, cz);
  const LengthLaw b = HalfWidthLaw({1.0588, -1.1863}, width, r0, cz);
  const double fz[] = {2000, 4000, 6000};
  const double two_a[] = {87.4, 131.8, 169.0}, two_b[] = {120.7, 141.2, 151.1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(2e3 * HalfLength(a, fz[i]), two_a[i], 0.05) << fz[i];
    EXPECT_NEAR(2e3 * HalfWidth(b, fz[i]), two_b[i], 0.05) << fz[i];
    // The property-file form evaluated directly agrees to round-off.
    const double x = fz[i] / (cz * r0);
    EXPECT_NEAR(HalfLength(a, fz[i]), r0 * (0.7308 * x + 0.6715 * std::sqrt(x)), 1e-15);
    EXPECT_NEAR(HalfWidth(b, fz[i]), width * (-1.1863 * x + 1.0588 * std::cbrt(x)), 1e-15);
  }
  // q_a1 = Q_RA2/Cz, q_a2 = Q_RA1 sqrt(R0/Cz): the root term is Q_RA1.
  EXPECT_DOUBLE_EQ(a.q1, 0.7308 / cz);
  EXPECT_DOUBLE_EQ(a.q2, 0.6715 * std::sqrt(r0 / cz));
  const PatchKeys ra = QRaKeys(a, r0, cz), rb = QRbKeys(b, width, r0, cz);
  EXPECT_NEAR(ra.k1, 0.6715, 1e-15);
  EXPECT_NEAR(ra.k2, 0.7308, 1e-15);
  EXPECT_NEAR(rb.k1, 1.0588, 1e-15);
  EXPECT_NEAR(rb.k2, -1.1863, 1e-15);
}

// Seed table 6.3: m_b 3.50 kg, f_xz 185 Hz, zeta_xz 0.4542 -> c = 4.729e6 N/m,
// k = 2 zeta sqrt(c m) = 3696 N s/m (by hand: 2*0.4542*sqrt(4.729e6*3.5)).
TEST(Conversions, RingFrequencyAndDampingBothWays) {
  const double c = RingStiffness(185.0, 3.5);
  EXPECT_NEAR(c, 4.7290e6, 0.0002e6);
  const double k = RingDamping(0.4542, c, 3.5);
  EXPECT_NEAR(k, 2 * 0.4542 * std::sqrt(c * 3.5), 1e-9);
  EXPECT_NEAR(k, 3695.7, 1.0);
  EXPECT_NEAR(RingFrequency(c, 3.5), 185.0, 1e-12);
  EXPECT_NEAR(RingDampingRatio(k, c, 3.5), 0.4542, 1e-15);
  // Rotational modes: inertia in place of mass (I_by 0.20 kg m^2, f_theta 188 Hz).
  EXPECT_NEAR(RingFrequency(RingStiffness(188.0, 0.20), 0.20), 188.0, 1e-12);
}

TEST(Numbers, ShortestRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 20) - 10);
    EXPECT_EQ(std::stod(ShortestNumber(v)), v);
  }
  EXPECT_EQ(ShortestNumber(0.1), "0.1");
  EXPECT_EQ(ShortestNumber(163000), "163000");
}

TEST(FitJson, ShapeAndNulls) {
  pipeline::CampaignFit r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.std.fill(std::nan(""));
  r.std[model::Idx(model::P::c_y)] = 12.5;
  r.identified[model::Idx(model::P::c_y)] = true;
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, std::nan(""));
  fit::ExperimentScore e;
  e.id = "z";
  e.type = model::ExperimentType::static_load;
  e.channels.push_back({"fy", 10, 2.0, 0.01, {}, {}, {}, ""});
  r.experiments.push_back(e);
  const nlohmann::json j = nlohmann::json::parse(FitJson(r, {"c.yaml", "t", 1300, 0.12}));
  EXPECT_EQ(j["model"][0], "elliptic_contour");
  EXPECT_EQ(j["parameters"]["c_y"]["std"].get<double>(), 12.5);
  EXPECT_TRUE(j["parameters"]["c_z0"]["std"].is_null());
  EXPECT_EQ(j["parameters"]["c_y"]["key"], "LATERAL_STIFFNESS");
  EXPECT_EQ(j["parameters"]["c_y"]["unit"], "N/m");
  EXPECT_EQ(j["experiments"][0]["id"], "z");
  for (const char* k : {"rms", "nrmse", "n"}) EXPECT_TRUE(j["experiments"][0].contains(k));
  EXPECT_TRUE(j.contains("converged"));
  // A campaign path need not be UTF-8 (a Linux file name is bytes): written
  // with U+FFFD in its place, never an exception (found by fuzz_pipeline,
  // with an experiment id; the campaign reader now refuses those).
  const nlohmann::json bad = nlohmann::json::parse(FitJson(r, {"c\xCE.yaml", "t", 1300, 0.12}));
  EXPECT_EQ(bad["campaign"], "c\xEF\xBF\xBD.yaml");
}

TEST(Tir, WritesStandardKeysAndContourFractions) {
  pipeline::CampaignFit r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.std.fill(std::nan(""));
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, std::nan(""));
  const std::string tir = TirFile(r, {"c.yaml", "t", 1300, 0.12});
  // Each value read back under its own key (a substring search would let
  // "= 0.5" match MC_CONTOUR_A's 0.5833).
  const data::TirFile t = data::TirFile::Parse(tir, "w.tir");
  const struct {
    const char* section;
    const char* key;
    const char* text;
  } expected[] = {{"DIMENSION", "UNLOADED_RADIUS", "0.299"},
                  // sqrt(163000^2 + 4 * 1.5e6 * 1300): the tangent at FNOMIN.
                  {"VERTICAL", "VERTICAL_STIFFNESS", "185388.7806745597"},
                  {"VERTICAL", "FNOMIN", "1300"},
                  {"STRUCTURAL", "LATERAL_STIFFNESS", "140000"},
                  {"VERTICAL", "MC_CONTOUR_A", "0.5833333333333334"},
                  {"VERTICAL", "MC_CONTOUR_B", "0.5"}};
  for (const auto& e : expected) EXPECT_EQ(t.Text(e.section, e.key).value_or("missing"), e.text) << e.key;
  EXPECT_FALSE(t.Has("VERTICAL", "Q_FZ1"));  // MF 6.2 readers derive it
  r.model = model::ExtensionSet::Baseline();
  EXPECT_NE(TirFile(r, {"c.yaml", "t", 1300, 0.12}).find("MC_CONTOUR_A             = 0 "),
            std::string::npos);
}

// The rig artefacts' evidence in the report: with plank_unevenness and
// hysteresis in the model, a figure each captioned "the rig, not the
// tyre", the plank's disturbance over the runs' common-mode residual and
// the static residual split by loading direction; a model without
// artefacts shows neither. Hand-made results: a relaxation run whose
// measured-minus-baseline residual is a bump, a static loop whose
// residual follows the direction. Broken (AddArtefactFigures not called)
// the captions are missing.
TEST(HtmlReport, ArtefactsShowTheirEvidenceAsTheRigNotTheTyre) {
  // One channel of one experiment, sampled at n points: abscissa, measured, residual (model - measured).
  const auto experiment = [](const char* id, model::ExperimentType type, const char* channel, const char* abscissa,
                             int n, const std::function<std::array<double, 3>(int)>& sample) {
    fit::ExperimentScore e;
    e.id = id;
    e.type = type;
    fit::ChannelScore c;
    c.channel = channel;
    c.abscissa_name = abscissa;
    for (int i = 0; i < n; ++i) {
      const std::array<double, 3> v = sample(i);
      c.abscissa.push_back(v[0]);
      c.measured.push_back(v[1]);
      c.residual.push_back(v[2]);
    }
    e.channels.push_back(c);
    return e;
  };
  const auto bump = [](double x) { return 8 * std::exp(-std::pow((x - 0.2) / 0.03, 2)); };
  pipeline::CampaignFit base;
  base.value = model::DefaultParams();
  const fit::ExperimentScore relax =
      experiment("relax_1", model::ExperimentType::relaxation, "fy", "x", 200, [&](int i) {
        const double x = 0.002 * i;
        return std::array<double, 3>{x, -100 + bump(x), -bump(x)};
      });
  const fit::ExperimentScore loop =
      experiment("static_z_0", model::ExperimentType::static_load, "fz", "deflection", 80, [](int i) {
        const double d = 1e-3 * (i < 40 ? i : 80 - i);
        return std::array<double, 3>{d, 180e3 * d, i < 40 ? -20.0 : 20.0};
      });
  // A drum run whose baseline leaves a slow swell of fz (30 N over 0.2 s).
  const fit::ExperimentScore drum =
      experiment("drum_0_50", model::ExperimentType::drum_cleat, "fz", "t", 1000, [](int i) {
        const double t = 2e-4 * i;
        return std::array<double, 3>{t, 0.0, -150 * t};
      });
  base.experiments = {relax, loop, drum};
  pipeline::CampaignFit with = base;
  with.model = model::ExtensionSet::Parse("plank_unevenness,hysteresis,drum_unevenness");
  with.value[model::Idx(model::P::drum_h1_cos)] = 0.3e-3;
  with.value[model::Idx(model::P::drum_h2_sin)] = 0.1e-3;
  for (int k = 0; k <= 40; ++k) {
    with.relaxation.plank.x.push_back(0.01 * k);
    with.relaxation.plank.fy.push_back(bump(0.01 * k));
    with.relaxation.plank.fy_std.push_back(0.5);
  }
  with.relaxation.plank.rms = 2.1;
  with.relaxation.plank.rms_std = 0.2;
  with.relaxation.plank.runs = 1;
  ReportInput in;
  in.model = &with;
  in.baseline = &base;
  const std::string html = HtmlReport(in);
  EXPECT_NE(html.find("<figcaption>the rig, not the tyre: plank_unevenness, rms 2.1"), std::string::npos);
  EXPECT_NE(html.find("<figcaption>the rig, not the tyre: hysteresis: the static residual split by loading direction"),
            std::string::npos);
  // sqrt((0.3^2 + 0.1^2) / 2) mm
  EXPECT_NE(html.find("<figcaption>the rig, not the tyre: drum_unevenness, 0.224 mm rms out of round"),
            std::string::npos);
  ReportInput plain;
  plain.model = &base;
  EXPECT_EQ(HtmlReport(plain).find("the rig, not the tyre"), std::string::npos);
}

}  // namespace
}  // namespace mcswift::reports
