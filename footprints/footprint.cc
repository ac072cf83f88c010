#include "footprints/footprint.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "data/text.h"
#include "footprints/codec.h"

namespace mcswift::footprints {

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kRootQuarterPi = std::sqrt(kPi / 4);

std::string Mm(double m, int digits = 1) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << m * 1e3;
  return o.str();
}

// Single channel at the image's own depth, and in *to_255 the factor that
// takes it to 0..255 (1 for 8 bit, 1/257 for 16 bit). The whole image is
// not converted to float: the reduced copy and the patch's box are (a
// float copy of an A4 scan is 25 MB written for nothing).
cv::Mat OneChannel(const cv::Mat& image, double* to_255) {
  cv::Mat g = image;
  if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, g, cv::COLOR_BGRA2GRAY);
  else if (image.channels() != 1) throw FootprintError("unsupported number of image channels");
  *to_255 = g.depth() == CV_16U ? 1.0 / 257 : 1.0;
  return g;
}

cv::Mat ToFloat(const cv::Mat& g, double to_255) {
  cv::Mat f;
  g.convertTo(f, CV_32F, to_255);
  return f;
}

float Median(std::vector<float> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Paint thinner than this fraction of the way from the paper to the print's
// full ink is not looked for as print (AnalysePrint).
constexpr double kLowFraction = 0.1;
// How far beyond Otsu's outline a faded rim is followed.
constexpr double kRimReach_m = 10e-3;

cv::Mat Disc(int d) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(d, d)); }

// Median of a float image under a mask (0 for an empty mask).
double MedianUnder(const cv::Mat& img, const cv::Mat& mask) {
  std::vector<float> v;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (mask.at<uchar>(y, x)) v.push_back(img.at<float>(y, x));
  return Median(std::move(v));
}

// The 8-bit mask of the labels (CV_32S) whose `keep` is 255.
cv::Mat Relabel(const cv::Mat& labels, const std::vector<uchar>& keep) {
  cv::Mat out(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* m = out.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x) m[x] = keep[static_cast<std::size_t>(l[x])];
  }
  return out;
}

// The components of `mask` that meet `seed` (both 8-bit, 0/255).
cv::Mat ComponentsMeeting(const cv::Mat& mask, const cv::Mat& seed) {
  cv::Mat labels;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<uchar> keep(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (seed.at<uchar>(y, x)) keep[static_cast<std::size_t>(labels.at<int>(y, x))] = 255;
  keep[0] = 0;
  return Relabel(labels, keep);
}

// The pieces of `ink` of at least `min_piece` pixels that lie at least half
// in `selected` (all 8-bit masks of one size).
cv::Mat PiecesMostlyIn(const cv::Mat& ink, const cv::Mat& selected, double min_piece) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
  std::vector<int> in_selected(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* m = selected.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (m[x]) ++in_selected[static_cast<std::size_t>(l[x])];
  }
  std::vector<uchar> keep(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    keep[static_cast<std::size_t>(i)] = area >= min_piece && 2 * in_selected[static_cast<std::size_t>(i)] >= area ? 255 : 0;
  }
  return Relabel(labels, keep);
}

// `patch` (8-bit, a closing of k px wide) opened by 1.5 closings or 0.4 of
// the patch's width, whichever is wider, and under half the width: a drop
// or blob the closing joined to the print is a bump narrower than that, and
// goes. The width is 4 sqrt of the smaller eigenvalue of the second moments
// (exact for an ellipse). An opening that takes more than half the patch
// (an odd shape) is not used.
cv::Mat OpenedPatch(const cv::Mat& patch, int k) {
  const cv::Moments pm = cv::moments(patch, true);
  const double mu20 = pm.mu20 / pm.m00, mu02 = pm.mu02 / pm.m00, mu11 = pm.mu11 / pm.m00;
  const double lmin = 0.5 * (mu20 + mu02) - std::sqrt(0.25 * (mu20 - mu02) * (mu20 - mu02) + mu11 * mu11);
  const double width = 4 * std::sqrt(std::max(lmin, 0.0));
  const int d = std::max(3, std::min(static_cast<int>(std::max(1.5 * k, 0.4 * width)), static_cast<int>(0.5 * width) - 1) | 1);
  cv::Mat opened;
  cv::morphologyEx(patch, opened, cv::MORPH_OPEN, Disc(d));
  if (cv::countNonZero(opened) < cv::countNonZero(patch) / 2) return patch.clone();
  return opened;
}

// The patch at the low level (n_reduced above `low`): that mask with the
// specks of paint on the paper (a reduced pixel or two) opened off by 3 x 3,
// which keeps a rim along the print, closed by k like the Otsu patch, and
// its components that meet the Otsu `patch`.
cv::Mat LowPatch(const cv::Mat& n_reduced, double low, const cv::Mat& patch, int k) {
  cv::Mat m;
  cv::compare(n_reduced, low, m, cv::CMP_GT);
  cv::morphologyEx(m, m, cv::MORPH_OPEN, cv::Mat::ones(3, 3, CV_8U));
  cv::morphologyEx(m, m, cv::MORPH_CLOSE, Disc(k));
  cv::bitwise_or(m, patch, m);
  return ComponentsMeeting(m, patch);
}

// The low level at full resolution: a tenth of the way from the paper to
// the print's `core` ink and six times the smoothed paper's spread above
// the paper, measured (every second pixel) where `near_patch` is 0; the
// reduced copy's `fallback` when the box holds too little paper.
double LowLevel(const cv::Mat& smooth, const cv::Mat& near_patch, double core, double fallback) {
  std::vector<float> paper;
  for (int y = 0; y < smooth.rows; y += 2)
    for (int x = 0; x < smooth.cols; x += 2)
      if (!near_patch.at<uchar>(y, x)) paper.push_back(smooth.at<float>(y, x));
  if (paper.size() < 200) return fallback;
  const double med = Median(paper);
  for (float& v : paper) v = std::abs(v - static_cast<float>(med));
  const double spread = 1.4826 * Median(paper);
  return std::max(med + kLowFraction * (core - med), med + 6 * spread);
}

// Median of the image's outer strip: the sheet.
float BorderMedian(const cv::Mat& g) {
  std::vector<float> v;
  const int m = std::max(2, std::min(g.rows, g.cols) / 50);
  for (int y = 0; y < g.rows; y += 2)
    for (int x = 0; x < g.cols; x += 2)
      if (y < m || x < m || y >= g.rows - m || x >= g.cols - m) v.push_back(g.at<float>(y, x));
  return Median(std::move(v));
}

// The sheet's brightness: a quadratic surface in full-resolution pixel
// coordinates, fitted to the paper (above Otsu's threshold) of a reduced
// copy, so that a lighting gradient does not move the threshold across the
// sheet.
struct Background {
  double c[6] = {};
  double inv_w = 1, inv_h = 1;  // normalisation of x and y
  double At(double x, double y) const {
    const double X = x * inv_w, Y = y * inv_h;
    return std::max(1.0, c[0] + c[1] * X + c[2] * Y + c[3] * X * X + c[4] * X * Y + c[5] * Y * Y);
  }
};

// `reduced` is the grey image reduced by `r` (a reduced pixel covers r x r
// full pixels).
Background FitBackground(const cv::Mat& reduced, int r, cv::Size full) {
  cv::Mat r8;
  reduced.convertTo(r8, CV_8U);
  cv::Mat paper;
  cv::threshold(r8, paper, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  Background bg;
  bg.inv_w = 1.0 / full.width;
  bg.inv_h = 1.0 / full.height;
  cv::Matx66d A = cv::Matx66d::zeros();
  cv::Vec6d b;
  const int step = std::max(1, std::max(reduced.rows, reduced.cols) / 400);
  for (int y = 0; y < reduced.rows; y += step)
    for (int x = 0; x < reduced.cols; x += step) {
      if (!paper.at<uchar>(y, x)) continue;
      const double X = ((x + 0.5) * r - 0.5) * bg.inv_w, Y = ((y + 0.5) * r - 0.5) * bg.inv_h;
      const double t[6] = {1, X, Y, X * X, X * Y, Y * Y};
      for (int i = 0; i < 6; ++i) {
        for (int j = 0; j < 6; ++j) A(i, j) += t[i] * t[j];
        b[i] += t[i] * reduced.at<float>(y, x);
      }
    }
  cv::Vec6d c;
  if (!cv::solve(A, b, c, cv::DECOMP_SVD)) throw FootprintError("no paper background found");
  for (int i = 0; i < 6; ++i) bg.c[i] = c[i];
  return bg;
}

// Ink measure n = 1 - g / background: ~0 on paper, towards 1 in ink, for a
// grey image whose pixel (0, 0) is full-resolution pixel `origin` and whose
// pixels each cover `r` x `r` full pixels.
cv::Mat InkMeasure(const cv::Mat& grey, const Background& bg, cv::Point origin, int r) {
  cv::Mat n(grey.size(), CV_32F);
  for (int y = 0; y < grey.rows; ++y) {
    const float* g = grey.ptr<float>(y);
    float* o = n.ptr<float>(y);
    const double fy = origin.y + (y + 0.5) * r - 0.5;
    for (int x = 0; x < grey.cols; ++x)
      o[x] = static_cast<float>(1.0 - g[x] / bg.At(origin.x + (x + 0.5) * r - 0.5, fy));
  }
  return n;
}

// Otsu's level on an ink measure (0..1) and the binary mask above it.
double OtsuLevel(const cv::Mat& n, cv::Mat* mask) {
  cv::Mat n8;
  n.convertTo(n8, CV_8U, 255.0);
  return cv::threshold(n8, *mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU) / 255.0;
}

// Mean of img along a short segment across the edge, at offset t (px) from
// p along d: the average of five parallel profiles one pixel apart; NaN
// off the image (an ink measure is negative on paper brighter than the fit).
double Profile(const cv::Mat& img, cv::Point2d p, cv::Point2d d, double t) {
  const cv::Point2d q(-d.y, d.x);
  double acc = 0;
  int n = 0;
  for (int k = -2; k <= 2; ++k) {
    const cv::Point2d s = p + d * t + q * k;
    const int x0 = static_cast<int>(std::floor(s.x)), y0 = static_cast<int>(std::floor(s.y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) continue;
    const double fx = s.x - x0, fy = s.y - y0;
    acc += (1 - fy) * ((1 - fx) * img.at<float>(y0, x0) + fx * img.at<float>(y0, x0 + 1)) +
           fy * ((1 - fx) * img.at<float>(y0 + 1, x0) + fx * img.at<float>(y0 + 1, x0 + 1));
    ++n;
  }
  return n ? acc / n : std::numeric_limits<double>::quiet_NaN();
}

// The first fall of the profile below `level` going outward from `from`
// to `to` in steps of `step`, interpolated; `prev` is the value taken for
// the start. NaN when the profile leaves the image or does not fall.
double FirstFall(const cv::Mat& img, cv::Point2d p, cv::Point2d d, double level, double from, double to, double step,
                 double prev) {
  for (double t = from + step; t <= to; t += step) {
    const double v = Profile(img, p, d, t);
    if (std::isnan(v) || std::isnan(prev)) break;
    if (prev >= level && v < level) return t - step + step * (prev - level) / (prev - v);
    prev = v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// Sub-pixel edge: the outermost crossing of `level`, going outward from the
// extreme pixel centre p along d, within 3 px; 0.5 (the pixel's own edge)
// when the profile does not cross cleanly.
double EdgeOffset(const cv::Mat& img, cv::Point2d p, cv::Point2d d, double level) {
  const double t = FirstFall(img, p, d, level, -1.0, 3.0, 0.05, Profile(img, p, d, -1.0));
  return std::isnan(t) ? 0.5 : t;
}

// How an edge is located on a profile across it.
struct EdgeRule {
  double level = 0;  // the crossing sought (a fixed level), or the level that finds the step
  // > 0: the edge is where the profile falls to half the step's height,
  // read `inner_px` inside the crossing of `level` (StepEdge): the middle of
  // the last step down to the paper, whatever the ink's strength there (a
  // faded rim ends in a lower step than the full ink of the tread's core).
  double inner_px = 0;
  double reach_px = 3;    // how far beyond the outline's extreme the low level is sought
  double lateral_px = 5;  // spacing of the seven profiles along the edge (EdgeOffset)
};

double StepEdge(const cv::Mat& img, cv::Point2d p, cv::Point2d d, const EdgeRule& rule) {
  // The first fall below the low level going outward from the outline's
  // extreme, up to `reach_px` beyond it: the end of a faded rim that Otsu's
  // class left out, or just past a sharp edge.
  const double t0 = FirstFall(img, p, d, rule.level, -1.0, rule.reach_px, 0.1, Profile(img, p, d, -1.0));
  if (std::isnan(t0)) return EdgeOffset(img, p, d, rule.level);
  // The step's height: the profile inner_px inside the fall, less half
  // of its rise over the next inner_px inward (a fade still rising there
  // would put the half-height crossing inside the step; on a flat inside
  // nothing changes), by at most a third: paint texture or a groove deeper
  // in is not a fade.
  const double inner = Profile(img, p, d, t0 - rule.inner_px), deeper = Profile(img, p, d, t0 - 2 * rule.inner_px);
  const double height =
      std::isnan(deeper) || !(deeper > inner) ? inner : std::max(inner - 0.5 * (deeper - inner), inner * 2 / 3);
  if (!(height > rule.level)) return t0;
  const double edge = FirstFall(img, p, d, 0.5 * height, t0 - rule.inner_px, t0 + 1.0, 0.05, height);
  return std::isnan(edge) ? t0 : edge;
}

// The step edge (StepEdge) at seven places along the edge, `lateral_px`
// apart, and the third outermost of them: a paint dot on the paper just
// beyond the edge moves one or two neighbours outward; a groove opening
// onto the edge, or a hole in the paint, moves up to four inward. On a tip
// of radius R the profiles beside the apex lie s^2 / 2R inside it (0.01 mm
// at s = 0.5 mm and R = 10 mm).
double EdgeOffset(const cv::Mat& img, cv::Point2d p, cv::Point2d d, const EdgeRule& rule) {
  if (!(rule.inner_px > 0)) return EdgeOffset(img, p, d, rule.level);
  const cv::Point2d q(-d.y, d.x);
  double e[7];
  for (int k = -3; k <= 3; ++k) e[k + 3] = StepEdge(img, p + q * (k * rule.lateral_px), d, rule);
  std::sort(e, e + 7);
  return e[4];
}

std::string ImplausibleSize(double two_a_m, double scale) {
  return "2a = " + Mm(two_a_m) + " mm is implausible (20-400 mm): check the scale (" +
         Mm(scale, 4) + " mm/px)";
}

// Dimensions of the gross outline `hull` (px) measured on `img` (the ink
// measure or the pressure) at threshold `level`.
void Measure(const std::vector<cv::Point>& hull, const cv::Mat& img, const EdgeRule& rule,
             const std::optional<double>& heading_deg, double scale, Footprint* out) {
  const cv::Moments m = cv::moments(hull);
  if (m.m00 <= 0) throw FootprintError("no print found (degenerate outline)");
  double theta;
  if (heading_deg) {
    theta = *heading_deg * kPi / 180;
  } else {
    theta = 0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02);  // principal (long) axis
  }
  // Fold to (-90, 90] degrees: a direction, not a sense.
  while (theta <= -kPi / 2) theta += kPi;
  while (theta > kPi / 2) theta -= kPi;
  const cv::Point2d eu(std::cos(theta), std::sin(theta)), ev(-std::sin(theta), std::cos(theta));
  const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  cv::Point2d pumin, pumax, pvmin, pvmax;
  for (const cv::Point& p : hull) {
    const cv::Point2d d = cv::Point2d(p) - c;
    const double u = d.dot(eu), v = d.dot(ev);
    if (u < umin) umin = u, pumin = p;
    if (u > umax) umax = u, pumax = p;
    if (v < vmin) vmin = v, pvmin = p;
    if (v > vmax) vmax = v, pvmax = p;
  }
  const double e[4] = {EdgeOffset(img, pumax, eu, rule), EdgeOffset(img, pumin, -eu, rule),
                       EdgeOffset(img, pvmax, ev, rule), EdgeOffset(img, pvmin, -ev, rule)};
  const double L = umax - umin + e[0] + e[1];
  const double W = vmax - vmin + e[2] + e[3];
  out->length_m = L * scale;
  out->width_m = W * scale;
  out->a_m = 0.5 * out->length_m * kRootQuarterPi;
  out->b_m = 0.5 * out->width_m * kRootQuarterPi;
  out->heading_deg = theta * 180 / kPi;
  out->scale_m_per_px = scale;
  // Hull through pixel centres, grown by the mean edge offset g of the four
  // extremes (half a pixel for a clean threshold): A + P g + pi g^2.
  const double g = 0.25 * (e[0] + e[1] + e[2] + e[3]);
  out->gross_area_m2 = (cv::contourArea(hull) + g * cv::arcLength(hull, true) + (g > 0 ? kPi * g * g : 0.0)) * scale * scale;
  if (2 * out->a_m < 20e-3 || 2 * out->a_m > 400e-3) throw FootprintError(ImplausibleSize(2 * out->a_m, scale));
}

// The patch as one component of `mask` (8-bit, 0/255, `scale` m per px):
// the largest component, refusing an implausible size, several prints, a
// print that falls apart, and a print touching the border.
cv::Mat LargestComponent(const cv::Mat& mask, double cell_m, double scale, double min_area_px,
                         double closing_px, const std::string& closing) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (!best || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  if (!best || stats.at<int>(best, cv::CC_STAT_AREA) < min_area_px) throw FootprintError("no print found");
  const cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                     stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  // A first size check on the bounding box: a wrong scale is the likeliest
  // cause of everything below, so it is named first.
  const double two_a = std::max(box.width, box.height) * cell_m * kRootQuarterPi;
  if (two_a < 20e-3 || two_a > 400e-3) throw FootprintError(ImplausibleSize(two_a, scale));
  // Other large components: pieces of this print when a chain of gaps of
  // at most a few closings joins them to it (the grooves did not close),
  // else separate prints.
  std::vector<int> big;
  for (int i = 1; i < n; ++i)
    if (i != best && stats.at<int>(i, cv::CC_STAT_AREA) > 0.2 * stats.at<int>(best, cv::CC_STAT_AREA))
      big.push_back(i);
  int apart = 0, pieces = 0;
  if (!big.empty()) {
    cv::Mat grown, clusters;
    const int d = 2 * static_cast<int>(std::ceil(2 * closing_px)) + 1;  // bridges gaps of 4 closings
    cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(d, d)));
    cv::connectedComponents(grown, clusters, 8, CV_32S);
    std::vector<int> cluster_of(static_cast<std::size_t>(n), -1);
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x) cluster_of[static_cast<std::size_t>(labels.at<int>(y, x))] = clusters.at<int>(y, x);
    for (int i : big) (cluster_of[static_cast<std::size_t>(i)] == cluster_of[static_cast<std::size_t>(best)] ? pieces : apart) += 1;
  }
  if (apart) throw FootprintError(std::to_string(apart + 1) + " separate prints found; one print per image");
  if (pieces)
    throw FootprintError("the print falls apart into " + std::to_string(pieces + 1) +
                         " pieces: tread grooves wider than the " + closing +
                         " closing, or a wrong scale (" + Mm(scale, 4) + " mm/px)");
  if (box.x == 0 || box.y == 0 || box.x + box.width >= mask.cols || box.y + box.height >= mask.rows)
    throw FootprintError("the print touches the image border");
  cv::Mat out;
  cv::compare(labels, best, out, cv::CMP_EQ);
  return out;
}

std::vector<cv::Point> HullOf(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  std::vector<cv::Point> hull;
  if (all.size() >= 3) cv::convexHull(all, hull);
  if (hull.size() < 3) throw FootprintError("no print found");
  return hull;
}

void CentroidOffset(const cv::Mat& weights, const Footprint& f, const std::vector<cv::Point>& hull,
                    Footprint* out) {
  const cv::Moments w = cv::moments(weights, false);
  const cv::Moments g = cv::moments(hull);
  if (w.m00 <= 0) return;
  const double th = f.heading_deg * kPi / 180;
  const cv::Point2d ev(-std::sin(th), std::cos(th));
  // Middle of the width: the centre of the lateral extents.
  double vmin = 1e300, vmax = -1e300;
  const cv::Point2d gc(g.m10 / g.m00, g.m01 / g.m00);
  for (const cv::Point& p : hull) {
    const double v = (cv::Point2d(p) - gc).dot(ev);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  const cv::Point2d wc(w.m10 / w.m00, w.m01 / w.m00);
  out->centroid_offset_m = ((wc - gc).dot(ev) - 0.5 * (vmin + vmax)) * f.scale_m_per_px;
}

cv::Mat DebugImage(const cv::Mat& grey, const std::vector<cv::Point>& hull, const Footprint& f) {
  cv::Mat g8, bgr;
  grey.convertTo(g8, CV_8U);
  cv::cvtColor(g8, bgr, cv::COLOR_GRAY2BGR);
  const int t = std::max(1, std::max(bgr.cols, bgr.rows) / 600);
  cv::polylines(bgr, hull, true, cv::Scalar(0, 180, 0), t, cv::LINE_AA);
  const cv::Moments m = cv::moments(hull);
  const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
  const double th = f.heading_deg * kPi / 180, s = f.scale_m_per_px;
  const cv::Point2d eu(std::cos(th), std::sin(th)), ev(-std::sin(th), std::cos(th));
  cv::line(bgr, c - eu * (0.5 * f.length_m / s), c + eu * (0.5 * f.length_m / s), cv::Scalar(0, 0, 220), t, cv::LINE_AA);
  cv::line(bgr, c - ev * (0.5 * f.width_m / s), c + ev * (0.5 * f.width_m / s), cv::Scalar(220, 0, 0), t, cv::LINE_AA);
  const std::string text = "L " + Mm(f.length_m) + " mm  W " + Mm(f.width_m) + " mm  2a " +
                           Mm(2 * f.a_m) + " mm  void " + std::to_string(int(std::lround(100 * f.void_ratio))) + "%";
  cv::putText(bgr, text, cv::Point(10 * t, 30 * t), cv::FONT_HERSHEY_SIMPLEX, 0.8 * t, cv::Scalar(0, 0, 0), t, cv::LINE_AA);
  const double k = std::min(1.0, 1200.0 / std::max(bgr.cols, bgr.rows));
  if (k < 1) cv::resize(bgr, bgr, cv::Size(), k, k, cv::INTER_AREA);
  return bgr;
}

struct Rectified {
  cv::Mat grey;  // float, 0..255
  double scale = 0;
  double reprojection_m = -1;
};

// Photographed print: the checkerboard's corners give the homography from
// the photo to the print plane; the photo is resampled at the requested
// scale and the board is painted over with the sheet's grey.
Rectified Rectify(const cv::Mat& grey, const Checkerboard& b, const AnalysisOptions& o) {
  if (b.cols < 2 || b.rows < 2 || !(b.square_m > 0))
    throw FootprintError("checkerboard needs inner corners (cols x rows >= 2 x 2) and a square size");
  cv::Mat g8;
  grey.convertTo(g8, CV_8U);
  const cv::Size pattern(b.cols, b.rows);
  const double f = std::min(1.0, 1000.0 / std::max(g8.rows, g8.cols));
  cv::Mat small;
  cv::resize(g8, small, cv::Size(), f, f, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(small, pattern, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                     cv::CALIB_CB_FAST_CHECK))
    throw FootprintError("no " + std::to_string(b.cols) + "x" + std::to_string(b.rows) +
                         " checkerboard found (and no scale given)");
  for (cv::Point2f& p : corners) p *= static_cast<float>(1 / f);
  cv::cornerSubPix(g8, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  std::vector<cv::Point2f> world;
  for (int i = 0; i < b.rows; ++i)
    for (int j = 0; j < b.cols; ++j)
      world.emplace_back(static_cast<float>(j * b.square_m * 1e3), static_cast<float>(i * b.square_m * 1e3));
  const cv::Mat H = cv::findHomography(corners, world, 0);
  if (H.empty()) throw FootprintError("checkerboard homography failed");
  std::vector<cv::Point2f> back;
  cv::perspectiveTransform(corners, back, H);
  double ss = 0;
  for (std::size_t i = 0; i < back.size(); ++i) ss += std::pow(cv::norm(back[i] - world[i]), 2);
  Rectified r;
  r.reprojection_m = std::sqrt(ss / static_cast<double>(back.size())) * 1e-3;
  if (r.reprojection_m > o.max_reprojection_m)
    throw FootprintError("checkerboard reprojection error " + Mm(r.reprojection_m, 3) +
                         " mm is above " + Mm(o.max_reprojection_m, 3) + " mm");
  // Bounds of the photo in the print plane (mm), then pixels at the output scale.
  std::vector<cv::Point2f> frame{{0, 0}, {float(g8.cols), 0}, {float(g8.cols), float(g8.rows)}, {0, float(g8.rows)}}, wf;
  cv::perspectiveTransform(frame, wf, H);
  const cv::Rect2f box = cv::boundingRect(wf);
  const double px_mm = o.rectified_scale_m_per_px * 1e3;
  const double w = box.width / px_mm, h = box.height / px_mm;
  if (!(w > 10 && h > 10 && w < 12000 && h < 12000))
    throw FootprintError("checkerboard gives an implausible view of the sheet");
  cv::Mat T = (cv::Mat_<double>(3, 3) << 1 / px_mm, 0, -box.x / px_mm, 0, 1 / px_mm, -box.y / px_mm, 0, 0, 1);
  const float paper = BorderMedian(grey);
  cv::warpPerspective(grey, r.grey, T * H, cv::Size(static_cast<int>(w), static_cast<int>(h)),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, paper);
  // Paint the board (and half a square around it) with the sheet's grey.
  const double sq = b.square_m * 1e3;
  std::vector<cv::Point2f> outer{{float(-1.5 * sq), float(-1.5 * sq)},
                                 {float((b.cols + 0.5) * sq), float(-1.5 * sq)},
                                 {float((b.cols + 0.5) * sq), float((b.rows + 0.5) * sq)},
                                 {float(-1.5 * sq), float((b.rows + 0.5) * sq)}}, po;
  cv::perspectiveTransform(outer, po, T);
  std::vector<cv::Point> poly;
  for (const auto& p : po) poly.emplace_back(cvRound(p.x), cvRound(p.y));
  cv::fillConvexPoly(r.grey, poly, cv::Scalar(paper));
  r.scale = o.rectified_scale_m_per_px;
  return r;
}

}  // namespace

Footprint AnalysePrint(const cv::Mat& image, const AnalysisOptions& o) {
  if (image.empty()) throw FootprintError("empty image");
  double to_255 = 1;
  cv::Mat grey = OneChannel(image, &to_255);
  Footprint out;
  double scale = o.scale_m_per_px;
  if (o.board) {
    const Rectified rect = Rectify(ToFloat(grey, to_255), *o.board, o);
    grey = rect.grey;
    to_255 = 1;
    scale = rect.scale;
    out.reprojection_error_m = rect.reprojection_m;
  }
  if (!(scale > 0)) throw FootprintError("no scale given and no checkerboard to find it");

  // Find the patch on a copy reduced so that the groove closing is a few
  // pixels wide: background, threshold, closing, one component.
  const double groove_px = o.groove_m / scale;
  const int r = std::max(1, std::min(static_cast<int>(groove_px / 8), std::min(grey.rows, grey.cols) / 60));
  cv::Mat reduced;
  cv::resize(grey, reduced, cv::Size((grey.cols + r - 1) / r, (grey.rows + r - 1) / r), 0, 0, cv::INTER_AREA);
  reduced = ToFloat(reduced, to_255);
  // Polarity: the sheet is the border; a dark sheet means a light print.
  const bool inverted = BorderMedian(reduced) < 128;
  if (inverted) reduced = 255.0 - reduced;
  const Background bg = FitBackground(reduced, r, grey.size());
  const cv::Mat n_reduced = InkMeasure(reduced, bg, {0, 0}, r);
  cv::Mat coarse;
  OtsuLevel(n_reduced, &coarse);
  {
    // Contrast between the classes: a blank sheet has none worth the name.
    cv::Mat paper;
    cv::bitwise_not(coarse, paper);
    if (cv::mean(n_reduced, coarse)[0] - cv::mean(n_reduced, paper)[0] < 0.2)
      throw FootprintError("no print found (no contrast)");
  }
  const int k = std::max(3, static_cast<int>(std::lround(groove_px / r)) | 1);
  const cv::Mat otsu_reduced = coarse.clone();
  cv::morphologyEx(coarse, coarse, cv::MORPH_CLOSE, Disc(k));
  const double min_area_px = std::pow(10e-3 / (scale * r), 2);  // a patch under 10 x 10 mm is no print
  const cv::Mat patch = LargestComponent(coarse, scale * r, scale, min_area_px, k, Mm(o.groove_m, 0) + " mm");

  // The print's full ink (the median of the patch's Otsu class) and the
  // paper's level beside it. The outline is sought down to a tenth of the
  // way from the paper to the full ink, so that a faded rim, where the paint
  // thins out as the contact pressure falls towards the edge, stays part of
  // the print; the edge itself is then placed on the last step down to the
  // paper (EdgeRule), not at a level set by the tread's core.
  cv::Mat core_mask, far_r;
  cv::bitwise_and(otsu_reduced, patch, core_mask);
  cv::dilate(patch, far_r, Disc(2 * k + 1));
  const double core = MedianUnder(n_reduced, core_mask);
  const double paper_r = MedianUnder(n_reduced, 255 - far_r);
  const double low_r = paper_r + kLowFraction * (core - paper_r);
  // The patch at that level sets the box; only ink that lies mostly in
  // the opened Otsu patch (Otsu's: a speck of paint on the paper does not
  // reach its level) counts as print.
  const cv::Mat patch_low = LowPatch(n_reduced, low_r, patch, k);
  const cv::Mat selected = OpenedPatch(patch, k);
  cv::Mat grown_r, near_r;
  cv::dilate(patch_low, grown_r, Disc(3));
  cv::dilate(patch_low, near_r, Disc(5));

  // Full resolution from here, in the patch's box (with paper around it) only.
  cv::Rect box_r = cv::boundingRect(patch_low);
  const int margin_r = 4;
  box_r = cv::Rect(box_r.x - margin_r, box_r.y - margin_r, box_r.width + 2 * margin_r, box_r.height + 2 * margin_r) &
          cv::Rect(cv::Point(), patch.size());
  const cv::Rect box = cv::Rect(box_r.x * r, box_r.y * r, box_r.width * r, box_r.height * r) &
                       cv::Rect(cv::Point(), grey.size());
  const auto full = [&](const cv::Mat& reduced_mask) {
    cv::Mat m;
    cv::resize(reduced_mask(box_r), m, cv::Size(box_r.width * r, box_r.height * r), 0, 0, cv::INTER_NEAREST);
    return m(cv::Rect(0, 0, box.width, box.height)).clone();
  };
  const cv::Mat region = full(grown_r), region_selected = full(selected), near_patch = full(near_r);
  cv::Mat g = ToFloat(grey(box), to_255);
  if (inverted) g = 255.0 - g;
  const cv::Mat ink_measure = InkMeasure(g, bg, box.tl(), 1);
  cv::Mat ink;
  OtsuLevel(ink_measure, &ink);
  const double smooth_px = std::max(1.0, 0.15e-3 / scale);
  cv::Mat smooth;
  cv::GaussianBlur(ink_measure, smooth, cv::Size(), smooth_px);
  // The low level at full resolution, above the smoothed paper's noise
  // too, measured on the paper around the patch (beyond 2 mm of it).
  const double low = LowLevel(smooth, near_patch, core, low_r);
  // The print's ink: Otsu's class in pieces larger than a square millimetre
  // that lie mostly in the opened patch (speckle and paint drops beside the
  // print are not print; tread blocks are far larger).
  cv::Mat in_region;
  cv::bitwise_and(ink, region, in_region);
  const cv::Mat patch_ink = PiecesMostlyIn(in_region, region_selected, 1e-6 / (scale * scale));
  // The outline from that ink opened by about half a millimetre: paint
  // spatter touching the edge is not contact (tread blocks are far wider).
  cv::Mat outline_ink;
  const int open = std::max(3, static_cast<int>(std::lround(0.6e-3 / scale)) | 1);
  cv::morphologyEx(patch_ink, outline_ink, cv::MORPH_OPEN, Disc(open));
  const std::vector<cv::Point> hull = HullOf(outline_ink);
  Measure(hull, smooth, EdgeRule{low, 2 * smooth_px + 2, kRimReach_m / scale, 0.5e-3 / scale}, o.heading_deg, scale, &out);
  cv::Mat inside = cv::Mat::zeros(patch_ink.size(), CV_8U);
  cv::fillConvexPoly(inside, hull, cv::Scalar(255));
  cv::bitwise_and(patch_ink, inside, inside);
  out.net_area_m2 = cv::countNonZero(inside) * scale * scale;
  out.void_ratio = std::max(0.0, 1 - out.net_area_m2 / out.gross_area_m2);
  CentroidOffset(inside, out, hull, &out);
  if (o.debug_image) {
    std::vector<cv::Point> shifted;
    for (const cv::Point& p : hull) shifted.push_back(p + box.tl());
    const cv::Mat full_grey = ToFloat(grey, to_255);
    out.debug = DebugImage(inverted ? 255.0 - full_grey : full_grey, shifted, out);
  }
  return out;
}

Footprint AnalysePressure(const cv::Mat& pressure, double pitch_m, const AnalysisOptions& o) {
  if (pressure.empty()) throw FootprintError("empty pressure map");
  if (pressure.channels() != 1) throw FootprintError("a pressure map has one channel");
  if (!(pitch_m > 0)) throw FootprintError("no sensel pitch given");
  cv::Mat p;
  pressure.convertTo(p, CV_32F);
  double pmax;
  cv::minMaxLoc(p, nullptr, &pmax);
  if (!(pmax > 0)) throw FootprintError("no print found (no positive pressure)");
  // Mean contact pressure over the loaded sensels, then the edge iso-line.
  cv::Mat loaded = p > 0.05 * pmax;
  const double mean = cv::mean(p, loaded)[0];
  const double level = o.edge_fraction * mean;
  cv::Mat mask = p > level;
  cv::Mat patch = LargestComponent(mask, pitch_m, pitch_m, 4, 1, "sensel");
  // The outline on the bilinear interpolation of the sensel centres, a
  // quarter millimetre or finer: a tilted edge then gives the same iso-line
  // whatever the phase of the sensel grid, which the sensel centres alone
  // do not (their extreme is the one sensel that reaches furthest out).
  const int up = std::clamp(static_cast<int>(std::ceil(pitch_m / 0.25e-3)), 1, 16);
  cv::Mat fine, region, fine_mask;
  cv::resize(p, fine, cv::Size(p.cols * up, p.rows * up), 0, 0, cv::INTER_LINEAR);
  cv::dilate(patch, region, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::resize(region, region, fine.size(), 0, 0, cv::INTER_NEAREST);
  cv::bitwise_and(fine > level, region, fine_mask);
  Footprint out;
  const std::vector<cv::Point> hull = HullOf(fine_mask);
  Measure(hull, fine, EdgeRule{level, 0}, o.heading_deg, pitch_m / up, &out);
  cv::Mat around;
  cv::dilate(patch, around, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat around01;
  around.convertTo(around01, CV_32F, 1.0 / 255);
  out.load_n = cv::sum(p.mul(around01))[0] * pitch_m * pitch_m;
  cv::Mat weights;
  fine.copyTo(weights, fine_mask);
  out.net_area_m2 = cv::countNonZero(fine_mask) * out.scale_m_per_px * out.scale_m_per_px;
  out.void_ratio = std::max(0.0, 1 - out.net_area_m2 / out.gross_area_m2);
  CentroidOffset(weights, out, hull, &out);
  if (o.debug_image) {
    cv::Mat g;
    cv::normalize(fine, g, 0, 255, cv::NORM_MINMAX);
    out.debug = DebugImage(255.0 - g, hull, out);
  }
  out.scale_m_per_px = pitch_m;  // report the sensel pitch, not the interpolation's
  return out;
}

namespace {

using Bytes = std::vector<unsigned char>;

std::uint32_t Be16(const Bytes& b, std::size_t i) { return std::uint32_t{b[i]} << 8 | b[i + 1]; }
std::uint32_t Be32(const Bytes& b, std::size_t i) { return Be16(b, i) << 16 | Be16(b, i + 2); }
std::uint32_t Le16(const Bytes& b, std::size_t i) { return std::uint32_t{b[i + 1]} << 8 | b[i]; }
std::uint32_t Le32(const Bytes& b, std::size_t i) { return Le16(b, i + 2) << 16 | Le16(b, i); }

// An image file's width and height from its header, and whether the file
// holds all the data its structure announces (what a decoder given a
// truncated file would fill in or leave grey without saying so). Checked:
// PNG (the chunks up to IEND), JPEG (the marker segments and entropy-coded
// data up to EOI; an EXIF thumbnail inside APP1 is skipped with it, bytes
// after EOI are allowed), BMP (the pixel array within the file), TIFF (the
// first IFD's ImageWidth and ImageLength). Any other format is refused
// before decoding: OpenCV would hand it to whichever decoder it has (GDCM's
// for DICOM asserts and aborts the process on a short file; found by
// fuzz_image), and a footprint scan is one of these four.
struct ImageHeader {
  std::uint64_t width = 0, height = 0;  // 0: not read from the header
  std::string broken;                   // why the file is truncated or corrupt, empty when it is whole
};

ImageHeader PngHeader(const Bytes& b) {
  ImageHeader h;
  if (b.size() < 33 || Be32(b, 12) != 0x49484452u) return {0, 0, "no IHDR chunk (corrupt PNG)"};
  h.width = Be32(b, 16);
  h.height = Be32(b, 20);
  std::size_t i = 8;
  while (i + 12 <= b.size()) {
    const std::uint64_t end = i + 12 + std::uint64_t{Be32(b, i)};
    if (end > b.size()) break;
    if (Be32(b, i + 4) == 0x49454E44u) return h;  // IEND
    i = static_cast<std::size_t>(end);
  }
  h.broken = "truncated PNG (its chunks end before IEND)";
  return h;
}

ImageHeader JpegHeader(const Bytes& b) {
  ImageHeader h;
  std::size_t i = 2;
  while (i + 1 < b.size()) {
    if (b[i] != 0xFF) return {h.width, h.height, "corrupt JPEG (no marker where one belongs)"};
    const unsigned m = b[i + 1];
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (m == 0xD9) return h;  // EOI
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) {
      i += 2;
      continue;
    }
    if (i + 4 > b.size()) break;
    const std::size_t end = i + 2 + Be16(b, i + 2);
    if (end > b.size()) break;
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC && i + 9 <= b.size()) {
      h.height = Be16(b, i + 5);
      h.width = Be16(b, i + 7);
    }
    i = end;
    if (m == 0xDA) {  // a scan's entropy-coded data: to the next marker (FF then not 00 or RSTn)
      while (i + 1 < b.size() && !(b[i] == 0xFF && b[i + 1] != 0x00 && !(b[i + 1] >= 0xD0 && b[i + 1] <= 0xD7))) ++i;
    }
  }
  h.broken = "truncated JPEG (its data end before the end-of-image marker)";
  return h;
}

ImageHeader BmpHeader(const Bytes& b) {
  if (b.size() < 26) return {0, 0, "truncated BMP (no header)"};
  ImageHeader h;
  h.width = Le32(b, 18);
  const std::int32_t height = static_cast<std::int32_t>(Le32(b, 22));
  h.height = static_cast<std::uint64_t>(height < 0 ? -static_cast<std::int64_t>(height) : height);
  if (Le32(b, 2) > b.size() || Le32(b, 10) > b.size()) h.broken = "truncated BMP (shorter than its header says)";
  return h;
}

ImageHeader TiffHeader(const Bytes& b) {
  const bool le = b[0] == 'I';
  const auto u16 = [&](std::size_t i) { return le ? Le16(b, i) : Be16(b, i); };
  const auto u32 = [&](std::size_t i) { return le ? Le32(b, i) : Be32(b, i); };
  ImageHeader h;
  const std::size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return {0, 0, "truncated TIFF (no first image directory)"};
  const std::size_t n = u16(ifd);
  if (ifd + 2 + 12 * n > b.size()) return {0, 0, "truncated TIFF (its first image directory is cut)"};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t e = ifd + 2 + 12 * k;
    const std::uint32_t tag = u16(e), type = u16(e + 2);
    const std::uint64_t v = type == 3 ? u16(e + 8) : u32(e + 8);
    if (tag == 256) h.width = v;
    if (tag == 257) h.height = v;
  }
  return h;
}

ImageHeader HeaderOf(const Bytes& b) {
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return PngHeader(b);
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return JpegHeader(b);
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return BmpHeader(b);
  if (b.size() >= 8 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                        (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42)))
    return TiffHeader(b);
  return {0, 0, "not a PNG, JPEG, BMP or TIFF image (the formats mcswift reads)"};
}

std::string Megapixels(std::uint64_t px) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", 1e-6 * static_cast<double>(px));
  return s;
}

}  // namespace

cv::Mat DecodeImage(const std::vector<unsigned char>& bytes, bool grey) {
  const data::InputLimits& limits = data::Limits();
  if (bytes.empty()) throw FootprintError("empty image file");
  const ImageHeader h = HeaderOf(bytes);
  const auto too_many = [&](std::uint64_t px) {
    return "the image has " + Megapixels(px) + " Mpx, more than the limit of " + Megapixels(limits.max_image_pixels) +
           " Mpx (--max-image-mpixels raises it)";
  };
  if (h.width > 0 && h.height > 0 && h.width * h.height > limits.max_image_pixels)
    throw FootprintError(too_many(h.width * h.height));
  if (!h.broken.empty()) throw FootprintError(h.broken);
  cv::Mat m = DecodeWithOpenCv(bytes, grey);
  if (m.empty()) throw FootprintError("cannot decode the image (not an image, or a corrupt one)");
  if (m.total() > limits.max_image_pixels) throw FootprintError(too_many(m.total()));
  return m;
}

cv::Mat LoadImage(const std::string& path, bool grey) {
  if (const std::optional<std::string> why = data::NotAnInputFile(path, data::Limits().max_file_bytes))
    throw FootprintError("image: " + *why);
  // One read of the whole file (a byte-wise stream iterator cost 4 % of a
  // footprint run on A4 scans).
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw FootprintError("cannot read the image");
  const std::streamoff size = in.tellg();
  if (size < 0) throw FootprintError("cannot read the image");
  Bytes bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) throw FootprintError("cannot read the image");
  return DecodeImage(bytes, grey);
}

Footprint AnalyseFile(const std::string& path, const AnalysisOptions& o, double pitch_m, double pressure_scale) {
  if (!(pitch_m > 0)) return AnalysePrint(LoadImage(path, /*grey=*/true), o);
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  cv::Mat p = ext == ".csv" ? LoadPressureCsv(path) : LoadImage(path);
  if (p.channels() != 1) throw FootprintError("a pressure map has one channel");
  p.convertTo(p, CV_64F, pressure_scale);
  return AnalysePressure(p, pitch_m, o);
}

cv::Mat LoadPressureCsv(const std::string& path) {
  if (const std::optional<std::string> why = data::NotAnInputFile(path, data::Limits().max_file_bytes))
    throw FootprintError("pressure grid: " + *why);
  std::ifstream in(path);
  if (!in) throw FootprintError("cannot open the pressure grid");
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream ss(line);
    std::vector<double> row;
    std::string tok;
    while (ss >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(v))
        throw FootprintError("line " + std::to_string(line_no) + ": '" + tok + "' is not a number");
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (!rows.empty() && row.size() != rows[0].size())
      throw FootprintError("line " + std::to_string(line_no) + ": " + std::to_string(row.size()) +
                           " values, the first row has " + std::to_string(rows[0].size()));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw FootprintError("empty pressure grid");
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_64F);
  for (int i = 0; i < m.rows; ++i)
    for (int j = 0; j < m.cols; ++j) m.at<double>(i, j) = rows[i][j];
  return m;
}

std::string EncodePng(const cv::Mat& image) {
  const std::vector<unsigned char> png = EncodePngBytes(image);
  return std::string(png.begin(), png.end());
}

}  // namespace mcswift::footprints
