// orbmaint/geo/time_model.hpp: the time scales and the inertial frame that turn the study's inertial
// positions into Earth-fixed ones (and so into longitudes).
//
//   document  the 2013 study's chain (earth_rotation.hpp): UTC serves as UT1 and as TT, IAU-82 GMST
//             plus a four-term equation of the equinoxes, and the elements are true-of-date. The
//             default: it reproduces the study's numbers.
//   erfa      UT1 = UTC + dut1_s and TT = TAI + 32.184 s with TAI - UTC from ERFA's leap-second table,
//             then, by frame:
//     tod     R3(GAST), ERFA's Greenwich apparent sidereal time (IAU 2006 precession, IAU 2000A
//             nutation) from UT1 and TT; the elements are true-of-date, as the document reads them.
//     gcrs    ERFA's celestial-to-terrestrial matrix (IAU 2006/2000A, CIO based) from TT and UT1; the
//             elements are in the GCRS (the J2000-aligned frame). Polar motion is taken as zero: it
//             tilts the pole by x_p, y_p ~ 0.3" and leaves an equatorial longitude unchanged to first
//             order.
// The erfa model needs liberfa (the IAU SOFA routines, Debian liberfa-dev; link with -lerfa).
#pragma once

#include <erfa.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "orbmaint/geo/earth_rotation.hpp"

namespace orbmaint::geo {

enum class TimeModel { document, erfa };
enum class Frame { tod, gcrs };

inline const char* name_of(TimeModel m) { return m == TimeModel::document ? "document" : "erfa"; }
inline const char* name_of(Frame f) { return f == Frame::tod ? "tod" : "gcrs"; }

struct EarthOrientation {
  TimeModel time_model = TimeModel::document;
  Frame frame = Frame::tod;
  double dut1_s = 0.0;  // UT1 - UTC, seconds (erfa only; IERS Bulletin A or B)
};

// UT1 and TT of a UTC Julian date, each as ERFA's two-part Julian date (2400000.5 + MJD).
struct TimeScales {
  double ut1_a, ut1_b, tt_a, tt_b;
};

// Throws std::domain_error for a date outside ERFA's leap-second table (before 1960 or too far
// beyond its last entry for the table to be trusted).
inline TimeScales time_scales(double jd_utc, double dut1_s) {
  const double utc_a = 2400000.5, utc_b = jd_utc - 2400000.5;  // exact: the two are within a factor 2
  TimeScales t{};
  double tai_a = 0.0, tai_b = 0.0;
  if (eraUtctai(utc_a, utc_b, &tai_a, &tai_b) != 0 || eraUtcut1(utc_a, utc_b, dut1_s, &t.ut1_a, &t.ut1_b) != 0)
    throw std::domain_error(
        "outside ERFA's leap-second table (UTC from 1960 to a few years after the table's last leap second)");
  eraTaitt(tai_a, tai_b, &t.tt_a, &t.tt_b);
  return t;
}

// The rotation taking an inertial vector (the elements' frame) to the Earth-fixed frame at a UTC
// Julian date.
inline Eigen::Matrix3d inertial_to_earth_fixed(const EarthOrientation& m, double jd_utc) {
  if (m.time_model == TimeModel::document) return earth_fixed_rotation(gast_deg(jd_utc) * kDeg);
  const TimeScales t = time_scales(jd_utc, m.dut1_s);
  if (m.frame == Frame::tod) return earth_fixed_rotation(eraGst06a(t.ut1_a, t.ut1_b, t.tt_a, t.tt_b));
  double c2t[3][3];
  eraC2t06a(t.tt_a, t.tt_b, t.ut1_a, t.ut1_b, 0.0, 0.0, c2t);
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = c2t[i][j];
  return r;
}

}  // namespace orbmaint::geo
