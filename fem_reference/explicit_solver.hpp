#pragma once
// Explicit central differences for the FE reference: the same scheme as springmass::Simulation
// (physics.md §1 Eq 8-11 with c = alpha m, start of the corrected Eq 12), written for the FE
// model (row-sum lumped mass, MembraneFE forces, PressureLoad). Velocity form, algebraically
// identical to Eq 11 (papers/derivations.md):
//   v_{n+1/2} = ((1 - alpha dt/2) v_{n-1/2} + dt F_n / m) / (1 + alpha dt/2),  x_{n+1} = x_n + dt v_{n+1/2}
// start x_0 given, v_0 = 0: v_{-1/2} = -dt/2 F_0/m (x_{-1} = x_0 + dt^2/2 M^{-1} F_0).
// No deal.II in this header or its .cpp.

#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"

#include <functional>
#include <string>
#include <vector>

namespace fem_reference {

class ExplicitSolver {
 public:
  // x0: #nodes*3 [m]; dt [s] (use model.stable_time_step() times a safety factor); alpha [1/s].
  ExplicitSolver(const MembraneFE& model, std::vector<double> x0, double dt, double damping_alpha);

  void fix_dof(int node, int component);  // the position of that dof is held
  void add_node_mass(int node, double mass);  // [kg], before the first step (e.g. a tip fitting)
  void add_pressure(const PressureLoad* load, double gauge_pressure);  // [Pa]; load outlives this
  void set_gauge_pressure(int k, double p) { loads_[k].second = p; }

  // Extra forces per step (self-contact from the contact module, as springmass::Simulation takes
  // them): f += F(x_n, v_{n-1/2}); x, v, f: #nodes*3.
  void set_extra_forces(std::function<void(const double* x, const double* v, double* f)> fn) { extra_ = std::move(fn); }
  void step();  // one step of Eq 11
  // Kinetic damping: the next step starts again from rest at x_n (corrected Eq 12), as
  // springmass::Simulation::restart_from_rest.
  void restart_from_rest() { restart_ = true; }
  // 1/2 m v_{n-1/2}.v_{n-1/2} over the given nodes [J].
  double kinetic_energy(const std::vector<int>& nodes) const;

  double time() const { return time_; }
  long steps_taken() const { return step_; }
  double dt() const { return dt_; }
  const std::vector<double>& positions() const { return x_; }         // x_n [m]
  const std::vector<double>& half_step_velocity() const { return v_; }  // v_{n-1/2} [m/s]
  // max_i |v_i| [m/s] at t_{n-1/2}.
  double max_speed() const;
  bool non_finite() const { return non_finite_; }

 private:
  const MembraneFE& model_;
  std::vector<std::pair<const PressureLoad*, double>> loads_;
  std::function<void(const double*, const double*, double*)> extra_;
  std::vector<double> x_, v_, f_, inv_mass_;
  double dt_, alpha_;
  double time_ = 0;
  long step_ = 0;
  bool started_ = false, restart_ = false, non_finite_ = false;
};

// Damped relaxation to a steady state with the rule of `inflate run` (apps/run_driver.cpp): every
// 64 steps, steady when max|v| (2/alpha) < tolerance max_i |x_i - X_i| three checks in a row.
struct RelaxationResult {
  std::string status;  // "steady", "finished" (t_end reached), "diverged"
  long steps = 0;
  double time = 0;       // [s]
  double wall_time = 0;  // [s]
};
RelaxationResult relax_to_steady(ExplicitSolver& solver, const std::vector<double>& reference,
                                 double damping_alpha, double t_end, double tolerance);

}  // namespace fem_reference
