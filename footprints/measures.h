// What the analysis of one footprint gives, as plain numbers (SI): the part
// of footprints::Footprint that the fits take, without its image, so that
// fit/ needs no OpenCV header.
#pragma once

namespace mcswift::footprints {

struct PrintMeasures {
  double length_m = 0, width_m = 0;  // L and W of the gross outline
  double a_m = 0, b_m = 0;           // equivalent rectangle: 2a = L sqrt(pi/4), 2b = W sqrt(pi/4)
  double gross_area_m2 = 0, net_area_m2 = 0, void_ratio = 0;
  // Lateral offset of the net centroid (pressure-weighted for maps) from the
  // middle of the width, positive to the left of the rolling direction.
  double centroid_offset_m = 0;
  double heading_deg = 0;      // rolling direction in the (rectified) image
  double scale_m_per_px = 0;
  double reprojection_error_m = -1;  // checkerboard rectification, -1 if none
  double load_n = -1;                // pressure maps: sum(p A), -1 for prints
};

}  // namespace mcswift::footprints
