#include "sim/integrate.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace mcswift::sim {

namespace {

int Callback(sunrealtype t, N_Vector y, N_Vector dy, void* user) {
  const Rhs& f = *static_cast<const Rhs*>(user);
  f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
  return 0;
}

// The classical fourth-order Runge-Kutta method at a fixed step dividing
// the output interval.
Trajectory IntegrateRk4(const Rhs& f, std::vector<double> y, double t0, double dt, int samples,
                        const IntegrateOptions& o) {
  Trajectory out;
  const int n = static_cast<int>(y.size());
  const int substeps = Rk4Substeps(dt, o.max_fixed_step);
  const double h = dt / substeps;
  std::vector<double> work(5 * y.size());
  out.t.push_back(t0);
  out.y.push_back(y);
  for (int k = 1; k < samples; ++k) {
    for (int s = 0; s < substeps; ++s) Rk4Step(f, t0 + (k - 1) * dt + s * h, h, n, y.data(), work.data());
    out.steps += substeps;
    bool finite = true;
    for (double v : y) finite = finite && std::isfinite(v);
    if (!finite) {
      out.ok = false;
      out.message = Rk4LeftTheFiniteNumbers(t0 + k * dt, h);
      break;
    }
    out.t.push_back(t0 + k * dt);
    out.y.push_back(y);
  }
  out.rhs_evals = 4 * out.steps;
  return out;
}

}  // namespace

Trajectory Integrate(const Rhs& f, std::vector<double> y0, double t0, double dt, int samples,
                     const IntegrateOptions& o) {
  if (o.method == IntegrateOptions::Method::rk4) return IntegrateRk4(f, std::move(y0), t0, dt, samples, o);
  Trajectory out;
  const auto n = static_cast<sunindextype>(y0.size());
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  for (sunindextype i = 0; i < n; ++i) NV_Ith_S(y, i) = y0[static_cast<std::size_t>(i)];
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  Rhs rhs = f;
  CVodeInit(mem, Callback, t0, y);
  CVodeSStolerances(mem, o.rtol, o.atol);
  CVodeSetUserData(mem, &rhs);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetMaxNumSteps(mem, o.max_steps);
  CVodeSetMaxStep(mem, o.max_step > 0 ? o.max_step : dt);
  out.t.push_back(t0);
  out.y.push_back(y0);
  for (int k = 1; k < samples; ++k) {
    double t = 0;
    const int flag = CVode(mem, t0 + k * dt, y, &t, CV_NORMAL);
    if (flag < 0) {
      out.ok = false;
      out.message = std::string("CVODE stopped at t = ") + std::to_string(t) + " s: " + CVodeGetReturnFlagName(flag);
      break;
    }
    out.t.push_back(t);
    const double* p = N_VGetArrayPointer(y);
    out.y.emplace_back(p, p + n);
  }
  long v = 0;
  CVodeGetNumSteps(mem, &v);
  out.steps = v;
  CVodeGetNumRhsEvals(mem, &v);
  out.rhs_evals = v;
  long fd = 0;
  CVodeGetNumLinRhsEvals(mem, &fd);
  out.rhs_evals += fd;
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace mcswift::sim
