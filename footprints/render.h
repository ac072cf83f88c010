// Synthetic footprints with a known truth: the ground truth of the footprint
// tests and of `mcswift synth`. A super-elliptic patch of given length L and
// width W, a chevron tread of a chosen void ratio, paint texture, speckle,
// smudges, blur, a lighting gradient, rotation, scale and noise; seeded and
// deterministic. Variants: a photographed print with a checkerboard in the
// print plane (perspective), and a pressure-mat map.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace mcswift::footprints {

struct PrintStyle {
  double length_m = 0.12;   // extent along the rolling direction
  double width_m = 0.045;   // extent across it
  double exponent = 2.5;    // super-ellipse |2u/L|^n + |2v/W|^n <= 1
  double void_ratio = 0.3;  // grooves as a fraction of the patch (away from the tips)
  double groove_width_m = 2.5e-3;
  double groove_angle_deg = 35;  // chevron: grooves slant from the centre line
  double scale_m_per_px = 1e-4;
  double heading_deg = 0;   // rolling direction in the image, from +x towards +y
  double margin_m = 0.02;
  bool inverted = false;    // light print on a dark sheet
  bool colour = false;      // blue ink on cream paper (BGR), else grey
  double blur_px = 1.0;     // Gaussian sigma
  double noise = 0.03;      // Gaussian, fraction of the paper-ink contrast
  double lighting = 0.25;   // relative brightness drop across the sheet
  double speckle = 3e-4;    // ink dots per paper pixel
  int smudges = 2;          // faint grey blobs beside the print
  // A faded rim: within rim_m of the edge the paint thins out, as the
  // contact pressure does, to rim_ink of the full ink at the edge itself
  // (a smoothstep in the distance from the edge); 0: a sharp edge.
  double rim_m = 0;
  double rim_ink = 1;
  // Paint drops beside the print: discs of a third of drop_size_m to
  // drop_size_m diameter whose edge is drop_gap_m to 2 drop_gap_m from the
  // patch's edge (the truth excludes them).
  int drops = 0;
  double drop_size_m = 3e-3;
  double drop_gap_m = 1.5e-3;
  std::uint32_t seed = 1;
};

struct RenderedPrint {
  cv::Mat image;            // CV_8UC1 or CV_8UC3
  double gross_area_m2 = 0; // the super-ellipse
  double net_area_m2 = 0;   // inked part of it (counted on the pixel grid)
};

RenderedPrint RenderPrint(const PrintStyle& style);

// A print with a checkerboard (inner corners cols x rows, square size) laid
// beside it on the sheet, photographed with a perspective: the sheet is
// rendered at style.scale_m_per_px and warped by a homography that tilts the
// view by `tilt` (0: straight down) and scales it by `zoom`.
struct PhotoStyle {
  int cols = 9, rows = 6;
  double square_m = 0.01;
  double tilt = 0.15;
  double zoom = 0.8;
};
RenderedPrint RenderPhoto(const PrintStyle& style, const PhotoStyle& photo);

// A pressure map (Pa per sensel, CV_64F) of the patch: p = p0 (1 - rho^8)
// inside, rho the super-elliptic radius, averaged over each sensel, plus
// noise; p0 so that sum(p A) equals the load.
struct PressureStyle {
  double length_m = 0.12, width_m = 0.045, exponent = 2.5;
  double pitch_m = 2.54e-3;  // sensel pitch
  double load_n = 1300;
  double heading_deg = 0;
  double noise_pa = 2e3;
  double margin_m = 0.015;
  std::uint32_t seed = 1;
};
struct RenderedPressure {
  cv::Mat pressure_pa;     // CV_64F
  // Extents of the iso-contour p = fraction * mean contact pressure of the
  // continuous field (the truth the map's edge is measured against).
  double length_m = 0, width_m = 0;
};
RenderedPressure RenderPressure(const PressureStyle& style, double edge_fraction);

}  // namespace mcswift::footprints
