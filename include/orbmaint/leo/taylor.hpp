// orbmaint/leo/taylor.hpp: an adaptive high-order Taylor-series integrator for the LEO model.
//
// The Taylor coefficients of the state are computed order by order with automatic-
// differentiation recurrences (products, reciprocal, quotient, sqrt, exp), for the equations of
// model.hpp in each mode of hybrid.hpp (T = 0, T = T_cap, or the holding thrust T_eq). With
// x_j the order-j coefficients, the step is h = 0.9 min_{j = p-1, p} (tol/|x_j|)^(1/j) (Jorba and
// Zou, 2005) and the order p = ceil(-ln(tol)/2) + 1. The step's polynomial is the dense output,
// exact to the truncation error everywhere in the step, so locating an event and landing on it
// cost a polynomial evaluation, not a partial step. rhs_evals counts (p + 1) per step: one
// evaluation-equivalent per order. The recurrences are arranged for speed (see jet()): every
// product's inner sum of an order in one vectorised pass, the terms that need the new order's
// coefficients added last, squares by symmetry, constant series skipped; BENCHMARKS.md section 1
// has what each step bought.
//
// Series of the auxiliary quantities (each a Taylor series in t):
//   s1 = r w, vv = u^2 + s1^2, v = sqrt(vv), ex = exp(-beta (r - 1)), im = 1/m, ir = 1/r,
//   k = ex v im / (2 B)  (drag over m v), T (mode), Tim = T im
//   r' = u, theta' = w, m' = -p T
//   u' = s1 w - ir^2 - k u + sin(alpha) Tim
//   w' = -g w + cos(alpha) Tim ir,  g = 2 u ir + k
//   SLIDE: T = T_eq, Tim = T_eq im = D v / (m along) = k vv / (u sin(alpha) + s1 cos(alpha))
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
  explicit TaylorLeo(double tol, double h_max = kTwoPi / 8.0, int order = 0) {
    restart(tol, h_max);
    if (order > 0) order_ = std::clamp(order, 4, kMaxOrder);
  }
  // This integrator as newly made by TaylorLeo(tol, h_max), for another run, but without clearing
  // its 10 KB of coefficients: a step's jet writes every coefficient the step reads (orders
  // 0..used), so what an earlier run left there is never seen, as within one run what a longer
  // earlier step left above a shorter step's order is not.
  void restart(double tol, double h_max) {
    if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("TaylorLeo: tol must be finite and > 0");
    run_ = PerRun{};
    tol_ = tol;
    h_max_ = h_max;
    order_ = std::clamp(static_cast<int>(std::ceil(-0.5 * std::log(tol))) + 1, 4, kMaxOrder);
  }
  int order() const { return order_; }

  // The propagator hands over the model and the current mode before every start().
  void bind(const detail::HybridLeo& sys) {
    run_.sys = &sys;
    run_.sin_alpha = std::sin(sys.problem().sc.alpha_deg * kPi / 180.0);
    run_.cos_alpha = std::cos(sys.problem().sc.alpha_deg * kPi / 180.0);
  }
  void set_mode(Mode m) { run_.mode = m; }

  // A step the propagator expects to be enough (the next switch is due within it), for the next
  // step only; 0: none. The jet then stops at the lowest order, from kMinHintedOrder up, whose
  // last two terms already meet the tolerance over that length: a burn arc of 0.03 orbit needs
  // about half the order of a quarter-orbit coast step, at a quarter of the cost. The step is still
  // sized by the error estimate of the order used, so a short hint costs a step, never accuracy.
  void set_step_hint(double h) { run_.hint = h > 0.0 ? std::min(h, h_max_) : 0.0; }
  static constexpr int kMinHintedOrder = 6;

  template <class F>
  void start(F&, double t, const State& x) {
    run_.t0 = run_.t1 = t;
    run_.x0 = run_.x1 = x;
  }

  template <class F>
  void step(F&, double t_limit) {
    begin_step();
    run_.used = jet(run_.x0, abs_tol());
    end_step(t_limit);
  }

  // A step in three parts, for a caller that computes the jets of several runs side by side
  // (src/leo/taylor_lanes.cpp): begin_step(), the jet (jet() here, or the caller's, which must
  // give the same coefficients bit for bit, through jet_task() and jet_done()), end_step().
  void begin_step() {
    if (!run_.sys) throw std::logic_error("TaylorLeo: bind() the model before stepping");
    run_.t0 = run_.t1;
    run_.x0 = run_.x1;
  }
  void end_step(double t_limit) {
    run_.hint = 0.0;
    // Step size from the last two orders (absolute-relative mix on r, u, w, m).
    const double atol = abs_tol();
    double h = h_max_;
    for (int j = run_.used - 1; j <= run_.used; ++j) {
      const double nj = norm(j);
      // (The step is a heuristic: single precision is plenty, and its exp and log are cheaper.
      // Near a singularity of the model, such as m -> 0, the ratio can underflow a float; double
      // precision then keeps the step from collapsing to zero.)
      if (nj > 0.0) {
        const double q = atol / nj;
        const float qf = static_cast<float>(q);
        h = std::min(h, qf > 0.0f ? 0.9 * std::exp(std::log(qf) / j) : 0.9 * std::exp(std::log(q) / j));
      }
    }
    h = std::min(h, t_limit - run_.t0);
    run_.t1 = (run_.t0 + h >= t_limit) ? t_limit : run_.t0 + h;
    run_.x1 = eval(run_.t1 - run_.t0);
    ++run_.steps;
    run_.evals += run_.used + 1;
  }

  // What a jet of the current step needs: the start, the tolerance, the hint, the order, the mode
  // and the model's constants (jet() takes its constants from here too).
  struct JetTask {
    State x0;
    double abs_tol, hint;
    int order;
    Mode mode;
    double sin_alpha, cos_alpha, c_drag, beta, pbar, thrust_cap;
  };
  JetTask jet_task() const {
    const Spacecraft& sc = run_.sys->problem().sc;
    return {run_.x0,
            abs_tol(),
            run_.hint,
            order_,
            run_.mode,
            run_.sin_alpha,
            run_.cos_alpha,
            1.0 / (2.0 * sc.bbar),
            sc.beta_bar,
            sc.pbar,
            run_.sys->thrust_cap()};
  }
  // The state's coefficients of orders 0..used of component i are written here, then jet_done(used).
  double* coefficients(std::size_t i) { return s_[i].c.data(); }
  void jet_done(int used) { run_.used = used; }

  double t0() const { return run_.t0; }
  double t1() const { return run_.t1; }
  const State& x1() const { return run_.x1; }
  State dense(double t) const { return t == run_.t1 ? run_.x1 : eval(t - run_.t0); }
  // The components C of dense(t), bit for bit (the others are 0, or at t1 those of x1()): the
  // event scan needs one switch, of one to three components, far more often than the whole state.
  template <detail::Components C>
  State dense_components(double t) const {
    if (t == run_.t1) return run_.x1;
    return eval_components<C>(std::array<double, 1>{t - run_.t0})[0];
  }
  // The same at N times together, one pass over the coefficients for all of them.
  template <detail::Components C, std::size_t N>
  std::array<State, N> dense_components(const std::array<double, N>& t) const {
    std::array<double, N> dt;
    for (std::size_t p = 0; p < N; ++p) dt[p] = t[p] - run_.t0;
    std::array<State, N> x = eval_components<C>(dt);
    for (std::size_t p = 0; p < N; ++p)
      if (t[p] == run_.t1) x[p] = run_.x1;
    return x;
  }
  template <class F>
  State advance_to(F&, double t) const {
    return dense(t);
  }
  long steps() const { return run_.steps; }
  long rhs_evals() const { return run_.evals; }

 private:
  // A Taylor series, stored forwards and mirrored: rev[kMaxOrder - j] = c[j]. The convolutions
  // sum_j a_j b_{n-j} then read both operands forwards, in pairs.
  struct Series {
    std::array<double, kMaxOrder + 1> c{}, rev{};
    double operator[](int j) const { return c[j]; }
  };

  // The polynomial at dt as even and odd parts, P(dt) = E(dt^2) + dt O(dt^2), each by Horner's rule
  // in dt^2: ten independent chains of half the length in flight instead of one long one, since
  // each multiply-add waits on the one before. A component's even and odd chains share one vector
  // operation, their coefficients j and j + 1 being adjacent; the lanes are independent, so the
  // bits are those of the scalar chains.
  State eval(double dt) const { return eval_components<detail::kAllComponents>(std::array<double, 1>{dt})[0]; }
  // The same for the components C only (the others 0), at N points dt side by side (each pair of
  // coefficients loaded once for all). The arithmetic of one component at one point depends on
  // neither C nor the other points, so every subset and batch gives the bits of eval().
  template <detail::Components C, std::size_t N>
  std::array<State, N> eval_components(const std::array<double, N>& dt) const {
    std::array<Pair, N> dt2s;
    for (std::size_t p = 0; p < N; ++p) {
      const double dt2 = dt[p] * dt[p];
      dt2s[p] = Pair{dt2, dt2};
    }
    const int top = run_.used & ~1;                    // highest even index
    std::array<std::array<Pair, kStateSize>, N> eo{};  // (even, odd) of each component at each point
    for (std::size_t i = 0; i < kStateSize; ++i)
      if ((C >> i) & 1u) {
        const Pair c = {s_[i][top], top + 1 <= run_.used ? s_[i][top + 1] : 0.0};
        for (std::size_t p = 0; p < N; ++p) eo[p][i] = c;
      }
    for (int j = top - 2; j >= 0; j -= 2)
      for (std::size_t i = 0; i < kStateSize; ++i)  // unrolled: the chains interleave
        if ((C >> i) & 1u) {
          const Pair c = fwd(static_cast<int>(i), j);
          for (std::size_t p = 0; p < N; ++p) eo[p][i] = eo[p][i] * dt2s[p] + c;
        }
    std::array<State, N> x{};
    for (std::size_t p = 0; p < N; ++p)
      for (std::size_t i = 0; i < kStateSize; ++i)
        if ((C >> i) & 1u) x[p][i] = eo[p][i][0] + dt[p] * eo[p][i][1];
    return x;
  }

  // The series: the state's five components first (StateIndex), then the auxiliary quantities of
  // the banner, and jr = j r_j (the exponential's recurrence).
  enum Aux : int {
    kJr = kStateSize,
    kS1,
    kUIr,
    kG,
    kVv,
    kV,
    kEx,
    kIm,
    kIr,
    kKv,
    kK,
    kT,
    kTim,
    kKvv,
    kDen,
    kSeriesCount
  };

  // A product a b whose order-n term sum_{j=0}^{n} a_j b_{n-j} the recurrences need.
  struct Product {
    int a, b;
  };
  // Products of every mode, of the thrusting modes (T im), and of SLIDE (the holding thrust).
  enum Common { pRW, pUIr, pJrEx, pRIr, pExV, pS1W, pKU, pGW, kCommonCount };
  static constexpr std::array<Product, kCommonCount> kCommon{{{kR, kThetadot},
                                                              {kRdot, kIr},
                                                              {kJr, kEx},
                                                              {kR, kIr},
                                                              {kEx, kV},
                                                              {kS1, kThetadot},
                                                              {kK, kRdot},
                                                              {kG, kThetadot}}};
  // Squares, whose inner sums are symmetric in j and n - j.
  enum Square { pUU, pSS, pVV, pIrIr, kSquareCount };
  static constexpr std::array<Product, kSquareCount> kSquare{{{kRdot, kRdot}, {kS1, kS1}, {kV, kV}, {kIr, kIr}}};
  enum Thrust { pMIm, pKvIm, pTimIr, kThrustCount };
  static constexpr std::array<Product, kThrustCount> kThrust{{{kMass, kIm}, {kKv, kIm}, {kTim, kIr}}};
  enum Slide { pKVv, pDenTim, pTimM, kSlideCount };
  static constexpr std::array<Product, kSlideCount> kSlide{{{kK, kVv}, {kDen, kTim}, {kTim, kMass}}};

  // Of the order-n term of a product, the two end terms (j = 0, n) need an order-n coefficient and
  // the inner ones only lower orders. So all inner sums of an order are computed first and the
  // order-n coefficients then follow one another, each adding its end terms: the chain of
  // dependent operations from order to order (its length, more than the operation count, sets the
  // cost) stays short, and the inner sums share one loop, two terms per vector operation. Lanes
  // and terms are added in a fixed order: the same result on every run and thread.
  using Pair = double __attribute__((vector_size(16)));
  Pair fwd(int a, int j) const {  // (a_j, a_{j+1})
    Pair v;
    std::memcpy(&v, s_[a].c.data() + j, sizeof v);
    return v;
  }
  Pair back(int b, int j, int n) const {  // (b_{n-j}, b_{n-j-1}), reading the mirror forwards
    Pair v;
    std::memcpy(&v, s_[b].rev.data() + (kMaxOrder - n + j), sizeof v);
    return v;
  }
  // Only the series read as the second factor of a product (or squared) need the mirror; the
  // others skip its store (a third of the stores of a jet).
  static constexpr std::array<bool, kSeriesCount> kMirrored = [] {
    std::array<bool, kSeriesCount> m{};
    for (const Product& p : kCommon) m[p.b] = true;
    for (const Product& p : kSquare) m[p.a] = true;
    for (const Product& p : kThrust) m[p.b] = true;
    for (const Product& p : kSlide) m[p.b] = true;
    return m;
  }();
  void put(int i, int j, double x) {
    s_[i].c[j] = x;
    if (kMirrored[i]) s_[i].rev[kMaxOrder - j] = x;
  }
  double term(const Product& p, int j, int n) const { return s_[p.a][j] * s_[p.b][n - j]; }

  // out[k] = sum_{j=1}^{n-1} of the product List[k] (zero below n = 2).
  template <const auto& List, std::size_t K = List.size()>
  void inner_sums(int n, std::array<double, K>& out) const {
    std::array<Pair, K> acc{};
    int j = 1;
    for (; j + 1 <= n - 1; j += 2)
#pragma GCC unroll 16
      for (std::size_t k = 0; k < K; ++k) acc[k] += fwd(List[k].a, j) * back(List[k].b, j, n);
    const bool odd = j == n - 1;
#pragma GCC unroll 16
    for (std::size_t k = 0; k < K; ++k) out[k] = (acc[k][0] + acc[k][1]) + (odd ? term(List[k], j, n) : 0.0);
  }
  // The same for squares: twice the sum over j < n - j, plus the middle term of an even n.
  template <const auto& List, std::size_t K = List.size()>
  void inner_squares(int n, std::array<double, K>& out) const {
    std::array<Pair, K> acc{};
    const int half = (n - 1) / 2;  // j = 1..half pair with n - j > j
    int j = 1;
    for (; j + 1 <= half; j += 2)
#pragma GCC unroll 16
      for (std::size_t k = 0; k < K; ++k) acc[k] += fwd(List[k].a, j) * back(List[k].a, j, n);
    const bool odd = j == half, even_n = n % 2 == 0 && n >= 2;
#pragma GCC unroll 16
    for (std::size_t k = 0; k < K; ++k)
      out[k] = 2.0 * ((acc[k][0] + acc[k][1]) + (odd ? term(List[k], j, n) : 0.0)) +
               (even_n ? term(List[k], n / 2, n) : 0.0);
  }

  // The tolerance of the step from t0 in absolute terms (relative on r and m above 1).
  double abs_tol() const { return tol_ * std::max(1.0, std::max(std::fabs(run_.x0[kR]), std::fabs(run_.x0[kMass]))); }

  // The largest order-j coefficient of r, rdot, thetadot, m (std::max, not fmax: the values are
  // finite, a NaN fails the callers' tests, and fmax is a call).
  double norm(int j) const {
    return std::max(std::max(std::fabs(s_[kR][j]), std::fabs(s_[kRdot][j])),
                    std::max(std::fabs(s_[kThetadot][j]), std::fabs(s_[kMass][j])));
  }

  // Taylor coefficients s_[component][0..p] of the solution through x0 in the current mode, with
  // p = order_, or lower under a step hint (see set_step_hint); returns p. atol: abs_tol().
  int jet(const State& x0, double atol) {
    const JetTask task = jet_task();
    const double sa = task.sin_alpha, ca = task.cos_alpha, c_drag = task.c_drag, beta = task.beta, pbar = task.pbar,
                 tcap = task.thrust_cap;
    Series &r = s_[kR], &u = s_[kRdot], &w = s_[kThetadot], &m = s_[kMass];
    Series &jr = s_[kJr], &s1 = s_[kS1], &uir = s_[kUIr], &g = s_[kG], &vv = s_[kVv], &v = s_[kV], &ex = s_[kEx];
    Series &im = s_[kIm], &ir = s_[kIr], &kv = s_[kKv], &k = s_[kK], &t = s_[kT], &tim = s_[kTim];
    Series &kvv = s_[kKvv], &den = s_[kDen];
    for (int i = 0; i < static_cast<int>(kStateSize); ++i) put(i, 0, x0[i]);
    const bool coast = run_.mode == Mode::coast || run_.mode == Mode::spent, burn = run_.mode == Mode::burn,
               slide = run_.mode == Mode::slide;

    // Order 0: the auxiliary quantities themselves.
    put(kJr, 0, 0.0);
    put(kS1, 0, r[0] * w[0]);
    put(kVv, 0, u[0] * u[0] + s1[0] * s1[0]);
    put(kV, 0, std::sqrt(vv[0]));
    put(kEx, 0, std::exp(-beta * (r[0] - 1.0)));
    put(kIm, 0, 1.0 / m[0]);
    put(kIr, 0, 1.0 / r[0]);
    put(kKv, 0, ex[0] * v[0]);
    put(kK, 0, c_drag * (kv[0] * im[0]));
    put(kUIr, 0, u[0] * ir[0]);
    put(kG, 0, 2.0 * uir[0] + k[0]);
    // SLIDE: T/m = D v / (m along) = k vv / den, a quotient series; m' = -p (T/m) m.
    double inv_den0 = 0.0;
    put(kT, 0, burn ? tcap : 0.0);
    if (slide) {
      put(kKvv, 0, k[0] * vv[0]);
      put(kDen, 0, sa * u[0] + ca * s1[0]);
      inv_den0 = 1.0 / den[0];
      put(kTim, 0, kvv[0] * inv_den0);
    } else {
      put(kTim, 0, t[0] * im[0]);
    }
    const double inv_2v0 = 1.0 / (2.0 * v[0]);

    std::array<double, kCommonCount> c{};
    std::array<double, kSquareCount> sq{};
    std::array<double, kThrustCount> q{};
    std::array<double, kSlideCount> sl{};
    double hint_pow = 1.0;
    for (int n = 0; n < order_; ++n) {
      if (n > 0) {
        // Order n of each auxiliary series: inner sum, then the end terms, in dependency order.
        inner_sums<kCommon>(n, c);
        inner_squares<kSquare>(n, sq);
        if (!coast) inner_sums<kThrust>(n, q);
        if (slide) inner_sums<kSlide>(n, sl);
        put(kS1, n, c[pRW] + (r[0] * w[n] + r[n] * w[0]));
        put(kVv, n, (sq[pUU] + 2.0 * (u[0] * u[n])) + (sq[pSS] + 2.0 * (s1[0] * s1[n])));
        put(kV, n, (vv[n] - sq[pVV]) * inv_2v0);
        put(kEx, n, -beta * (c[pJrEx] + jr[n] * ex[0]) * kInverse[n]);
        put(kIr, n, -(c[pRIr] + r[n] * ir[0]) * ir[0]);
        // COAST: no thrust, so m is constant and im[n > 0] = 0.
        put(kIm, n, coast ? 0.0 : -(q[pMIm] + m[n] * im[0]) * im[0]);
        put(kKv, n, c[pExV] + (ex[0] * v[n] + ex[n] * v[0]));
        put(kK, n, c_drag * (coast ? im[0] * kv[n] : q[pKvIm] + (kv[0] * im[n] + kv[n] * im[0])));
        put(kUIr, n, c[pUIr] + (u[0] * ir[n] + u[n] * ir[0]));
        put(kG, n, 2.0 * uir[n] + k[n]);
        if (slide) {
          put(kKvv, n, sl[pKVv] + (k[0] * vv[n] + k[n] * vv[0]));
          put(kDen, n, sa * u[n] + ca * s1[n]);
          put(kTim, n, (kvv[n] - (sl[pDenTim] + den[n] * tim[0])) * inv_den0);
        } else {
          put(kT, n, 0.0);  // T = 0 or T_cap, a constant
          put(kTim, n, t[0] * im[n]);
        }
      }
      // The right-hand sides' order-n terms (n = 0: the inner sums are zero and the two end
      // terms are one, hence the half).
      const double end = n == 0 ? 0.5 : 1.0;
      double du = (c[pS1W] + end * (s1[0] * w[n] + s1[n] * w[0])) - (sq[pIrIr] + 2.0 * end * (ir[0] * ir[n])) -
                  (c[pKU] + end * (k[0] * u[n] + k[n] * u[0]));
      double dw = -(c[pGW] + end * (g[0] * w[n] + g[n] * w[0]));
      if (!coast) {
        du += sa * tim[n];
        dw += ca * (q[pTimIr] + end * (tim[0] * ir[n] + tim[n] * ir[0]));
      }
      const double inv = kInverse[n + 1];
      put(kR, n + 1, u[n] * inv);
      put(kJr, n + 1, (n + 1) * r[n + 1]);
      put(kRdot, n + 1, du * inv);
      put(kTheta, n + 1, w[n] * inv);
      put(kThetadot, n + 1, dw * inv);
      const double thrust_n = slide ? sl[pTimM] + end * (tim[0] * m[n] + tim[n] * m[0]) : t[n];
      put(kMass, n + 1, coast ? 0.0 : -pbar * thrust_n * inv);
      if (run_.hint > 0.0) {
        hint_pow *= run_.hint;  // hint^(n + 1)
        if (n + 1 >= kMinHintedOrder && norm(n + 1) * hint_pow <= atol && norm(n) * hint_pow <= atol * run_.hint)
          return n + 1;
      }
    }
    return order_;
  }

  // 1/n for n = 1..kMaxOrder + 1 (index 0 unused).
  static constexpr std::array<double, kMaxOrder + 2> kInverse = [] {
    std::array<double, kMaxOrder + 2> a{};
    for (int n = 1; n <= kMaxOrder + 1; ++n) a[n] = 1.0 / n;
    return a;
  }();

  double tol_ = 0.0, h_max_ = 0.0;
  int order_ = 0;
  // Everything a run changes but the coefficients, so that restart() resets it in one assignment.
  struct PerRun {
    double sin_alpha = 0.0, cos_alpha = 1.0;
    int used = 0;
    double hint = 0.0;
    const detail::HybridLeo* sys = nullptr;
    Mode mode = Mode::coast;
    double t0 = 0.0, t1 = 0.0;
    State x0{}, x1{};
    long steps = 0, evals = 0;
  } run_;
  std::array<Series, kSeriesCount> s_{};
};

}  // namespace orbmaint::leo
