#include "footprints/render.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace mcswift::footprints {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Frame {
  double cx, cy;    // patch centre, px
  double cu, su;    // rolling direction (cos, sin) in the image
  double scale;     // m per px
};

// Print-frame coordinates (m) of pixel centre (x, y).
void ToPatch(const Frame& f, double x, double y, double* u, double* v) {
  const double dx = (x - f.cx) * f.scale, dy = (y - f.cy) * f.scale;
  *u = dx * f.cu + dy * f.su;
  *v = -dx * f.su + dy * f.cu;
}

double Rho(double u, double v, double length, double width, double n) {
  return std::pow(std::pow(std::abs(2 * u / length), n) + std::pow(std::abs(2 * v / width), n), 1 / n);
}

// Half extents (m) of the rotated patch's bounding box.
void HalfBox(double length, double width, double heading_deg, double* hx, double* hy) {
  const double h = heading_deg * kPi / 180;
  *hx = std::abs(0.5 * length * std::cos(h)) + std::abs(0.5 * width * std::sin(h));
  *hy = std::abs(0.5 * length * std::sin(h)) + std::abs(0.5 * width * std::cos(h));
}

// A smooth random field in [-1, 1] with features of about `cell` px.
cv::Mat SmoothNoise(cv::Size size, double cell, std::mt19937& rng) {
  const int gw = std::max(2, static_cast<int>(size.width / cell) + 2);
  const int gh = std::max(2, static_cast<int>(size.height / cell) + 2);
  cv::Mat grid(gh, gw, CV_32F);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int i = 0; i < grid.rows; ++i)
    for (int j = 0; j < grid.cols; ++j) grid.at<float>(i, j) = u(rng);
  cv::Mat out;
  cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

// Ink coverage k in [0, 1] of the patch with tread and texture; returns the
// inked pixel count of the patch (before speckle and blur).
long PaintPatch(const PrintStyle& s, const Frame& f, std::mt19937& rng, cv::Mat& k) {
  const cv::Mat texture = SmoothNoise(k.size(), 4e-3 / s.scale_m_per_px, rng);
  const double a = s.groove_angle_deg * kPi / 180;
  const double period = s.void_ratio > 0 ? s.groove_width_m / s.void_ratio : 1e9;
  long inked = 0;
  for (int y = 0; y < k.rows; ++y) {
    float* row = k.ptr<float>(y);
    const float* tex = texture.ptr<float>(y);
    for (int x = 0; x < k.cols; ++x) {
      double u, v;
      ToPatch(f, x, y, &u, &v);
      if (Rho(u, v, s.length_m, s.width_m, s.exponent) > 1) continue;
      // Grooves stop short of the leading and trailing tips, as on a
      // motorcycle crown; they may open to the shoulders.
      if (std::abs(2 * u / s.length_m) < 0.85) {
        const double c = u * std::cos(a) + std::abs(v) * std::sin(a);
        const double m = c - period * std::floor(c / period);
        if (m < s.groove_width_m) continue;
      }
      double fade = 1;
      if (s.rim_m > 0) {
        // Distance inside the edge: (1 - rho) over the gradient of rho.
        const double h = 0.25 * s.scale_m_per_px;
        const double gu = Rho(u + h, v, s.length_m, s.width_m, s.exponent) - Rho(u - h, v, s.length_m, s.width_m, s.exponent);
        const double gv = Rho(u, v + h, s.length_m, s.width_m, s.exponent) - Rho(u, v - h, s.length_m, s.width_m, s.exponent);
        const double grad = std::hypot(gu, gv) / (2 * h);
        const double d = grad > 0 ? (1 - Rho(u, v, s.length_m, s.width_m, s.exponent)) / grad : s.rim_m;
        const double t = std::clamp(d / s.rim_m, 0.0, 1.0);
        fade = s.rim_ink + (1 - s.rim_ink) * t * t * (3 - 2 * t);
      }
      row[x] = static_cast<float>((0.9 + 0.1 * tex[x]) * fade);
      ++inked;
    }
  }
  return inked;
}

void AddSpeckleAndSmudges(const PrintStyle& s, const Frame& f, std::mt19937& rng, cv::Mat& k) {
  const double patch_px = std::max(s.length_m, s.width_m) / s.scale_m_per_px;
  std::uniform_real_distribution<double> ux(0, k.cols), uy(0, k.rows), u01(0, 1);
  const int dots = static_cast<int>(s.speckle * static_cast<double>(k.total()));
  for (int i = 0; i < dots; ++i) {
    const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
    double u, v;
    ToPatch(f, c.x, c.y, &u, &v);
    // Ink dots on the paper, paper holes in the ink.
    const bool inside = Rho(u, v, s.length_m, s.width_m, s.exponent) <= 1;
    cv::circle(k, c, 1 + static_cast<int>(2 * u01(rng)), inside ? 0.0 : 0.9, cv::FILLED);
  }
  std::uniform_real_distribution<double> angle(0, 2 * kPi);
  for (int i = 0; i < s.drops; ++i) {
    // A disc whose whole circle, grown by the gap, lies outside the patch,
    // and whose circle grown by twice the gap does not.
    for (int tries = 0; tries < 200; ++tries) {
      const double radius = s.drop_size_m * (1 + 2 * u01(rng)) / 6, phi = angle(rng);
      const double gap = s.drop_gap_m * (1 + u01(rng));
      const double cu = std::cos(phi) * 0.5 * s.length_m, cv_ = std::sin(phi) * 0.5 * s.width_m;
      const double rb = Rho(cu, cv_, s.length_m, s.width_m, s.exponent);
      const double cn = std::hypot(cu, cv_) / rb;  // the edge's distance from the centre along phi
      const double reach = cn + radius + gap;
      const double pu = cu / std::hypot(cu, cv_) * reach, pv = cv_ / std::hypot(cu, cv_) * reach;
      const auto clear = [&](double grow) {
        for (int j = 0; j < 32; ++j) {
          const double a = 2 * kPi * j / 32;
          if (Rho(pu + (radius + grow) * std::cos(a), pv + (radius + grow) * std::sin(a), s.length_m, s.width_m,
                  s.exponent) <= 1)
            return false;
        }
        return true;
      };
      if (!clear(gap) || clear(2 * gap)) continue;
      const cv::Point2d c(f.cx + (pu * f.cu - pv * f.su) / f.scale, f.cy + (pu * f.su + pv * f.cu) / f.scale);
      cv::circle(k, cv::Point(cvRound(c.x * 16), cvRound(c.y * 16)), cvRound(radius / f.scale * 16), 0.95, cv::FILLED,
                 cv::LINE_8, 4);
      break;
    }
  }
  for (int i = 0; i < s.smudges; ++i) {
    // Faint blobs in the margin, clear of the patch.
    for (int tries = 0; tries < 50; ++tries) {
      const cv::Point c(static_cast<int>(ux(rng)), static_cast<int>(uy(rng)));
      const int r = static_cast<int>(0.05 * patch_px * (0.5 + u01(rng)));
      double u, v;
      ToPatch(f, c.x, c.y, &u, &v);
      const double rho = Rho(u, v, s.length_m, s.width_m, s.exponent);
      if (rho < 1.6 || c.x < r + 2 || c.y < r + 2 || c.x > k.cols - r - 3 || c.y > k.rows - r - 3)
        continue;
      cv::Mat blob = cv::Mat::zeros(k.size(), CV_32F);
      cv::ellipse(blob, c, cv::Size(r, r / 2 + 1), 360 * u01(rng), 0, 360, 0.3, cv::FILLED);
      k = cv::max(k, blob);
      break;
    }
  }
}

// Coverage -> image: lighting gradient, blur, colour or grey, inversion, noise.
cv::Mat Develop(const PrintStyle& s, const cv::Mat& coverage, std::mt19937& rng) {
  cv::Mat k;
  cv::GaussianBlur(coverage, k, cv::Size(), std::max(0.3, s.blur_px));
  cv::Mat light(k.size(), CV_32F);
  for (int y = 0; y < k.rows; ++y)
    for (int x = 0; x < k.cols; ++x)
      light.at<float>(y, x) = static_cast<float>(
          1 - s.lighting * (double(x) / k.cols) - 0.5 * s.lighting * (double(y) / k.rows));
  std::normal_distribution<float> g(0.f, 1.f);
  const float contrast = 200.f;
  const auto noisy = [&](float v) {
    return cv::saturate_cast<uchar>(v + static_cast<float>(s.noise) * contrast * g(rng));
  };
  if (s.colour) {
    const float paper[3] = {215, 235, 245}, ink[3] = {150, 60, 25};  // BGR
    cv::Mat out(k.size(), CV_8UC3);
    for (int y = 0; y < k.rows; ++y)
      for (int x = 0; x < k.cols; ++x) {
        const float kk = k.at<float>(y, x), l = light.at<float>(y, x);
        cv::Vec3b& px = out.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) {
          float v = l * (paper[c] * (1 - kk) + ink[c] * kk);
          if (s.inverted) v = 255 - v;
          px[c] = noisy(v);
        }
      }
    return out;
  }
  cv::Mat out(k.size(), CV_8UC1);
  for (int y = 0; y < k.rows; ++y)
    for (int x = 0; x < k.cols; ++x) {
      float v = light.at<float>(y, x) * (235.f - contrast * k.at<float>(y, x));
      if (s.inverted) v = 255 - v;
      out.at<uchar>(y, x) = noisy(v);
    }
  return out;
}

double SuperEllipseArea(double length, double width, double n) {
  const double g1 = std::tgamma(1 + 1 / n), g2 = std::tgamma(1 + 2 / n);
  return length * width * g1 * g1 / g2;
}

// A sheet with the patch in its middle and `margin` around its rotated box.
Frame CentredSheet(double length, double width, double heading_deg, double margin, double scale, int* cols,
                   int* rows) {
  double hx, hy;
  HalfBox(length, width, heading_deg, &hx, &hy);
  *cols = static_cast<int>(std::ceil(2 * (hx + margin) / scale));
  *rows = static_cast<int>(std::ceil(2 * (hy + margin) / scale));
  return {0.5 * (*cols - 1), 0.5 * (*rows - 1), std::cos(heading_deg * kPi / 180),
          std::sin(heading_deg * kPi / 180), scale};
}

}  // namespace

RenderedPrint RenderPrint(const PrintStyle& s) {
  std::mt19937 rng(s.seed);
  int cols = 0, rows = 0;
  const Frame f = CentredSheet(s.length_m, s.width_m, s.heading_deg, s.margin_m, s.scale_m_per_px, &cols, &rows);
  cv::Mat k = cv::Mat::zeros(rows, cols, CV_32F);
  const long inked = PaintPatch(s, f, rng, k);
  AddSpeckleAndSmudges(s, f, rng, k);
  RenderedPrint r;
  r.image = Develop(s, k, rng);
  r.gross_area_m2 = SuperEllipseArea(s.length_m, s.width_m, s.exponent);
  r.net_area_m2 = static_cast<double>(inked) * s.scale_m_per_px * s.scale_m_per_px;
  return r;
}

RenderedPrint RenderPhoto(const PrintStyle& style, const PhotoStyle& photo) {
  PrintStyle s = style;
  std::mt19937 rng(s.seed);
  double hx, hy;
  HalfBox(s.length_m, s.width_m, s.heading_deg, &hx, &hy);
  const double board_w = (photo.cols + 1) * photo.square_m, board_h = (photo.rows + 1) * photo.square_m;
  const double sheet_w = std::max(2 * hx, board_w) + 2 * s.margin_m;
  const double sheet_h = 2 * hy + board_h + 3 * s.margin_m;
  const int cols = static_cast<int>(std::ceil(sheet_w / s.scale_m_per_px));
  const int rows = static_cast<int>(std::ceil(sheet_h / s.scale_m_per_px));
  const Frame f{0.5 * (cols - 1), (s.margin_m + hy) / s.scale_m_per_px,
                std::cos(s.heading_deg * kPi / 180), std::sin(s.heading_deg * kPi / 180),
                s.scale_m_per_px};
  cv::Mat k = cv::Mat::zeros(rows, cols, CV_32F);
  const long inked = PaintPatch(s, f, rng, k);
  s.smudges = 0;
  AddSpeckleAndSmudges(s, f, rng, k);
  // The board: full-coverage squares, its top-left square at (bx, by).
  const double bx = 0.5 * (sheet_w - board_w), by = 2 * hy + 2 * s.margin_m;
  for (int i = 0; i <= photo.rows; ++i)
    for (int j = 0; j <= photo.cols; ++j) {
      if ((i + j) % 2) continue;
      const cv::Point p0(static_cast<int>(std::lround((bx + j * photo.square_m) / s.scale_m_per_px)),
                         static_cast<int>(std::lround((by + i * photo.square_m) / s.scale_m_per_px)));
      const int side = static_cast<int>(std::lround(photo.square_m / s.scale_m_per_px));
      cv::rectangle(k, cv::Rect(p0.x, p0.y, side, side), 1.0, cv::FILLED);
    }
  s.blur_px = 0.5;
  s.noise = 0;
  const cv::Mat sheet = Develop(s, k, rng);
  // Perspective: the far edge of the sheet (top) appears smaller.
  const double w = cols, h = rows;
  const std::vector<cv::Point2f> from{{0, 0}, {float(w), 0}, {float(w), float(h)}, {0, float(h)}};
  const float z = static_cast<float>(photo.zoom), t = static_cast<float>(photo.tilt);
  const std::vector<cv::Point2f> to{{float(t * w * z), 0},
                                    {float((1 - t) * w * z), float(0.02 * h * z)},
                                    {float(w * z), float(h * z)},
                                    {0, float(0.97 * h * z)}};
  const cv::Mat H = cv::getPerspectiveTransform(from, to);
  cv::Mat camera;
  const cv::Scalar paper = s.colour ? cv::Scalar(215, 235, 245) : cv::Scalar(s.inverted ? 20 : 235);
  cv::warpPerspective(sheet, camera, H, cv::Size(static_cast<int>(w * z), static_cast<int>(h * z)),
                      cv::INTER_AREA, cv::BORDER_CONSTANT, paper);
  // Camera noise after the optics.
  std::normal_distribution<double> g(0, 200 * style.noise);
  uchar* px = camera.data;  // continuous: warpPerspective allocated it
  for (std::size_t i = 0; i < camera.total() * camera.channels(); ++i)
    px[i] = cv::saturate_cast<uchar>(px[i] + g(rng));
  RenderedPrint r;
  r.image = camera;
  r.gross_area_m2 = SuperEllipseArea(s.length_m, s.width_m, s.exponent);
  r.net_area_m2 = static_cast<double>(inked) * s.scale_m_per_px * s.scale_m_per_px;
  return r;
}

RenderedPressure RenderPressure(const PressureStyle& s, double edge_fraction) {
  std::mt19937 rng(s.seed);
  int cols = 0, rows = 0;
  const Frame f = CentredSheet(s.length_m, s.width_m, s.heading_deg, s.margin_m, s.pitch_m, &cols, &rows);
  constexpr int kSub = 6;
  cv::Mat p = cv::Mat::zeros(rows, cols, CV_64F);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      double acc = 0;
      for (int i = 0; i < kSub; ++i)
        for (int j = 0; j < kSub; ++j) {
          double u, v;
          ToPatch(f, x - 0.5 + (j + 0.5) / kSub, y - 0.5 + (i + 0.5) / kSub, &u, &v);
          const double rho = Rho(u, v, s.length_m, s.width_m, s.exponent);
          if (rho < 1) acc += 1 - std::pow(rho, 8);
        }
      p.at<double>(y, x) = acc / (kSub * kSub);
    }
  const double p0 = s.load_n / (cv::sum(p)[0] * s.pitch_m * s.pitch_m);
  p *= p0;
  std::normal_distribution<double> g(0, s.noise_pa);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) p.at<double>(y, x) = std::max(0.0, p.at<double>(y, x) + g(rng));
  RenderedPressure r;
  r.pressure_pa = p;
  const double mean = s.load_n / SuperEllipseArea(s.length_m, s.width_m, s.exponent);
  const double rho_f = std::pow(1 - edge_fraction * mean / p0, 1.0 / 8);
  r.length_m = s.length_m * rho_f;
  r.width_m = s.width_m * rho_f;
  return r;
}

}  // namespace mcswift::footprints
