// orbmaint/leo/decision_margin.hpp: how close a run came to taking a different decision.
//
// The catalogue's conditioning test asks whether moving the start radius by 1e-12 moves ACTBAND by
// more than 1e-6 relative. Between its switches the law is smooth in the start, so such a jump
// needs a decision of the run to go the other way: a sign judged at a crossing (E <= E_th when r
// falls to r_th, r > r_th when E reaches E_th, holdable or not), the mode at the start, or a
// switch function that comes close to zero and turns back (r grazing r_th at an extremum, the
// saturation margin grazing zero in SLIDE, E grazing E_th in BURN), or the propellant running out
// (or the orbit decaying) just after a horizon or the end. DecisionMargin keeps the smallest such distance (nondimensional: r_b, the
// energy and force units of the model, orbits). A run whose margin is large cannot flip a
// decision under a 1e-12 change of its start; only runs with a small margin need the perturbed
// run that decides the flag (src/leo/catalogue.cpp, BENCHMARKS.md section 7 for the validation).
#pragma once

#include <cmath>
#include <limits>

#include "orbmaint/leo/hybrid.hpp"

namespace orbmaint::leo::detail {

class DecisionMargin {
 public:
  double value() const { return margin_; }
  void note(double distance) { margin_ = std::fmin(margin_, std::fabs(distance)); }

  // The mode at the start is decided by the signs of r - r_th and E - E_th.
  void start(const Values& g) {
    note(g[kSwRadius]);
    note(g[kSwEnergy]);
  }

  // A crossing of `sw` in `mode` judged on g (on_crossing in hybrid.hpp): the signs it reads.
  void judged(Mode mode, int sw, const Values& g) {
    switch (mode) {
      case Mode::coast:
        if (sw == kSwRadius) note(g[kSwEnergy]);  // on only with E <= E_th; burn when E < E_th
        if (sw == kSwEnergy) {                    // matters only at or below r_th, then holdable or not
          note(g[kSwRadius]);
          if (g[kSwRadius] <= 0.0) note(g[kSwSaturation]);
        }
        break;
      case Mode::burn:
        if (sw == kSwEnergy) {  // off above r_th, else held if holdable
          note(g[kSwRadius]);
          if (g[kSwRadius] <= 0.0) note(g[kSwSaturation]);
        }
        break;
      default: break;  // SLIDE's and SPENT's transitions read no sign
    }
  }

  // A located extremum of r in `mode`: in COAST and SLIDE the radius switch is watched, and an
  // extremum near r_th is where a crossing can appear or vanish.
  void turn(Mode mode, const Values& g) {
    if (mode == Mode::coast || mode == Mode::slide) note(g[kSwRadius]);
  }

  // The switch values sampled along a step, in order (a switch inside a piece resets the
  // sequence through mode_changed()). A switch function that approaches zero and turns back between
  // samples shows as a local extremum of the samples: E below E_th in BURN, the saturation margin
  // above zero in SLIDE (the only functions of those modes that are not monotone).
  void sampled(Mode mode, const Values& g) {
    const int sw = mode == Mode::burn ? kSwEnergy : (mode == Mode::slide ? kSwSaturation : -1);
    if (sw < 0) return;
    const double v = g[sw];
    if (n_ >= 2 && std::fabs(prev_) < std::fabs(prev2_) && std::fabs(prev_) <= std::fabs(v)) note(prev_);
    prev2_ = prev_;
    prev_ = v;
    if (n_ < 2) ++n_;
  }
  void mode_changed() { n_ = 0; }

 private:
  double margin_ = std::numeric_limits<double>::infinity();
  double prev_ = 0.0, prev2_ = 0.0;
  int n_ = 0;
};

}  // namespace orbmaint::leo::detail
