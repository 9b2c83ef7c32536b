#pragma once
// Explicit central differences for the FE reference: the integrator of
// mechanics/central_difference.hpp (papers/physics.md §1 Eq 8-11 with c = alpha m, start of the corrected
// Eq 12, the energy book), the one springmass::Simulation uses, driven by the FE model (row-sum
// lumped mass, MembraneFE forces, PressureLoad). No deal.II in this header or its .cpp.

#include "mechanics/central_difference.hpp"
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

  void fix_dof(int node, int component) { cd_.fix_dof(node, component); }  // the dof is held
  // [kg], before the first step (e.g. a tip fitting)
  void add_node_mass(int node, double mass) { cd_.add_node_mass(node, mass); }
  // A dead load (#nodes*3 [N], empty = none), e.g. gravity: mechanics::CentralDifference::set_body_force.
  void set_body_force(const std::vector<double>& f) { cd_.set_body_force(f); }
  // mechanics::CentralDifference::set_velocity_filter (the contact model's continuous-collision filter).
  void set_velocity_filter(mechanics::CentralDifference::VelocityFilter fn) { cd_.set_velocity_filter(std::move(fn)); }
  // Elastic forces beside the membrane's (the cables): mechanics::CentralDifference::set_elastic_forces;
  // their energy is booked as strain energy.
  void set_elastic_forces(mechanics::CentralDifference::ElasticForces fn) { cd_.set_elastic_forces(std::move(fn)); }
  // Returns its index k; load outlives this.
  int add_pressure(const PressureLoad* load, double gauge_pressure);  // [Pa]
  void set_gauge_pressure(int k, double p) { loads_[k].second = p; }
  const PressureLoad& pressure_load(int k) const { return *loads_[k].first; }

  // Extra forces per step (self-contact from the contact module, as springmass::Simulation takes
  // them): f += F(x_n, v_{n-1/2}); x, v, f: #nodes*3.
  void set_extra_forces(std::function<void(const double* x, const double* v, double* f)> fn) { extra_ = std::move(fn); }
  // One step of Eq 11. If observer is set, it sees the state at t_n (positions x_n, half-step
  // velocities either side) and the strain energy of the energy book is evaluated at x_n.
  void step(const std::function<void(const mechanics::StepView&)>* observer = nullptr);
  // Kinetic damping: the next step starts again from rest at x_n (corrected Eq 12), as
  // springmass::Simulation::restart_from_rest.
  void restart_from_rest() { cd_.restart_from_rest(); }
  // 1/2 m v_{n+1/2}.v_{n+1/2} over the given nodes after the last step [J].
  double kinetic_energy(const std::vector<int>& nodes) const;

  double time() const { return cd_.time(); }
  long steps_taken() const { return cd_.steps_taken(); }
  double dt() const { return cd_.dt(); }
  const std::vector<double>& positions() const { return cd_.positions(); }  // x_n [m]
  // v_{n-1/2} [m/s]: the velocity of the last step (x_n - x_{n-1}) / dt; 0 before the first.
  const std::vector<double>& half_step_velocity() const { return cd_.latest_velocity(); }
  const std::vector<double>& masses() const { return cd_.masses(); }  // #nodes [kg], with point masses
  // max_i |v_i| [m/s] at t_{n-1/2}.
  double max_speed() const;
  const mechanics::EnergyBook& energy() const { return cd_.energy(); }
  bool free_dof(int dof) const { return cd_.free_dof(dof); }
  // |F_int + F_ext + F_extra| / |F_ext| over the free dofs at x_n of the last step.
  double relative_residual() const { return cd_.relative_residual(); }
  // True once a non-finite value has appeared in any dof (the run has diverged).
  bool non_finite() const { return cd_.non_finite(); }
  // Checkpoint: the integrator is the whole state (the pressures are set again every step).
  void save_state(archive::Writer& w) const { cd_.save_state(w); }
  void load_state(archive::Reader& r) { cd_.load_state(r); }

 private:
  const MembraneFE& model_;
  mechanics::CentralDifference cd_;
  std::vector<std::pair<const PressureLoad*, double>> loads_;
  std::function<void(const double*, const double*, double*)> extra_;
};

// Damped relaxation to a steady state with the rule of `inflate run` (mechanics::SteadyRule: every
// 64 steps, steady when max|v| (2/alpha) < tolerance max_i |x_i - X_i| three checks in a row), for
// the unit tests of this folder; runs from a scene go through the run loop (apps/run_loop.hpp).
struct RelaxationResult {
  std::string status;  // "steady", "finished" (t_end reached), "diverged"
  long steps = 0;
  double time = 0;       // [s]
  double wall_time = 0;  // [s]
};
RelaxationResult relax_to_steady(ExplicitSolver& solver, const std::vector<double>& reference,
                                 double damping_alpha, double t_end, double tolerance);

}  // namespace fem_reference
