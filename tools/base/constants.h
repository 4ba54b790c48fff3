#pragma once
// Constants shared by every module.

namespace asmv {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;
/// Millimetres per metre: scene files may be in mm, Bullet works in mm, the API in m.
inline constexpr double kMmPerM = 1000.0;
/// How far from 1 the length of a quaternion typed by hand may be: written with a few digits
/// it is unit to about 1e-4; farther off is a typo.
inline constexpr double kUnitQuaternionTolerance = 1e-3;

}  // namespace asmv
