// Footprint analysis against rendered prints with a known truth: scans in
// several styles, a photographed print with a checkerboard, pressure maps,
// and the bad images of the issue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "data/text.h"
#include "footprints/footprint.h"
#include "footprints/render.h"
#include "test_util.h"

namespace mcswift::footprints {
namespace {

// LoadImage's message, or "" when it loads.
std::string LoadError(const std::string& path) {
  try {
    LoadImage(path);
  } catch (const FootprintError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  double length_mm, width_mm, heading_deg, void_ratio, noise;
  bool colour, inverted;
};

// 0.1 mm/px: L and W within 0.5 mm, gross area within 1 %, across rotation
// (-15..15 deg), void ratios 0.2-0.4, noise, colour and inverted sheets.
TEST(Footprint, ScansRecoverLengthWidthAndArea) {
  const Case cases[] = {
      {86, 31, 0, 0.2, 0.03, false, false},   {117, 44, -15, 0.3, 0.05, false, false},
      {144, 56, 15, 0.4, 0.03, true, false},  {169, 66, 8, 0.25, 0.08, false, true},
      {130, 50, -6, 0.35, 0.04, true, true},
  };
  std::uint32_t seed = 100;
  for (const Case& c : cases) {
    PrintStyle s;
    s.length_m = c.length_mm * 1e-3;
    s.width_m = c.width_mm * 1e-3;
    s.heading_deg = c.heading_deg;
    s.void_ratio = c.void_ratio;
    s.noise = c.noise;
    s.colour = c.colour;
    s.inverted = c.inverted;
    s.seed = ++seed;
    const RenderedPrint r = RenderPrint(s);
    AnalysisOptions o;
    o.scale_m_per_px = s.scale_m_per_px;
    const Footprint f = AnalysePrint(r.image, o);
    SCOPED_TRACE(::testing::Message() << "L " << c.length_mm << " heading " << c.heading_deg);
    EXPECT_NEAR(f.length_m, s.length_m, 0.25e-3);
    EXPECT_NEAR(f.width_m, s.width_m, 0.25e-3);
    EXPECT_NEAR(f.gross_area_m2 / r.gross_area_m2, 1.0, 0.01);
    EXPECT_NEAR(f.net_area_m2 / r.net_area_m2, 1.0, 0.02);
    EXPECT_NEAR(f.void_ratio, 1 - r.net_area_m2 / r.gross_area_m2, 0.02);
    EXPECT_NEAR(f.heading_deg, c.heading_deg, 0.5);
    EXPECT_NEAR(f.a_m, 0.5 * f.length_m * std::sqrt(M_PI / 4), 1e-15);
    EXPECT_NEAR(f.centroid_offset_m, 0.0, 0.3e-3);  // the tread is symmetric
    EXPECT_EQ(f.reprojection_error_m, -1);
  }
}

TEST(Footprint, GivenHeadingIsUsed) {
  PrintStyle s;
  s.heading_deg = 10;
  const RenderedPrint r = RenderPrint(s);
  AnalysisOptions o;
  o.scale_m_per_px = s.scale_m_per_px;
  o.heading_deg = 10;
  const Footprint f = AnalysePrint(r.image, o);
  EXPECT_DOUBLE_EQ(f.heading_deg, 10);
  EXPECT_NEAR(f.length_m, s.length_m, 0.5e-3);
}

// A photographed print with a 9x6 checkerboard of 10 mm squares, seen with a
// perspective: within 1 mm after rectification, reprojection error reported.
TEST(Footprint, CheckerboardPhotoIsRectified) {
  PrintStyle s;
  s.length_m = 0.13;
  s.width_m = 0.05;
  s.heading_deg = 4;
  s.seed = 7;
  PhotoStyle ph;
  const RenderedPrint r = RenderPhoto(s, ph);
  AnalysisOptions o;
  o.board = Checkerboard{ph.cols, ph.rows, ph.square_m};
  const Footprint f = AnalysePrint(r.image, o);
  EXPECT_NEAR(f.length_m, s.length_m, 1e-3);
  EXPECT_NEAR(f.width_m, s.width_m, 1e-3);
  EXPECT_GE(f.reprojection_error_m, 0.0);
  EXPECT_LT(f.reprojection_error_m, 0.2e-3);
  EXPECT_DOUBLE_EQ(f.scale_m_per_px, o.rectified_scale_m_per_px);
}

std::string ErrorOf(const cv::Mat& image, const AnalysisOptions& o) {
  try {
    AnalysePrint(image, o);
  } catch (const FootprintError& e) {
    return e.what();
  }
  return "";
}

// Barrel distortion bends the board's rows: no homography fits them to 0.2 mm.
TEST(Footprint, DistortedPhotoIsRefused) {
  PrintStyle s;
  s.seed = 8;
  PhotoStyle ph;
  ph.tilt = 0.05;
  const RenderedPrint r = RenderPhoto(s, ph);
  cv::Mat mx(r.image.size(), CV_32F), my(r.image.size(), CV_32F);
  const double cx = r.image.cols / 2.0, cy = r.image.rows / 2.0, k = 0.08 / (cx * cx);
  for (int y = 0; y < r.image.rows; ++y)
    for (int x = 0; x < r.image.cols; ++x) {
      const double dx = x - cx, dy = y - cy, f = 1 + k * (dx * dx + dy * dy);
      mx.at<float>(y, x) = static_cast<float>(cx + dx * f);
      my.at<float>(y, x) = static_cast<float>(cy + dy * f);
    }
  cv::Mat bent;
  cv::remap(r.image, bent, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(235));
  AnalysisOptions o;
  o.board = Checkerboard{ph.cols, ph.rows, ph.square_m};
  EXPECT_NE(ErrorOf(bent, o).find("reprojection error"), std::string::npos) << ErrorOf(bent, o);
}

// Pressure maps at the default edge (half the mean pressure): within half a
// sensel for 2.54, 5.08 and 10 mm sensels at several headings, and the load
// check sum(p A) within 0.5 % of the load.
TEST(Footprint, PressureMapsWithinHalfASensel) {
  std::uint32_t seed = 40;
  for (double pitch : {2.54e-3, 5.08e-3, 10e-3})
    for (double heading : {0.0, 7.0, -13.0}) {
      PressureStyle ps;
      ps.pitch_m = pitch;
      ps.heading_deg = heading;
      ps.seed = ++seed;
      AnalysisOptions o;
      const RenderedPressure r = RenderPressure(ps, o.edge_fraction);
      const Footprint f = AnalysePressure(r.pressure_pa, pitch, o);
      SCOPED_TRACE(::testing::Message() << "pitch " << pitch << " heading " << heading);
      EXPECT_NEAR(f.length_m, r.length_m, pitch / 2);
      EXPECT_NEAR(f.width_m, r.width_m, pitch / 2);
      EXPECT_NEAR(f.load_n, ps.load_n, 0.005 * ps.load_n);
      EXPECT_DOUBLE_EQ(f.scale_m_per_px, pitch);
    }
}

TEST(Footprint, BadImagesGiveReasons) {
  AnalysisOptions o;
  o.scale_m_per_px = 1e-4;
  EXPECT_EQ(ErrorOf(cv::Mat(), o), "empty image");
  EXPECT_EQ(ErrorOf(cv::Mat(800, 600, CV_8UC1, cv::Scalar(230)), o), "no print found (no contrast)");

  PrintStyle s;
  s.seed = 3;
  const cv::Mat one = RenderPrint(s).image;
  cv::Mat two;
  cv::hconcat(one, one, two);
  EXPECT_EQ(ErrorOf(two, o), "2 separate prints found; one print per image");
  EXPECT_EQ(ErrorOf(one(cv::Rect(0, 0, one.cols / 2, one.rows)).clone(), o),
            "the print touches the image border");
  AnalysisOptions no_scale;
  EXPECT_EQ(ErrorOf(one, no_scale), "no scale given and no checkerboard to find it");
  AnalysisOptions wrong = o;
  wrong.scale_m_per_px = 1.5e-5;  // a print of 18 mm
  EXPECT_NE(ErrorOf(one, wrong).find("mm is implausible (20-400 mm): check the scale (0.0150 mm/px)"),
            std::string::npos) << ErrorOf(one, wrong);
  wrong.scale_m_per_px = 1e-3;  // ten times too coarse: the grooves no longer close
  EXPECT_NE(ErrorOf(one, wrong).find("pieces: tread grooves wider than the 8 mm closing, or a wrong scale (1.0000 mm/px)"),
            std::string::npos) << ErrorOf(one, wrong);
  AnalysisOptions board = o;
  board.board = Checkerboard{9, 6, 0.01};
  EXPECT_EQ(ErrorOf(one, board), "no 9x6 checkerboard found (and no scale given)");
}

// Files: PNG, JPEG, TIFF (8 and 16 bit) load; a 16-bit TIFF pressure map and
// a CSV grid give the same outline; unreadable files are reasons.
TEST(Footprint, LoadsImageFormatsAndPressureFiles) {
  const auto dir = testing::ScratchDir("files");
  PrintStyle s;
  s.seed = 5;
  s.colour = true;
  const cv::Mat img = RenderPrint(s).image;
  AnalysisOptions o;
  o.scale_m_per_px = s.scale_m_per_px;
  for (const char* ext : {".png", ".jpg", ".tif"}) {
    const std::string p = (dir / (std::string("print") + ext)).string();
    ASSERT_TRUE(cv::imwrite(p, img));
    const Footprint f = AnalysePrint(LoadImage(p), o);
    EXPECT_NEAR(f.length_m, s.length_m, 0.5e-3) << ext;
    EXPECT_NEAR(f.width_m, s.width_m, 0.5e-3) << ext;
  }
  PressureStyle ps;
  ps.seed = 6;
  AnalysisOptions po;
  const RenderedPressure r = RenderPressure(ps, po.edge_fraction);
  cv::Mat counts;  // one count = 10 Pa
  r.pressure_pa.convertTo(counts, CV_16U, 0.1);
  ASSERT_TRUE(cv::imwrite((dir / "map.tif").string(), counts));
  cv::Mat back = LoadImage((dir / "map.tif").string());
  ASSERT_EQ(back.depth(), CV_16U);
  back.convertTo(back, CV_64F, 10.0);
  const Footprint ft = AnalysePressure(back, ps.pitch_m, po);
  std::string csv;
  for (int y = 0; y < r.pressure_pa.rows; ++y) {
    for (int x = 0; x < r.pressure_pa.cols; ++x)
      csv += (x ? "," : "") + std::to_string(r.pressure_pa.at<double>(y, x));
    csv += "\n";
  }
  testing::WriteFile(dir / "map.csv", csv);
  const Footprint fc = AnalysePressure(LoadPressureCsv((dir / "map.csv").string()), ps.pitch_m, po);
  EXPECT_NEAR(ft.length_m, r.length_m, ps.pitch_m / 2);
  EXPECT_NEAR(fc.length_m, ft.length_m, 0.05e-3);
  EXPECT_NEAR(fc.width_m, ft.width_m, 0.05e-3);

  testing::WriteFile(dir / "empty.png", "");
  testing::WriteFile(dir / "text.png", "not an image");
  std::filesystem::create_directories(dir / "folder.png");
  for (const auto& [bad, message] :
       {std::pair<const char*, const char*>{"empty.png", "empty image file"},
        {"text.png", "not a PNG, JPEG, BMP or TIFF image (the formats mcswift reads)"},
        {"missing.png", "image: no such file"},
        {"folder.png", "image: is a directory, not a file"}})
    EXPECT_EQ(LoadError((dir / bad).string()), message) << bad;
  testing::WriteFile(dir / "ragged.csv", "1,2,3\n4,5\n");
  try {
    LoadPressureCsv((dir / "ragged.csv").string());
    ADD_FAILURE();
  } catch (const FootprintError& e) {
    EXPECT_EQ(std::string(e.what()), "line 2: 2 values, the first row has 3");
  }
}

// Issue 18: a truncated file is an error naming it, not a silently partial
// print (OpenCV decodes what there is of a JPEG cut at 20 000 bytes: the
// issue's print came out 26 mm wide instead of 44), for PNG, JPEG, TIFF
// and BMP alike; the pixel limit is read from the header before decoding.
// Broken (cv::imread without the structure checks) the JPEG and TIFF
// cases load and the test fails on them.
TEST(Footprint, TruncatedAndOversizedImagesAreRefused) {
  const auto dir = testing::ScratchDir("truncated");
  PrintStyle s;
  s.seed = 5;
  const cv::Mat img = RenderPrint(s).image;
  for (const auto& [ext, message] : {std::pair<const char*, const char*>{".jpg", "truncated JPEG"},
                                     {".png", "truncated PNG"},
                                     {".bmp", "truncated BMP"},
                                     {".tif", ""}}) {
    const std::string whole = (dir / (std::string("whole") + ext)).string();
    ASSERT_TRUE(cv::imwrite(whole, img));
    EXPECT_EQ(LoadError(whole), "") << ext;  // loads whole
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = (dir / (std::string("cut") + ext)).string();
    testing::WriteFile(cut, bytes.substr(0, bytes.size() * 2 / 3));
    const std::string e = LoadError(cut);
    EXPECT_FALSE(e.empty()) << ext << ": a truncated file loaded";
    if (*message) {
      EXPECT_EQ(e.rfind(message, 0), 0u) << ext << ": " << e;
    }
  }
  // The case: a JPEG cut at 20 000 bytes.
  const std::string jpg = (dir / "whole.jpg").string();
  std::ifstream in(jpg, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 20000u);
  testing::WriteFile(dir / "head.jpg", bytes.substr(0, 20000));
  EXPECT_EQ(LoadError((dir / "head.jpg").string()), "truncated JPEG (its data end before the end-of-image marker)");
  // The pixel limit, from the header: no decode of the whole.
  const std::uintmax_t before = data::Limits().max_image_pixels;
  data::Limits().max_image_pixels = 1000;
  char mpx[32];
  std::snprintf(mpx, sizeof mpx, "%.1f", 1e-6 * static_cast<double>(img.total()));
  for (const char* ext : {".jpg", ".png", ".bmp", ".tif"})
    EXPECT_EQ(LoadError((dir / (std::string("whole") + ext)).string()),
              "the image has " + std::string(mpx) + " Mpx, more than the limit of 0.0 Mpx (--max-image-mpixels raises it)")
        << ext;
  data::Limits().max_image_pixels = before;
  // Formats other than the four are refused before any decoder sees them.
  // Found by fuzz_image: these 129 bytes went from cv::imdecode to GDCM,
  // whose reader asserted and aborted the process.
  const std::vector<unsigned char> dicom_like = [] {
    std::vector<unsigned char> b = {0xFF, 0x4F, 0xFF, 0x51, 0xFF, 0xD8, 0xFF, 0xCA, 0x00};
    b.insert(b.end(), 88, 0x1F);
    for (char c : std::string("<Capabilities")) b.push_back(static_cast<unsigned char>(c));
    for (unsigned char c : std::initializer_list<unsigned char>{0x1F, 0x1F, 0x1F, 0x05, 0x1A, 0xFF, 0xFF, 0xFF, 0xCC, 0x00, 0xEC, 0xFB})  // then "DICM"
      b.push_back(c);
    for (char c : std::string("DICM")) b.push_back(static_cast<unsigned char>(c));
    for (unsigned char c : std::initializer_list<unsigned char>{0x02, 0xFF, 0x00}) b.push_back(c);
    return b;
  }();
  const std::string not_ours = "not a PNG, JPEG, BMP or TIFF image (the formats mcswift reads)";
  try {
    (void)DecodeImage(dicom_like);
    ADD_FAILURE() << "decoded";
  } catch (const FootprintError& e) {
    EXPECT_EQ(std::string(e.what()), not_ours);
  }
  ASSERT_TRUE(cv::imwrite((dir / "whole.pgm").string(), img));
  EXPECT_EQ(LoadError((dir / "whole.pgm").string()), not_ours);
}

// A faded rim: paint thinning to 30 % of the full ink within 2.5 mm of the
// edge, as the contact pressure does, and four paint drops of 1-3 mm (or
// two blobs of 5-15 mm) 1.5-3 mm beside each print. The edge is the rim's
// end, not Otsu's level between the paper and the tread's core, which left
// 1.6-2.0 mm of every length and width out (the code before EdgeRule,
// checked); a drop the groove closing joins to the print is not print
// (without the opening of the patch every one of these six fails, scan 0
// by 9.6 mm; with an opening of 1.5 closings whatever the print's width,
// scan 3's blob is taken as print; both checked). Planted in renderer scans
// at 0.1 mm/px; the budget is the sharp scans' 0.25 mm.
TEST(Footprint, FadedRimIsFollowedAndPaintDropsAreNotPrint) {
  for (int i = 0; i < 6; ++i) {
    PrintStyle s;
    s.length_m = 0.09 + 0.015 * i;
    s.width_m = 0.4 * s.length_m;
    s.heading_deg = -12 + 5 * i;
    s.rim_m = 2.5e-3;
    s.rim_ink = 0.3;
    s.drops = 4;
    if (i % 2) s.drop_size_m = 15e-3, s.drops = 2;  // blobs of 5-15 mm
    s.colour = i % 3 == 1;
    s.inverted = i % 3 == 2;
    s.seed = 300 + i;
    const RenderedPrint r = RenderPrint(s);
    AnalysisOptions o;
    o.scale_m_per_px = s.scale_m_per_px;
    const Footprint f = AnalysePrint(r.image, o);
    EXPECT_NEAR(f.length_m, s.length_m, 0.25e-3) << "scan " << i;
    EXPECT_NEAR(f.width_m, s.width_m, 0.25e-3) << "scan " << i;
  }
}

}  // namespace
}  // namespace mcswift::footprints
