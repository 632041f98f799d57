#pragma once
/// @file
/// Angle units. Every angle inside the code is in radians; degrees appear only at the edges
/// (configuration files, logs, reports). The conversions keep the order of operations of
/// `x * 180 / pi` and `x * pi / 180`, so they round exactly as those expressions do.

namespace librarian::units {

/// pi, to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// Degrees in one radian (180 / pi).
inline constexpr double kDegreesPerRadian = 180.0 / kPi;
/// Radians in one degree (pi / 180): `x * kRadiansPerDegree` rounds as `x * (pi / 180)`.
inline constexpr double kRadiansPerDegree = kPi / 180.0;

/// Radians to degrees.
constexpr double degrees(double radians) { return radians * 180.0 / kPi; }
/// Degrees to radians.
constexpr double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace librarian::units
