#pragma once
// Explicit central-difference dynamics of the spring-mass membrane (physics.md §1, Eq 7-11 with
// the corrected start of Eq 12) and its energy bookkeeping.
//
// Eq 11, (M/dt^2 + C/2dt) x_{n+1} = F_n + 2M/dt^2 x_n - (M/dt^2 - C/2dt) x_{n-1} with C = alpha M,
// is advanced in its algebraically identical half-step velocity form
//   v_{n+1/2} = ((1 - alpha dt/2) v_{n-1/2} + dt F_n/m) / (1 + alpha dt/2),  x_{n+1} = x_n + dt v_{n+1/2}
// (papers/derivations.md), which avoids the round-off of differencing absolute positions.
// Start: x_0 = the given (folded) configuration, v_0 = 0, x_{-1} = x_0 + dt^2/2 F_0/m, i.e.
// v_{-1/2} = -dt/2 F_0/m.

#include "geometry/mesh.hpp"
#include "springmass/membrane.hpp"

#include <functional>
#include <string>
#include <vector>

namespace springmass {

// Energies [J] at time t_n. The balance kinetic_balance + strain + dissipated - external_work -
// initial strain energy is zero up to the O(dt^2) error of the scheme.
struct EnergyBook {
  double kinetic = 0;              // 1/2 m v_n.v_n, v_n = (v_{n-1/2} + v_{n+1/2})/2: the kinetic energy
  // 1/2 m v_{n-1/2}.v_{n+1/2}: the kinetic part of the energy that central differences conserve
  // exactly for linear forces (papers/derivations.md §3b). It differs from `kinetic` by
  // m (dt a)^2/8, which for modes near the stability limit (omega dt -> 2) is of the order of
  // their whole energy: a folded membrane that snaps open excites them, and a balance written with
  // `kinetic` then drifts by ~10 % although the motion is right.
  double kinetic_balance = 0;
  double strain = 0;
  double external_work = 0;        // work of pressure (and other external) forces since t_0
  double damping_dissipation = 0;  // energy removed by c = alpha m since t_0
  double initial_strain = 0;       // strain energy at t_0 (non-zero for folded states)
  double contact_work = 0;         // work of the extra (contact) forces since t_0: minus the
                                   // penalty energy stored and the contact damping dissipated
  double balance_error() const {
    return kinetic_balance + strain + damping_dissipation - external_work - contact_work - initial_strain;
  }
  // |balance error| relative to the largest energy that has entered the system.
  double relative_balance_error() const;
};

// The state at time t_n handed to an observer (output, history) before x advances.
struct StepView {
  double time = 0;
  long step = 0;
  const double* x = nullptr;             // #nodes*3 positions x_n [m]
  const double* v_prev_half = nullptr;   // v_{n-1/2} [m/s]
  const double* v_next_half = nullptr;   // v_{n+1/2} [m/s]
  double dt = 0;
  // v_n = (v_{n-1/2} + v_{n+1/2})/2, a_n = (v_{n+1/2} - v_{n-1/2})/dt
  double velocity(int dof) const { return 0.5 * (v_prev_half[dof] + v_next_half[dof]); }
  double acceleration(int dof) const { return (v_next_half[dof] - v_prev_half[dof]) / dt; }
};

struct PressureRegion {
  std::string name;
  std::vector<std::array<int, 3>> triangles;  // faces of a closed compartment (or open sheet)
  std::vector<std::vector<int>> lids;         // oriented lid rings closing it (geometry::Lid)
  double gauge_pressure = 0;                  // p - p_a [Pa], set by the driver each step
};

// Enclosed volume of a region's triangles and lids at x (#nodes*3 [m]) [m^3].
double region_volume(const PressureRegion& region, const double* x);

class Simulation {
 public:
  // reference: rest lengths and masses; initial: x_0 (same numbering; e.g. the folded state).
  Simulation(const geometry::Mesh& reference, const std::vector<geometry::Vec3>& initial,
             const MembraneModel& model, double dt, double damping_alpha);

  void fix_dof(int node, int component);  // component 0,1,2 = x,y,z; the position is held
  // Adds a lumped mass [kg] to a node (e.g. a rigid tip fitting), before the first step.
  void add_node_mass(int node, double mass);
  int add_pressure_region(PressureRegion region);
  void set_gauge_pressure(int region, double p) { regions_[region].gauge_pressure = p; }
  const PressureRegion& pressure_region(int region) const { return regions_[region]; }
  int num_pressure_regions() const { return static_cast<int>(regions_.size()); }

  // Extra forces per step (self-contact, from the contact module, which this folder does not
  // depend on): f += F(x_n, v_{n-1/2}); x, v, f: #nodes*3. Their work is booked as contact_work.
  void set_extra_forces(std::function<void(const double* x, const double* v, double* f)> fn) {
    extra_ = std::move(fn);
  }

  // One step of Eq 11. If observer is set, it sees the state at t_n (positions x_n, half-step
  // velocities either side) and the strain energy of the energy book is evaluated at x_n.
  void step(const std::function<void(const StepView&)>* observer = nullptr);
  // Kinetic damping (dynamic relaxation): the next step starts again from rest at x_n, with the
  // start of the corrected Eq 12 (v_{n-1/2} = -dt/2 F_n/m), i.e. all velocities are set to zero.
  // Called at a peak of the kinetic energy, it removes the energy of the dominant mode.
  void restart_from_rest() { restart_ = true; }
  // 1/2 m v_{n+1/2}.v_{n+1/2} over the given nodes after the last step [J].
  double kinetic_energy(const std::vector<int>& nodes) const;

  double time() const { return time_; }
  long steps_taken() const { return step_; }
  double dt() const { return dt_; }
  double damping_alpha() const { return alpha_; }
  const std::vector<double>& positions() const { return x_; }  // x_n, #nodes*3 [m]
  const std::vector<double>& masses() const { return mass_; }  // #nodes [kg]
  const Membrane& membrane() const { return membrane_; }
  const EnergyBook& energy() const { return energy_; }
  // Forces at x_n of the last step (internal + external), #nodes*3 [N].
  const std::vector<double>& last_internal_forces() const { return f_int_; }
  const std::vector<double>& last_external_forces() const { return f_ext_; }
  double strain_energy_now() const { return membrane_.strain_energy(x_.data()); }
  bool free_dof(int dof) const { return inv_mass_[dof] != 0; }
  // |F_int + F_ext| / |F_ext| over the free dofs at x_n of the last step (static equilibrium).
  double relative_residual() const;
  // True once a non-finite value has appeared (the run has diverged).
  bool non_finite() const { return non_finite_; }

 private:
  void compute_forces();

  Membrane membrane_;
  std::vector<double> mass_;     // #nodes
  std::vector<double> inv_mass_; // #nodes*3, 0 on fixed dofs
  std::vector<double> x_, v_old_, v_new_, f_int_, f_ext_, f_extra_;
  std::function<void(const double*, const double*, double*)> extra_;
  std::vector<PressureRegion> regions_;
  double dt_, alpha_;
  double time_ = 0;
  long step_ = 0;
  bool started_ = false;
  bool restart_ = false;  // restart_from_rest() was called
  bool non_finite_ = false;
  EnergyBook energy_;
};

}  // namespace springmass
