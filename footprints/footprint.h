// Footprint analysis: pure functions from an image (and its scale) to the
// contact-patch dimensions of MODEL.md section 5. No globals, no files
// except in the two loaders at the end.
//
// Paint/ink prints: grey conversion, polarity from the sheet's border
// (dark print on light paper or inverted), background flattening by a
// quadratic surface fitted to the paper, Otsu threshold, a closing wider than
// the grooves (on a reduced image, for speed) to find the patch as one
// component, its convex hull at full resolution as the gross outline, the ink
// inside it as the net area. Lengths are measured in the rolling direction
// (given, or the principal axis of the gross outline) with sub-pixel edges
// where the normalised image crosses the threshold.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "footprints/measures.h"

namespace mcswift::footprints {

// Why an image gave no footprint. The message is the reason only; callers
// add the file name.
class FootprintError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkerboard {
  int cols = 0, rows = 0;  // inner corners
  double square_m = 0;
};

struct AnalysisOptions {
  double scale_m_per_px = 0;  // 0: from the checkerboard (which must be given)
  std::optional<Checkerboard> board;
  std::optional<double> heading_deg;  // rolling direction in the image; else estimated
  double groove_m = 8e-3;             // closing diameter: wider than the tread grooves
  double rectified_scale_m_per_px = 1e-4;  // photographed prints are rectified to this
  double max_reprojection_m = 0.2e-3;      // refuse a checkerboard fit worse than this
  // Pressure maps: the edge is the iso-line at this fraction of the mean
  // contact pressure. At one half it lies where the field is smooth, and the
  // bilinear interpolation of the sensels finds it within half a sensel; at
  // low fractions on a steep edge the sensel average moves it outward by up
  // to most of a sensel (docs/footprints.md has the measured figures).
  double edge_fraction = 0.5;
  bool debug_image = false;
};

// The measures (footprints/measures.h) and, when asked, the outline image.
struct Footprint : PrintMeasures {
  cv::Mat debug;  // BGR: outline, axes, dimensions (when asked)
};

// An image as the bytes of a PNG file (for reports and --debug outlines).
std::string EncodePng(const cv::Mat& image);

// Throws FootprintError for an empty image, no print, several prints, a
// print touching the border, no scale, a failed or inaccurate checkerboard,
// or an implausible size (2a outside 20-400 mm).
Footprint AnalysePrint(const cv::Mat& image, const AnalysisOptions& options);

// A pressure map in Pa (any single-channel type; converted to double) with
// the sensel pitch in m. The edge is the iso-line at
// options.edge_fraction times the mean contact pressure.
Footprint AnalysePressure(const cv::Mat& pressure_pa, double pitch_m, const AnalysisOptions& options);

// Loaders: a PNG, JPEG, BMP or TIFF image (8 or 16 bit; other formats are
// refused before any decoder sees them),
// and a pressure grid as CSV (one row of numbers per sensel row). Throw
// FootprintError for an unreadable or empty file, one that is not a regular
// file or is larger than data::Limits(), an image of more pixels than its
// limit (read from the header before decoding where the format has one),
// and a truncated or corrupt PNG, JPEG, BMP or TIFF (OpenCV decodes what
// there is of a truncated JPEG and says nothing).
// With `grey`, a colour image is decoded straight to one channel (faster,
// and all a print's analysis uses; DecodeWithOpenCv).
cv::Mat LoadImage(const std::string& path, bool grey = false);
// The same checks and decoding on an image's bytes in memory.
cv::Mat DecodeImage(const std::vector<unsigned char>& bytes, bool grey = false);
cv::Mat LoadPressureCsv(const std::string& path);

// A footprint by its file, as campaigns and `mcswift footprint` give it:
// with pitch_m > 0 a pressure map (a .csv grid, any case of the extension,
// or an image), each value times pressure_scale Pa; else a print.
Footprint AnalyseFile(const std::string& path, const AnalysisOptions& options, double pitch_m = 0,
                      double pressure_scale = 1);

}  // namespace mcswift::footprints
