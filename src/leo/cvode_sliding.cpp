// src/leo/cvode_sliding.cpp: see cvode_sliding.hpp.
//
// CVODE follows the SUNDIALS rocket example's shape: a root return -> CVodeGetRootInfo -> the
// switch rules of hybrid.hpp -> CVodeRootInit with the new mode's mask and CVodeReInit. Root
// functions that are identically zero in a mode (E - E_th while sliding) are never active
// (docs/control-law.md section 4), and COAST watches "E falls to E_th" only when it starts above E_th (after
// BURN or SLIDE the energy leaves E_th downward, so its round-off sign must not fire). The right-
// hand side is the very same HybridLeo::rhs the Runge-Kutta steppers call.
#include "leo/cvode_sliding.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

#include "orbmaint/leo/hybrid.hpp"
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

struct UserData {
  const detail::HybridLeo* sys;
  Mode mode;
  int active[detail::kSwCount];
  int n_active;
};

State state_of(N_Vector y) {
  State x;
  for (std::size_t i = 0; i < kStateSize; ++i) x[i] = NV_Ith_S(y, static_cast<sunindextype>(i));
  return x;
}

int rhs(realtype, N_Vector y, N_Vector ydot, void* ud) {
  const UserData& u = *static_cast<UserData*>(ud);
  const State d = u.sys->rhs(u.mode, state_of(y));
  for (std::size_t i = 0; i < kStateSize; ++i) NV_Ith_S(ydot, static_cast<sunindextype>(i)) = d[i];
  return 0;
}

int roots(realtype, N_Vector y, realtype* gout, void* ud) {
  const UserData& u = *static_cast<UserData*>(ud);
  const detail::Values g = u.sys->switches(state_of(y), u.mode == Mode::slide);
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
  validate(p, o);
  const HybridLeo sys(p, o);
  const double t_final = kTwoPi * p.orbits;
  Result res;
  ModeLog log(res);
  UserData ud{&sys, Mode::coast, {}, 0};
  State x = initial_state(p);
  res.r_min = res.r_max = x[kR];
  auto note = [&](double r) {
    res.r_min = std::min(res.r_min, r);
    res.r_max = std::max(res.r_max, r);
  };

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

  // The root functions of a mode and their directions (CVODE: -1 falling, +1 rising, 0 both).
  // `resting` is left out: the switch that has just fired sits at zero on the restart point, and
  // CVODE would stop with "root found at and very near t"; it is armed again once the trajectory
  // has moved on (kSettle later, far shorter than the half orbit before it can cross again).
  // COAST watches "E falls to E_th" only from the start: after BURN or SLIDE it can only fall.
  const bool energy_above_at_start = sys.switches(x)[kSwEnergy] > 0.0;
  auto arm = [&](Mode m, int resting) {
    ud.mode = m;
    ud.n_active = 0;
    int dirs[kSwCount];
    auto add = [&](int sw, int dir) {
      if (sw == resting) return;
      ud.active[ud.n_active] = sw;
      dirs[ud.n_active++] = dir;
    };
    add(kSwRdot, 0);
    add(kSwFloor, -1);
    if (m == Mode::coast) {
      add(kSwRadius, -1);
      if (energy_above_at_start && res.arcs.empty()) add(kSwEnergy, -1);
    } else if (m == Mode::burn) {
      add(kSwEnergy, +1);
    } else {
      add(kSwRadius, +1);
      add(kSwSaturation, -1);
    }
    check(CVodeRootInit(cv.mem, ud.n_active, roots), "CVodeRootInit");
    check(CVodeSetRootDirection(cv.mem, dirs), "CVodeSetRootDirection");
  };
  const double kSettle = 1e-6 * kTwoPi;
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

  if (const Mode m0 = initial_mode(sys.switches(x)); m0 != Mode::coast) log.change(m0, 0.0);
  arm(log.mode(), -1);

  const double print_dt = kTwoPi * o.print_interval;
  long next_print = 1;
  double t = 0.0;
  while (t < t_final) {
    if (res.events >= o.max_events) {
      res.status = Status::budget_exhausted;
      break;
    }
    double tout = print_dt > 0.0 ? std::min(t_final, next_print * print_dt) : t_final;
    if (rearm_at >= 0.0) tout = std::min(tout, rearm_at);
    const int flag = CVode(cv.mem, tout, cv.y, &t, CV_NORMAL);
    if (flag == CV_TOO_MUCH_WORK) {
      res.status = Status::budget_exhausted;
      break;
    }
    check(flag, "CVode");
    x = state_of(cv.y);
    if (flag == CV_ROOT_RETURN) {
      int found[kSwCount] = {};
      check(CVodeGetRootInfo(cv.mem, found), "CVodeGetRootInfo");
      const Values g = sys.switches(x);
      ++res.events;
      note(x[kR]);
      Transition tr = Transition::ignore;
      int fired = -1;
      for (int k = 0; k < ud.n_active; ++k)
        if (found[k] != 0 && ud.active[k] != kSwRdot && tr == Transition::ignore) {
          tr = on_crossing(ud.mode, ud.active[k], g);
          fired = ud.active[k];
        }
      if (tr == Transition::decayed) {
        res.status = Status::decayed;
        break;
      }
      if (tr != Transition::ignore) {
        log.change(target_mode(tr), t);
        collect();
        check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
        arm(log.mode(), fired);
        rearm_at = std::min(t + kSettle, t_final);
      }
      continue;
    }
    if (rearm_at >= 0.0 && t >= rearm_at) {
      arm(ud.mode, -1);
      rearm_at = -1.0;
    }
    if (print_dt > 0.0 && t == next_print * print_dt) {
      res.series.push_back(sys.record(ud.mode, x, next_print * o.print_interval, t));
      ++next_print;
    }
  }
  collect();
  note(x[kR]);
  finish_run(res, log, p, sys, x, t, steps, nfe + nge);
  return res;
}

Result run_trajectory(const Problem& p, const Options& o) {
  if (o.law == Law::sliding && (o.integrator == IntegratorKind::cvode || o.integrator == IntegratorKind::cvode_bdf))
    return propagate_sliding_cvode(p, o);
  return simulate(p, o);
}

}  // namespace orbmaint::leo
