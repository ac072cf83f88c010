// Campaign and channel files: unit conversion, strictness, and messages that
// name the file, line, key or column and the value.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <random>

#include "data/campaign.h"
#include "data/channels.h"
#include "data/error.h"
#include "data/text.h"
#include "data/units.h"
#include "test_util.h"

namespace mcswift::data {
namespace {

using mcswift::testing::ScratchDir;
using mcswift::testing::WriteFile;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* kGoodCsv = "fz[kN],fy[N],axle_height[mm]\n1.0,-20,290.5\n2.0,-45,285.25\n";

std::string Campaign(const std::string& experiment) {
  return "tire:\n  name: t\n  unloaded_radius: 299 mm\n  width: 0.12 m\n  nominal_load: 1.3 kN\n"
         "experiments:\n" + experiment;
}

const char* kStatic =
    "  - id: z15\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n    data: z.csv\n";

// Loads a campaign with the given experiment text and CSV; returns the
// InputError message, or "" on success.
std::string Error(const std::string& yaml, const std::string& csv = kGoodCsv,
                  ReadOptions opts = {}) {
  const auto dir = ScratchDir("c");
  WriteFile(dir / "campaign.yaml", yaml);
  WriteFile(dir / "z.csv", csv);
  try {
    LoadCampaign((dir / "campaign.yaml").string(), opts);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectContains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "message: " << message << "\nexpected: " << part;
}

TEST(Units, Quantities) {
  EXPECT_DOUBLE_EQ(ParseQuantity("299 mm", Dimension::length), 0.299);
  EXPECT_DOUBLE_EQ(ParseQuantity("1.3 kN", Dimension::force), 1300);
  EXPECT_DOUBLE_EQ(ParseQuantity("15 deg", Dimension::angle), 15 * kDeg);
  EXPECT_DOUBLE_EQ(ParseQuantity("250 kPa", Dimension::pressure), 250e3);
  EXPECT_NEAR(ParseQuantity("50 km/h", Dimension::speed), 13.888888888888889, 1e-12);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.42", Dimension::length), 0.42);  // bare SI
  EXPECT_THROW(ParseQuantity("3 furlong", Dimension::length), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("3 N", Dimension::length), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("abc", Dimension::length), std::invalid_argument);
}

// Issue 19: ParseNumber reads with std::from_chars where it can and leaves
// the rest to strtod; the value is strtod's, bit for bit, on 20 000 seeded
// doubles written shortest, at 17 and at 6 digits, and on the forms only
// strtod takes ('+', hexadecimal, "infinity"); what strtod refuses (range,
// trailing text, a decimal comma) is refused. Fails if the fast path
// rounded differently or took a partial cell (checked: from_chars's result
// kept when it stops short of the end).
TEST(Units, NumbersAreReadAsStrtodReadsThem) {
  const auto by_strtod = [](const std::string& s) -> std::optional<double> {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
    return v;
  };
  std::mt19937_64 rng(19);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> plain(-400.0, 400.0);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    double v = i % 2 ? plain(rng) : 0.0;
    if (i % 2 == 0) {
      const std::uint64_t b = bits(rng);
      std::memcpy(&v, &b, sizeof v);
      if (!std::isfinite(v)) continue;
    }
    char buf[64];
    for (const char* format : {"%.17g", "%.6g", "%.3f"}) {
      std::snprintf(buf, sizeof buf, format, v);
      const std::optional<double> expected = by_strtod(buf), got = ParseNumber(buf);
      ASSERT_EQ(got.has_value(), expected.has_value()) << buf;
      if (got) {
        ASSERT_EQ(std::memcmp(&*got, &*expected, sizeof(double)), 0) << buf;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50000);
  for (const char* text : {"+1.5", "0x1p3", "-0x1.8p-2", "infinity", "-inf", "1e-5", ".5", "5.", "-0"}) {
    const std::optional<double> got = ParseNumber(text);
    ASSERT_TRUE(got.has_value()) << text;
    EXPECT_EQ(*got, *by_strtod(text)) << text;
  }
  EXPECT_TRUE(std::isnan(*ParseNumber("nan")));
  for (const char* text : {"1e400", "-1e400", "1,5", "1.5x", "1e", "e5", "--1", "", " ", "0x", "1.5 N"})
    EXPECT_FALSE(ParseNumber(text).has_value()) << "'" << text << "'";
  EXPECT_EQ(*ParseNumber(" 2.5 "), 2.5);  // cells are trimmed
}

TEST(Campaign, LoadsAndConverts) {
  const auto dir = ScratchDir("ok");
  WriteFile(dir / "campaign.yaml",
            Campaign(std::string(kStatic) +
                     "  - id: c10\n    type: static_load\n    load_case: C\n    camber: 10 deg\n"
                     "    hub_rotation_height: 50 mm\n    data: z.csv\n    holdout: true\n"));
  WriteFile(dir / "z.csv", kGoodCsv);
  const data::Campaign c = LoadCampaign((dir / "campaign.yaml").string(), {});
  EXPECT_DOUBLE_EQ(*c.tire.unloaded_radius, 0.299);
  EXPECT_DOUBLE_EQ(c.tire.nominal_load, 1300);
  ASSERT_EQ(c.experiments.size(), 2u);
  const Experiment& e = c.experiments[0];
  EXPECT_EQ(e.type, ExperimentType::static_load);
  EXPECT_DOUBLE_EQ(e.Get("camber"), 15 * kDeg);
  EXPECT_FALSE(e.holdout);
  EXPECT_DOUBLE_EQ(e.channels.Get("fz")[1], 2000.0);
  EXPECT_DOUBLE_EQ(e.channels.Get("axle_height")[0], 0.2905);
  EXPECT_EQ(e.channels.lines[1], 3);
  EXPECT_TRUE(c.experiments[1].holdout);
  EXPECT_DOUBLE_EQ(c.experiments[1].Get("hub_rotation_height"), 0.05);
}

TEST(Campaign, MissingFile) {
  try {
    LoadCampaign("/nonexistent/campaign.yaml", {});
    FAIL();
  } catch (const InputError& e) {
    ExpectContains(e.what(), "/nonexistent/campaign.yaml: campaign file not found");
  }
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    load_case: Z\n"
                                "    camber: 0 deg\n    data: missing.csv\n")),
                 "campaign.yaml:11: key 'data': value 'missing.csv': file not found");
}

// Found by fuzz_campaign: a map where a key name belongs is the user's
// error with a line, not an internal error.
TEST(Campaign, NonScalarKeyIsAnInputError) {
  ExpectContains(Error("{a: 1}: 2\ntire:\n  name: t\n"), "campaign.yaml:1: unexpected YAML structure");
}

TEST(Campaign, UnknownKeyNamesLine) {
  ExpectContains(Error(Campaign(std::string(kStatic) + "    speeed: 3 m/s\n")),
                 "campaign.yaml:12: key 'speeed': unknown key for a static_load experiment");
  ExpectContains(Error("tire:\n  name: t\n  nominal_load: 1 kN\n  colour: red\nexperiments:\n" +
                       std::string(kStatic)),
                 "campaign.yaml:4: key 'tire.colour': unknown key");
}

TEST(Campaign, MissingRequiredKey) {
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    camber: 0 deg\n"
                                "    data: z.csv\n")),
                 "key 'load_case': required key missing in experiment 'a'");
  ExpectContains(Error(Campaign("  - id: c\n    type: static_load\n    load_case: C\n"
                                "    camber: 5 deg\n    data: z.csv\n")),
                 "key 'hub_rotation_height': load case C needs");
}

TEST(Campaign, UnknownUnitAndWrongDimension) {
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    load_case: Z\n"
                                "    camber: 15 grad\n    data: z.csv\n")),
                 "campaign.yaml:10: key 'camber': value '15 grad': unknown unit 'grad'");
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    load_case: Z\n"
                                "    camber: 15 mm\n    data: z.csv\n")),
                 "value '15 mm': unit 'mm' is a length, expected a angle");
}

TEST(Campaign, ImpossibleValues) {
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    load_case: Z\n"
                                "    camber: 95 deg\n    data: z.csv\n")),
                 "key 'camber': value '95 deg': value out of the physical range");
  ExpectContains(Error(Campaign("  - id: a\n    type: static_load\n    load_case: Q\n"
                                "    camber: 5 deg\n    data: z.csv\n")),
                 "campaign.yaml:9: key 'load_case': value 'Q': load case must be Z, R or C");
  ExpectContains(Error("tire:\n  name: t\n  nominal_load: -5 N\nexperiments:\n" + std::string(kStatic)),
                 "key 'tire.nominal_load': value '-5 N': value out of the physical range");
}

// Found by fuzz_pipeline: YAML is Unicode, yaml-cpp passes any bytes, and
// an id that is not UTF-8 made fit.json's writer throw after the fit (exit
// 2). It is refused, escaped in the message; strict UTF-8, so an overlong
// form or a surrogate is refused too, and real UTF-8 accepted.
TEST(Campaign, TextThatIsNotUtf8IsRefused) {
  for (const std::string& id : {std::string("z\xCE"), std::string("z\xC0\xAF"), std::string("z\xED\xA0\x80"),
                                std::string("z\xF4\x90\x80\x80")})
    ExpectContains(Error(Campaign("  - id: " + id + "\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n"
                                  "    data: z.csv\n")),
                   "campaign.yaml:7: key 'id': value '" + Printable(id) + "': not valid UTF-8 text");
  EXPECT_EQ(Printable("z\xCE"), "z\\xCE");
  EXPECT_EQ(Error(Campaign("  - id: \xC3\xA9t\xC3\xA9-\xE2\x82\xAC-\xF0\x9F\x9A\xB2\n    type: static_load\n"
                           "    load_case: Z\n    camber: 15 deg\n    data: z.csv\n")),
            "");
}

TEST(Campaign, DuplicatedIdAndUnknownType) {
  ExpectContains(Error(Campaign(std::string(kStatic) + kStatic)),
                 "key 'id': value 'z15': duplicated experiment id");
  ExpectContains(Error(Campaign("  - id: a\n    type: flatplank\n")),
                 "key 'type': value 'flatplank': unknown experiment type");
}

// A campaign's paths stay inside its folder (a campaign may come from
// someone else): absolute, "../" and a symbolic link out are refused with
// the key, the value and where it leads, and never read; the option lets
// them through. Inside, a symbolic link and a subfolder are fine.
TEST(Campaign, PathsAreConfinedToTheCampaignsFolder) {
  namespace fs = std::filesystem;
  const auto root = ScratchDir("confined");
  WriteFile(root / "outside.csv", kGoodCsv);
  WriteFile(root / "c" / "sub" / "z.csv", kGoodCsv);
  fs::create_symlink(root / "outside.csv", root / "c" / "link_out.csv");
  fs::create_symlink(root / "c" / "sub" / "z.csv", root / "c" / "link_in.csv");
  const auto load = [&](const std::string& data, bool allow) {
    WriteFile(root / "c" / "campaign.yaml",
              Campaign("  - id: z15\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n    data: " +
                       data + "\n"));
    ReadOptions opts;
    opts.allow_outside_paths = allow;
    try {
      LoadCampaign((root / "c" / "campaign.yaml").string(), opts);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string outside = fs::canonical(root / "outside.csv").string();
  for (const std::string& p : {std::string("../outside.csv"), outside, std::string("link_out.csv"),
                               std::string("sub/../../outside.csv")}) {
    const std::string m = load(p, false);
    ExpectContains(m, "campaign.yaml:11: key 'data': value '" + p + "': leads outside the campaign's folder");
    ExpectContains(m, "unless --allow-outside-paths is given");
    EXPECT_EQ(m.find("fz[kN]"), std::string::npos) << m;  // nothing of the file's content
    EXPECT_EQ(load(p, true), "") << p;
  }
  ExpectContains(load("link_out.csv", false), "(to " + outside + ")");
  EXPECT_EQ(load("sub/z.csv", false), "");
  EXPECT_EQ(load("link_in.csv", false), "");
  EXPECT_EQ(load("./sub/../sub/z.csv", false), "");
  // The base property file too.
  WriteFile(root / "base.tir", "[VERTICAL]\nFNOMIN=1300\n");
  WriteFile(root / "c" / "campaign.yaml",
            "tire:\n  name: t\n  nominal_load: 1.3 kN\n  base_property_file: ../base.tir\nexperiments:\n" +
                std::string(kStatic));
  WriteFile(root / "c" / "z.csv", kGoodCsv);
  try {
    LoadCampaign((root / "c" / "campaign.yaml").string(), {});
    ADD_FAILURE() << "a base property file outside the folder was read";
  } catch (const InputError& e) {
    ExpectContains(e.what(), "campaign.yaml:4: key 'tire.base_property_file': value '../base.tir': leads outside");
  }
}

TEST(Channels, WrongDimensionInHeader) {
  ExpectContains(Error(Campaign(kStatic), "fz[mm],fy[N],axle_height[mm]\n1,2,290\n"),
                 "z.csv:1: key 'fz': value 'mm': unit is a length, channel 'fz' needs a force");
}

TEST(Channels, EmptyAndMalformed) {
  ExpectContains(Error(Campaign(kStatic), ""), "z.csv: empty channel file");
  ExpectContains(Error(Campaign(kStatic), "fz[N],fy[N],axle_height[mm]\n"),
                 "z.csv: channel file has no data rows");
  ExpectContains(Error(Campaign(kStatic), "fz[N],fy[N],axle_height[mm]\n1,2\n"),
                 "z.csv:2: row has 2 values, the file declares 3 channels");
  ExpectContains(Error(Campaign(kStatic), "fz[N],fy[N],axle_height[mm]\n1,x,290\n"),
                 "z.csv:2: key 'fy': value 'x': not a number");
  ExpectContains(Error(Campaign(kStatic), "fz,fy[N],axle_height[mm]\n1,2,290\n"),
                 "key 'fz': column header must be name[unit]");
  ExpectContains(Error(Campaign(kStatic), "fz[N],fy[N]\n1,2\n"),
                 "key 'axle_height|deflection': required channel missing");
}

// Issue 18: inputs that are not regular files or exceed the size limit,
// a UTF-8 byte-order mark, spreadsheet dialects (';', tabs, decimal
// commas), and values that are long or binary: each an exit-1 message that
// names the real problem. Broken (the BOM kept) the first case reads
// "required channel missing" as before; (no separator check) the second
// reads "unknown unit".
TEST(Channels, MessagesThatNameTheRealProblem) {
  // A BOM before the header is harmless and accepted.
  EXPECT_EQ(Error(Campaign(kStatic), std::string("\xEF\xBB\xBF") + kGoodCsv), "");
  for (const auto& [csv, message] : {
           std::pair<const char*, const char*>{
               "fz[kN];fy[N];axle_height[mm]\n1,0;-20;290,5\n",
               "z.csv:1: this file uses ';' to separate its columns: mcswift reads ',' CSV with '.' decimals"},
           {"fz[kN]\tfy[N]\taxle_height[mm]\n1\t-20\t290\n", "z.csv:1: this file uses tabs to separate its columns"},
           {"fz[kN],fy[N],axle_height[mm]\n1,0,-20,290,5\n",
            "z.csv:2: row has 5 values, the file declares 3 channels (decimal commas? mcswift reads '.' decimals)"}})
    ExpectContains(Error(Campaign(kStatic), csv), message);
  // A 10-kB value is cut, a binary one escaped.
  const std::string long_value(10000, '7');
  const std::string m = Error(Campaign(kStatic), "fz[kN],fy[N],axle_height[mm]\n1," + long_value + "x,290\n");
  ExpectContains(m, "... (10001 bytes)");
  EXPECT_LT(m.size(), 400u) << m;
  const std::string b = Error(Campaign(kStatic), std::string("fz[kN],fy[N],axle_height[mm]\n1,\x01\x1b[31m\xff,290\n"));
  ExpectContains(b, "value '\\x01\\x1B[31m\\xFF'");
  // A data path that is a directory, and a FIFO (read, it would block).
  const auto dir = ScratchDir("not_files");
  WriteFile(dir / "campaign.yaml", Campaign("  - id: z15\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n"
                                            "    data: sub\n"));
  std::filesystem::create_directories(dir / "sub");
  const auto load = [&] {
    try {
      LoadCampaign((dir / "campaign.yaml").string(), {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ExpectContains(load(), "sub: channel file: is a directory, not a file");
  std::filesystem::remove(dir / "sub");
  ASSERT_EQ(::mkfifo((dir / "sub").c_str(), 0600), 0);
  ExpectContains(load(), "sub: channel file: is not a regular file (a FIFO, a device or a socket): not read");
  std::filesystem::remove(dir / "sub");
  // A device (the issue's /dev/zero grew to 4.2 GB): refused unread, once
  // the campaign is allowed outside its folder at all.
  WriteFile(dir / "campaign.yaml", Campaign("  - id: z15\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n"
                                            "    data: /dev/zero\n"));
  ReadOptions outside;
  outside.allow_outside_paths = true;
  try {
    LoadCampaign((dir / "campaign.yaml").string(), outside);
    ADD_FAILURE() << "/dev/zero was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: channel file: is not a regular file (a FIFO, a device or a socket): not read");
  }
  WriteFile(dir / "campaign.yaml", Campaign("  - id: z15\n    type: static_load\n    load_case: Z\n    camber: 15 deg\n"
                                            "    data: sub\n"));
  // Larger than the limit.
  std::string big = kGoodCsv;
  for (int i = 0; i < 40; ++i) big += "3.0,-60,280\n";
  WriteFile(dir / "sub", big);
  const std::uintmax_t before = Limits().max_file_bytes;
  Limits().max_file_bytes = 400;  // above the campaign's size, below the channel file's
  ExpectContains(load(), "sub: channel file: is " + std::to_string(big.size()) +
                             " bytes, more than the limit of 400 bytes (--max-input-mb raises it)");
  Limits().max_file_bytes = before;
  EXPECT_EQ(load(), "");
  // YAML nested 200 000 deep: named, before the parser recurses (it said "bad file").
  const std::string deep = Campaign(kStatic) + "extra: " + std::string(200000, '[') + std::string(200000, ']') + "\n";
  ExpectContains(Error(deep), "nested deeper than 64 levels: not a campaign");
  // Quotes and comments are not nesting.
  std::string quoted = Campaign(kStatic);
  quoted.replace(quoted.find("name: t"), 7, "name: '" + std::string(70, '[') + "' # " + std::string(70, '{'));
  EXPECT_EQ(Error(quoted), "");
}

TEST(Channels, BadRowsRejectedOrDropped) {
  const std::string csv = "fz[N],fy[N],axle_height[mm]\n100,-2,290\n200,NaN,289\n300,-6,-5\n400,-8,287\n";
  ExpectContains(Error(Campaign(kStatic), csv),
                 "z.csv:3: key 'fy': value 'NaN': not a finite number (use --drop-bad-rows");
  std::vector<std::string> warnings;
  ReadOptions drop;
  drop.drop_bad_rows = true;
  drop.warn = [&](const std::string& w) { warnings.push_back(w); };
  EXPECT_EQ(Error(Campaign(kStatic), csv, drop), "");
  ASSERT_EQ(warnings.size(), 2u);
  ExpectContains(warnings[0], "z.csv:3: key 'fy'");
  ExpectContains(warnings[1], "z.csv:4: key 'axle_height': value '-5': outside the physical range");
}

// C-axis forces are rotated to W axes by the experiment's camber (15 deg
// here): the wheel's (fyc, fzc) = (Fy cos g + Fz sin g, Fz cos g - Fy sin g)
// of a road-frame pair comes back as that pair. Fails if the rotation is
// left out, has the wrong sign, or the channels keep their C names.
TEST(Channels, WheelAxesAreRotatedToTheRoadsByTheCamber) {
  const double g = 15 * kDeg, fy = -40, fz = 1300;
  const double yc = fy * std::cos(g) + fz * std::sin(g), zc = fz * std::cos(g) - fy * std::sin(g);
  const auto dir = ScratchDir("cax");
  WriteFile(dir / "campaign.yaml", Campaign(kStatic));
  WriteFile(dir / "z.csv", "fzc[N],fyc[N],axle_height[mm],fxc[N]\n" + ShortestNumber(zc) + "," + ShortestNumber(yc) +
                               ",290,7\n");
  const data::Campaign c = LoadCampaign((dir / "campaign.yaml").string(), {});
  const ChannelTable& t = c.experiments.at(0).channels;
  EXPECT_EQ(t.names, (std::vector<std::string>{"fz", "fy", "axle_height", "fx"}));
  EXPECT_NEAR(t.Get("fy")[0], fy, 1e-9);
  EXPECT_NEAR(t.Get("fz")[0], fz, 1e-9);
  EXPECT_EQ(t.Get("fx")[0], 7.0);
  // At camber the pair rotates together: half of it is an error, and so is
  // a channel in both systems, and C axes where there is no camber.
  ExpectContains(Error(Campaign(kStatic), "fz[N],fyc[N],axle_height[mm]\n1300,-40,290\n"),
                 "z.csv: key 'fyc': a C-axis channel at camber 15 deg is rotated to W axes with its pair, and 'fzc' is "
                 "missing");
  ExpectContains(Error(Campaign(kStatic), "fz[N],fy[N],fyc[N],axle_height[mm]\n1300,-40,-40,290\n"),
                 "z.csv: key 'fyc': channel given in both W and C axes ('fy' and 'fyc'): keep one");
  ExpectContains(Error(Campaign("  - id: re\n    type: rolling_radius\n    data: z.csv\n"),
                       "fzc[N],camber[deg],re[mm]\n1300,10,290\n"),
                 "z.csv: key 'fzc': a C-axis channel needs the experiment's camber");
  // At camber 0 the two systems are one: the channels are only renamed.
  const std::string upright = "  - id: z0\n    type: static_load\n    load_case: Z\n    camber: 0 deg\n    data: z.csv\n";
  EXPECT_EQ(Error(Campaign(upright), "fz[N],fyc[N],axle_height[mm]\n1300,-40,290\n"), "");
}

TEST(Channels, FormatRoundTrips) {
  const std::vector<double> v{0.1234567890123456, 0.2990000000000001, 1.299};
  const std::string text = FormatChannelCsv({"axle_height", "fz"}, {"mm", "kN"}, {v, v});
  const auto dir = ScratchDir("rt");
  WriteFile(dir / "x.csv", text);
  const ChannelTable t = ReadChannelCsv((dir / "x.csv").string(), {});
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(t.Get("axle_height")[i], v[i], 1e-15 * std::abs(v[i]));
    EXPECT_NEAR(t.Get("fz")[i], v[i], 1e-15 * std::abs(v[i]));
  }
}

}  // namespace
}  // namespace mcswift::data
