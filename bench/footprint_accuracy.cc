// Accuracy of the footprint analysis against rendered truth (not pass/fail;
// the tests assert the tolerances): scans over rotation, void ratio, noise
// and sheet style; photographed prints with a checkerboard; pressure maps at
// several sensel pitches. Prints one table; docs/footprints.md quotes it.
#include <cmath>
#include <cstdio>

#include "footprints/footprint.h"
#include "footprints/render.h"

using namespace mcswift::footprints;

int main() {
  std::printf("scans at 0.1 mm/px (error = measured - truth)\n");
  std::printf("%6s %6s %7s %5s %5s %6s | %7s %7s %8s %8s\n", "L mm", "W mm", "head", "void", "noise", "style",
              "dL mm", "dW mm", "gross %", "dvoid");
  double worst_l = 0, worst_w = 0, worst_a = 0;
  int n = 0;
  for (double heading : {-15.0, -5.0, 0.0, 7.0, 15.0})
    for (double void_ratio : {0.2, 0.3, 0.4})
      for (int style = 0; style < 3; ++style) {
        PrintStyle s;
        s.length_m = 0.086 + 0.083 * ((n * 7) % 11) / 10.0;
        s.width_m = s.length_m * (0.36 + 0.03 * (n % 3));
        s.heading_deg = heading;
        s.void_ratio = void_ratio;
        s.noise = 0.03 + 0.02 * (n % 3);
        s.colour = style == 1;
        s.inverted = style == 2;
        s.seed = 1000 + n++;
        const RenderedPrint r = RenderPrint(s);
        AnalysisOptions o;
        o.scale_m_per_px = s.scale_m_per_px;
        const Footprint f = AnalysePrint(r.image, o);
        const double dl = (f.length_m - s.length_m) * 1e3, dw = (f.width_m - s.width_m) * 1e3;
        const double da = 100 * (f.gross_area_m2 / r.gross_area_m2 - 1);
        worst_l = std::max(worst_l, std::abs(dl));
        worst_w = std::max(worst_w, std::abs(dw));
        worst_a = std::max(worst_a, std::abs(da));
        std::printf("%6.1f %6.1f %7.1f %5.2f %5.2f %6s | %7.3f %7.3f %8.3f %8.4f\n", s.length_m * 1e3,
                    s.width_m * 1e3, heading, void_ratio, s.noise, style == 0 ? "grey" : style == 1 ? "colour" : "invert",
                    dl, dw, da, f.void_ratio - (1 - r.net_area_m2 / r.gross_area_m2));
      }
  std::printf("worst over %d scans: |dL| %.3f mm, |dW| %.3f mm, |gross area| %.3f %%\n\n", n, worst_l, worst_w, worst_a);

  // Faded rims (paint thinning to rim_ink of the full ink within rim_m of
  // the edge) and paint drops 1.5-3 mm beside the print.
  for (int drops : {0, 4}) {
    double wl = 0, ww = 0;
    int m = 0;
    for (double rim_ink : {0.2, 0.3, 0.5})
      for (double rim_mm : {1.0, 2.5, 4.0}) {
        PrintStyle s;
        s.length_m = 0.09 + 0.008 * m;
        s.width_m = 0.4 * s.length_m;
        s.heading_deg = -12 + 3 * m;
        s.rim_m = rim_mm * 1e-3;
        s.rim_ink = rim_ink;
        s.drops = drops;
        s.colour = m % 3 == 1;
        s.inverted = m % 3 == 2;
        s.seed = 2000 + m++;
        AnalysisOptions o;
        o.scale_m_per_px = s.scale_m_per_px;
        const Footprint f = AnalysePrint(RenderPrint(s).image, o);
        wl = std::max(wl, std::abs(f.length_m - s.length_m) * 1e3);
        ww = std::max(ww, std::abs(f.width_m - s.width_m) * 1e3);
      }
    std::printf("faded rims (ink 0.2-0.5 over 1-4 mm), %d drops: worst over %d scans: |dL| %.3f mm, |dW| %.3f mm\n",
                drops, m, wl, ww);
  }
  std::printf("\n");

  std::printf("photographed prints, 9x6 checkerboard of 10 mm squares\n");
  for (double tilt : {0.05, 0.15, 0.25}) {
    PrintStyle s;
    s.length_m = 0.13;
    s.width_m = 0.05;
    s.seed = 77;
    PhotoStyle ph;
    ph.tilt = tilt;
    AnalysisOptions o;
    o.board = Checkerboard{ph.cols, ph.rows, ph.square_m};
    const Footprint f = AnalysePrint(RenderPhoto(s, ph).image, o);
    std::printf("tilt %.2f: dL %.3f mm, dW %.3f mm, reprojection %.4f mm\n", tilt, (f.length_m - s.length_m) * 1e3,
                (f.width_m - s.width_m) * 1e3, f.reprojection_error_m * 1e3);
  }

  for (double fraction : {0.5, 0.1}) {
  std::printf("\npressure maps (edge at %.1f of the mean pressure)\n", fraction);
  for (double pitch : {2.54e-3, 5.08e-3, 10e-3})
    for (double heading : {0.0, 7.0, -13.0}) {
      PressureStyle ps;
      ps.pitch_m = pitch;
      ps.heading_deg = heading;
      ps.seed = 5;
      AnalysisOptions o;
      o.edge_fraction = fraction;
      const RenderedPressure r = RenderPressure(ps, o.edge_fraction);
      const Footprint f = AnalysePressure(r.pressure_pa, pitch, o);
      std::printf("pitch %5.2f mm heading %5.1f: dL %6.3f mm, dW %6.3f mm (half sensel %.2f), sum(pA) %.1f N of %.0f\n",
                  pitch * 1e3, heading, (f.length_m - r.length_m) * 1e3, (f.width_m - r.width_m) * 1e3,
                  pitch * 500, f.load_n, ps.load_n);
    }
  }
  return 0;
}
