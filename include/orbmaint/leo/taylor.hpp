// orbmaint/leo/taylor.hpp: an adaptive high-order Taylor-series integrator for the LEO model.
//
// The Taylor coefficients of the state are computed order by order with automatic-
// differentiation recurrences (products, reciprocal, quotient, sqrt, exp), for the equations of
// model.hpp in each mode of hybrid.hpp (T = 0, T = T_cap, or the holding thrust T_eq). With
// x_j the order-j coefficients, the step is h = 0.9 min_{j = p-1, p} (tol/|x_j|)^(1/j) (Jorba and
// Zou, 2005) and the order p = ceil(-ln(tol)/2) + 1. The step's polynomial is the dense output,
// exact to the truncation error everywhere in the step, so locating an event and landing on it
// cost a polynomial evaluation, not a partial step. rhs_evals counts (p + 1) per step: one
// evaluation-equivalent per order.
//
// Series of the auxiliary quantities (each a Taylor series in t):
//   s1 = r w, vv = u^2 + s1^2, v = sqrt(vv), ex = exp(-beta (r - 1)), im = 1/m, ir = 1/r,
//   k = ex v im / (2 B)  (drag over m v), T (mode), Tim = T im
//   r' = u, theta' = w, m' = -p T
//   u' = s1 w - ir^2 - k u + sin(alpha) Tim
//   w' = -2 w u ir - k w + cos(alpha) Tim ir
//   SLIDE: T = T_eq = (ex vv v / (2 B)) / (u sin(alpha) + s1 cos(alpha))
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/state.hpp"

namespace orbmaint::leo {

class TaylorLeo {
 public:
  static constexpr int kMaxOrder = 30;

  // order 0: the Jorba-Zou order for tol.
  explicit TaylorLeo(double tol, double h_max = kTwoPi / 8.0, int order = 0) : tol_(tol), h_max_(h_max) {
    if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("TaylorLeo: tol must be finite and > 0");
    order_ = order > 0 ? std::clamp(order, 4, kMaxOrder)
                       : std::clamp(static_cast<int>(std::ceil(-0.5 * std::log(tol))) + 1, 4, kMaxOrder);
  }
  int order() const { return order_; }

  // The propagator hands over the model and the current mode before every start().
  void bind(const detail::HybridLeo& sys) { sys_ = &sys; }
  void set_mode(Mode m) { mode_ = m; }

  template <class F>
  void start(F&, double t, const State& x) {
    t0_ = t1_ = t;
    x0_ = x1_ = x;
    h_ = 0.0;
  }

  template <class F>
  void step(F&, double t_limit) {
    if (!sys_) throw std::logic_error("TaylorLeo: bind() the model before stepping");
    t0_ = t1_;
    x0_ = x1_;
    jet(x0_);
    // Step size from the last two orders (absolute-relative mix on r, u, w, m).
    const double scale = std::fmax(1.0, std::fmax(std::fabs(x0_[kR]), std::fabs(x0_[kMass])));
    double h = h_max_;
    for (int j = order_ - 1; j <= order_; ++j) {
      const double nj = std::fmax(std::fmax(std::fabs(c_[kR][j]), std::fabs(c_[kRdot][j])),
                                  std::fmax(std::fabs(c_[kThetadot][j]), std::fabs(c_[kMass][j])));
      if (nj > 0.0) h = std::fmin(h, 0.9 * std::pow(tol_ * scale / nj, 1.0 / j));
    }
    h = std::fmin(h, t_limit - t0_);
    h_ = h;
    t1_ = (t0_ + h >= t_limit) ? t_limit : t0_ + h;
    x1_ = eval(t1_ - t0_);
    ++steps_;
    evals_ += order_ + 1;
  }

  double t0() const { return t0_; }
  double t1() const { return t1_; }
  const State& x1() const { return x1_; }
  State dense(double t) const { return t == t1_ ? x1_ : eval(t - t0_); }
  template <class F>
  State advance_to(F&, double t) const {
    return dense(t);
  }
  long steps() const { return steps_; }
  long rhs_evals() const { return evals_; }

 private:
  using Series = std::array<double, kMaxOrder + 1>;

  // Horner's rule on the five components side by side: five independent chains in flight instead
  // of one, since each multiply-add waits on the one before.
  State eval(double dt) const {
    State x;
    for (std::size_t i = 0; i < kStateSize; ++i) x[i] = c_[i][order_];
    for (int j = order_ - 1; j >= 0; --j)
      for (std::size_t i = 0; i < kStateSize; ++i) x[i] = x[i] * dt + c_[i][j];
    return x;
  }

  // sum_{j=lo}^{hi} a_j b_{n-j} in four interleaved partial sums: the products are independent, and
  // one running sum would wait out the adder's latency on every term. The order of the additions is
  // fixed, so the result is the same on every run and thread.
  static double dot(const Series& a, const Series& b, int lo, int hi, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int j = lo;
    for (; j + 3 <= hi; j += 4) {
      s0 += a[j] * b[n - j];
      s1 += a[j + 1] * b[n - j - 1];
      s2 += a[j + 2] * b[n - j - 2];
      s3 += a[j + 3] * b[n - j - 3];
    }
    for (; j <= hi; ++j) s0 += a[j] * b[n - j];
    return (s0 + s1) + (s2 + s3);
  }

  // Taylor coefficients c_[component][0..order_] of the solution through x0 in the current mode.
  void jet(const State& x0) {
    const Spacecraft& sc = sys_->problem().sc;
    const double sa = std::sin(sc.alpha_deg * kPi / 180.0), ca = std::cos(sc.alpha_deg * kPi / 180.0);
    const double c_drag = 1.0 / (2.0 * sc.bbar), beta = sc.beta_bar, pbar = sc.pbar, tcap = sys_->thrust_cap();
    Series &r = c_[kR], &u = c_[kRdot], &th = c_[kTheta], &w = c_[kThetadot], &m = c_[kMass];
    for (std::size_t i = 0; i < kStateSize; ++i) c_[i][0] = x0[i];
    auto conv = [](const Series& a, const Series& b, int n) { return dot(a, b, 0, n, n); };
    // sum_{j=lo}^{n-lo} a_j a_{n-j} by symmetry: half the products.
    auto sym = [](const Series& a, int n, int lo) {
      const int half = n > 0 ? (n - 1) / 2 : -1;  // j = lo..half pair with n - j > j
      double s = half >= lo ? 2.0 * dot(a, a, lo, half, n) : 0.0;
      if (n % 2 == 0) s += a[n / 2] * a[n / 2];
      return s;
    };
    const bool coast = mode_ == Mode::coast, burn = mode_ == Mode::burn;
    // COAST: no thrust, so m is constant (im_[n>0] = 0). BURN: T = T_cap is constant.
    for (int n = 0; n < order_; ++n) {
      // Products whose order-n term needs only state terms up to n.
      s1_[n] = conv(r, w, n);
      wu_[n] = conv(w, u, n);
      vv_[n] = sym(u, n, 0) + sym(s1_, n, 0);
      if (n == 0) {
        v_[0] = std::sqrt(vv_[0]);
        ex_[0] = std::exp(-beta * (r[0] - 1.0));
        im_[0] = 1.0 / m[0];
        ir_[0] = 1.0 / r[0];
      } else {
        for (int j = 1; j <= n; ++j) jr_[j] = j * r[j];
        const double se = dot(jr_, ex_, 1, n, n), sr = dot(r, ir_, 1, n, n);
        v_[n] = (vv_[n] - (n > 1 ? sym(v_, n, 1) : 0.0)) / (2.0 * v_[0]);
        ex_[n] = -beta * se / n;
        ir_[n] = -sr * ir_[0];
        if (coast) {
          im_[n] = 0.0;
        } else {
          im_[n] = -dot(m, im_, 1, n, n) * im_[0];
        }
      }
      kv_[n] = conv(ex_, v_, n);
      k_[n] = c_drag * (coast ? im_[0] * kv_[n] : conv(kv_, im_, n));
      if (coast || burn) {
        t_[n] = (burn && n == 0) ? tcap : 0.0;
      } else {
        exvv_[n] = conv(ex_, vv_, n);
        num_[n] = c_drag * conv(exvv_, v_, n);
        den_[n] = sa * u[n] + ca * s1_[n];
        t_[n] = (num_[n] - dot(den_, t_, 1, n, n)) / den_[0];
      }
      // The right-hand sides' order-n terms, all products in one pass.
      double du = conv(s1_, w, n) - sym(ir_, n, 0) - conv(k_, u, n);
      double dw = -2.0 * conv(wu_, ir_, n) - conv(k_, w, n);
      if (!coast) {
        tim_[n] = burn ? tcap * im_[n] : conv(t_, im_, n);
        du += sa * tim_[n];
        dw += ca * conv(tim_, ir_, n);
      }
      const double inv = 1.0 / (n + 1);
      r[n + 1] = u[n] * inv;
      u[n + 1] = du * inv;
      th[n + 1] = w[n] * inv;
      w[n + 1] = dw * inv;
      m[n + 1] = coast ? 0.0 : -pbar * t_[n] * inv;
    }
  }

  double tol_, h_max_, h_ = 0.0;
  int order_;
  const detail::HybridLeo* sys_ = nullptr;
  Mode mode_ = Mode::coast;
  double t0_ = 0.0, t1_ = 0.0;
  State x0_{}, x1_{};
  std::array<Series, kStateSize> c_{};
  Series jr_{}, s1_{}, vv_{}, v_{}, ex_{}, im_{}, ir_{}, kv_{}, k_{}, t_{}, tim_{}, wu_{}, exvv_{}, num_{}, den_{};
  long steps_ = 0, evals_ = 0;
};

}  // namespace orbmaint::leo
