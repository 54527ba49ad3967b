// orbmaint/rk4.hpp: classic fixed-step fourth-order Runge-Kutta with cubic Hermite dense output.
//
// The stepper takes one step at a time and does not loop: the hybrid propagator owns the loop,
// the limits and the events. The right-hand side is autonomous, f(x) -> dx/dt. The derivative at
// the end of a step is the next step's k1 and the Hermite end slope, so a step costs 4 evaluations.
#pragma once

#include <algorithm>

#include "orbmaint/state.hpp"

namespace orbmaint {

class Rk4 {
 public:
  explicit Rk4(double h) : h_(h) {}
  static constexpr int order() { return 4; }

  template <class F>
  void start(F& f, double t, const State& x) {
    t0_ = t1_ = t;
    x0_ = x1_ = x;
    f1_ = f(x);
    f0_ = f1_;
    ++evals_;
  }

  // One step from the current end point, never past t_limit.
  template <class F>
  void step(F& f, double t_limit) {
    const double h = std::min(h_, t_limit - t1_);
    t0_ = t1_;
    x0_ = x1_;
    f0_ = f1_;
    x1_ = rk4_step(f, x0_, f0_, h);
    t1_ = (h == h_) ? t0_ + h_ : t_limit;
    f1_ = f(x1_);
    ++evals_;
    ++steps_;
  }

  double t0() const { return t0_; }
  double t1() const { return t1_; }
  const State& x1() const { return x1_; }

  // Cubic Hermite interpolant through (x0, f0) and (x1, f1): third order, enough to locate roots.
  State dense(double t) const {
    const double h = t1_ - t0_;
    if (h == 0.0) return x1_;
    const double s = (t - t0_) / h;
    const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    const double h10 = s * (1.0 - s) * (1.0 - s);
    const double h01 = s * s * (3.0 - 2.0 * s);
    const double h11 = s * s * (s - 1.0);
    State x{};
    for (std::size_t i = 0; i < kStateSize; ++i)
      x[i] = h00 * x0_[i] + h10 * h * f0_[i] + h01 * x1_[i] + h11 * h * f1_[i];
    return x;
  }

  // A partial RK4 step from the step's start to t: lands on an event with full RK4 accuracy.
  template <class F>
  State advance_to(F& f, double t) {
    if (t == t1_) return x1_;
    return rk4_step(f, x0_, f0_, t - t0_);
  }

  long steps() const { return steps_; }
  long rhs_evals() const { return evals_; }

 private:
  template <class F>
  State rk4_step(F& f, const State& x, const State& k1, double h) {
    State y{};
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + 0.5 * h * k1[i];
    const State k2 = f(y);  // k2 = f(x + h/2 k1)
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + 0.5 * h * k2[i];
    const State k3 = f(y);  // k3 = f(x + h/2 k2)
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + h * k3[i];
    const State k4 = f(y);  // k4 = f(x + h k3)
    evals_ += 3;
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return y;
  }

  double h_;
  double t0_ = 0.0, t1_ = 0.0;
  State x0_{}, x1_{}, f0_{}, f1_{};
  long steps_ = 0, evals_ = 0;
};

}  // namespace orbmaint
