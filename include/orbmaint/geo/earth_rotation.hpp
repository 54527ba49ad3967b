// orbmaint/geo/earth_rotation.hpp: Julian date, sidereal time and longitude, as in Chouw (2013).
//
//   JD (Vallado alg. 14) = 367 Y - floor(7 (Y + floor((M + 9)/12))/4) + floor(275 M/9) + D + 1721013.5
//                          + ((s/60 + min)/60 + h)/24
//   T = (JD - 2451545)/36525
//   GMST (IAU-82, Vallado eq. 3-43) = 67310.54841 s + (876600 h * 3600 + 8640184.812866) T
//                                     + 0.093104 T^2 - 6.2e-6 T^3   (seconds; /240 -> degrees)
//   Four-term nutation (Eagle gast1, Meeus ch. 22), arcseconds:
//     dpsi = -17.20 sin Om - 1.32 sin 2L - 0.23 sin 2L' + 0.21 sin 2 Om
//     deps =   9.20 cos Om + 0.57 cos 2L + 0.10 cos 2L' - 0.09 cos 2 Om
//     L = 280.4665 + 36000.7698 T, L' = 218.3165 + 481267.8813 T, Om = 125.04452 - 1934.136261 T (deg)
//   eps = 23 deg 26' 21.448" - 46.815" T - 0.00059" T^2 + 0.001813" T^3 + deps
//   GAST = GMST + dpsi cos eps;   r_ecef = R3(GAST) r_eci (the inertial vector turned by -GAST about
//   the pole);   longitude = atan2(y_ecef, x_ecef)
// UTC is used for UT1 and TT alike, as in the document.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "orbmaint/geo/elements.hpp"

namespace orbmaint::geo {

inline double julian_date(int year, int month, int day, int hour, int minute, double second) {
  return 367.0 * year - std::floor(7.0 * (year + std::floor((month + 9) / 12.0)) / 4.0) +
         std::floor(275.0 * month / 9.0) + day + 1721013.5 + ((second / 60.0 + minute) / 60.0 + hour) / 24.0;
}

inline double julian_centuries(double jd) { return (jd - 2451545.0) / 36525.0; }

// Greenwich mean sidereal time, degrees in [0, 360).
inline double gmst_deg(double jd) {
  const double t = julian_centuries(jd);
  const double sec = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t * t * t;
  double deg = std::fmod(sec / 240.0, 360.0);
  return deg < 0.0 ? deg + 360.0 : deg;
}

struct Nutation {
  double dpsi_arcsec, deps_arcsec, eps_deg;
};

inline Nutation nutation(double jd) {
  const double t = julian_centuries(jd);
  const double l = (280.4665 + 36000.7698 * t) * kDeg;
  const double lp = (218.3165 + 481267.8813 * t) * kDeg;
  const double om = (125.04452 - 1934.136261 * t) * kDeg;
  Nutation n{};
  n.dpsi_arcsec = -17.20 * std::sin(om) - 1.32 * std::sin(2 * l) - 0.23 * std::sin(2 * lp) + 0.21 * std::sin(2 * om);
  n.deps_arcsec = 9.20 * std::cos(om) + 0.57 * std::cos(2 * l) + 0.10 * std::cos(2 * lp) - 0.09 * std::cos(2 * om);
  const double eps0 =
      23.0 + 26.0 / 60.0 + 21.448 / 3600.0 + (-46.815 * t - 0.00059 * t * t + 0.001813 * t * t * t) / 3600.0;
  n.eps_deg = eps0 + n.deps_arcsec / 3600.0;
  return n;
}

// Greenwich apparent sidereal time, degrees in [0, 360).
inline double gast_deg(double jd) {
  const Nutation n = nutation(jd);
  double deg = std::fmod(gmst_deg(jd) + n.dpsi_arcsec / 3600.0 * std::cos(n.eps_deg * kDeg), 360.0);
  return deg < 0.0 ? deg + 360.0 : deg;
}

// The rotation from the inertial frame to the Earth-fixed one for a sidereal angle theta (radians):
// R3(theta), a turn of the vector by -theta about the pole.
inline Eigen::Matrix3d earth_fixed_rotation(double theta) {
  return Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// East longitude of an Earth-fixed position, degrees in (-180, 180].
inline double longitude_of_earth_fixed(const Eigen::Vector3d& r_ecef) {
  double lon = std::atan2(r_ecef.y(), r_ecef.x()) / kDeg;
  if (lon <= -180.0) lon += 360.0;
  return lon;
}

// East longitude of an inertial position at Julian date jd with the document's sidereal time.
inline double longitude_deg(const Eigen::Vector3d& r_eci, double jd) {
  return longitude_of_earth_fixed(earth_fixed_rotation(gast_deg(jd) * kDeg) * r_eci);
}

}  // namespace orbmaint::geo
