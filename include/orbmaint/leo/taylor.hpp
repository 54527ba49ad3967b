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

  // The polynomial at dt as even and odd parts, P(dt) = E(dt^2) + dt O(dt^2), each by Horner's rule
  // in dt^2, for the five components side by side: ten independent chains of half the length in
  // flight instead of one long one, since each multiply-add waits on the one before.
  State eval(double dt) const {
    const double dt2 = dt * dt;
    const int top = order_ & ~1;  // highest even index
    State even, odd;
    for (std::size_t i = 0; i < kStateSize; ++i) {
      even[i] = c_[i][top];
      odd[i] = top + 1 <= order_ ? c_[i][top + 1] : 0.0;
    }
    for (int j = top - 2; j >= 0; j -= 2)
      for (std::size_t i = 0; i < kStateSize; ++i) {
        even[i] = even[i] * dt2 + c_[i][j];
        odd[i] = odd[i] * dt2 + c_[i][j + 1];
      }
    State x;
    for (std::size_t i = 0; i < kStateSize; ++i) x[i] = even[i] + dt * odd[i];
    return x;
  }

  // The order-n term of a product a b is sum_{j=0}^{n} a_j b_{n-j}: the two end terms need an
  // order-n coefficient, the inner ones (j = 1..n-1) only coefficients of lower orders. So every
  // inner sum of order n is computed first, in one pass over j, and the order-n coefficients then
  // follow one another, each adding its end terms. This keeps the chain of dependent operations
  // from order to order short (its length, more than the operation count, set the cost) and the
  // loop overhead shared. The sums run two terms per vector operation, with the lanes added in a
  // fixed order: the same result on every run and thread.
  using Pair = double __attribute__((vector_size(16)));
  static Pair fwd(const Series& a, int j) {
    Pair v;
    std::memcpy(&v, a.c.data() + j, sizeof v);
    return v;
  }
  // (a_{n-j}, a_{n-j-1}) as a pair reading the mirror forwards.
  static Pair back(const Series& a, int j, int n) {
    Pair v;
    std::memcpy(&v, a.rev.data() + (kMaxOrder - n + j), sizeof v);
    return v;
  }

  // Inner sums of the products every mode needs.
  struct CommonInner {
    double rw = 0, wu = 0, uu = 0, ss = 0, vv = 0, jr_ex = 0, r_ir = 0, ex_v = 0;
    double s1w = 0, irir = 0, ku = 0, wu_ir = 0, kw = 0;
  };
  // Inner sums of the products of the thrusting modes (T im, and in SLIDE the holding thrust).
  struct ThrustInner {
    double m_im = 0, kv_im = 0, tim_ir = 0, ex_vv = 0, exvv_v = 0, den_t = 0, t_im = 0;
  };

  static double lanes(Pair p) { return p[0] + p[1]; }

  // The inner sums over j = 1..n-1 (zero below n = 2).
  void common_inner(int n, CommonInner& s) const {
    const Series &r = c_[kR], &u = c_[kRdot], &w = c_[kThetadot];
    Pair rw{}, wu{}, uu{}, ss{}, vv{}, jr_ex{}, r_ir{}, ex_v{}, s1w{}, irir{}, ku{}, wu_ir{}, kw{};
    int j = 1;
    for (; j + 1 <= n - 1; j += 2) {
      rw += fwd(r, j) * back(w, j, n);
      wu += fwd(w, j) * back(u, j, n);
      uu += fwd(u, j) * back(u, j, n);
      ss += fwd(s1_, j) * back(s1_, j, n);
      vv += fwd(v_, j) * back(v_, j, n);
      jr_ex += fwd(jr_, j) * back(ex_, j, n);
      r_ir += fwd(r, j) * back(ir_, j, n);
      ex_v += fwd(ex_, j) * back(v_, j, n);
      s1w += fwd(s1_, j) * back(w, j, n);
      irir += fwd(ir_, j) * back(ir_, j, n);
      ku += fwd(k_, j) * back(u, j, n);
      wu_ir += fwd(wu_, j) * back(ir_, j, n);
      kw += fwd(k_, j) * back(w, j, n);
    }
    s = {lanes(rw), lanes(wu), lanes(uu), lanes(ss), lanes(vv), lanes(jr_ex), lanes(r_ir), lanes(ex_v),
         lanes(s1w), lanes(irir), lanes(ku), lanes(wu_ir), lanes(kw)};
    if (j == n - 1) {  // an odd count leaves one term
      const int i = n - j;
      s.rw += r[j] * w[i];
      s.wu += w[j] * u[i];
      s.uu += u[j] * u[i];
      s.ss += s1_[j] * s1_[i];
      s.vv += v_[j] * v_[i];
      s.jr_ex += jr_[j] * ex_[i];
      s.r_ir += r[j] * ir_[i];
      s.ex_v += ex_[j] * v_[i];
      s.s1w += s1_[j] * w[i];
      s.irir += ir_[j] * ir_[i];
      s.ku += k_[j] * u[i];
      s.wu_ir += wu_[j] * ir_[i];
      s.kw += k_[j] * w[i];
    }
  }

  void thrust_inner(int n, bool slide, ThrustInner& s) const {
    const Series& m = c_[kMass];
    Pair m_im{}, kv_im{}, tim_ir{}, ex_vv{}, exvv_v{}, den_t{}, t_im{};
    int j = 1;
    for (; j + 1 <= n - 1; j += 2) {
      m_im += fwd(m, j) * back(im_, j, n);
      kv_im += fwd(kv_, j) * back(im_, j, n);
      tim_ir += fwd(tim_, j) * back(ir_, j, n);
      if (slide) {
        ex_vv += fwd(ex_, j) * back(vv_, j, n);
        exvv_v += fwd(exvv_, j) * back(v_, j, n);
        den_t += fwd(den_, j) * back(t_, j, n);
        t_im += fwd(t_, j) * back(im_, j, n);
      }
    }
    s = {lanes(m_im), lanes(kv_im), lanes(tim_ir), lanes(ex_vv), lanes(exvv_v), lanes(den_t), lanes(t_im)};
    if (j == n - 1) {
      const int i = n - j;
      s.m_im += m[j] * im_[i];
      s.kv_im += kv_[j] * im_[i];
      s.tim_ir += tim_[j] * ir_[i];
      if (slide) {
        s.ex_vv += ex_[j] * vv_[i];
        s.exvv_v += exvv_[j] * v_[i];
        s.den_t += den_[j] * t_[i];
        s.t_im += t_[j] * im_[i];
      }
    }
  }

  // Taylor coefficients c_[component][0..order_] of the solution through x0 in the current mode.
  void jet(const State& x0) {
    const Spacecraft& sc = sys_->problem().sc;
    const double sa = std::sin(sc.alpha_deg * kPi / 180.0), ca = std::cos(sc.alpha_deg * kPi / 180.0);
    const double c_drag = 1.0 / (2.0 * sc.bbar), beta = sc.beta_bar, pbar = sc.pbar, tcap = sys_->thrust_cap();
    Series &r = c_[kR], &u = c_[kRdot], &th = c_[kTheta], &w = c_[kThetadot], &m = c_[kMass];
    for (std::size_t i = 0; i < kStateSize; ++i) c_[i].set(0, x0[i]);
    const bool coast = mode_ == Mode::coast, burn = mode_ == Mode::burn, slide = mode_ == Mode::slide;

    // Order 0: the auxiliary quantities themselves.
    jr_.set(0, 0.0);
    s1_.set(0, r[0] * w[0]);
    wu_.set(0, w[0] * u[0]);
    vv_.set(0, u[0] * u[0] + s1_[0] * s1_[0]);
    v_.set(0, std::sqrt(vv_[0]));
    ex_.set(0, std::exp(-beta * (r[0] - 1.0)));
    im_.set(0, 1.0 / m[0]);
    ir_.set(0, 1.0 / r[0]);
    kv_.set(0, ex_[0] * v_[0]);
    k_.set(0, c_drag * (kv_[0] * im_[0]));
    double inv_den0 = 0.0;
    if (slide) {
      exvv_.set(0, ex_[0] * vv_[0]);
      num_.set(0, c_drag * (exvv_[0] * v_[0]));
      den_.set(0, sa * u[0] + ca * s1_[0]);
      inv_den0 = 1.0 / den_[0];
      t_.set(0, num_[0] * inv_den0);
    } else {
      t_.set(0, burn ? tcap : 0.0);
    }
    tim_.set(0, t_[0] * im_[0]);
    const double inv_2v0 = 1.0 / (2.0 * v_[0]);

    CommonInner s;
    ThrustInner q;
    for (int n = 0; n < order_; ++n) {
      if (n > 0) {
        // Order n of each auxiliary series: inner sum, then the end terms, in dependency order.
        common_inner(n, s);
        if (!coast) thrust_inner(n, slide, q);
        s1_.set(n, s.rw + (r[0] * w[n] + r[n] * w[0]));
        wu_.set(n, s.wu + (w[0] * u[n] + w[n] * u[0]));
        vv_.set(n, (s.uu + 2.0 * (u[0] * u[n])) + (s.ss + 2.0 * (s1_[0] * s1_[n])));
        v_.set(n, (vv_[n] - s.vv) * inv_2v0);
        ex_.set(n, -beta * (s.jr_ex + jr_[n] * ex_[0]) * kInverse[n]);
        ir_.set(n, -(s.r_ir + r[n] * ir_[0]) * ir_[0]);
        // COAST: no thrust, so m is constant and im_[n > 0] = 0.
        im_.set(n, coast ? 0.0 : -(q.m_im + m[n] * im_[0]) * im_[0]);
        kv_.set(n, s.ex_v + (ex_[0] * v_[n] + ex_[n] * v_[0]));
        k_.set(n, c_drag * (coast ? im_[0] * kv_[n] : q.kv_im + (kv_[0] * im_[n] + kv_[n] * im_[0])));
        if (slide) {
          exvv_.set(n, q.ex_vv + (ex_[0] * vv_[n] + ex_[n] * vv_[0]));
          num_.set(n, c_drag * (q.exvv_v + (exvv_[0] * v_[n] + exvv_[n] * v_[0])));
          den_.set(n, sa * u[n] + ca * s1_[n]);
          t_.set(n, (num_[n] - (q.den_t + den_[n] * t_[0])) * inv_den0);
          tim_.set(n, q.t_im + (t_[0] * im_[n] + t_[n] * im_[0]));
        } else {
          t_.set(n, 0.0);  // BURN: T = T_cap is constant
          tim_.set(n, t_[0] * im_[n]);
        }
      }
      // The right-hand sides' order-n terms (n = 0: s is all zeros and the end terms count once).
      const double end = n == 0 ? 0.5 : 1.0;
      double du = (s.s1w + end * (s1_[0] * w[n] + s1_[n] * w[0])) - (s.irir + 2.0 * end * (ir_[0] * ir_[n])) -
                  (s.ku + end * (k_[0] * u[n] + k_[n] * u[0]));
      double dw = -2.0 * (s.wu_ir + end * (wu_[0] * ir_[n] + wu_[n] * ir_[0])) -
                  (s.kw + end * (k_[0] * w[n] + k_[n] * w[0]));
      if (!coast) {
        du += sa * tim_[n];
        dw += ca * (q.tim_ir + end * (tim_[0] * ir_[n] + tim_[n] * ir_[0]));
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
