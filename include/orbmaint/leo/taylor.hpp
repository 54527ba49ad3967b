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
#include <cstring>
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
  // A Taylor series, stored forwards and mirrored: rev[kMaxOrder - j] = c[j]. The convolutions
  // sum_j a_j b_{n-j} then read both operands forwards, in pairs.
  struct Series {
    std::array<double, kMaxOrder + 1> c{}, rev{};
    double operator[](int j) const { return c[j]; }
    void set(int j, double x) {
      c[j] = x;
      rev[kMaxOrder - j] = x;
    }
  };

  // Horner's rule on the five components side by side: five independent chains in flight instead
  // of one, since each multiply-add waits on the one before.
  State eval(double dt) const {
    State x;
    for (std::size_t i = 0; i < kStateSize; ++i) x[i] = c_[i][order_];
    for (int j = order_ - 1; j >= 0; --j)
      for (std::size_t i = 0; i < kStateSize; ++i) x[i] = x[i] * dt + c_[i][j];
    return x;
  }

  // sum_{j=lo}^{hi} a_j b_{n-j} (hi <= n), two terms per vector operation in four partial sums
  // (lanes of two accumulators), added in a fixed order: the same result on every run and thread.
  using Pair = double __attribute__((vector_size(16)));
  static Pair load_pair(const double* p) {
    Pair v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static double dot(const Series& a, const Series& b, int lo, int hi, int n) {
    const double* pa = a.c.data() + lo;
    const double* pb = b.rev.data() + (kMaxOrder - n + lo);
    const int len = hi - lo + 1;
    Pair s0 = {0.0, 0.0}, s1 = {0.0, 0.0};
    int j = 0;
    for (; j + 4 <= len; j += 4) {
      s0 += load_pair(pa + j) * load_pair(pb + j);
      s1 += load_pair(pa + j + 2) * load_pair(pb + j + 2);
    }
    if (j + 2 <= len) {
      s0 += load_pair(pa + j) * load_pair(pb + j);
      j += 2;
    }
    double s = (s0[0] + s1[0]) + (s0[1] + s1[1]);
    if (j < len) s += pa[j] * pb[j];
    return s;
  }

  // The order-n recurrences form one long chain of dependent operations (each order needs the
  // last), so its length, not the operation count, sets the cost. The terms of a convolution that
  // need no order-n coefficient are summed on their own (the processor runs them ahead, off the
  // chain) and the one or two new terms are added last; divisions are reciprocal multiplies.
  //   inner(a, b, n)     = sum_{j=1}^{n-1} a_j b_{n-j}
  //   inner_sym(a, n)    = the same for a = b, by symmetry (half the products)
  static double inner(const Series& a, const Series& b, int n) { return n >= 2 ? dot(a, b, 1, n - 1, n) : 0.0; }
  static double inner_sym(const Series& a, int n) {
    const int half = (n - 1) / 2;  // j = 1..half pair with n - j > j
    double s = half >= 1 ? 2.0 * dot(a, a, 1, half, n) : 0.0;
    if (n % 2 == 0 && n >= 2) s += a[n / 2] * a[n / 2];
    return s;
  }
  static double conv(const Series& a, const Series& b, int n) {
    return n == 0 ? a[0] * b[0] : inner(a, b, n) + (a[0] * b[n] + a[n] * b[0]);
  }
  static double square(const Series& a, int n) {
    return n == 0 ? a[0] * a[0] : inner_sym(a, n) + 2.0 * (a[0] * a[n]);
  }

  // Taylor coefficients c_[component][0..order_] of the solution through x0 in the current mode.
  void jet(const State& x0) {
    const Spacecraft& sc = sys_->problem().sc;
    const double sa = std::sin(sc.alpha_deg * kPi / 180.0), ca = std::cos(sc.alpha_deg * kPi / 180.0);
    const double c_drag = 1.0 / (2.0 * sc.bbar), beta = sc.beta_bar, pbar = sc.pbar, tcap = sys_->thrust_cap();
    Series &r = c_[kR], &u = c_[kRdot], &th = c_[kTheta], &w = c_[kThetadot], &m = c_[kMass];
    for (std::size_t i = 0; i < kStateSize; ++i) c_[i].set(0, x0[i]);
    jr_.set(0, 0.0);
    const bool coast = mode_ == Mode::coast, burn = mode_ == Mode::burn;
    double inv_2v0 = 0.0, inv_den0 = 0.0;
    // COAST: no thrust, so m is constant (im_[n>0] = 0). BURN: T = T_cap is constant.
    for (int n = 0; n < order_; ++n) {
      // Products whose order-n term needs only state terms up to n.
      s1_.set(n, conv(r, w, n));
      wu_.set(n, conv(w, u, n));
      vv_.set(n, square(u, n) + square(s1_, n));
      if (n == 0) {
        v_.set(0, std::sqrt(vv_[0]));
        inv_2v0 = 1.0 / (2.0 * v_[0]);
        ex_.set(0, std::exp(-beta * (r[0] - 1.0)));
        im_.set(0, 1.0 / m[0]);
        ir_.set(0, 1.0 / r[0]);
      } else {
        v_.set(n, (vv_[n] - inner_sym(v_, n)) * inv_2v0);
        ex_.set(n, -beta * (inner(jr_, ex_, n) + jr_[n] * ex_[0]) * kInverse[n]);
        ir_.set(n, -(inner(r, ir_, n) + r[n] * ir_[0]) * ir_[0]);
        im_.set(n, coast ? 0.0 : -(inner(m, im_, n) + m[n] * im_[0]) * im_[0]);
      }
      kv_.set(n, conv(ex_, v_, n));
      k_.set(n, c_drag * (coast ? im_[0] * kv_[n] : conv(kv_, im_, n)));
      if (coast || burn) {
        t_.set(n, (burn && n == 0) ? tcap : 0.0);
      } else {
        exvv_.set(n, conv(ex_, vv_, n));
        num_.set(n, c_drag * conv(exvv_, v_, n));
        den_.set(n, sa * u[n] + ca * s1_[n]);
        if (n == 0) inv_den0 = 1.0 / den_[0];
        t_.set(n, (num_[n] - (n == 0 ? 0.0 : inner(den_, t_, n) + den_[n] * t_[0])) * inv_den0);
      }
      // The right-hand sides' order-n terms.
      double du = conv(s1_, w, n) - square(ir_, n) - conv(k_, u, n);
      double dw = -2.0 * conv(wu_, ir_, n) - conv(k_, w, n);
      if (!coast) {
        tim_.set(n, burn ? tcap * im_[n] : conv(t_, im_, n));
        du += sa * tim_[n];
        dw += ca * conv(tim_, ir_, n);
      }
      const double inv = kInverse[n + 1];
      r.set(n + 1, u[n] * inv);
      jr_.set(n + 1, (n + 1) * r[n + 1]);
      u.set(n + 1, du * inv);
      th.set(n + 1, w[n] * inv);
      w.set(n + 1, dw * inv);
      m.set(n + 1, coast ? 0.0 : -pbar * t_[n] * inv);
    }
  }

  // 1/n for n = 1..kMaxOrder + 1 (index 0 unused).
  static constexpr std::array<double, kMaxOrder + 2> kInverse = [] {
    std::array<double, kMaxOrder + 2> a{};
    for (int n = 1; n <= kMaxOrder + 1; ++n) a[n] = 1.0 / n;
    return a;
  }();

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
