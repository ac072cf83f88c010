// TYDEX 1.3 reader and writer: files written here in the styles rigs deliver
// (fixed columns, blank-separated, CRLF, factor and offsets, NOTAVAIL,
// unknown blocks and codes), the bad inputs of the issue, and the acceptance
// check that a .tdx campaign loads exactly the numbers of the same CSV one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "data/campaign.h"
#include "data/error.h"
#include "data/tydex.h"
#include "synth/synth.h"
#include "test_util.h"

namespace mcswift::data {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A fixed-column file as a rig's export writes it, with a channel in kN
// through factor and offset, a block mcswift does not know, and an unknown code.
const char* kRigFile =
    "**HEADER\n"
    "RELEASE   Release of TYDEX-Format       1.3\n"
    "MEASID    Measurement ID                FP-0815 static Z\n"
    "**COMMENTS\n"
    "Flatplank, camber 15 deg, load case Z\n"
    "\n"
    "**CONSTANTS\n"
    "NOMPRES   Nominal inflation pressure    kPa       250\n"
    "FNOMIN    Nominal load                  N         1300\n"
    "**MODELDEFINITION\n"
    "anything the rig wants to say\n"
    "**MEASURCHANNELS\n"
    "MEASNUMB  Measurement point number      -         1         0         0\n"
    "RUNTIME   Running time                  s         1         0         0\n"
    "FZW       Vertical force                kN        0.001     0.01      0\n"
    "FYW       Lateral force                 N         1         0         0\n"
    "LOADRAD   Loaded radius                 mm        1         0         0\n"
    "TEMPAIR   Air temperature               -         1         0         0\n"
    "INCLANGL  Inclination angle             deg       1         0         0\n"
    "**MEASURDATA\n"
    "1 0.0 1000 -5.5 295.5 21 15\n"
    "2 0.5 2000 -9.0 294.0 21 15\n"
    "3 1.0 3000 -12.5 292.5 21.5 15\n"
    "**END\n";

TEST(Tydex, ReadsFixedColumnsWithFactorAndOffset) {
  const TydexData d = ParseTydex(kRigFile, "rig.tdx", {});
  const ChannelTable& t = d.channels;
  ASSERT_EQ(t.rows(), 3u);
  // raw * factor + offset in kN, then to N: 1000 * 0.001 + 0.01 = 1.01 kN.
  EXPECT_DOUBLE_EQ(t.Get("fz")[0], 1010.0);
  EXPECT_DOUBLE_EQ(t.Get("fz")[2], 3010.0);
  EXPECT_DOUBLE_EQ(t.Get("fy")[1], -9.0);
  EXPECT_DOUBLE_EQ(t.Get("axle_height")[0], 0.2955);
  EXPECT_DOUBLE_EQ(t.Get("camber")[0], 15 * kDeg);
  EXPECT_DOUBLE_EQ(t.Get("t")[2], 1.0);
  EXPECT_TRUE(t.Has("tempair"));  // unknown code kept under its lower-case name
  EXPECT_EQ(t.lines[0], 21);      // file lines of the rows, for later messages
  ASSERT_EQ(d.constants.size(), 2u);
  EXPECT_EQ(d.constants[0].name, "NOMPRES");
  EXPECT_EQ(d.constants[0].unit, "kPa");
  EXPECT_EQ(d.constants[0].value, "250");
  EXPECT_EQ(d.header[1].value, "FP-0815 static Z");
  EXPECT_EQ(d.comments.front(), "Flatplank, camber 15 deg, load case Z");
}

TEST(Tydex, ReadsBlankSeparatedCrlfAndNotavail) {
  const std::string text =
      "**HEADER\r\nRELEASE 1.3\r\n**MEASURCHANNELS\r\n"
      "RUNTIME Running time s 1\r\n"
      "FZ Force normal N 1 0\r\n"
      "FY Lateral force channel 2 N 1 0 0\r\n"
      "MXW Overturning moment Nm 1 0 0\r\n"
      "**MEASURDATA\r\n"
      "0 500 1 NOTAVAIL\r\n"
      "1 600 2 NOTAVAIL\r\n";
  const ChannelTable t = ParseTydex(text, "free.tdx", {}).channels;
  // FZ, FY: the C axes' codes (the campaign rotates them to W); MXW all NOTAVAIL: absent.
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "fzc", "fyc"}));
  EXPECT_DOUBLE_EQ(t.Get("fzc")[1], 600.0);
  EXPECT_DOUBLE_EQ(t.Get("fyc")[1], 2.0);
}

// A file is streamed (two passes over its data block, past a byte-order
// mark), and must read exactly as its text in memory: rows, values, lines,
// the all-NOTAVAIL channel left out; the same error where there are no rows.
TEST(Tydex, AFileStreamedReadsAsItsText) {
  const std::string crlf =
      "**MEASURCHANNELS\r\nRUNTIME Running time s 1\r\nFZW Vertical force N 1 0\r\nMXW Moment Nm 1 0 0\r\n"
      "**MEASURDATA\r\n0 500 NOTAVAIL\r\n\r\n1 600 NOTAVAIL\r\n   \r\n2 650 NOTAVAIL";  // no last line end
  const std::string blocks_after = std::string(kRigFile) + "**COMMENTS\na block after the data\n";
  const auto dir = testing::ScratchDir("stream");
  int k = 0;
  for (const std::string& text : {std::string(kRigFile), crlf, crlf + "\r\n**END\r\n", blocks_after,
                                  std::string("**MEASURCHANNELS\nFZW Vertical force N 1 0 0\n**MEASURDATA")}) {
    const std::string file = (dir / ("f" + std::to_string(++k) + ".tdx")).string();
    testing::WriteFile(file, "\xEF\xBB\xBF" + text);
    std::string from_text, from_file;
    ChannelTable a, b;
    try {
      a = ParseTydex(text, file, {}).channels;
    } catch (const InputError& e) {
      from_text = e.what();
    }
    try {
      b = ReadTydex(file, {}).channels;
    } catch (const InputError& e) {
      from_file = e.what();
    }
    EXPECT_EQ(from_file, from_text) << text;
    EXPECT_EQ(b.names, a.names) << text;
    EXPECT_EQ(b.values, a.values) << text;
    EXPECT_EQ(b.lines, a.lines) << text;
    if (k == 2) {
      EXPECT_EQ(b.names, (std::vector<std::string>{"t", "fz"}));
      EXPECT_EQ(b.lines, (std::vector<int>{6, 8, 10}));
      EXPECT_DOUBLE_EQ(b.Get("fz").at(2), 650.0);
    }
    if (k == 4) {
      EXPECT_EQ(b.rows(), 3u);
    }
    if (k == 5) {
      EXPECT_NE(from_file.find("channel file has no data rows"), std::string::npos) << from_file;
    }
  }
}

TEST(Tydex, NotavailInAChannelWithDataIsABadRow) {
  const std::string text =
      "**MEASURCHANNELS\nRUNTIME Running time s 1 0 0\nFZW Vertical force N 1 0 0\n"
      "**MEASURDATA\n0 500\n1 NOTAVAIL\n2 700\n";
  try {
    ParseTydex(text, "gap.tdx", {});
    FAIL() << "NOTAVAIL in a channel with data must not be used silently";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gap.tdx:6: key 'fz': value 'NOTAVAIL'"), std::string::npos)
        << e.what();
  }
  std::vector<std::string> warnings;
  ReadOptions drop;
  drop.drop_bad_rows = true;
  drop.warn = [&](const std::string& w) { warnings.push_back(w); };
  const ChannelTable t = ParseTydex(text, "gap.tdx", drop).channels;
  EXPECT_EQ(t.Get("fz"), (std::vector<double>{500, 700}));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("gap.tdx:6"), std::string::npos);
}

void ExpectError(const std::string& text, const std::string& where) {
  try {
    ParseTydex(text, "bad.tdx", {});
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
  }
}

TEST(Tydex, BadInputNamesFileLineAndKey) {
  const std::string ch = "**MEASURCHANNELS\nRUNTIME Running time s 1 0 0\nFZW Vertical force N 1 0 0\n";
  ExpectError(ch + "**MEASURDATA\n0 500\n1 600 7\n", "bad.tdx:6: row has 3 values, **MEASURCHANNELS declares 2");
  ExpectError(ch + "**MEASURDATA\n0 5OO\n", "bad.tdx:5: key 'fz': value '5OO': not a number");
  ExpectError("**MEASURCHANNELS\nFZW Vertical force newtons 1 0 0\n**MEASURDATA\n1\n",
              "bad.tdx:2: key 'FZW'");
  ExpectError("**MEASURCHANNELS\nFZW Vertical force m 1 0 0\n**MEASURDATA\n1\n",
              "bad.tdx:2: key 'fz': value 'm': unit is a length");
  ExpectError(ch, "**MEASURDATA': block missing");
  ExpectError("**MEASURDATA\n1 2\n", "bad.tdx:1: key '**MEASURDATA': data block before **MEASURCHANNELS");
  ExpectError("RUNTIME 1\n" + ch, "bad.tdx:1:");
  ExpectError(ch + "**MEASURDATA\n0 1\n**END\n3 4\n", "bad.tdx:7: key '**END'");
  ExpectError("**MEASURCHANNELS\nFZW Vertical force N 0 0 0\n**MEASURDATA\n1\n",
              "conversion factor must be finite and non-zero");
}

// Found by fuzz_tydex: control blanks (\v, \f) on a line of their own.
TEST(Tydex, LinesOfControlBlanksAreBlank) {
  const std::string text = "**HEADER\n\v\n**MEASURCHANNELS\n\f\nFZW Vertical force N 1 0 0\n"
                           "**MEASURDATA\n\v\n500\n";
  EXPECT_EQ(ParseTydex(text, "cb.tdx", {}).channels.Get("fz"), std::vector<double>{500});
}

TEST(Tydex, WriterRoundTripsExactlyTheCsvValues) {
  const std::vector<std::string> names{"t", "fz", "fy", "mx", "axle_height", "camber"};
  const std::vector<std::string> units{"s", "N", "N", "Nm", "mm", "deg"};
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<double>> cols(names.size());
  for (int r = 0; r < 50; ++r) {
    cols[0].push_back(0.1 * r);
    cols[1].push_back(1300 + 400 * g(rng));
    cols[2].push_back(30 * g(rng));
    cols[3].push_back(2 * g(rng));
    cols[4].push_back(0.29 + 0.003 * g(rng));
    cols[5].push_back(0.3 * g(rng));
  }
  const auto dir = testing::ScratchDir("rt");
  testing::WriteFile(dir / "a.csv", FormatChannelCsv(names, units, cols));
  TydexMeta meta;
  meta.measid = "rt";
  meta.constants.push_back({"FNOMIN", "Nominal load", "N", "1300", 0});
  testing::WriteFile(dir / "a.TDX", FormatTydex(meta, names, units, cols));
  const ChannelTable csv = ReadChannelFile((dir / "a.csv").string(), {});
  const ChannelTable tdx = ReadChannelFile((dir / "a.TDX").string(), {});
  EXPECT_EQ(tdx.names, csv.names);
  EXPECT_EQ(tdx.values, csv.values);  // bit for bit
  const TydexData d = ReadTydex((dir / "a.TDX").string(), {});
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].value, "1300");
  EXPECT_EQ(d.header[0].value, "1.3");
}

TEST(Tydex, CodesMapBothWays) {
  for (const char* n : {"t", "x", "fx", "fy", "fz", "mx", "my", "mz", "axle_height", "deflection",
                        "position", "camber", "re", "speed", "slip_angle"}) {
    const std::string_view code = CodeForChannel(n);
    ASSERT_FALSE(code.empty()) << n;
    EXPECT_EQ(ChannelForCode(code), n);
  }
  EXPECT_EQ(ChannelForCode("fzw"), "fz");  // codes are case-insensitive
  EXPECT_EQ(ChannelForCode("FX"), "fxc");  // the C axes' codes (data::ToRoadAxes rotates them)
  EXPECT_EQ(ChannelForCode("fy"), "fyc");
  EXPECT_EQ(ChannelForCode("FYW"), "fy");
  EXPECT_TRUE(ChannelForCode("NOSUCH").empty());
}

TEST(Tydex, TdxCampaignLoadsTheSameNumbersAsCsv) {
  synth::Options o;
  o.seed = 11;
  o.experiments = {"static_load", "rolling_radius"};  // the types with channel files
  const Campaign csv = LoadCampaign(testing::WriteSynth(o, "csv"), {});
  o.format = synth::Format::tdx;
  const Campaign tdx = LoadCampaign(testing::WriteSynth(o, "tdx"), {});
  ASSERT_EQ(csv.experiments.size(), tdx.experiments.size());
  for (std::size_t i = 0; i < csv.experiments.size(); ++i) {
    EXPECT_NE(tdx.experiments[i].data_file.find(".tdx"), std::string::npos);
    EXPECT_EQ(tdx.experiments[i].channels.values, csv.experiments[i].channels.values)
        << csv.experiments[i].id;
  }
}

}  // namespace
}  // namespace mcswift::data
