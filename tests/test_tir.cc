// Property files: byte-exact round trips in the styles other tools write,
// [UNITS] honoured both ways, in-place merge that touches only fitted keys,
// and errors that name file, line and key.
#include <gtest/gtest.h>

#include <sstream>

#include "data/error.h"
#include "data/tir.h"
#include "model/params.h"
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
            "bad.tir:2: value 'UNLOADED_RADIUS 0.3': line without '=' outside a comment (not an entry, a section or "
            "a table row)");
  EXPECT_EQ(ErrorOf("[DIMENSION\nWIDTH=1\n"), "bad.tir:1: value '[DIMENSION': unterminated section header");
  EXPECT_EQ(ErrorOf("[UNITS]\nLENGTH='furlong'\n"),
            "bad.tir:2: key 'LENGTH': value ''furlong'': unknown unit in [UNITS]");
  EXPECT_EQ(ErrorOf("FNOMIN = 4000\n[VERTICAL]\n"), "bad.tir:1: key 'FNOMIN': key outside any section");
  EXPECT_EQ(ErrorOf(std::string("[VERTICAL]\nFNOMIN = 4\0\x01\x02\n", 25)),
            "bad.tir:2: binary data (a NUL byte): not a property file");
  EXPECT_NE(ErrorOf("[VERTICAL]\nX = " + std::string(10 << 20, '1') + "\n").find("bad.tir:2: value 'X = 111"),
            std::string::npos);
}

// What a reader survives is a warning naming file, line, key and value: a
// key given twice (the last wins, as line-by-line readers assign) and text
// in a key mcswift reads as a number (kept verbatim, not read).
TEST(Tir, DuplicatesAndTextInNumbersAreWarnings) {
  const TirFile t = TirFile::Parse("[DIMENSION]\nWIDTH=1\nwidth=2\n[INERTIA]\nMASS = kg\n", "w.tir");
  ASSERT_EQ(t.warnings().size(), 2u);
  EXPECT_EQ(t.warnings()[0],
            "w.tir:3: key 'WIDTH': value '2': given twice in [DIMENSION] (line 2 too): this last one is used, as "
            "line-by-line readers assign");
  EXPECT_EQ(t.warnings()[1], "w.tir:5: key 'MASS': value 'kg': not a number: kept as written, not read by mcswift");
  EXPECT_EQ(*t.Si("DIMENSION", "WIDTH"), 2.0);
  EXPECT_FALSE(t.Si("INERTIA", "MASS").has_value());
  EXPECT_EQ(*t.Text("INERTIA", "MASS"), "kg");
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
  pipeline::CampaignFit r;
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
// parameters that were written, including Q_FZ2 and the contour fractions;
// the rig's parameters (artefacts) are never written, even when fitted.
TEST(Tir, WrittenParametersReadBack) {
  pipeline::CampaignFit r;
  r.model = model::ExtensionSet::All().With(model::Extension::camber_offset);
  r.value = model::DefaultParams();
  r.value[model::Idx(model::P::camber_offset_R)] = 0.01;
  r.value[model::Idx(model::P::c_z1)] = 1.234e6;
  r.value[model::Idx(model::P::b_s)] = 0.0713;
  r.value[model::Idx(model::P::R0)] = 0.301;
  const TirFile t = TirFile::Parse(reports::TirFile(r, {"c.yaml", "t", 1300, 0.12}), "w.tir");
  const reports::TirParams back = reports::ParamsFromTir(t);
  for (std::size_t i = 0; i < model::kNumParams; ++i) {
    if (!model::OfTheTyre(static_cast<model::P>(i))) {
      EXPECT_FALSE(back.present[i]) << model::kParamSpecs[i].name;
      continue;
    }
    EXPECT_TRUE(back.present[i]) << model::kParamSpecs[i].name;
    EXPECT_NEAR(back.value[i], r.value[i], 1e-12 * std::abs(r.value[i])) << model::kParamSpecs[i].name;
  }
}

}  // namespace
}  // namespace mcswift::data

namespace mcswift::data {
namespace {

// The forms property files written by other tools take (written here from the
// format's public descriptions, not copied): a PAC2002-style preamble of '!'
// lines before [MDI_HEADER], trailing blanks after section names, empty
// values, text in a numeric key, [SHAPE] with and without its {radial width}
// header, tab-separated [DEFLECTION_LOAD_CURVE] and [BOTTOMING_CURVE]
// tables, a table given twice, and a header-less file.
std::string OtherToolsFile() {
  std::string t;
  for (int i = 0; i < 15; ++i) t += "!: COMMENT: line " + std::to_string(i) + " of an exporter's preamble\n";
  t += "[MDI_HEADER]   \nFILE_TYPE                ='tir'\nFILE_VERSION             =3.0\n"
       "[UNITS]\nLENGTH                   ='meter'\nFORCE                    ='newton'\nANGLE                    ='radians'\n"
       "MASS                     ='kg'\nTIME                     ='second'\n"
       "[MODEL]\nFITTYP                   = 61\nTYRESIDE                 = 'LEFT'\nPROPERTY_FILE_FORMAT     =\n"
       "[DIMENSION]\nUNLOADED_RADIUS          = 0.3135   $Free tyre radius\nWIDTH                    = 0.205\n"
       "RIM_RADIUS               = 0.1905\n"
       "[SHAPE]\n{radial width}\n 1.0    0.0\n 1.0    0.4\n 0.97   0.85\n 0.92   1.0\n"
       "[INERTIA]\nMASS                     = kg\nIXX                      = 0.4\n"
       "[VERTICAL]\nFNOMIN                   = 4000\nVERTICAL_STIFFNESS       = 209651.5\nVERTICAL_DAMPING         = 50\n"
       "Q_FZ2                    = 15\nBREFF                    = 8.386\nDREFF                    = 0.25826\n"
       "FREFF                    = 0.07394\nBOTTOM_OFFST             = 0.01\n"
       "[DEFLECTION_LOAD_CURVE]\n{pen\tfz}\n0.000\t0.0\n0.005\t1050.2\n0.010\t2180.7\n0.020\t4600.0\n"
       "[BOTTOMING_CURVE]\n{pen fz}\n0.0 0.0\n0.01 5e4   $ bottomed\n"
       "[CONTACT_PATCH]\nQ_RA1                    = 0.79\nQ_RA2                    = 0.7308\nQ_RB1                    = 1.0588\n"
       "Q_RB2                    = -1.1863\n"
       "[SHAPE]\n 1.0  0.0\n 0.9  1.0\n";
  return t;
}

TEST(Tir, FilesOfOtherToolsAreReadAndKept) {
  const std::string text = OtherToolsFile();
  for (int variant = 0; variant < 3; ++variant) {
    std::string v = text;
    if (variant == 1)  // CRLF
      for (std::size_t i = v.find('\n'); i != std::string::npos; i = v.find('\n', i + 2)) v.insert(i, "\r");
    if (variant == 2)  // lower-case keys and sections
      for (char& c : v)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    SCOPED_TRACE(variant);
    const TirFile t = TirFile::Parse(v, "other.tir");
    EXPECT_EQ(t.Serialize(), v);  // every byte kept
    EXPECT_EQ(*t.Si("VERTICAL", "FNOMIN"), 4000.0);
    EXPECT_EQ(*t.Si("CONTACT_PATCH", "Q_RA1"), 0.79);
    ASSERT_EQ(t.warnings().size(), 1u);  // MASS = kg
    EXPECT_NE(t.warnings()[0].find("other.tir:40: key 'MASS'"), std::string::npos) << t.warnings()[0];
    int table_rows = 0;
    for (const TirLine& l : t.lines()) table_rows += l.kind == TirLine::Kind::table;
    EXPECT_EQ(table_rows, 5 + 5 + 3 + 2);
    EXPECT_TRUE(CheckTir(t).empty());
  }
  // Header-less: no [MDI_HEADER], no [UNITS] (SI), just sections.
  const TirFile bare = TirFile::Parse("[VERTICAL]\nFNOMIN = 4000\n[SHAPE]\n1 0\n1 1\n", "bare.tir");
  EXPECT_EQ(*bare.Si("VERTICAL", "FNOMIN"), 4000.0);
}

// A file merged with itself changes no byte but the one provenance line,
// however its values convert (Q_FZ2 = 15 through c_z1 with R0 0.3135 m and
// FNOMIN 4000 N comes back as 15.000000000000002, which was written).
TEST(Tir, SelfMergeKeepsEveryByte) {
  const auto dir = mcswift::testing::ScratchDir("self");
  for (int variant = 0; variant < 3; ++variant) {
    std::string text = OtherToolsFile();
    if (variant == 1)
      for (std::size_t i = text.find('\n'); i != std::string::npos; i = text.find('\n', i + 2)) text.insert(i, "\r");
    if (variant == 2) {  // a strongly progressive law: c_z0 = sqrt(Cz^2 - 4 c_z1 Fz0) cancels 92 % of Cz^2
      const std::size_t at = text.find("= 15\n");
      text.replace(at, 5, "= 62.5\n");
    }
    mcswift::testing::WriteFile(dir / "f.tir", text);
    const TirFile t = TirFile::Parse(text, "f.tir");
    const reports::TirParams p = reports::ParamsFromTir(t);
    pipeline::CampaignFit r;
    r.model = model::ExtensionSet::All();
    r.value = p.value;
    r.identified = p.present;
    const std::string out =
        reports::TirFile(r, {"f.tir", "t", *t.Si("VERTICAL", "FNOMIN"), 0}, (dir / "f.tir").string());
    const std::string eol = variant == 1 ? "\r\n" : "\n";
    ASSERT_EQ(out.substr(0, text.size()), text) << variant;
    const std::string tail = out.substr(text.size());
    EXPECT_EQ(tail.rfind("! mcswift", 0), 0u) << tail;
    EXPECT_EQ(tail.find(eol), tail.size() - eol.size()) << "one provenance line only: " << tail;
  }
}

}  // namespace
}  // namespace mcswift::data

namespace mcswift::data {
namespace {

// Every key the registry writes is one whose number is read back through
// [UNITS] (data/tir_keys.def): a registry key missing there would be read
// as a bare number whatever the file's units.
TEST(Tir, EveryRegistryKeyIsKnown) {
  int keys = 0;
  for (const model::ParamSpec& s : model::kParamSpecs) {
    if (s.key.empty()) continue;
    ++keys;
    EXPECT_TRUE(IsKnownKey(std::string(s.key))) << s.name << ": " << s.key;
  }
  EXPECT_GT(keys, 20);
  EXPECT_FALSE(IsKnownKey("NO_SUCH_KEY"));
}

// The dimensions data/tir_keys.def declares as SI units scale through
// [UNITS]: a damping in N s/m read from kN, mm and ms.
TEST(Tir, KeyUnitsFromTheKeyTable) {
  const std::string in(
      "[UNITS]\nLENGTH = 'mm'\nFORCE = 'kN'\nTIME = 'ms'\nMASS = 'g'\n[VERTICAL]\nVERTICAL_DAMPING = 2\n"
      "[INERTIA]\nBELT_IXX = 3\n[STRUCTURAL]\nFREQ_LONG = 0.09\n");
  const TirFile tir = TirFile::Parse(in, "u.tir");
  EXPECT_NEAR(*tir.Si("VERTICAL", "VERTICAL_DAMPING"), 2 * 1e3 * 1e-3 / 1e-3, 1e-9);  // N s/m
  EXPECT_NEAR(*tir.Si("INERTIA", "BELT_IXX"), 3 * 1e-3 * 1e-6, 1e-15);            // kg m^2
  EXPECT_NEAR(*tir.Si("STRUCTURAL", "FREQ_LONG"), 90, 1e-9);                      // 1/ms
}

}  // namespace
}  // namespace mcswift::data
