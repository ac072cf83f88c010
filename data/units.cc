#include "data/units.h"

#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace mcswift::data {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Entry {
  std::string_view symbol;
  Unit unit;
};

constexpr std::array<Entry, 31> kUnits{{
    {"-", {Dimension::dimensionless, 1.0}},
    {"1", {Dimension::dimensionless, 1.0}},
    {"m", {Dimension::length, 1.0}},
    {"cm", {Dimension::length, 1e-2}},
    {"mm", {Dimension::length, 1e-3}},
    {"N", {Dimension::force, 1.0}},
    {"kN", {Dimension::force, 1e3}},
    {"Nm", {Dimension::moment, 1.0}},
    {"N.m", {Dimension::moment, 1.0}},
    {"kNm", {Dimension::moment, 1e3}},
    {"rad", {Dimension::angle, 1.0}},
    {"deg", {Dimension::angle, kPi / 180.0}},
    {"Pa", {Dimension::pressure, 1.0}},
    {"kPa", {Dimension::pressure, 1e3}},
    {"bar", {Dimension::pressure, 1e5}},
    {"MPa", {Dimension::pressure, 1e6}},
    {"m/s", {Dimension::speed, 1.0}},
    {"mm/s", {Dimension::speed, 1e-3}},
    {"km/h", {Dimension::speed, 1.0 / 3.6}},
    {"s", {Dimension::time, 1.0}},
    {"ms", {Dimension::time, 1e-3}},
    {"kg", {Dimension::mass, 1.0}},
    {"N/m", {Dimension::stiffness, 1.0}},
    {"N/mm", {Dimension::stiffness, 1e3}},
    {"kN/m", {Dimension::stiffness, 1e3}},
    {"mm/px", {Dimension::image_scale, 1e-3}},
    {"m/px", {Dimension::image_scale, 1.0}},
    {"um/px", {Dimension::image_scale, 1e-6}},
    {"Hz", {Dimension::frequency, 1.0}},
    {"kHz", {Dimension::frequency, 1e3}},
    {"1/s", {Dimension::frequency, 1.0}},
}};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}
}  // namespace

std::string_view DimensionName(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "dimensionless";
    case Dimension::length: return "length";
    case Dimension::force: return "force";
    case Dimension::moment: return "moment";
    case Dimension::angle: return "angle";
    case Dimension::pressure: return "pressure";
    case Dimension::speed: return "speed";
    case Dimension::time: return "time";
    case Dimension::mass: return "mass";
    case Dimension::stiffness: return "stiffness";
    case Dimension::image_scale: return "image scale";
    case Dimension::frequency: return "frequency";
  }
  return "?";
}

std::optional<Unit> LookUpUnit(std::string_view symbol) {
  for (const auto& e : kUnits)
    if (e.symbol == symbol) return e.unit;
  return std::nullopt;
}

std::optional<double> ParseNumber(std::string_view text) {
  text = Trim(text);
  if (text.empty()) return std::nullopt;
  // std::from_chars reads the plain decimal forms, correctly rounded as
  // strtod is, without a copy or the locale; what it does not take whole
  // (a leading '+', hexadecimal, out of range) or reads as subnormal
  // (strtod's ERANGE) is strtod's to decide.
  double fast = 0;
  const auto [end_fast, ec] = std::from_chars(text.data(), text.data() + text.size(), fast);
  if (ec == std::errc() && end_fast == text.data() + text.size() &&
      !(fast != 0 && std::abs(fast) < std::numeric_limits<double>::min()))
    return fast;
  std::string s(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return v;
}

double ParseQuantity(std::string_view text, Dimension expected) {
  text = Trim(text);
  std::size_t split = text.find_first_of(" \t");
  std::string_view number = text.substr(0, split);
  std::string_view symbol = split == std::string_view::npos ? "" : Trim(text.substr(split));
  const std::optional<double> v = ParseNumber(number);
  if (!v || !std::isfinite(*v)) throw std::invalid_argument("not a number");
  if (symbol.empty()) return *v;
  const std::optional<Unit> u = LookUpUnit(symbol);
  if (!u) throw std::invalid_argument("unknown unit '" + std::string(symbol) + "'");
  if (u->dimension != expected)
    throw std::invalid_argument("unit '" + std::string(symbol) + "' is a " +
                                std::string(DimensionName(u->dimension)) + ", expected a " +
                                std::string(DimensionName(expected)));
  return *v * u->to_si;
}

double ParseQuantityGlued(std::string text, Dimension expected) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool exponent = (c == 'e' || c == 'E') && i + 1 < text.size() &&
                          (std::isdigit(static_cast<unsigned char>(text[i + 1])) || text[i + 1] == '-' ||
                           text[i + 1] == '+');
    if (std::isalpha(static_cast<unsigned char>(c)) && !exponent) {
      if (i > 0 && text[i - 1] != ' ') text.insert(i, " ");
      break;
    }
  }
  return ParseQuantity(text, expected);
}

std::string ShortestNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace mcswift::data
