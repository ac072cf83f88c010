// Time integration outside the model: SUNDIALS CVODE (BDF, dense Newton)
// for the stiff road spring of the rigid-ring contact, and the classical
// fixed-step RK4 (its step templated on the scalar) for non-stiff systems.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace mcswift::sim {

// dy/dt = f(t, y); f writes dy (same size as y).
using Rhs = std::function<void(double t, const double* y, double* dy)>;

struct IntegrateOptions {
  // bdf: CVODE (variable-order BDF, dense Newton), for stiff systems.
  // rk4: the classical fourth-order Runge-Kutta method at a fixed step of at
  // most max_fixed_step that divides the output interval, for non-stiff
  // systems: the drum's ring (largest |eigenvalue| a few thousand 1/s
  // against 2e4 1/s steps). Per 0.2 s run at 10 kHz it is several times
  // cheaper than CVODE (bench_ring), and smooth in the parameters (no
  // step-size decisions), which finite-difference Jacobians want. ARKODE's
  // explicit RK (SUNDIALS' own) was measured first: no faster than CVODE,
  // its per-stage vector overhead exceeds the 15-state right-hand side.
  enum class Method { bdf, rk4 };
  Method method = Method::bdf;
  double max_fixed_step = 5e-5;  // s, rk4
  double rtol = 1e-7, atol = 1e-10;  // bdf
  int max_steps = 100000;  // between two outputs
  // Largest internal step, s; 0: the output interval. Inputs that are
  // short pulses (a cleat under the tyre) are only seen with steps below
  // their length: from rest CVODE would otherwise step right over them.
  double max_step = 0;
};

struct Trajectory {
  std::vector<double> t;
  std::vector<std::vector<double>> y;  // y[k] at t[k]
  bool ok = true;
  std::string message;  // why the integration stopped early
  long steps = 0, rhs_evals = 0;  // the integrator's work (CVODE's rhs_evals include its Jacobians')
};

// One step of h from t of the classical fourth-order Runge-Kutta method on
// y[0..n), dy/dt = f(t, y) (f(t, y, dy)), in the scalar T (double, or a
// ceres::Jet that carries derivatives through the step); work holds 5 n.
// Integrate's rk4 and the drum run (sim/drum.h) step with it.
template <class T, class F>
void Rk4Step(const F& f, double t, double h, int n, T* y, T* work) {
  T* const k1 = work;
  T* const k2 = work + n;
  T* const k3 = work + 2 * n;
  T* const k4 = work + 3 * n;
  T* const tmp = work + 4 * n;
  f(t, y, k1);
  for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
  f(t + 0.5 * h, tmp, k2);
  for (int i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
  f(t + 0.5 * h, tmp, k3);
  for (int i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
  f(t + h, tmp, k4);
  for (int i = 0; i < n; ++i) y[i] += h / 6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// The number of fixed RK4 steps per output interval dt: the fewest of at
// most max_fixed_step.
inline int Rk4Substeps(double dt, double max_fixed_step) {
  return static_cast<int>(std::max(1.0, std::ceil(dt / max_fixed_step - 1e-9)));
}

// Why a fixed-step RK4 run stopped at t with a step of h.
inline std::string Rk4LeftTheFiniteNumbers(double t, double h) {
  return "the fixed-step Runge-Kutta solution left the finite numbers at t = " + std::to_string(t) +
         " s (a step of " + std::to_string(h) + " s is too long for this system: use the BDF integrator)";
}

// y(t) at t = t0 + k dt, k = 0..samples-1, from y0.
Trajectory Integrate(const Rhs& f, std::vector<double> y0, double t0, double dt, int samples,
                     const IntegrateOptions& o = {});

}  // namespace mcswift::sim
