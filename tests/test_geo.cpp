// tests/test_geo.cpp: the GEO two-burn study's physics and time scales.
#include <catch2/catch.hpp>

#include <cmath>

#include "orbmaint/geo/time_model.hpp"
#include "orbmaint/geo/two_burn.hpp"

using namespace orbmaint::geo;

namespace {

constexpr double kEps = 2.220446049250313e-16;

// A near-geostationary orbit like the document's Run A (degrees read as degrees).
StateRV run_a_state() {
  return elements_to_state(
      {42086.0, 3.1444358e-5, 0.112549692 * kDeg, -0.691284657 * kDeg, 3.1385711011 * kDeg, -0.182442757 * kDeg});
}

double period(double a) { return 2.0 * kPi * std::sqrt(a * a * a / kMuEarth); }

}  // namespace

TEST_CASE("elements -> state -> elements round trips", "[geo]") {
  const Elements in{42300.0, 0.01, 3.0 * kDeg, 40.0 * kDeg, 70.0 * kDeg, 200.0 * kDeg};
  const Elements out = state_to_elements(elements_to_state(in));
  CHECK(out.a == Approx(in.a).epsilon(1e-13));
  CHECK(out.e == Approx(in.e).epsilon(1e-10));
  CHECK(out.i == Approx(in.i).epsilon(1e-12));
  CHECK(out.raan == Approx(in.raan).epsilon(1e-12));
  CHECK(out.argp == Approx(in.argp).epsilon(1e-9));
  CHECK(out.nu == Approx(in.nu).epsilon(1e-9));
  // A circular equatorial orbit at A has the geostationary speed.
  const StateRV geo = elements_to_state({geo_radius(), 0.0, 0.0, 0.0, 0.0, 0.0});
  CHECK(geo.v.norm() == Approx(std::sqrt(kMuEarth / geo_radius())).epsilon(1e-15));
  CHECK(geo_radius() == Approx(42164.17).margin(0.01));  // the document's A = 42164 km
}

TEST_CASE("Julian date and sidereal time match published worked examples", "[geo][time]") {
  // Vallado, Fundamentals of Astrodynamics and Applications, Example 3-4: 1996 October 26, 14:20 UT
  // -> JD 2,450,383.097 222 22.
  CHECK(julian_date(1996, 10, 26, 14, 20, 0.0) == Approx(2450383.09722222).margin(1e-8));
  // Vallado Example 3-5: 1992 August 20, 12:14 UT1 -> JD 2,448,855.009 722, GMST 152.578 787 810 deg.
  const double jd = julian_date(1992, 8, 20, 12, 14, 0.0);
  CHECK(jd == Approx(2448855.009722).margin(1e-6));
  CHECK(gmst_deg(jd) == Approx(152.578787810).margin(1e-8));
  // Meeus, Astronomical Algorithms, Example 12.a: 1987 April 10, 0h UT -> GMST 13h 10m 46.3668s.
  CHECK(gmst_deg(2446895.5) / 15.0 == Approx(13.0 + 10.0 / 60.0 + 46.3668 / 3600.0).margin(1e-7));
  // The four-term nutation stays within its amplitude (|dpsi| <= 17.2 + 1.32 + 0.23 + 0.21 arcsec),
  // and GAST differs from GMST by dpsi cos(eps).
  const Nutation n = nutation(jd);
  CHECK(std::fabs(n.dpsi_arcsec) <= 18.96);
  CHECK(n.eps_deg == Approx(23.44).margin(0.01));
  CHECK(gast_deg(jd) - gmst_deg(jd) == Approx(n.dpsi_arcsec / 3600.0 * std::cos(n.eps_deg * kDeg)).margin(1e-12));
}

TEST_CASE("longitude: a geostationary satellite stays put, wrapped to -180 < lon <= 180", "[geo][time]") {
  const double jd0 = julian_date(2012, 3, 28, 12, 13, 31.0);
  const StateRV geo = elements_to_state({geo_radius(), 0.0, 0.0, 0.0, 0.0, 0.0});
  const double lon0 = longitude_deg(geo.r, jd0);
  CHECK(lon0 > -180.0);
  CHECK(lon0 <= 180.0);
  // One day later at the same orbital rate (the sidereal rate): the longitude is unchanged to the
  // precession/nutation drift of GAST (a few 1e-5 deg/day).
  const StateRV later = kepler_propagate(geo, 86400.0);
  CHECK(std::fabs(longitude_deg(later.r, jd0 + 1.0) - lon0) < 1e-3);
}

TEST_CASE("Kepler propagation conserves energy and angular momentum to round-off", "[geo][kepler]") {
  const StateRV s0 = run_a_state();
  const double e0 = specific_energy(s0);
  const Eigen::Vector3d h0 = s0.r.cross(s0.v);
  StateRV s = s0;
  for (int k = 0; k < 100; ++k) s = kepler_propagate(s, 8640.0);  // 10 days in 100 hops
  CHECK(std::fabs(specific_energy(s) - e0) <= 200 * kEps * std::fabs(e0));
  CHECK((s.r.cross(s.v) - h0).norm() <= 200 * kEps * h0.norm());
  // After exactly one period it is back where it started.
  const StateRV back = kepler_propagate(s0, period(semi_major_axis(s0)));
  CHECK((back.r - s0.r).norm() <= 1e-7);  // km: 1e-12 relative
}

TEST_CASE("the document's RK4 agrees with Kepler to its truncation error (16x per halving)", "[geo][rk4]") {
  const StateRV s0 = run_a_state();
  const double t = 2.0 * 86400.0;
  const StateRV exact = kepler_propagate(s0, t);
  // Steps of 160, 80, 40 s show the order; at 10 s the error (5e-9 km) is near round-off.
  const double e160 = (rk4_propagate(s0, 0.0, t, 160.0).r - exact.r).norm();
  const double e80 = (rk4_propagate(s0, 0.0, t, 80.0).r - exact.r).norm();
  const double e40 = (rk4_propagate(s0, 0.0, t, 40.0).r - exact.r).norm();
  const double e10 = (rk4_propagate(s0, 0.0, t, 10.0).r - exact.r).norm();
  INFO("RK4 position errors after 2 days: h=160 s " << e160 << " km, 80 s " << e80 << ", 40 s " << e40 << ", 10 s "
                                                    << e10);
  CHECK(e160 / e80 == Approx(16.0).epsilon(0.1));
  CHECK(e80 / e40 == Approx(16.0).epsilon(0.1));
  CHECK(e10 < 1e-6);  // km: the 10 s step of the document is far below any effect studied
  // A burn epoch off the 10 s grid splits the step: both propagators land on it.
  TwoBurnSettings cfg;
  cfg.propagator = Propagator::rk4;
  const StateRV a = propagate(s0, 0.0, 42389.0, cfg);
  CHECK((a.r - kepler_propagate(s0, 42389.0).r).norm() < 1e-6);
}

TEST_CASE("one burn of the whole delta-V nulls the drift to first order", "[geo][physics]") {
  TwoBurnSettings cfg;
  cfg.s0 = run_a_state();
  const double d0 = drift_deg_per_day(drift_rate(semi_major_axis(cfg.s0)));
  CHECK(d0 == Approx(1.0039).margin(1e-4));  // the document's "1 deg/day (eastward)"
  const StateRV at = propagate(cfg.s0, 0.0, 42389.0, cfg);
  const double dv = drift_nulling_dv(at, cfg);
  CHECK(dv * 1e3 == Approx(2.853).margin(1e-3));  // m/s, with V = |v| at the burn
  const TwoBurnOutcome one = run_two_burn(at, 42389.0, 12 * 3600.0, 1.0, dv, cfg);
  // Second-order remainder ~ D0^2: below 1 % of the initial drift.
  CHECK(std::fabs(one.drift_deg_day) < 0.01 * d0);
  CHECK(one.dv2_m_s == 0.0);
}

TEST_CASE("two equal burns half an orbit apart cancel the eccentricity they add", "[geo][physics]") {
  TwoBurnSettings cfg;
  cfg.s0 = elements_to_state({42086.0, 0.0, 0.0, 0.0, 0.0, 0.0});  // circular, drifting east
  const double dv = drift_nulling_dv(cfg.s0, cfg);
  const double half = 0.5 * period(42086.0);
  const TwoBurnOutcome single = run_two_burn(cfg.s0, 0.0, half, 1.0, dv, cfg);
  const TwoBurnOutcome split = run_two_burn(cfg.s0, 0.0, half, 0.5, dv, cfg);
  // One burn leaves e = 2 dV/V; two halves half an orbit apart leave only second-order terms.
  CHECK(single.ecc == Approx(2.0 * dv / cfg.s0.v.norm()).epsilon(2e-3));
  CHECK(split.ecc < 0.01 * single.ecc);
  CHECK(std::fabs(split.drift_deg_day) < 0.01);
}

namespace {

// A UTC date as the study's Julian date, and its TT and UT1 built here from ERFA's leap-second table
// (eraDat) and the definitions TT = TAI + 32.184 s, UT1 = UTC + dut1: not through time_model.hpp's route.
struct Epoch {
  int y, mo, d, h, mi;
  double s, dut1;
};

double tt_minus_utc_s(const Epoch& e) {
  double dat = 0.0;
  REQUIRE(eraDat(e.y, e.mo, e.d, 0.0, &dat) == 0);
  return dat + 32.184;
}

const Epoch kEpochs[] = {{2012, 3, 29, 0, 0, 0.0, -0.5051893},  // Run A's first day; IERS Bulletin B 291
                         {2012, 3, 30, 17, 45, 12.5, -0.5062},
                         {2000, 1, 1, 12, 0, 0.0, 0.3554},
                         {2019, 11, 5, 3, 17, 41.0, -0.16}};

}  // namespace

TEST_CASE("erfa time model: TT and UT1 and the rotations agree with ERFA taken another way", "[geo][time][erfa]") {
  for (const Epoch& e : kEpochs) {
    const double jd = julian_date(e.y, e.mo, e.d, e.h, e.mi, e.s);
    INFO("epoch " << e.y << "-" << e.mo << "-" << e.d << " " << e.h << ":" << e.mi << ":" << e.s);
    const TimeScales t = time_scales(jd, e.dut1);
    const double utc_b = jd - 2400000.5;
    CHECK((t.tt_a - 2400000.5 + t.tt_b - utc_b) * 86400.0 == Approx(tt_minus_utc_s(e)).margin(1e-5));
    CHECK((t.ut1_a - 2400000.5 + t.ut1_b - utc_b) * 86400.0 == Approx(e.dut1).margin(1e-5));
    const double tt_b = utc_b + tt_minus_utc_s(e) / 86400.0, ut1_b = utc_b + e.dut1 / 86400.0;

    // True of date: R3(GAST) with GAST = GMST(IAU 2006) + equation of the equinoxes (IAU 2006/2000A).
    const double gast = eraGmst06(2400000.5, ut1_b, 2400000.5, tt_b) + eraEe06a(2400000.5, tt_b);
    const Eigen::Matrix3d tod = inertial_to_earth_fixed({TimeModel::erfa, Frame::tod, e.dut1}, jd);
    double rz[3][3];
    eraIr(rz);
    eraRz(gast, rz);
    // GCRS: the equinox-based route, R3(GAST) times the bias-precession-nutation matrix, against
    // the implementation's CIO-based celestial-to-terrestrial matrix (they agree to micro-arcseconds).
    double npb[3][3], c2t[3][3];
    eraPnm06a(2400000.5, tt_b, npb);
    eraRxr(rz, npb, c2t);
    const Eigen::Matrix3d gcrs = inertial_to_earth_fixed({TimeModel::erfa, Frame::gcrs, e.dut1}, jd);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        CHECK(tod(i, j) == Approx(rz[i][j]).margin(1e-11));    // 2 micro-arcseconds
        CHECK(gcrs(i, j) == Approx(c2t[i][j]).margin(1e-10));  // 20 micro-arcseconds
      }
  }
  // Outside the leap-second table: refused, not extrapolated silently.
  CHECK_THROWS_AS(time_scales(julian_date(1950, 1, 1, 0, 0, 0.0), 0.0), std::domain_error);
}

TEST_CASE("erfa time model: longitudes differ from the document's by UT1 - UTC and nutation only",
          "[geo][time][erfa]") {
  // Over Run A's three days: lon_document - lon_erfa = dut1 x (sidereal/solar rate) x 15"/s, plus the
  // difference of the equations of the equinoxes (IAU 2000A against the document's four terms), plus
  // the precession term by which IAU 2006 GMST differs from the 1982 expression (-0.019" in 2012,
  // ERFA's eraGmst06 - eraGmst82 at the same instant). What is left is round-off and the document's
  // own GMST against ERFA's 1982 one: below 1e-4".
  const double dut1 = -0.5051893;
  const EarthOrientation erfa{TimeModel::erfa, Frame::tod, dut1};
  const EarthOrientation doc{};
  const Eigen::Vector3d r = run_a_state().r;
  const double jd0 = julian_date(2012, 3, 29, 0, 0, 0.0);
  double worst = 0.0;
  for (int k = 0; k <= 72; ++k) {
    const double jd = jd0 + k / 24.0;
    const double lon_doc = longitude_of_earth_fixed(inertial_to_earth_fixed(doc, jd) * r);
    const double lon_erfa = longitude_of_earth_fixed(inertial_to_earth_fixed(erfa, jd) * r);
    CHECK(lon_doc == longitude_deg(r, jd));                 // the document model is the study's chain itself
    const double tt_b = jd - 2400000.5 + 66.184 / 86400.0;  // TAI - UTC = 34 s in March 2012
    const Nutation n = nutation(jd);
    const double ee_doc_arcsec = n.dpsi_arcsec * std::cos(n.eps_deg * kDeg);
    const double ee_erfa_arcsec = eraEe06a(2400000.5, tt_b) / kDeg * 3600.0;
    const double ut1_arcsec = dut1 * 1.00273781191135448 * 15.0;
    const double utc_b = jd - 2400000.5;
    const double precession_arcsec =
        (eraGmst06(2400000.5, utc_b, 2400000.5, tt_b) - eraGmst82(2400000.5, utc_b)) / kDeg * 3600.0;
    CHECK(std::fabs(precession_arcsec) < 0.02);
    const double expected = ut1_arcsec + (ee_erfa_arcsec - ee_doc_arcsec) + precession_arcsec;
    const double residual = (lon_doc - lon_erfa) * 3600.0 - expected;
    worst = std::fmax(worst, std::fabs(residual));
    CHECK(std::fabs((lon_doc - lon_erfa) * 3600.0) > 7.0);  // the UT1 term (7.6") dominates
  }
  INFO("largest residual " << worst << " arcsec");
  CHECK(worst < 1e-4);
}
