// orbmaint/leo/problem.hpp: one LEO maintenance run, fully specified and checked.
//
// The control law of Gardner (1994): thrust turns on when the radius has decayed to
// r_th = r0 - dr and the specific energy is at most E_th, and turns off when E reaches E_th.
// All values are nondimensional (Appendix B units); time is counted in orbits of 2*pi.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "orbmaint/leo/model.hpp"

namespace orbmaint::leo {

enum class Law { sliding, legacy };
// cvode and cvode_bdf (SUNDIALS) live in the compiled library: orbmaint::leo::run_trajectory.
enum class IntegratorKind { dopri5, rk4, taylor, cvode, cvode_bdf };

inline const char* to_string(Law law) { return law == Law::sliding ? "sliding" : "legacy"; }
inline const char* to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::dopri5: return "dopri5";
    case IntegratorKind::rk4: return "rk4";
    case IntegratorKind::taylor: return "taylor";
    case IntegratorKind::cvode: return "cvode";
    case IntegratorKind::cvode_bdf: return "cvode-bdf";
  }
  return "?";
}

inline bool uses_tolerance(IntegratorKind k) { return k != IntegratorKind::rk4; }

inline bool parse_law(const std::string& name, Law& out) {
  for (Law l : {Law::sliding, Law::legacy})
    if (name == to_string(l)) {
      out = l;
      return true;
    }
  return false;
}

inline bool parse_integrator(const std::string& name, IntegratorKind& out) {
  for (IntegratorKind k : {IntegratorKind::dopri5, IntegratorKind::rk4, IntegratorKind::taylor, IntegratorKind::cvode,
                           IntegratorKind::cvode_bdf})
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

struct Problem {
  Spacecraft sc{};
  double r0 = 1.0;              // initial radius (circular start), r_b
  double m0 = 1.0;              // initial mass, m_b
  double dr = 0.001035681;      // orbital decay allowed before thrusting: r_th = r0 - dr
  double eth = -0.499492695;    // cut-off specific energy E_th, mu/r_b
  double orbits = 50.0;         // length of the run, orbits of 2*pi time units
  double r_perturbation = 0.0;  // added to the initial radius only (conditioning checks), r_b
  double dry_mass = 0.0;        // sliding law: the mass with the propellant spent, m_b (0: none, see
                                // kNoDryMassLimit)
};

// Without a dry mass the whole mass is propellant, and the limit is m -> 0. The model's drag and
// thrust accelerations grow as 1/m, so no integrator can reach m = 0 itself (its steps shrink with
// m); the run stops thrusting at this fraction of m0 instead, which is zero for every purpose of
// the result.
inline constexpr double kNoDryMassLimit = 1e-6;
inline double mass_limit(const Problem& p) { return p.dry_mass > 0.0 ? p.dry_mass : kNoDryMassLimit * p.m0; }

// The start of every run: circular at r0 (+ r_perturbation), thetadot = r^-3/2, mass m0.
inline State initial_state(const Problem& p) {
  const double r = p.r0 + p.r_perturbation;
  return {r, 0.0, 0.0, std::pow(1.0 / r, 1.5), p.m0};
}

// How to integrate. Fields a law does not use are ignored by it.
struct Options {
  Law law = Law::sliding;
  IntegratorKind integrator = IntegratorKind::taylor;
  double tol = 1e-12;               // dopri5, taylor and cvode: rtol = atol
  double steps_per_orbit = 5000.0;  // rk4 and legacy: fixed steps per 2*pi (legacy STEP = 1/this)
  double print_interval = 0.0;      // series output every this many orbits; 0 = no series
  long max_steps = 100'000'000;     // budget: a run never hangs (at most kMaxBudget)
  long max_events = 1'000'000;      // budget on mode switches and extrema
  double decay_floor = 0.985;       // sliding: r below this ends the run with status "decayed"
  std::vector<double> horizons;     // sliding: also report the run over [0, h] for each h, orbits
  double settle_window = 0.0;       // sliding: the band is settled after this many orbits without
                                    // growth (0: no settle detection); see kSettleTolerance
  bool until_settled = false;       // sliding: stop once settled (and past the last horizon)
  // When set, asked every kStopPollSteps steps whether to stop (with stop_context); true ends the
  // run by RunStopped. For a caller that must stop a long run on request (Python's Ctrl-C); the
  // command line and the catalogue leave it null and stop between runs instead.
  bool (*stop_requested)(void* context) = nullptr;
  void* stop_context = nullptr;
};

// A run ended early by Options::stop_requested. The run has no result.
class RunStopped : public std::runtime_error {
 public:
  RunStopped() : std::runtime_error("run stopped on request") {}
};

// How often a run asks Options::stop_requested: a few microseconds of work apart.
inline constexpr long kStopPollSteps = 256;
inline void poll_stop(const Options& o, long steps) {
  if (o.stop_requested != nullptr && steps % kStopPollSteps == 0 && o.stop_requested(o.stop_context))
    throw RunStopped();
}

// The largest step or event budget a run accepts: 1e5 orbits of 1e7 fixed steps each.
inline constexpr long kMaxBudget = 1'000'000'000'000L;
// The most series records a run may collect (each is 14 doubles in memory and one CSV row).
inline constexpr double kMaxSeriesRows = 1e6;
// The band envelope grows when r_max rises, or r_min falls, by more than this relative amount
// from its values at the last growth.
inline constexpr double kSettleTolerance = 1e-9;
// The default window, for until_settled without one: the 47.5 km band of the Appendix D spacecraft
// stays flat from orbit 67 to past orbit 360 and then grows until orbit 660, so a window of a few
// hundred orbits can be fooled; 500 is not, there.
inline constexpr double kDefaultSettleWindow = 500.0;

// One-line message naming the parameter and what it may be; thrown on bad input.
class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(const std::string& param, const std::string& allowed)
      : std::invalid_argument(param + ": " + allowed), param_(param) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

// A value in a message: the shortest decimal that reads back as the same double (0.98, not
// 0.97999999999999998).
inline std::string number_text(double v) {
  char buf[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

inline void require(bool ok, const char* param, const char* allowed) {
  if (!ok) throw InvalidInput(param, allowed);
}

inline void validate(const Problem& p, const Options& o) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(p.sc.td) && p.sc.td >= 0.0, "td", "must be a finite number >= 0");
  require(finite(p.sc.bbar) && p.sc.bbar > 0.0, "bbar", "must be a finite number > 0");
  require(finite(p.sc.pbar) && p.sc.pbar >= 0.0, "pbar", "must be a finite number >= 0");
  require(finite(p.sc.beta_bar) && p.sc.beta_bar >= 0.0, "beta_bar", "must be a finite number >= 0");
  require(finite(p.sc.alpha_deg) && std::fabs(p.sc.alpha_deg) < 90.0, "alpha_deg",
          "must be a finite angle with |alpha| < 90 degrees");
  require(finite(p.r0) && p.r0 > 0.0, "r0", "must be a finite number > 0");
  require(finite(p.m0) && p.m0 > 0.0, "m0", "must be a finite number > 0");
  if (!(finite(p.dr) && p.dr >= 0.0 && p.dr < p.r0))
    throw InvalidInput("dr", "must be a finite number with 0 <= dr < r0 (r0 = " + number_text(p.r0) + ")");
  require(finite(p.eth) && p.eth < 0.0, "eth", "must be a finite negative energy (bound orbit)");
  require(finite(p.orbits) && p.orbits > 0.0 && p.orbits <= 1e5, "orbits", "must be a number in (0, 1e5]");
  require(finite(p.r_perturbation) && std::fabs(p.r_perturbation) < 1e-3, "r_perturbation", "must be |dr0| < 1e-3");
  require(finite(o.tol) && o.tol >= 1e-15 && o.tol <= 1e-2, "tol", "must be in [1e-15, 1e-2]");
  require(finite(o.steps_per_orbit) && o.steps_per_orbit >= 8.0 && o.steps_per_orbit <= 1e7, "steps_per_orbit",
          "must be in [8, 1e7]");
  require(finite(o.print_interval) && o.print_interval >= 0.0, "print_interval",
          "must be a finite number of orbits >= 0 (0 = no series)");
  require(o.max_steps >= 1 && o.max_steps <= kMaxBudget, "max_steps", "must be a whole number in [1, 1e12]");
  require(o.max_events >= 1 && o.max_events <= kMaxBudget, "max_events", "must be a whole number in [1, 1e12]");
  // The series is collected in memory before it is written: its size is bounded before the run.
  require(o.print_interval == 0.0 || p.orbits / o.print_interval <= kMaxSeriesRows, "print_interval",
          "gives more than 1e6 series records (orbits / print_interval must be at most 1e6)");
  // The 1994 program prints every round(print_interval * steps_per_orbit) steps: at least one.
  const double two_pi = 8.0 * std::atan(1.0);  // as the legacy loop computes its print period
  require(o.law != Law::legacy || o.print_interval == 0.0 ||
              std::lround((two_pi * o.print_interval) / (two_pi * (1.0 / o.steps_per_orbit))) >= 1,
          "print_interval", "must be at least half a step (0.5 / steps_per_orbit orbits) with the legacy law");
  // The floor must lie below r_th: say which values meet there, since a default floor (0.985) is
  // usually met by a large band or a low start the user did set.
  require(finite(o.decay_floor) && o.decay_floor > 0.0, "decay_floor", "must be a finite radius > 0 (r_b), below r0 - dr");
  if (!(o.decay_floor < p.r0 - p.dr))
    throw InvalidInput("decay_floor", "must be in (0, r0 - dr): decay_floor " + number_text(o.decay_floor) +
                                          " is not below r_th = r0 - dr = " + number_text(p.r0) + " - " +
                                          number_text(p.dr) + " (lower decay_floor, or give a smaller band or a higher r0)");
  require(finite(p.dry_mass) && p.dry_mass >= 0.0 && p.dry_mass < p.m0, "dry_mass",
          "must be a finite mass with 0 <= dry_mass < m0 (0 = no dry mass)");
  for (std::size_t i = 0; i < o.horizons.size(); ++i)
    require(finite(o.horizons[i]) && o.horizons[i] > 0.0 && o.horizons[i] <= p.orbits &&
                (i == 0 || o.horizons[i] > o.horizons[i - 1]),
            "horizons", "must be increasing numbers of orbits in (0, orbits]");
  require(finite(o.settle_window) && o.settle_window >= 0.0 && o.settle_window <= p.orbits, "settle_window",
          "must be a number of orbits in [0, orbits] (0 = no settle detection)");
  // The 1994 program has no propellant limit, horizons or settle detection: refuse them rather than
  // run without them.
  if (o.law == Law::legacy) {
    require(p.dry_mass == 0.0, "dry_mass", "needs the sliding law (the legacy law has no propellant limit)");
    require(o.horizons.empty(), "horizons", "need the sliding law");
    require(o.settle_window == 0.0, "settle_window", "settle detection needs the sliding law");
    require(!o.until_settled, "until_settled", "settle detection needs the sliding law");
  }
}

// The cut-off energy that goes with an allowed decay dr on the ordered-band line: the energy of the
// circle of radius 1 + dr, E_th = -1/(2(1+dr)), so a burn ends when the orbit's semi-major axis is
// back at r_b + dr, the top of a band of width 2 dr around r_b. Every band-to-control conversion
// (flags, catalogue bands, lookup answers) goes through here.
inline double eth_for_dr(double dr) { return -1.0 / (2.0 * (1.0 + dr)); }

// Ordered band in km -> control parameters (docs/model.md section 5): dr = (b/2)/r_b and E_th = eth_for_dr(dr).
struct BandControl {
  double dr, eth;
};
inline BandControl control_for_band_km(double band_km, double rb_km) {
  require(std::isfinite(band_km) && band_km >= 0.0, "band_km", "must be a finite band >= 0 km");
  require(std::isfinite(rb_km) && rb_km > 0.0, "rb_km", "must be a finite radius > 0 km");
  const double dr = (band_km / 2.0) / rb_km;
  return {dr, eth_for_dr(dr)};
}

}  // namespace orbmaint::leo
