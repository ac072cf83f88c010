// Units at the file boundary: every quantity read from a campaign or channel
// file is converted to SI here and nowhere else (MODEL.md, "Units").
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace mcswift::data {

enum class Dimension {
  dimensionless, length, force, moment, angle, pressure, speed, time, mass,
  stiffness,       // N/m
  image_scale,     // length per pixel
  frequency,
};

std::string_view DimensionName(Dimension d);

struct Unit {
  Dimension dimension;
  double to_si;  // SI value = value * to_si
};

// nullopt for an unknown unit symbol.
std::optional<Unit> LookUpUnit(std::string_view symbol);

// Parse "0.299 m", "250 kPa", "15 deg" or a bare number (taken as SI). Throws
// std::invalid_argument with a short reason (unknown unit, wrong dimension,
// not a number); callers add file, line and key.
double ParseQuantity(std::string_view text, Dimension expected);
// The same for a command-line value, where the blank before the unit may be
// missing ("0.1mm/px" as well as "0.1 mm/px"; an exponent is not a unit).
double ParseQuantityGlued(std::string text, Dimension expected);

// Shortest decimal text that parses back to exactly the same double.
std::string ShortestNumber(double v);

// Strict number parse: the whole text must be one finite or non-finite double.
std::optional<double> ParseNumber(std::string_view text);

}  // namespace mcswift::data
