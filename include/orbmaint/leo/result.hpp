// orbmaint/leo/result.hpp: what one LEO run returns.
#pragma once

#include <limits>
#include <vector>

#include "orbmaint/state.hpp"

namespace orbmaint::leo {

enum class Status {
  ok,                    // ran to the requested number of orbits
  budget_exhausted,      // hit max_steps or max_events (the law degenerates, e.g. dr = 0 or TD <= 1)
  decayed,               // radius fell below the decay floor
  propellant_exhausted,  // the mass reached the dry mass: no more thrust (the run coasts on)
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::budget_exhausted: return "budget_exhausted";
    case Status::decayed: return "decayed";
    case Status::propellant_exhausted: return "propellant_exhausted";
  }
  return "?";
}

// One output record: the 1994 program's ORBPAR, ORBEL and ORBETC rows merged.
struct SeriesRecord {
  double orbit, radius, velocity, fuel, energy;  // ORBPAR
  double sma, ecc, apogee, perigee, period;      // ORBEL
  double drag, gamma_deg, thrust, fkt_fuel;      // ORBETC
};

// One thrusting arc of the sliding law: [t_begin, t_end] in BURN (slide = false) or SLIDE.
struct ThrustArc {
  double t_begin, t_end;
  bool slide;
};

// The run over [0, orbits] for one horizon of Options::horizons.
struct HorizonResult {
  double orbits = 0.0;
  double actband = 0.0, r_min = 0.0, r_max = 0.0, fuel = 0.0;
  long burns = 0, slides = 0;
  Status status = Status::ok;
  // DecisionMargin (decision_margin.hpp) over [0, orbits]; NaN where the loop does not track it.
  double decision_margin = std::numeric_limits<double>::quiet_NaN();
};

struct Result {
  double actband = 0.0;  // r_max - r_min over the run
  double r_min = 0.0, r_max = 0.0;
  double fuel = 0.0;         // m0 - m at the end
  double fkt_fuel = 0.0;     // forced-Keplerian fuel p_bar * D0 * t_end
  long burns = 0;            // COAST -> BURN switches (legacy: off -> on)
  long slides = 0;           // entries into SLIDE (legacy: 0)
  double thrust_time = 0.0;  // time with thrust on (BURN + SLIDE), t_b
  double slide_time = 0.0;   // time in SLIDE, t_b
  double t_end = 0.0;        // time reached, t_b
  long steps = 0;
  long rhs_evals = 0;
  long events = 0;  // located switch and extremum events
  Status status = Status::ok;
  State final_state{};
  std::vector<SeriesRecord> series;
  std::vector<ThrustArc> arcs;  // sliding law only, in time order
  // Sliding law only. NaN where there is nothing to report.
  double exhausted_orbit = std::numeric_limits<double>::quiet_NaN();  // when the dry mass was reached
  std::vector<HorizonResult> horizons;                                // one per Options::horizons
  bool settled = false;  // the band did not grow for the settle window before the end
  double settle_orbit = std::numeric_limits<double>::quiet_NaN();     // the last growth of the band
  double settled_actband = std::numeric_limits<double>::quiet_NaN();  // ACTBAND when settled
  double fuel_per_orbit = std::numeric_limits<double>::quiet_NaN();   // from settle_orbit to the end
  double lifetime_orbits = std::numeric_limits<double>::quiet_NaN();  // dry mass reached at that rate
  // How close the run came to a different decision (decision_margin.hpp): the Runge-Kutta/Taylor
  // loop tracks it, CVODE and the legacy law do not (NaN).
  double decision_margin = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace orbmaint::leo
