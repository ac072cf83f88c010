// Property files: byte-exact round trips in the styles other tools write,
// [UNITS] honoured both ways, in-place merge that touches only fitted keys,
// and errors that name file, line and key.
#include <gtest/gtest.h>

#include <sstream>

#include "data/error.h"
#include "data/tir.h"
#include "reports/results.h"
#include "test_util.h"

namespace mcswift::data {
namespace {

// TNO-like: aligned columns, $ comments, header comments, unknown section.
const char* kTno =
    "[MDI_HEADER]\n"
    "FILE_TYPE                ='tir'\n"
    "FILE_VERSION             =3.0\n"
    "$----------------------------------------------------------------units\n"
    "[UNITS]\n"
    "LENGTH                   ='meter'\n"
    "FORCE                    ='newton'\n"
    "ANGLE                    ='radians'\n"
    "$-----------------------------------------------------------dimensions\n"
    "[DIMENSION]\n"
    "UNLOADED_RADIUS          = 0.3135                 $Free tyre radius\n"
    "WIDTH                    = 0.205                  $Nominal section width of the tyre\n"
    "[VERTICAL]\n"
    "FNOMIN                   = 4000                   $Nominal wheel load\n"
    "VERTICAL_STIFFNESS       = 209651.5               $Tyre vertical stiffness\n"
    "Q_FZ2                    = 15.0                   $Quadratic term in load vs. deflection\n"
    "MC_CONTOUR_A             = 0                      $Motorcycle contour ellipse A\n"
    "[SOME_VENDOR_SECTION]\n"
    "MAGIC                    = 'keep me'              ! vendor comment\n"
    "[STRUCTURAL]\n"
    "LATERAL_STIFFNESS        = 150000\n";

// Terse style: no spaces, lower-case keys, CRLF, millimetres and kN, a
// quoted value with a '$' inside, no newline at the end.
const char* kTerse =
    "[units]\r\nlength='mm'\r\nforce='kN'\r\nangle='deg'\r\n"
    "[dimension]\r\nunloaded_radius=299\r\nwidth=120\r\n"
    "[vertical]\r\nfnomin=1.3\r\nvertical_stiffness=0.163\r\ntyreside='LEFT $ side'\r\n"
    "[structural]\r\nlateral_stiffness=0.14";

TEST(Tir, RoundTripsByteForByte) {
  for (const char* text : {kTno, kTerse}) {
    const TirFile t = TirFile::Parse(text, "x.tir");
    EXPECT_EQ(t.Serialize(), text);
  }
}

TEST(Tir, KeysCaseInsensitiveAndUnitsToSi) {
  const TirFile t = TirFile::Parse(kTerse, "x.tir");
  EXPECT_DOUBLE_EQ(*t.Si("DIMENSION", "UNLOADED_RADIUS"), 0.299);
  EXPECT_DOUBLE_EQ(*t.Si("Dimension", "width"), 0.12);
  EXPECT_DOUBLE_EQ(*t.Si("VERTICAL", "FNOMIN"), 1300);
  EXPECT_NEAR(*t.Si("VERTICAL", "VERTICAL_STIFFNESS"), 163000, 1e-9);  // kN/mm
  EXPECT_EQ(*t.Text("VERTICAL", "TYRESIDE"), "'LEFT $ side'");
  const TirFile s = TirFile::Parse(kTno, "y.tir");
  EXPECT_DOUBLE_EQ(*s.Si("VERTICAL", "VERTICAL_STIFFNESS"), 209651.5);
  EXPECT_EQ(*s.Text("SOME_VENDOR_SECTION", "MAGIC"), "'keep me'");
}

TEST(Tir, SetWritesInTheFilesUnitsAndKeepsOtherLines) {
  TirFile t = TirFile::Parse(kTerse, "x.tir");
  t.SetSi("DIMENSION", "UNLOADED_RADIUS", 0.301);
  t.SetSi("STRUCTURAL", "LATERAL_STIFFNESS", 0.14e6);  // unchanged value
  const std::string out = t.Serialize();
  EXPECT_NE(out.find("unloaded_radius=301\r\n"), std::string::npos) << out;
  EXPECT_NE(out.find("lateral_stiffness=0.14"), std::string::npos);
  EXPECT_DOUBLE_EQ(*TirFile::Parse(out, "x").Si("DIMENSION", "UNLOADED_RADIUS"), 0.301);
  // Every other byte is the same.
  std::string expected = kTerse;
  expected.replace(expected.find("unloaded_radius=299"), 19, "unloaded_radius=301");
  EXPECT_EQ(out, expected);
}

// The comment stays in its column when the new value fits the field.
TEST(Tir, SetKeepsCommentColumnAndAppendsMissingKeys) {
  TirFile t = TirFile::Parse(kTno, "x.tir");
  t.SetSi("VERTICAL", "VERTICAL_STIFFNESS", 163017.36943084947);
  t.SetSi("VERTICAL", "BREFF", 8.4, "Low load stiffness of effective rolling radius");
  t.SetSi("INERTIA", "BELT_MASS", 3.5);
  const std::string out = t.Serialize();
  EXPECT_NE(out.find("VERTICAL_STIFFNESS       = 163017.36943084947     $Tyre vertical stiffness\n"),
            std::string::npos) << out;
  EXPECT_NE(out.find("MC_CONTOUR_A             = 0                      $Motorcycle contour ellipse A\n"
                     "BREFF                    = 8.4"),
            std::string::npos);
  EXPECT_NE(out.find("[INERTIA]\nBELT_MASS                = 3.5\n"), std::string::npos);
  const TirFile back = TirFile::Parse(out, "x");
  EXPECT_EQ(*back.Si("VERTICAL", "VERTICAL_STIFFNESS"), 163017.36943084947);
}

std::string ErrorOf(const std::string& text) {
  try {
    TirFile::Parse(text, "bad.tir");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Tir, BadInputNamesFileLineKey) {
  EXPECT_EQ(ErrorOf("[DIMENSION]\nUNLOADED_RADIUS 0.3\n"),
            "bad.tir:2: value 'UNLOADED_RADIUS 0.3': line without '=' outside a comment");
  EXPECT_EQ(ErrorOf("[DIMENSION\nWIDTH=1\n"), "bad.tir:1: value '[DIMENSION': unterminated section header");
  EXPECT_EQ(ErrorOf("[DIMENSION]\nWIDTH=1\nwidth=2\n"),
            "bad.tir:3: key 'WIDTH': key appears twice in section [DIMENSION]");
  EXPECT_EQ(ErrorOf("[VERTICAL]\nFNOMIN = four thousand\n"),
            "bad.tir:2: key 'FNOMIN': value 'four thousand': not a number");
  EXPECT_EQ(ErrorOf("[UNITS]\nLENGTH='furlong'\n"),
            "bad.tir:2: key 'LENGTH': value ''furlong'': unknown unit in [UNITS]");
}

TEST(Tir, CheckFindsImpossibleValues) {
  const TirFile t = TirFile::Parse("[VERTICAL]\nFNOMIN=-3\nFZMIN=500\nFZMAX=100\n", "c.tir");
  const std::vector<std::string> p = CheckTir(t);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "c.tir:2: key 'FNOMIN': value '-3': must be positive");
  EXPECT_EQ(p[1], "c.tir:4: key 'FZMAX': value '100': FZMIN must be below FZMAX");
}

TEST(Tir, FittypOfKnownVersionsOnly) {
  for (const char* v : {"5", "6", "21", "52", "61", "62"})
    EXPECT_EQ(ErrorOf(std::string("[MODEL]\nFITTYP = ") + v + " $version\n"), "") << v;
  EXPECT_EQ(ErrorOf("[MODEL]\nFITTYP = 7\n"),
            "bad.tir:2: key 'FITTYP': value '7': unknown Magic Formula version (FITTYP 5, 6, 21, 52, 61 or 62)");
  EXPECT_NE(ErrorOf("[MODEL]\nFITTYP = 'MF62'\n").find("bad.tir:2: key 'FITTYP'"), std::string::npos);
}

// A section the base file lacks is created where MF-Swift 6.2 has it, before
// the banner of the next section present; one outside the layout goes last.
TEST(Tir, NewSectionsGoInTheMfSwiftLayout) {
  TirFile t = TirFile::Parse(
      "[MODEL]\nFITTYP=62\n$----vertical\n[VERTICAL]\nFNOMIN=1300\n"
      "$----lateral\n[LATERAL_COEFFICIENTS]\nPCY1=1.3\n[VENDOR]\nX=1\n",
      "x.tir");
  t.SetSi("STRUCTURAL", "LATERAL_STIFFNESS", 140000);
  t.SetSi("DIMENSION", "WIDTH", 0.12);
  t.SetSi("MC_EXTENSIONS", "MC_Q_AG1", 0.5);
  EXPECT_EQ(t.Serialize(),
            "[MODEL]\nFITTYP=62\n[DIMENSION]\nWIDTH                    = 0.12\n"
            "$----vertical\n[VERTICAL]\nFNOMIN=1300\n"
            "[STRUCTURAL]\nLATERAL_STIFFNESS        = 140000\n"
            "$----lateral\n[LATERAL_COEFFICIENTS]\nPCY1=1.3\n[VENDOR]\nX=1\n"
            "[MC_EXTENSIONS]\nMC_Q_AG1                 = 0.5\n");
}

TEST(Tir, CheckFindsRingAndRangeProblems) {
  const TirFile t = TirFile::Parse(
      "[STRUCTURAL]\nFREQ_LAT=0\nDAMP_LAT=-0.1\n[INFLATION_PRESSURE_RANGE]\nPRESMIN=300000\n"
      "PRESMAX=200000\n[VERTICAL_FORCE_RANGE]\nFZMIN=100\nFZMAX=5000\n",
      "r.tir");
  const std::vector<std::string> p = CheckTir(t);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], "r.tir:2: key 'FREQ_LAT': value '0': must be positive");
  EXPECT_EQ(p[1], "r.tir:3: key 'DAMP_LAT': value '-0.1': must not be negative");
  EXPECT_EQ(p[2], "r.tir:6: key 'PRESMAX': value '200000': PRESMIN must be below PRESMAX");
}

// Found by fuzz_tir: a file ending in a lone CR, then a key appended.
TEST(Tir, AppendAfterALastLineEndingInCr) {
  TirFile t = TirFile::Parse("[units]\r", "cr.tir");
  t.SetSi("VERTICAL", "VERTICAL_STIFFNESS", 163000.5);
  EXPECT_EQ(t.Serialize(), "[units]\r\n[VERTICAL]\r\nVERTICAL_STIFFNESS       = 163000.5\r\n");
  EXPECT_EQ(*TirFile::Parse(t.Serialize(), "cr2.tir").Si("VERTICAL", "VERTICAL_STIFFNESS"), 163000.5);
}

// A fit merged into a base file changes only the identified keys.
TEST(Tir, MergeChangesOnlyFittedKeys) {
  const auto dir = mcswift::testing::ScratchDir("m");
  mcswift::testing::WriteFile(dir / "base.tir", kTno);
  fit::FitResult r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.value[model::Idx(model::P::R0)] = 0.3135;
  r.identified[model::Idx(model::P::c_y)] = true;
  r.identified[model::Idx(model::P::c_z0)] = true;
  const std::string out = reports::TirFile(r, {"c.yaml", "t", 1300, 0.12}, (dir / "base.tir").string());
  std::istringstream a(kTno), b(out);
  std::string la, lb;
  int changed = 0, n = 0;
  while (std::getline(a, la)) {
    ASSERT_TRUE(static_cast<bool>(std::getline(b, lb)));
    ++n;
    if (la != lb) {
      ++changed;
      EXPECT_TRUE(la.rfind("VERTICAL_STIFFNESS", 0) == 0 || la.rfind("LATERAL_STIFFNESS", 0) == 0) << la;
    }
  }
  EXPECT_EQ(changed, 2);
  // Only a provenance comment follows the base file's lines.
  ASSERT_TRUE(static_cast<bool>(std::getline(b, lb)));
  EXPECT_EQ(lb.rfind("! mcswift", 0), 0u);
  EXPECT_FALSE(static_cast<bool>(std::getline(b, lb)));
  const TirFile m = TirFile::Parse(out, "m");
  EXPECT_EQ(*m.Si("STRUCTURAL", "LATERAL_STIFFNESS"), 140e3);
  EXPECT_EQ(*m.Si("VERTICAL", "MC_CONTOUR_A"), 0.0);  // not identified: base value kept
}

}  // namespace
}  // namespace mcswift::data

namespace mcswift::data {
namespace {

// A key appended to a section goes after its last entry, before the banner
// comment of the next section.
TEST(Tir, AppendGoesBeforeTheNextSectionsBanner) {
  TirFile t = TirFile::Parse("[A]\nX=1\n$-------b\n[B]\nY=2\n", "x.tir");
  t.SetSi("A", "Z", 3);
  EXPECT_EQ(t.Serialize(), "[A]\nX=1\nZ                        = 3\n$-------b\n[B]\nY=2\n");
}

// The parameter <-> key binding both ways: a fresh file read back gives the
// parameters that were written, including Q_FZ2 and the contour fractions.
TEST(Tir, WrittenParametersReadBack) {
  fit::FitResult r;
  r.model = model::ExtensionSet::All();
  r.value = model::DefaultParams();
  r.value[model::Idx(model::P::c_z1)] = 1.234e6;
  r.value[model::Idx(model::P::b_s)] = 0.0713;
  r.value[model::Idx(model::P::R0)] = 0.301;
  const TirFile t = TirFile::Parse(reports::TirFile(r, {"c.yaml", "t", 1300, 0.12}), "w.tir");
  const reports::TirParams back = reports::ParamsFromTir(t);
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    EXPECT_TRUE(back.present[i]) << model::kParamSpecs[i].name;
    EXPECT_NEAR(back.value[i], r.value[i], 1e-12 * std::abs(r.value[i])) << model::kParamSpecs[i].name;
  }
}

}  // namespace
}  // namespace mcswift::data
