// orbmaint/dopri5.hpp: adaptive Dormand-Prince 5(4) Runge-Kutta with its 4th-order dense output.
//
// Dormand & Prince (1980) tableau, 7 stages with first-same-as-last, local extrapolation (the
// 5th-order solution is propagated, the embedded 4th-order one only measures the error), and the
// continuous extension of Hairer, Norsett & Wanner (Solving ODEs I, sec. II.6). The step-size
// controller is the standard one: h_new = h * clamp(0.9 * err^(-1/5), 0.2, 5), where err is the
// RMS of the local error scaled by atol + rtol*|x|. The stepper takes one accepted step at a time;
// the hybrid propagator owns the loop and the events.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "orbmaint/state.hpp"

namespace orbmaint {

namespace detail::dp5 {
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                        a65 = -5103.0 / 18656;
// 5th-order weights (also row 7 of the tableau: the FSAL stage is evaluated at the new solution).
inline constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// Embedded 4th-order weights.
inline constexpr double bh1 = 5179.0 / 57600, bh3 = 7571.0 / 16695, bh4 = 393.0 / 640, bh5 = -92097.0 / 339200,
                        bh6 = 187.0 / 2100, bh7 = 1.0 / 40;
// Dense-output weights of the 4th-order continuous extension.
inline constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                        d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                        d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace detail::dp5

class Dopri5 {
 public:
  // rtol = atol = tol; h_max bounds a step (2*pi/8: an orbit always holds several steps, so
  // sampling switch functions per step cannot skip a whole pair of roots); h_first is the first
  // trial step (the controller grows it by up to 5x per step).
  explicit Dopri5(double tol, double h_max = kTwoPi / 8.0, double h_first = 1e-3)
      : tol_(tol), h_max_(h_max), h_first_(h_first) {
    if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("Dopri5: tol must be finite and > 0");
  }
  static constexpr int order() { return 5; }

  template <class F>
  void start(F& f, double t, const State& x) {
    t0_ = t1_ = t;
    x0_ = x1_ = x;
    k_[0] = f(x);
    ++evals_;
    k_[6] = k_[0];
    if (h_ == 0.0) h_ = std::min(h_max_, h_first_);
    dense_ready_ = false;
  }

  template <class F>
  void step(F& f, double t_limit) {
    using namespace detail::dp5;
    const State x = x1_;
    const State k1 = k_[6];  // FSAL: the last stage of the previous step
    bool rejected = false;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100) throw std::runtime_error("Dopri5: step size underflow (100 rejections)");
      const bool last = h_ >= t_limit - t1_;
      const double h = last ? t_limit - t1_ : h_;
      std::array<State, 7> k;
      const State xn = stages(f, x, k1, h, k);
      k[6] = f(xn);
      const State& k3 = k[2];
      const State& k4 = k[3];
      const State& k5 = k[4];
      const State& k6 = k[5];
      const State& k7 = k[6];
      ++evals_;
      // Local error estimate: 5th-order minus embedded 4th-order solution.
      double err2 = 0.0;
      for (std::size_t i = 0; i < kStateSize; ++i) {
        const double e = h * ((b1 - bh1) * k1[i] + (b3 - bh3) * k3[i] + (b4 - bh4) * k4[i] + (b5 - bh5) * k5[i] +
                              (b6 - bh6) * k6[i] - bh7 * k7[i]);
        const double sc = tol_ + tol_ * std::max(std::fabs(x[i]), std::fabs(xn[i]));
        err2 += (e / sc) * (e / sc);
      }
      const double err = std::sqrt(err2 / kStateSize);
      const double fac = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
      if (err <= 1.0) {
        t0_ = t1_;
        x0_ = x;
        t1_ = last ? t_limit : t1_ + h;
        x1_ = xn;
        k_ = k;
        h_step_ = h;
        // A step cut short by t_limit says nothing about the size the controller wants next.
        if (h == h_) h_ = std::min(h_max_, h * (rejected ? std::min(fac, 1.0) : fac));
        ++steps_;
        dense_ready_ = false;
        return;
      }
      rejected = true;
      h_ = h * fac;
    }
  }

  double t0() const { return t0_; }
  double t1() const { return t1_; }
  const State& x1() const { return x1_; }

  // Continuous extension: x(t0 + s*h) for s in [0, 1], 4th order.
  State dense(double t) {
    using namespace detail::dp5;
    const double h = h_step_;
    if (t1_ == t0_) return x1_;
    if (!dense_ready_) {
      for (std::size_t i = 0; i < kStateSize; ++i) {
        const double dy = x1_[i] - x0_[i];
        const double bspl = h * k_[0][i] - dy;
        rc_[0][i] = x0_[i];
        rc_[1][i] = dy;
        rc_[2][i] = bspl;
        rc_[3][i] = dy - h * k_[6][i] - bspl;
        rc_[4][i] = h * (d1 * k_[0][i] + d3 * k_[2][i] + d4 * k_[3][i] + d5 * k_[4][i] + d6 * k_[5][i] + d7 * k_[6][i]);
      }
      dense_ready_ = true;
    }
    const double s = (t - t0_) / h;
    const double s1 = 1.0 - s;
    State y{};
    for (std::size_t i = 0; i < kStateSize; ++i)
      y[i] = rc_[0][i] + s * (rc_[1][i] + s1 * (rc_[2][i] + s * (rc_[3][i] + s1 * rc_[4][i])));
    return y;
  }

  // A 5th-order step from the step's start to t (shorter than the accepted step, so at least as
  // accurate): lands on an event with the method's own accuracy rather than the interpolant's.
  template <class F>
  State advance_to(F& f, double t) {
    if (t == t1_) return x1_;
    std::array<State, 7> k;
    return stages(f, x0_, k_[0], t - t0_, k);
  }

  long steps() const { return steps_; }
  long rhs_evals() const { return evals_; }

 private:
  // Stages 2-6 from x with slope k1 over h (k[0] = k1 ... k[5] = k6); returns the 5th-order solution.
  template <class F>
  State stages(F& f, const State& x, const State& k1, double h, std::array<State, 7>& k) {
    using namespace detail::dp5;
    k[0] = k1;
    State y{};
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + h * (a21 * k1[i]);
    k[1] = f(y);  // k2 = f(x + h a21 k1)
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + h * (a31 * k1[i] + a32 * k[1][i]);
    k[2] = f(y);  // k3
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] = x[i] + h * (a41 * k1[i] + a42 * k[1][i] + a43 * k[2][i]);
    k[3] = f(y);  // k4
    for (std::size_t i = 0; i < kStateSize; ++i)
      y[i] = x[i] + h * (a51 * k1[i] + a52 * k[1][i] + a53 * k[2][i] + a54 * k[3][i]);
    k[4] = f(y);  // k5
    for (std::size_t i = 0; i < kStateSize; ++i)
      y[i] = x[i] + h * (a61 * k1[i] + a62 * k[1][i] + a63 * k[2][i] + a64 * k[3][i] + a65 * k[4][i]);
    k[5] = f(y);  // k6
    evals_ += 5;
    for (std::size_t i = 0; i < kStateSize; ++i)
      y[i] = x[i] + h * (b1 * k1[i] + b3 * k[2][i] + b4 * k[3][i] + b5 * k[4][i] + b6 * k[5][i]);
    return y;
  }

  double tol_, h_max_, h_first_;
  double h_ = 0.0, h_step_ = 0.0;
  double t0_ = 0.0, t1_ = 0.0;
  State x0_{}, x1_{};
  std::array<State, 7> k_{};
  std::array<State, 5> rc_{};
  bool dense_ready_ = false;
  long steps_ = 0, evals_ = 0;
};

}  // namespace orbmaint
