// orbmaint/geo/two_burn.hpp: the last station-acquisition delta-V split into two tangential burns
// (Chouw 2013; the decoded inputs and every reading choice are in docs/geo-study.md).
//
//   A = (mu/omega_E^2)^(1/3) (42164.17 km), drift D = -1.5 (a - A)/A (radians of longitude per radian
//   of Earth rotation, reported in deg/day as D * omega_E * 86400 s: the sidereal day, 360.9856 deg),
//   and a tangential dV changes it by -3 dV/V, so the dV that nulls the drift D0 is dV = D0 V/3,
//   computed once ("based on one impulse") and split: dV1 = x dV, dV2 = (1 - x) dV, along the
//   velocity at the burn epochs t1 and t1 + separation. V is |v| at the first burn by default
//   (the document's "magnitude of velocity vector"), or V_GEO = sqrt(mu/A).
// Two propagators: exact Kepler (kepler.hpp) and the document's fixed-step RK4 at 10 s on a grid
// anchored at the epoch, whose step is split at a burn epoch (rk4_twobody.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <vector>

#include "orbmaint/geo/earth_rotation.hpp"
#include "orbmaint/geo/elements.hpp"
#include "orbmaint/geo/kepler.hpp"
#include "orbmaint/geo/rk4_twobody.hpp"

namespace orbmaint::geo {

inline double geo_radius(double mu = kMuEarth) { return std::cbrt(mu / (kOmegaEarth * kOmegaEarth)); }
inline double drift_rate(double a, double mu = kMuEarth) {
  const double A = geo_radius(mu);
  return -1.5 * (a - A) / A;
}
inline double drift_deg_per_day(double d) { return d * kOmegaEarth * 86400.0 / kDeg; }

enum class Propagator { kepler, rk4 };
enum class DvReference { v_burn, v_geo };

struct TwoBurnSettings {
  StateRV s0;                // state at the epoch (t = 0)
  double jd0 = 0.0;          // Julian date of the epoch
  double t_after = 86400.0;  // propagation after the second burn, s
  Propagator propagator = Propagator::kepler;
  double rk4_step = 10.0;  // s
  DvReference dv_reference = DvReference::v_burn;
  double mu = kMuEarth;
  // Inertial -> Earth-fixed rotation at a UTC Julian date: the document's sidereal time unless the
  // study chooses another time model (time_model.hpp).
  std::function<Eigen::Matrix3d(double jd_utc)> to_earth_fixed = [](double jd) {
    return earth_fixed_rotation(gast_deg(jd) * kDeg);
  };
};

// East longitude (degrees, (-180, 180]) of an inertial position t seconds after the epoch.
inline double longitude_at(const Eigen::Vector3d& r, double t, const TwoBurnSettings& cfg) {
  return longitude_of_earth_fixed(cfg.to_earth_fixed(cfg.jd0 + t / 86400.0) * r);
}

// Propagates from t_from to t_to (seconds since the epoch); on_step(t, state) after each RK4 step.
template <class OnStep>
StateRV propagate(const StateRV& s, double t_from, double t_to, const TwoBurnSettings& cfg, OnStep&& on_step) {
  if (cfg.propagator == Propagator::kepler) {
    const StateRV out = kepler_propagate(s, t_to - t_from, cfg.mu);
    on_step(t_to, out);
    return out;
  }
  // RK4 on the epoch grid k*h: first a partial step up to the next grid point.
  StateRV x = s;
  double t = t_from;
  const double h = cfg.rk4_step;
  const double next = std::ceil(t / h) * h;
  if (next > t && next < t_to) {
    x = rk4_step(x, next - t, cfg.mu);
    t = next;
    on_step(t, x);
  }
  return rk4_propagate(x, t, t_to, h, on_step, cfg.mu);
}

inline StateRV propagate(const StateRV& s, double t_from, double t_to, const TwoBurnSettings& cfg) {
  return propagate(s, t_from, t_to, cfg, [](double, const StateRV&) {});
}

// An impulse dv (km/s) along the velocity.
inline StateRV tangential_burn(const StateRV& s, double dv) {
  const double v = s.v.norm();
  return {s.r, s.v + (dv / v) * s.v};
}

// The single-impulse delta-V (km/s) that nulls the drift of the orbit through state s.
inline double drift_nulling_dv(const StateRV& s, const TwoBurnSettings& cfg) {
  const double d0 = drift_rate(semi_major_axis(s, cfg.mu), cfg.mu);
  const double v = cfg.dv_reference == DvReference::v_burn ? s.v.norm() : std::sqrt(cfg.mu / geo_radius(cfg.mu));
  return d0 * v / 3.0;
}

struct TwoBurnOutcome {
  double ecc, drift_deg_day, lon_deg, dv1_m_s, dv2_m_s;
};

inline TwoBurnOutcome outcome_of(const StateRV& s, double t, double dv1, double dv2, const TwoBurnSettings& cfg) {
  const double a = semi_major_axis(s, cfg.mu);
  return {eccentricity_vector(s, cfg.mu).norm(), drift_deg_per_day(drift_rate(a, cfg.mu)), longitude_at(s.r, t, cfg),
          dv1 * 1e3, dv2 * 1e3};
}

// One case: from the state at the first burn epoch t1, burns of x*dv and (1-x)*dv `sep` apart,
// then t_after of coasting. on_step(t, state) sees every propagated point (for histories).
template <class OnStep>
TwoBurnOutcome run_two_burn(const StateRV& at_t1, double t1, double sep, double ratio, double dv_total,
                            const TwoBurnSettings& cfg, OnStep&& on_step) {
  const double dv1 = ratio * dv_total, dv2 = (1.0 - ratio) * dv_total;
  StateRV s = tangential_burn(at_t1, dv1);
  s = propagate(s, t1, t1 + sep, cfg, on_step);
  s = tangential_burn(s, dv2);
  const double t_end = t1 + sep + cfg.t_after;
  s = propagate(s, t1 + sep, t_end, cfg, on_step);
  return outcome_of(s, t_end, dv1, dv2, cfg);
}

inline TwoBurnOutcome run_two_burn(const StateRV& at_t1, double t1, double sep, double ratio, double dv_total,
                                   const TwoBurnSettings& cfg) {
  return run_two_burn(at_t1, t1, sep, ratio, dv_total, cfg, [](double, const StateRV&) {});
}

}  // namespace orbmaint::geo
