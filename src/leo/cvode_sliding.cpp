// src/leo/cvode_sliding.cpp: see cvode_sliding.hpp.
//
// CVODE follows the SUNDIALS rocket example's shape: a root return -> CVodeGetRootInfo -> the
// switch rules of hybrid.hpp -> CVodeRootInit with the new mode's mask and CVodeReInit. The root
// functions and their directions are built from the mode's watch list (hybrid.hpp), masked by
// cvode_watches (run.hpp: why CVODE guards a switch differently from the Runge-Kutta loop). The
// mode, the result, the extrema, the series and the transitions are the shared HybridRun's; the
// right-hand side is the very same HybridLeo::rhs the Runge-Kutta steppers call.
#include "orbmaint/io/leo/cvode_sliding.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

#include "orbmaint/leo/hybrid.hpp"
#include "orbmaint/leo/run.hpp"
#include "orbmaint/leo/simulate.hpp"

namespace orbmaint::leo {

namespace {

thread_local std::string last_cvode_message;  // what CVODE said about its last error

void check(int flag, const char* call) {
  if (flag < 0)
    throw std::runtime_error(std::string(call) + " failed: " + CVodeGetReturnFlagName(flag) +
                             (last_cvode_message.empty() ? "" : " (" + last_cvode_message + ")"));
}
template <class T>
T* check_ptr(T* p, const char* call) {
  if (!p) throw std::runtime_error(std::string(call) + " failed: returned NULL");
  return p;
}

// Every SUNDIALS object of one run, freed in reverse order.
struct CvodeObjects {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  CvodeObjects() { check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create"); }
  ~CvodeObjects() {
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (nls) SUNNonlinSolFree(nls);
    if (mem) CVodeFree(&mem);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  CvodeObjects(const CvodeObjects&) = delete;
  CvodeObjects& operator=(const CvodeObjects&) = delete;
};

// The run and the root functions of its current mode (switch indices, in CVODE's order).
struct UserData {
  const detail::HybridRun* run;
  int active[detail::kSwCount];
  int n_active;
};

// CVODE's root direction for a listed crossing: -1 falling, +1 rising.
int direction(detail::Crossing c) {
  return (c == detail::Crossing::down_incl || c == detail::Crossing::down_strict) ? -1 : +1;
}

State state_of(N_Vector y) {
  State x;
  for (std::size_t i = 0; i < kStateSize; ++i) x[i] = NV_Ith_S(y, static_cast<sunindextype>(i));
  return x;
}

int rhs(realtype, N_Vector y, N_Vector ydot, void* ud) {
  const UserData& u = *static_cast<UserData*>(ud);
  const State d = u.run->rhs(state_of(y));
  for (std::size_t i = 0; i < kStateSize; ++i) NV_Ith_S(ydot, static_cast<sunindextype>(i)) = d[i];
  return 0;
}

int roots(realtype, N_Vector y, realtype* gout, void* ud) {
  const UserData& u = *static_cast<UserData*>(ud);
  const detail::Values g = u.run->sample(state_of(y));
  for (int k = 0; k < u.n_active; ++k) gout[k] = g[u.active[k]];
  return 0;
}

// CVODE's messages go into the exception instead of stderr.
void keep_message(int, const char*, const char* function, char* msg, void*) {
  last_cvode_message = std::string(function) + ": " + msg;
}

}  // namespace

Result propagate_sliding_cvode(const Problem& p, const Options& o) {
  using namespace detail;
  HybridRun run(p, o);
  const HybridLeo& sys = run.system();
  const double t_final = run.t_final();
  UserData ud{&run, {}, 0};
  State x = run.initial();

  last_cvode_message.clear();
  CvodeObjects cv;
  cv.y = check_ptr(N_VNew_Serial(kStateSize, cv.ctx), "N_VNew_Serial");
  for (std::size_t i = 0; i < kStateSize; ++i) NV_Ith_S(cv.y, static_cast<sunindextype>(i)) = x[i];
  const bool bdf = o.integrator == IntegratorKind::cvode_bdf;
  cv.mem = check_ptr(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, cv.ctx), "CVodeCreate");
  check(CVodeSetErrHandlerFn(cv.mem, keep_message, nullptr), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv.mem, rhs, 0.0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &ud), "CVodeSetUserData");
  check(CVodeSStolerances(cv.mem, o.tol, o.tol), "CVodeSStolerances");
  if (bdf) {
    cv.a = check_ptr(SUNDenseMatrix(kStateSize, kStateSize, cv.ctx), "SUNDenseMatrix");
    cv.ls = check_ptr(SUNLinSol_Dense(cv.y, cv.a, cv.ctx), "SUNLinSol_Dense");
    check(CVodeSetLinearSolver(cv.mem, cv.ls, cv.a), "CVodeSetLinearSolver");
  } else {
    cv.nls = check_ptr(SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx), "SUNNonlinSol_FixedPoint");
    check(CVodeSetNonlinearSolver(cv.mem, cv.nls), "CVodeSetNonlinearSolver");
  }
  check(CVodeSetMaxNumSteps(cv.mem, o.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetStopTime(cv.mem, t_final), "CVodeSetStopTime");
  check(CVodeSetNoInactiveRootWarn(cv.mem), "CVodeSetNoInactiveRootWarn");

  // The root functions of the current mode: rdot both ways (the extrema of r), then the mode's
  // watch list as cvode_watches masks it; `resting` is the switch that has just fired.
  const bool energy_above_at_start = sys.switches(x)[kSwEnergy] > 0.0;
  auto arm = [&](int resting) {
    ud.n_active = 0;
    int dirs[kSwCount];
    if (kSwRdot != resting) {
      ud.active[ud.n_active] = kSwRdot;
      dirs[ud.n_active++] = 0;
    }
    for (const Watch& w : watch_list(run.mode()))
      if (cvode_watches(run.mode(), w.sw, resting, energy_above_at_start, !run.result().arcs.empty())) {
        ud.active[ud.n_active] = w.sw;
        dirs[ud.n_active++] = direction(w.c);
      }
    check(CVodeRootInit(cv.mem, ud.n_active, roots), "CVodeRootInit");
    check(CVodeSetRootDirection(cv.mem, dirs), "CVodeSetRootDirection");
  };
  double rearm_at = -1.0;  // when the resting switch is armed again (< 0: nothing resting)
  long steps = 0, nfe = 0, nge = 0;
  auto collect = [&] {  // CVodeReInit resets the counters: add them up first
    long v = 0;
    check(CVodeGetNumSteps(cv.mem, &v), "CVodeGetNumSteps");
    steps += v;
    check(CVodeGetNumRhsEvals(cv.mem, &v), "CVodeGetNumRhsEvals");
    nfe += v;
    check(CVodeGetNumGEvals(cv.mem, &v), "CVodeGetNumGEvals");
    nge += v;
  };

  arm(-1);
  double t = 0.0;
  int last_root = -1;  // the switch of the root CVode returned last, until the next call
  for (long calls = 0; t < t_final; ++calls) {
    poll_stop(o, calls);
    if (run.events_exhausted()) {
      run.out_of_budget();
      break;
    }
    double tout = run.printing() ? std::min(t_final, run.next_print_time()) : t_final;
    if (rearm_at >= 0.0) tout = std::min(tout, rearm_at);
    tout = std::min(tout, run.next_horizon_time());
    const double t_before = t;
    const int flag = CVode(cv.mem, tout, cv.y, &t, CV_NORMAL);
    if (flag == CV_ILL_INPUT && last_root >= 0) {
      // CVODE refuses to go on past a root whose function stays within its tolerance of zero just
      // after it (cvRcheck2: "root found at and very near t"), as a crossing that grazes its
      // threshold does: a start 1e-12 above r_th crosses it at t ~ 1e-8. Restart there with that
      // switch resting, as after a switch. (Runs that never meet this are unchanged.)
      t = t_before;
      for (std::size_t i = 0; i < kStateSize; ++i) NV_Ith_S(cv.y, static_cast<sunindextype>(i)) = x[i];
      collect();
      check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
      arm(last_root);
      rearm_at = std::min(t + kCvodeSettleTime, t_final);
      last_root = -1;
      continue;
    }
    last_root = -1;
    if (flag == CV_TOO_MUCH_WORK) {
      run.out_of_budget();
      break;
    }
    check(flag, "CVode");
    x = state_of(cv.y);
    if (flag == CV_ROOT_RETURN) {
      int found[kSwCount] = {};
      check(CVodeGetRootInfo(cv.mem, found), "CVodeGetRootInfo");
      const Values g = sys.switches(x);
      run.count_event();
      run.pass(t, [&](double) { return x; });
      run.note_extremum(x, t);
      // The first switch (in the order of the root functions) whose crossing changes the run.
      Transition tr = Transition::ignore;
      int fired = -1;
      for (int k = 0; k < ud.n_active; ++k) {
        if (found[k] != 0 && last_root < 0) last_root = ud.active[k];
        if (found[k] != 0 && ud.active[k] != kSwRdot && tr == Transition::ignore) {
          tr = run.judge(ud.active[k], g);
          fired = ud.active[k];
        }
      }
      if (run.apply(tr, t)) break;
      if (tr != Transition::ignore) {
        collect();
        check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
        arm(fired);
        rearm_at = std::min(t + kCvodeSettleTime, t_final);
      }
      if (run.done_settling(t)) break;
      continue;
    }
    if (rearm_at >= 0.0 && t >= rearm_at) {
      arm(-1);
      rearm_at = -1.0;
    }
    if (run.printing() && t == run.next_print_time()) run.print(x, t);
    if (t == run.next_horizon_time()) run.pass(t, [&](double) { return x; });
    if (run.done_settling(t)) break;
  }
  collect();
  return run.finish(x, t, steps, nfe + nge);
}

Result run_trajectory(const Problem& p, const Options& o) {
  if (o.law == Law::sliding && (o.integrator == IntegratorKind::cvode || o.integrator == IntegratorKind::cvode_bdf))
    return propagate_sliding_cvode(p, o);
  return simulate(p, o);
}

}  // namespace orbmaint::leo
