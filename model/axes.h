// The two axis systems a force or moment is given in (MODEL.md "Units,
// frames, signs"; TYDEX's W and C axes). W is the road's: x forward, y
// lateral, z up along the road's normal. C is the wheel's: the same x, y
// along the spin axis (e_a), z in the wheel plane (-e_r); it is W rotated
// by the camber g about x. With e_a = (cos g, sin g) and -e_r =
// (-sin g, cos g) in W's (y, z):
//   y_C =  y_W cos g + z_W sin g,   z_C = -y_W sin g + z_W cos g.
// x components (Fx, Mx) are the same in both. Templated on the scalar.
#pragma once

#include <cmath>

namespace mcswift::model {

template <class T>
struct YZ {
  T y, z;
};

// A vector's (y, z) in C axes from its (y, z) in W axes, at camber g (rad).
template <class T>
YZ<T> WheelFromRoad(const T& y, const T& z, double camber) {
  const double c = std::cos(camber), s = std::sin(camber);
  return {y * T(c) + z * T(s), z * T(c) - y * T(s)};
}

// A vector's (y, z) in W axes from its (y, z) in C axes: the inverse.
template <class T>
YZ<T> RoadFromWheel(const T& y, const T& z, double camber) {
  const double c = std::cos(camber), s = std::sin(camber);
  return {y * T(c) - z * T(s), z * T(c) + y * T(s)};
}

}  // namespace mcswift::model
