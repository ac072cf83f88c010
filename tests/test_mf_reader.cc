// Golden values for the independent MF 6.1 / 6.2 reference reader. Every
// expected number below is worked out by hand in the comment next to it, from
// the formulas listed in data/mf_reader.h, not taken from the code under test.
#include "data/mf_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace mcswift::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The public MF-Swift 6.2 example car tyre (205/60R15) dimensions.
std::map<std::string, double> CarKeys() {
  return {
      {"FITTYP", 62},
      {"UNLOADED_RADIUS", 0.3135},
      {"WIDTH", 0.205},
      {"FNOMIN", 4000},
      {"VERTICAL_STIFFNESS", 209651.5},
      {"Q_RA1", 0.6715},
      {"Q_RA2", 0.7308},
      {"Q_RB1", 1.0588},
      {"Q_RB2", -1.1863},
  };
}

std::string ThrownMessage(const std::map<std::string, double>& keys) {
  try {
    MfReader reader(keys);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Cz R0 = 209651.5 * 0.3135 = 65725.74525 N, the load scale of the patch.
//
// Fz = 2000: n = 2000 / 65725.74525 = 0.0304294758
//   sqrt(n) = 0.1744404...   cbrt(n) = 0.3121990...
//   a = 0.3135 (0.7308 * 0.0304295 + 0.6715 * 0.1744405)
//     = 0.3135 (0.0222379 + 0.1171368) = 0.3135 * 0.1393747 = 0.0436939 m
//   b = 0.205 (-1.1863 * 0.0304295 + 1.0588 * 0.3121990)
//     = 0.205 (-0.0360985 + 0.3305563) = 0.205 * 0.2944578 = 0.0603638 m
//   2a = 87.39 mm, 2b = 120.73 mm
// Fz = 4000: n = 0.0608589516, sqrt = 0.2466961, cbrt = 0.3933461
//   a = 0.3135 (0.0444757 + 0.1656564) = 0.0658764 m -> 2a = 131.75 mm
//   b = 0.205 (-0.0721970 + 0.4164748) = 0.0705770 m -> 2b = 141.15 mm
// Fz = 6000: n = 0.0912884274, sqrt = 0.3021398, cbrt = 0.4502689
//   a = 0.3135 (0.0667136 + 0.2028868) = 0.0845197 m -> 2a = 169.04 mm
//   b = 0.205 (-0.1082955 + 0.4767447) = 0.0755321 m -> 2b = 151.06 mm
TEST(MfReader, ContactPatchOfThePublicCarFile) {
  const MfReader reader(CarKeys());
  struct Row {
    double fz, two_a_mm, two_b_mm;
  };
  for (const Row& row : {Row{2000, 87.4, 120.7}, Row{4000, 131.8, 141.2},
                         Row{6000, 169.0, 151.1}}) {
    SCOPED_TRACE(row.fz);
    // "To 0.1 mm": the published figures are rounded to one decimal.
    EXPECT_NEAR(2000 * reader.ContactHalfLength(row.fz), row.two_a_mm, 0.05);
    EXPECT_NEAR(2000 * reader.ContactHalfWidth(row.fz), row.two_b_mm, 0.05);
  }
  // Tighter, against the unrounded hand values above.
  EXPECT_NEAR(reader.ContactHalfLength(2000), 0.0436939, 2e-7);
  EXPECT_NEAR(reader.ContactHalfWidth(2000), 0.0603638, 2e-7);
  EXPECT_NEAR(reader.ContactHalfLength(6000), 0.0845197, 2e-7);
  EXPECT_NEAR(reader.ContactHalfWidth(6000), 0.0755321, 2e-7);
  // The patch laws use Cz, not FNOMIN: a different FNOMIN leaves them alone.
  auto keys = CarKeys();
  keys["FNOMIN"] = 5000;
  EXPECT_DOUBLE_EQ(MfReader(keys).ContactHalfLength(4000),
                   reader.ContactHalfLength(4000));
  EXPECT_DOUBLE_EQ(reader.ContactHalfLength(0), 0.0);
}

TEST(MfReader, ContactPatchNeedsItsKeys) {
  auto keys = CarKeys();
  keys.erase("Q_RA2");
  keys.erase("WIDTH");
  const MfReader reader(keys);
  try {
    reader.ContactHalfLength(4000);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Q_RA2"), std::string::npos);
  }
  try {
    reader.ContactHalfWidth(4000);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WIDTH"), std::string::npos);
  }
  EXPECT_THROW(MfReader(CarKeys()).ContactHalfLength(-1.0),
               std::invalid_argument);
}

// Q_FZ2 = 0: Q_FZ1 = Cz R0 / Fz0 = 65725.74525 / 4000 = 16.4314363125, and
// Fz = Fz0 Q_FZ1 rho / R0 = Cz rho exactly.
//   rho = 0.01 m -> Fz = 2096.515 N; rho = 0.025 m -> 5241.2875 N.
TEST(MfReader, LinearVerticalLawIsCzTimesDeflection) {
  const MfReader reader(CarKeys());
  EXPECT_NEAR(reader.QFz1(), 16.4314363125, 1e-10);
  EXPECT_NEAR(reader.VerticalForce(0.01), 2096.515, 1e-9);
  EXPECT_NEAR(reader.VerticalForce(0.025), 5241.2875, 1e-9);
  EXPECT_NEAR(reader.Deflection(4000), 4000 / 209651.5, 1e-15);
  // No contact, no force.
  EXPECT_EQ(reader.VerticalForce(0.0), 0.0);
  EXPECT_EQ(reader.VerticalForce(-0.003), 0.0);
  EXPECT_EQ(reader.Deflection(0.0), 0.0);
  EXPECT_THROW(reader.Deflection(-10.0), std::invalid_argument);
  EXPECT_THROW(reader.Deflection(NAN), std::invalid_argument);
}

// Q_FZ2 = 10: (Cz R0 / Fz0)^2 = 16.4314363125^2 = 269.9920993
//   Q_FZ1 = sqrt(269.9920993 - 40) = sqrt(229.9920993) = 15.16549041
// At Fz = Fz0 (c = 1): x = 2 / (15.16549041 + sqrt(229.9920993 + 40))
//   = 2 / (15.16549041 + 16.43143631) = 2 / 31.59692672 = 0.06329730
//   rho = 0.3135 * 0.06329730 = 0.01984370 m
// Tangent there: Fz0/R0 (Q_FZ1 + 2 Q_FZ2 x) = Fz0/R0 sqrt(Q_FZ1^2 + 4 Q_FZ2)
//   = Fz0/R0 * Cz R0/Fz0 = Cz, which is why Q_FZ1 is derived this way.
TEST(MfReader, QuadraticVerticalLawHasFileStiffnessAtNominalLoad) {
  auto keys = CarKeys();
  keys["Q_FZ2"] = 10;
  const MfReader reader(keys);
  EXPECT_NEAR(reader.QFz1(), 15.16549041, 1e-8);
  const double rho0 = reader.Deflection(4000);
  EXPECT_NEAR(rho0, 0.01984370, 1e-8);
  EXPECT_NEAR(reader.VerticalForce(rho0), 4000, 1e-9);

  // Central difference, step 1 micrometre: the quadratic's second
  // difference is exact, so only rounding (~1e-10 relative) remains.
  const double h = 1e-6;
  const double numeric =
      (reader.VerticalForce(rho0 + h) - reader.VerticalForce(rho0 - h)) /
      (2 * h);
  EXPECT_NEAR(numeric, 209651.5, 209651.5 * 1e-7);
  EXPECT_NEAR(reader.TangentStiffness(rho0), 209651.5, 1e-6);

  // With Q_FZ2 > 0 the law stiffens with deflection and its tangent at Fz0
  // is Cz, so the secant from 0 to Fz0 is softer than Cz: the tyre deflects
  // more than a linear spring of stiffness Cz, 0.0198437 > 4000 / 209651.5
  // = 0.0190793 m.
  EXPECT_GT(rho0, 4000 / 209651.5);

  for (double x : {1e-6, 1e-3, 0.005, 0.0198, 0.04, 0.08}) {
    SCOPED_TRACE(x);
    EXPECT_NEAR(reader.Deflection(reader.VerticalForce(x)), x, 1e-15);
  }
  for (double fz : {1.0, 500.0, 4000.0, 12000.0}) {
    SCOPED_TRACE(fz);
    EXPECT_NEAR(reader.VerticalForce(reader.Deflection(fz)), fz, fz * 1e-13);
  }
}

// Q_FZ2 = -50: Q_FZ1 = sqrt(269.9920993 + 200) = 21.67930117. The force peaks
// at x = Q_FZ1 / 100 with Fz = Fz0 Q_FZ1^2 / 200 = 4000 * 469.9920993 / 200
// = 9399.842 N; no deflection gives more.
TEST(MfReader, SofteningVerticalLawHasAPeak) {
  auto keys = CarKeys();
  keys["Q_FZ2"] = -50;
  const MfReader reader(keys);
  EXPECT_NEAR(reader.QFz1(), 21.67930117, 1e-8);
  EXPECT_NEAR(reader.VerticalForce(0.3135 * reader.QFz1() / 100), 9399.842,
              1e-3);
  EXPECT_NEAR(reader.VerticalForce(reader.Deflection(9000)), 9000, 1e-8);
  EXPECT_THROW(reader.Deflection(9400), std::domain_error);
  // Past twice the peak deflection the quadratic is negative: no pull.
  EXPECT_EQ(reader.VerticalForce(0.3135 * 0.5), 0.0);
}

// Loaded radius: R_Omega = R0 Q_RE0 = 0.3135 * 1.002 = 0.314127 m at
// standstill; linear law, Fz = 4000: rho = 4000 / 209651.5 = 0.01907928 m,
// R_L = 0.314127 - 0.01907928 = 0.29504772 m.
TEST(MfReader, LoadedRadius) {
  auto keys = CarKeys();
  keys["Q_RE0"] = 1.002;
  keys["Q_V1"] = 7e-4;  // speed growth, zero at standstill
  const MfReader reader(keys);
  EXPECT_NEAR(reader.FreeRadius(), 0.314127, 1e-12);
  EXPECT_NEAR(reader.LoadedRadius(4000), 0.29504772, 1e-8);
  EXPECT_NEAR(reader.LoadedRadius(0), 0.314127, 1e-12);
  // Q_RE0 defaults to 1.
  EXPECT_DOUBLE_EQ(MfReader(CarKeys()).FreeRadius(), 0.3135);
}

// Re with BREFF = 8.4, DREFF = 0.27, FREFF = 0.07, Q_RE0 = 1:
//   Fz0 / Cz = 4000 / 209651.5 = 0.01907928
// Fz = 4000, rho_Fz = 1: atan(8.4) = 1.45230637
//   Re = 0.3135 - 0.01907928 (0.27 * 1.45230637 + 0.07 * 1)
//      = 0.3135 - 0.01907928 * 0.46212272 = 0.3135 - 0.00881697 = 0.30468303
// Fz = 2000, rho_Fz = 0.5: atan(4.2) = 1.33705315
//   Re = 0.3135 - 0.01907928 (0.36100435 + 0.035) = 0.3135 - 0.00755548
//      = 0.30594452
// Deflection form with Q_FZ2 = 10, Fz = 4000: rho = 0.01984370 (above), so
//   rho_Fz = 0.01984370 * 209651.5 / 4000 = 1.04006548
//   atan(8.4 * 1.04006548) = atan(8.73655) = 1.45682463
//   Re = 0.3135 - 0.01907928 (0.27 * 1.45682463 + 0.07 * 1.04006548)
//      = 0.3135 - 0.01907928 * 0.46614723 = 0.3135 - 0.00889379 = 0.30460621
TEST(MfReader, EffectiveRollingRadius) {
  auto keys = CarKeys();
  keys["BREFF"] = 8.4;
  keys["DREFF"] = 0.27;
  keys["FREFF"] = 0.07;
  const MfReader linear(keys);
  EXPECT_NEAR(linear.EffectiveRollingRadius(4000), 0.30468303, 1e-8);
  EXPECT_NEAR(linear.EffectiveRollingRadius(2000), 0.30594452, 1e-8);
  EXPECT_DOUBLE_EQ(linear.EffectiveRollingRadius(0), 0.3135);
  // With a linear law Fz/Fz0 and rho Cz/Fz0 are the same number.
  EXPECT_NEAR(linear.EffectiveRollingRadiusDeflectionForm(4000),
              linear.EffectiveRollingRadius(4000), 1e-15);

  keys["Q_FZ2"] = 10;
  const MfReader quadratic(keys);
  // The manual's Fz/Fz0 form does not depend on Q_FZ2 ...
  EXPECT_NEAR(quadratic.EffectiveRollingRadius(4000), 0.30468303, 1e-8);
  // ... the deflection form does.
  EXPECT_NEAR(quadratic.EffectiveRollingRadiusDeflectionForm(4000),
              0.30460621, 1e-8);

  keys.erase("BREFF");
  try {
    MfReader(keys).EffectiveRollingRadius(4000);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("BREFF"), std::string::npos);
  }
}

// m = 3.5 kg, f = 185 Hz: omega = 2 pi 185 = 370 pi = 1162.389282 rad/s
//   c = 3.5 (370 pi)^2 = 3.5 * 136900 pi^2 = 479150 pi^2
//     = 479150 * 9.869604401 = 4.729021e6 N/m
//   DAMP_LONG = 0.05: k = 2 * 0.05 sqrt(4729020.95 * 3.5)
//     = 0.1 sqrt(16551573.3) = 0.1 * 4068.3625 = 406.83625 N s/m
// BELT_IXX = 0.34 kg m^2, FREQ_YAW = 60 Hz: c = 0.34 (120 pi)^2
//   = 0.34 * 14400 pi^2 = 4896 pi^2 = 48321.583 N m/rad
TEST(MfReader, RingModesFromFrequencies) {
  auto keys = CarKeys();
  keys["BELT_MASS"] = 3.5;
  keys["BELT_IXX"] = 0.34;
  keys["FREQ_LONG"] = 185;
  keys["DAMP_LONG"] = 0.05;
  keys["FREQ_YAW"] = 60;
  keys["FREQ_LAT"] = 120;  // no DAMP_LAT: zero damping, flagged
  // FREQ_WINDUP without BELT_IYY: the windup mode is left out.
  keys["FREQ_WINDUP"] = 90;
  const auto modes = MfReader(keys).RingModes();
  ASSERT_EQ(modes.size(), 5u);
  EXPECT_EQ(modes[0].name, "longitudinal");
  EXPECT_EQ(modes[1].name, "vertical");
  EXPECT_EQ(modes[2].name, "lateral");
  EXPECT_EQ(modes[3].name, "yaw");
  EXPECT_EQ(modes[4].name, "camber");

  const double c_long = 479150 * kPi * kPi;
  EXPECT_NEAR(c_long, 4.729021e6, 1.0);
  for (int i : {0, 1}) {
    EXPECT_NEAR(modes[i].stiffness, c_long, c_long * 1e-14);
    EXPECT_NEAR(modes[i].stiffness, 4.7290e6, 0.00005e6);
    EXPECT_NEAR(modes[i].damping, 406.83625, 1e-4);
    EXPECT_TRUE(modes[i].damping_given);
    EXPECT_EQ(modes[i].stiffness_unit, "N/m");
    EXPECT_EQ(modes[i].damping_unit, "N s/m");
    EXPECT_EQ(modes[i].inertia_key, "BELT_MASS");
  }
  EXPECT_FALSE(modes[2].damping_given);
  EXPECT_EQ(modes[2].damping, 0.0);
  EXPECT_NEAR(modes[3].stiffness, 4896 * kPi * kPi, 1e-8);
  EXPECT_NEAR(modes[3].stiffness, 48321.583, 1e-3);
  EXPECT_EQ(modes[4].stiffness, modes[3].stiffness);
  EXPECT_EQ(modes[3].stiffness_unit, "N m/rad");
  EXPECT_EQ(modes[3].inertia_key, "BELT_IXX");

  keys["BELT_IYY"] = 0.6;
  const auto with_windup = MfReader(keys).RingModes();
  ASSERT_EQ(with_windup.size(), 6u);
  EXPECT_EQ(with_windup[5].name, "windup");
  // 0.6 (180 pi)^2 = 0.6 * 32400 pi^2 = 19440 pi^2
  EXPECT_NEAR(with_windup[5].stiffness, 19440 * kPi * kPi, 1e-8);

  keys["FREQ_LAT"] = 0;
  EXPECT_THROW(MfReader(keys).RingModes(), std::invalid_argument);
}

TEST(MfReader, MissingRequiredKeyIsNamed) {
  for (const char* key : {"UNLOADED_RADIUS", "FNOMIN", "VERTICAL_STIFFNESS"}) {
    SCOPED_TRACE(key);
    auto keys = CarKeys();
    keys.erase(key);
    const std::string message = ThrownMessage(keys);
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
  // With several missing, the first in the documented order is named.
  auto keys = CarKeys();
  keys.erase("FNOMIN");
  keys.erase("VERTICAL_STIFFNESS");
  EXPECT_NE(ThrownMessage(keys).find("FNOMIN"), std::string::npos);
  keys = CarKeys();
  keys["VERTICAL_STIFFNESS"] = -1;
  EXPECT_NE(ThrownMessage(keys).find("VERTICAL_STIFFNESS"), std::string::npos);
}

// Q_FZ2 = 100: 269.9920993 - 400 = -130.0079007 < 0, no real Q_FZ1.
TEST(MfReader, NegativeQFz1RadicandIsNamed) {
  auto keys = CarKeys();
  keys["Q_FZ2"] = 100;
  const std::string message = ThrownMessage(keys);
  for (const char* part :
       {"VERTICAL_STIFFNESS", "Q_FZ2", "FNOMIN", "209651.5", "100", "4000",
        "-130.0079"}) {
    EXPECT_NE(message.find(part), std::string::npos)
        << part << " not in: " << message;
  }
}

TEST(MfReader, FittypAndFileQFz1) {
  auto keys = CarKeys();
  EXPECT_EQ(MfReader(keys).Fittyp(), 62);
  EXPECT_EQ(MfReader(keys, 61).Fittyp(), 61);
  keys["FITTYP"] = 61;
  EXPECT_EQ(MfReader(keys).Fittyp(), 61);
  keys["FITTYP"] = 21;  // MF 5.2
  EXPECT_THROW(MfReader{keys}, std::invalid_argument);
  keys.erase("FITTYP");
  EXPECT_EQ(MfReader(keys).Fittyp(), 62);  // default

  // A Q_FZ1 in the file is reported but, as in MF 6.1/6.2 readers, not used.
  EXPECT_FALSE(MfReader(keys).FileQFz1().has_value());
  keys["Q_FZ1"] = 99;
  const MfReader reader(keys);
  ASSERT_TRUE(reader.FileQFz1().has_value());
  EXPECT_EQ(*reader.FileQFz1(), 99);
  EXPECT_NEAR(reader.QFz1(), 16.4314363125, 1e-10);

  keys["Q_FZ2"] = NAN;
  EXPECT_THROW(MfReader{keys}, std::invalid_argument);
}

}  // namespace
}  // namespace mcswift::data
