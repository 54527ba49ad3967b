// orbmaint/root.hpp: one-dimensional root location on a bracket, for switch functions on dense output.
//
// The caller supplies a bracket [a, b] whose ends lie on opposite sides of the switch: a on the
// side before the switch ("pre") and b on the side after it ("post"), as decided by a predicate.
// The Illinois variant of regula falsi narrows the bracket without ever giving up either side, and
// returns the post end: the point the hybrid propagator lands on, so that the switch condition
// holds there exactly (r strictly above r_th when leaving SLIDE, docs/control-law.md section 4).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace orbmaint {

struct Bracket {
  double pre;   // last time known to be on the pre side
  double post;  // first time known to be on the post side: where the switch is applied
  int iterations;
};

// g(t) is the switch function; is_post(g) tells which side a value lies on. The bracket is narrowed
// to a few ulps of t, or to width_tol if that is wider (for roots whose time matters less).
template <class G, class IsPost>
Bracket locate_root(G&& g, IsPost&& is_post, double a, double ga, double b, double gb, double width_tol = 0.0) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  int side = 0;               // which end was replaced last (Illinois halves the stale end's weight)
  bool probe_failed = false;  // the last trial was a probe that did not cross
  int it = 0;
  for (; it < 200; ++it) {
    const double width = b - a, tol = std::max(width_tol, 4.0 * eps * std::max(1.0, std::fabs(b)));
    if (width <= tol) break;
    double t = (ga == gb) ? 0.5 * (a + b) : b - gb * (b - a) / (gb - ga);
    // Once the secant has converged onto the root from one side it would creep towards it, or,
    // where g is round-off near the root (or exactly 0 at an end), land on the end itself. Such a
    // trial (within half the tolerance of the end last replaced, or outside the bracket) becomes
    // a probe at that distance from the end: past the root, it closes the bracket. A probe that
    // did not cross is followed by a bisection (so g = 0 on a stretch costs at most two trials
    // per halving).
    const double gap = 0.5 * tol;
    bool probe = false;
    if (probe_failed || t != t) {
      t = 0.5 * (a + b);
    } else if (!(t < b - gap) && (side == +1 || !(t < b))) {
      t = b - gap;
      probe = true;
    } else if (!(t > a + gap) && (side == -1 || !(t > a))) {
      t = a + gap;
      probe = true;
    }
    const double gt = g(t);
    const int now = is_post(gt) ? +1 : -1;
    probe_failed = probe && ((now == +1) == (t > 0.5 * (a + b)));  // stayed on the side of its end
    if (now == +1) {
      b = t;
      gb = gt;
      if (side == +1) ga *= 0.5;
    } else {
      a = t;
      ga = gt;
      if (side == -1) gb *= 0.5;
    }
    side = now;
  }
  return {a, b, it};
}

// Illinois regula falsi to a value tolerance: a root of g in [a, b] (g(a), g(b) of opposite signs),
// starting from the trial point x0, stopping when |g| <= g_tol or after max_evals evaluations of g.
// For expensive g (a simulation per value), where the bracket width is not the goal.
struct Solve {
  double x, gx;
  int evals;
};

template <class G>
Solve illinois_solve(G&& g, double a, double ga, double b, double gb, double x0, double g_tol, int max_evals) {
  double x = x0, gx = g(x);
  int evals = 1, side = 0;
  while (std::fabs(gx) > g_tol && evals < max_evals && b != a) {
    if ((gx < 0) == (ga < 0)) {
      a = x;
      ga = gx;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = x;
      gb = gx;
      if (side == +1) ga *= 0.5;
      side = +1;
    }
    x = b - gb * (b - a) / (gb - ga);
    gx = g(x);
    ++evals;
  }
  return {x, gx, evals};
}

}  // namespace orbmaint
