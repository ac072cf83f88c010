// Result files: property-file conversions both ways, exact numbers, fit.json shape.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "reports/results.h"

namespace mcswift::reports {
namespace {

TEST(Conversions, VerticalLawBothWays) {
  // Seed eq. 3.1 in MF 6.2 terms: Q_FZ2 = c_z1 R0^2 / Fz0 = 1.5e6 * 0.299^2 / 1300.
  const double q = QFz2FromCz1(1.5e6, 0.299, 1300);
  EXPECT_NEAR(q, 1.5e6 * 0.299 * 0.299 / 1300, 1e-12);
  EXPECT_NEAR(q, 103.155, 1e-3);
  EXPECT_NEAR(Cz1FromQFz2(q, 0.299, 1300), 1.5e6, 1e-6);
  // Same force either way: Fz0 (Q_FZ1 r + Q_FZ2 r^2), r = rho/R0, Q_FZ1 = Cz R0/Fz0.
  const double rho = 0.012, r0 = 0.299, fz0 = 1300, cz = 163e3;
  const double mf = fz0 * ((cz * r0 / fz0) * rho / r0 + q * (rho / r0) * (rho / r0));
  EXPECT_NEAR(mf, 1.5e6 * rho * rho + cz * rho, 1e-9);
}

TEST(Conversions, ContourFractionsBothWays) {
  EXPECT_DOUBLE_EQ(ContourFraction(0.06, 0.12), 0.5);
  EXPECT_DOUBLE_EQ(SemiAxisFromFraction(ContourFraction(0.0713, 0.12), 0.12), 0.0713);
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
  fit::FitResult r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.std.fill(std::nan(""));
  r.std[model::Idx(model::P::c_y)] = 12.5;
  r.identified[model::Idx(model::P::c_y)] = true;
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, std::nan(""));
  fit::ExperimentScore e;
  e.id = "z";
  e.type = "static_load";
  e.channels.push_back({"fy", 10, 2.0, 0.01});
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
}

TEST(Tir, WritesStandardKeysAndContourFractions) {
  fit::FitResult r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.std.fill(std::nan(""));
  r.correlation = Eigen::MatrixXd::Constant(model::kNumParams, model::kNumParams, std::nan(""));
  const std::string tir = TirFile(r, {"c.yaml", "t", 1300, 0.12});
  for (const char* s : {"[DIMENSION]", "UNLOADED_RADIUS", "= 0.299", "[VERTICAL]",
                        "VERTICAL_STIFFNESS", "= 163000", "LATERAL_STIFFNESS", "= 140000",
                        "FNOMIN", "MC_CONTOUR_A", "= 0.5833333333333334", "MC_CONTOUR_B", "= 0.5"})
    EXPECT_NE(tir.find(s), std::string::npos) << s;
  r.model = model::ExtensionSet::Baseline();
  EXPECT_NE(TirFile(r, {"c.yaml", "t", 1300, 0.12}).find("MC_CONTOUR_A             = 0 "),
            std::string::npos);
}

}  // namespace
}  // namespace mcswift::reports
