// angles.h — the one degree-to-radian factor. Interfaces take degrees where a person types
// them (rolls, fields of view, bin widths); the geometry inside works in radians.
#pragma once

namespace graspd {

inline constexpr double kRadiansPerDegree = 0.017453292519943295;  // π / 180, as a double

}  // namespace graspd
