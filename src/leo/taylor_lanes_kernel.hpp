// src/leo/taylor_lanes_kernel.hpp: the body of jet_lanes_W (taylor_lanes.hpp), included by one
// translation unit per instruction set.
//
// This is TaylorLeo::jet() (include/orbmaint/leo/taylor.hpp) with every series a vector of W
// lanes: read the two side by side. Each lane performs the scalar jet's operations in its order:
//   - order 0 per lane in scalar code, with the same expressions;
//   - each product's inner sum as the scalar jet's two partial sums (its Pair lanes: the terms of
//     odd j and of even j), added as (first + second) + (the odd term or +0);
//   - squares by the same symmetry, end terms and right-hand sides by the same expressions;
//   - a mode's formula chosen per lane by a select, never by arithmetic on masks;
//   - no fused multiply-add: the translation units are compiled with -ffp-contract=off.
// Runs in different modes share a pass: every lane evaluates the union of the modes' formulas
// present in the pass (thrust products only if a lane thrusts, holding-thrust products only if one
// slides) and keeps its own. A lane stops where its own jet would (its order, or its step hint);
// the pass goes on while any lane needs more orders.
//
// Everything here has internal linkage and uses only built-in operations, so no inline function
// compiled for a wider instruction set can be merged into code that runs on a narrower one.
#ifndef ORBMAINT_LANES
#error "define ORBMAINT_LANES (2, 4 or 8) before including taylor_lanes_kernel.hpp"
#endif

#include "lane_jet.hpp"

namespace orbmaint::leo {
namespace {

constexpr int W = ORBMAINT_LANES;
typedef double V __attribute__((vector_size(8 * ORBMAINT_LANES)));
typedef long long M __attribute__((vector_size(8 * ORBMAINT_LANES)));

constexpr int kMaxOrder = 30;       // TaylorLeo::kMaxOrder
constexpr int kMinHintedOrder = 6;  // TaylorLeo::kMinHintedOrder

// The series, as in TaylorLeo: the state, then the auxiliary quantities.
enum : int { sR, sU, sTh, sW, sM, sJr, sS1, sUIr, sG, sVv, sV, sEx, sIm, sIr, sKv, sK, sT, sTim, sKvv, sDen, kSeries };

inline double max_of(double a, double b) { return a < b ? b : a; }  // std::max
inline double abs_of(double a) { return __builtin_fabs(a); }

struct Pass {
  V s[kSeries][kMaxOrder + 1];

  // The inner sums sum_{j=1}^{n-1} a_j b_{n-j} of K products {a[k], b[k]}, each lane's added as
  // TaylorLeo::inner_sums adds it (the terms of odd and of even j apart, then together), in one
  // loop over j for all K: 2K independent chains of additions in flight.
  template <int K>
  void inner_all(const int (&a)[K], const int (&b)[K], int n, V (&out)[K]) const {
    V acc0[K] = {}, acc1[K] = {};
    int j = 1;
    for (; j + 1 <= n - 1; j += 2)
#pragma GCC unroll 16
      for (int k = 0; k < K; ++k) {
        acc0[k] += s[a[k]][j] * s[b[k]][n - j];
        acc1[k] += s[a[k]][j + 1] * s[b[k]][n - j - 1];
      }
    const V zero = {};
    const bool odd = j == n - 1;
#pragma GCC unroll 16
    for (int k = 0; k < K; ++k) out[k] = (acc0[k] + acc1[k]) + (odd ? s[a[k]][j] * s[b[k]][n - j] : zero);
  }
  // The same for K squares sum_{j=1}^{n-1} a_j a_{n-j}, as TaylorLeo::inner_squares adds them.
  template <int K>
  void squares_all(const int (&a)[K], int n, V (&out)[K]) const {
    V acc0[K] = {}, acc1[K] = {};
    const int half = (n - 1) / 2;
    int j = 1;
    for (; j + 1 <= half; j += 2)
#pragma GCC unroll 16
      for (int k = 0; k < K; ++k) {
        acc0[k] += s[a[k]][j] * s[a[k]][n - j];
        acc1[k] += s[a[k]][j + 1] * s[a[k]][n - j - 1];
      }
    const V zero = {};
    const bool odd = j == half, even_n = n % 2 == 0 && n >= 2;
#pragma GCC unroll 16
    for (int k = 0; k < K; ++k)
      out[k] = 2.0 * ((acc0[k] + acc1[k]) + (odd ? s[a[k]][j] * s[a[k]][n - j] : zero)) +
               (even_n ? s[a[k]][n / 2] * s[a[k]][n / 2] : zero);
  }
  double norm(int l, int j) const {
    return max_of(max_of(abs_of(s[sR][j][l]), abs_of(s[sU][j][l])), max_of(abs_of(s[sW][j][l]), abs_of(s[sM][j][l])));
  }
};

// The products of TaylorLeo (kCommon, kSquare, kThrust, kSlide), in its order.
constexpr int kCommonA[8] = {sR, sU, sJr, sR, sEx, sS1, sK, sG}, kCommonB[8] = {sW, sIr, sEx, sIr, sV, sW, sU, sW};
constexpr int kSquareA[4] = {sU, sS1, sV, sIr};
constexpr int kThrustA[3] = {sM, sKv, sTim}, kThrustB[3] = {sIm, sIm, sIr};
constexpr int kSlideA[3] = {sK, sDen, sTim}, kSlideB[3] = {sVv, sTim, sM};

inline V select(M m, V a, V b) { return m ? a : b; }

void jet_lanes(LaneJet* const* lane, int n_lanes) {
  Pass P;
  auto& s = P.s;
  // Lanes past n_lanes repeat lane 0: the same finite values, discarded.
  V sa, ca, c_drag, neg_beta, neg_pbar, inv_den0, inv_2v0;
  M coast, slide;
  bool any_thrust = false, any_slide = false;
  int order_max = 0;
  for (int l = 0; l < W; ++l) {
    const LaneJet& J = *lane[l < n_lanes ? l : 0];
    const double r0 = J.x0[0], u0 = J.x0[1], w0 = J.x0[3], m0 = J.x0[4];
    const bool burn = J.mode == kLaneBurn, sl = J.mode == kLaneSlide;
    any_thrust = any_thrust || J.mode != kLaneCoast;
    any_slide = any_slide || sl;
    order_max = J.order > order_max ? J.order : order_max;
    coast[l] = J.mode == kLaneCoast ? -1 : 0;
    slide[l] = sl ? -1 : 0;
    sa[l] = J.sin_alpha;
    ca[l] = J.cos_alpha;
    c_drag[l] = J.c_drag;
    neg_beta[l] = -J.beta;
    neg_pbar[l] = -J.pbar;
    for (int i = 0; i < 5; ++i) s[i][0][l] = J.x0[i];
    const double s1 = r0 * w0, vv = u0 * u0 + s1 * s1, v = __builtin_sqrt(vv);
    const double ex = __builtin_exp(-J.beta * (r0 - 1.0)), im = 1.0 / m0, ir = 1.0 / r0, kv = ex * v;
    const double k = J.c_drag * (kv * im), uir = u0 * ir, g = 2.0 * uir + k, t = burn ? J.thrust_cap : 0.0;
    s[sJr][0][l] = 0.0;
    s[sS1][0][l] = s1;
    s[sVv][0][l] = vv;
    s[sV][0][l] = v;
    s[sEx][0][l] = ex;
    s[sIm][0][l] = im;
    s[sIr][0][l] = ir;
    s[sKv][0][l] = kv;
    s[sK][0][l] = k;
    s[sUIr][0][l] = uir;
    s[sG][0][l] = g;
    s[sT][0][l] = t;
    if (sl) {
      const double kvv = k * vv, den = J.sin_alpha * u0 + J.cos_alpha * s1, inv = 1.0 / den;
      s[sKvv][0][l] = kvv;
      s[sDen][0][l] = den;
      inv_den0[l] = inv;
      s[sTim][0][l] = kvv * inv;
    } else {
      s[sKvv][0][l] = 0.0;
      s[sDen][0][l] = 1.0;
      inv_den0[l] = 1.0;
      s[sTim][0][l] = t * im;
    }
    inv_2v0[l] = 1.0 / (2.0 * v);
  }

  // Per lane: the hint's running power, and the order it stops at (0: still going).
  double hint_pow[W];
  int used[W];
  for (int l = 0; l < W; ++l) {
    hint_pow[l] = 1.0;
    used[l] = l < n_lanes ? 0 : -1;  // -1: an idle lane, never waited for
  }
  int running = n_lanes;

  // 1/n, as TaylorLeo's table holds it (the same division).
  double inverse[kMaxOrder + 2];
  for (int i = 1; i <= kMaxOrder + 1; ++i) inverse[i] = 1.0 / i;
  const V zero = {};
  V cRW = zero, cUIr = zero, cJrEx = zero, cRIr = zero, cExV = zero, cS1W = zero, cKU = zero, cGW = zero;
  V qUU = zero, qSS = zero, qVV = zero, qIrIr = zero;
  V tMIm = zero, tKvIm = zero, tTimIr = zero;
  V hKVv = zero, hDenTim = zero, hTimM = zero;
  const V r0 = s[sR][0], u0 = s[sU][0], w0 = s[sW][0], m0 = s[sM][0], s10 = s[sS1][0], vv0 = s[sVv][0];
  const V v0 = s[sV][0], ex0 = s[sEx][0], im0 = s[sIm][0], ir0 = s[sIr][0], kv0 = s[sKv][0], k0 = s[sK][0];
  const V g0 = s[sG][0], t0 = s[sT][0], tim0 = s[sTim][0];
  for (int n = 0; n < order_max && running > 0; ++n) {
    if (n > 0) {
      V c[8], q[4], t3[3], h3[3];
      P.inner_all(kCommonA, kCommonB, n, c);
      P.squares_all(kSquareA, n, q);
      cRW = c[0], cUIr = c[1], cJrEx = c[2], cRIr = c[3], cExV = c[4], cS1W = c[5], cKU = c[6], cGW = c[7];
      qUU = q[0], qSS = q[1], qVV = q[2], qIrIr = q[3];
      if (any_thrust) {
        P.inner_all(kThrustA, kThrustB, n, t3);
        tMIm = t3[0], tKvIm = t3[1], tTimIr = t3[2];
      }
      if (any_slide) {
        P.inner_all(kSlideA, kSlideB, n, h3);
        hKVv = h3[0], hDenTim = h3[1], hTimM = h3[2];
      }
      s[sS1][n] = cRW + (r0 * s[sW][n] + s[sR][n] * w0);
      s[sVv][n] = (qUU + 2.0 * (u0 * s[sU][n])) + (qSS + 2.0 * (s10 * s[sS1][n]));
      s[sV][n] = (s[sVv][n] - qVV) * inv_2v0;
      s[sEx][n] = neg_beta * (cJrEx + s[sJr][n] * ex0) * inverse[n];
      s[sIr][n] = -(cRIr + s[sR][n] * ir0) * ir0;
      s[sIm][n] = select(coast, zero, -(tMIm + s[sM][n] * im0) * im0);
      s[sKv][n] = cExV + (ex0 * s[sV][n] + s[sEx][n] * v0);
      s[sK][n] = c_drag * select(coast, im0 * s[sKv][n], tKvIm + (kv0 * s[sIm][n] + s[sKv][n] * im0));
      s[sUIr][n] = cUIr + (u0 * s[sIr][n] + s[sU][n] * ir0);
      s[sG][n] = 2.0 * s[sUIr][n] + s[sK][n];
      s[sT][n] = zero;
      if (any_slide) {
        s[sKvv][n] = hKVv + (k0 * s[sVv][n] + s[sK][n] * vv0);
        s[sDen][n] = sa * s[sU][n] + ca * s[sS1][n];
        s[sTim][n] = select(slide, (s[sKvv][n] - (hDenTim + s[sDen][n] * tim0)) * inv_den0, t0 * s[sIm][n]);
      } else {
        s[sTim][n] = t0 * s[sIm][n];
      }
    }
    const double end = n == 0 ? 0.5 : 1.0;
    V du = (cS1W + end * (s10 * s[sW][n] + s[sS1][n] * w0)) - (qIrIr + 2.0 * end * (ir0 * s[sIr][n])) -
           (cKU + end * (k0 * s[sU][n] + s[sK][n] * u0));
    V dw = -(cGW + end * (g0 * s[sW][n] + s[sG][n] * w0));
    if (any_thrust) {
      du = select(coast, du, du + sa * s[sTim][n]);
      dw = select(coast, dw, dw + ca * (tTimIr + end * (tim0 * s[sIr][n] + s[sTim][n] * ir0)));
    }
    const double inv = inverse[n + 1];
    s[sR][n + 1] = s[sU][n] * inv;
    s[sJr][n + 1] = (n + 1) * s[sR][n + 1];
    s[sU][n + 1] = du * inv;
    s[sTh][n + 1] = s[sW][n] * inv;
    s[sW][n + 1] = dw * inv;
    const V thrust_n =
        any_slide ? select(slide, hTimM + end * (tim0 * s[sM][n] + s[sTim][n] * m0), s[sT][n]) : s[sT][n];
    s[sM][n + 1] = select(coast, zero, neg_pbar * thrust_n * inv);
    // Each lane's own stop: its step hint met (as TaylorLeo::jet tests it), or its order reached.
    for (int l = 0; l < n_lanes; ++l) {
      if (used[l] != 0) continue;
      const LaneJet& J = *lane[l];
      if (J.hint > 0.0) {
        hint_pow[l] *= J.hint;
        if (n + 1 >= kMinHintedOrder && P.norm(l, n + 1) * hint_pow[l] <= J.abs_tol &&
            P.norm(l, n) * hint_pow[l] <= J.abs_tol * J.hint) {
          used[l] = n + 1;
          --running;
          continue;
        }
      }
      if (n + 1 == J.order) {
        used[l] = J.order;
        --running;
      }
    }
  }
  for (int l = 0; l < n_lanes; ++l) {
    LaneJet& J = *lane[l];
    J.used = used[l];
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j <= used[l]; ++j) J.out[i][j] = s[i][j][l];
  }
}

}  // namespace
}  // namespace orbmaint::leo
