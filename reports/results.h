// Result files of a fit (INTERFACES.md): fit.json, a first MF-Swift 6.2 style
// tire.tir ([DIMENSION], [VERTICAL], [STRUCTURAL] keys), and the readable
// summary printed on stdout. Reads results only.
#pragma once

#include <string>

#include "fit/static_fit.h"

namespace mcswift::reports {

struct RunInfo {
  std::string campaign_file;
  std::string tire_name;
  double nominal_load = 0;  // N
  double width = 0;         // m, 0 if unknown
};

std::string FitJson(const fit::FitResult& r, const RunInfo& info);
// A fresh property file, or, with base_path, the base file with the
// identified values replaced in place and everything else byte for byte.
std::string TirFile(const fit::FitResult& r, const RunInfo& info,
                    const std::string& base_path = "");
std::string Summary(const fit::FitResult& r, const RunInfo& info);

// Shortest decimal text that parses back to the same double.
std::string ShortestNumber(double v);

// Property-file conversions of MODEL.md sections 1-2 (both ways, tested).
// MF 6.1/6.2 vertical law Fz = Fz0 (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2) with
// Q_FZ1 = Cz R0 / Fz0, so c_z0 = VERTICAL_STIFFNESS, c_z1 = Q_FZ2 Fz0 / R0^2.
double QFz2FromCz1(double c_z1, double r0, double fz0);
double Cz1FromQFz2(double q_fz2, double r0, double fz0);
// Contour semi-axes as fractions of WIDTH: b_s = MC_CONTOUR_A * WIDTH (axial),
// c_s = MC_CONTOUR_B * WIDTH (radial).
double ContourFraction(double semi_axis, double width);
double SemiAxisFromFraction(double fraction, double width);

}  // namespace mcswift::reports
