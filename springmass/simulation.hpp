#pragma once
// Explicit central-difference dynamics of the spring-mass membrane: the integrator of
// mechanics/central_difference.hpp (papers/physics.md §1, Eq 7-11 with the corrected start of Eq 12 and
// its energy book) driven by the edge-spring forces, the follower pressure of the regions and the
// extra forces (contact, drives).

#include "geometry/mesh.hpp"
#include "mechanics/central_difference.hpp"
#include "mechanics/parallel.hpp"
#include "springmass/membrane.hpp"

#include <functional>
#include <string>
#include <vector>

namespace springmass {

using mechanics::EnergyBook;
using mechanics::StepView;

struct PressureRegion {
  std::string name;
  std::vector<std::array<int, 3>> triangles;  // faces of a closed compartment (or open sheet)
  std::vector<std::vector<int>> lids;         // oriented lid rings closing it (geometry::Lid)
  double gauge_pressure = 0;                  // p - p_a [Pa], set by the driver each step
  mechanics::ScatterSchedule schedule;        // of `triangles`, made by Simulation::add_pressure_region
};

// Enclosed volume of a region's triangles and lids at x (#nodes*3 [m]) [m^3].
double region_volume(const PressureRegion& region, const double* x);

class Simulation {
 public:
  // reference: rest lengths and masses; initial: x_0 (same numbering; e.g. the folded state).
  Simulation(const geometry::Mesh& reference, const std::vector<geometry::Vec3>& initial,
             const mechanics::MembraneModel& model, double dt, double damping_alpha);

  void fix_dof(int node, int component) { cd_.fix_dof(node, component); }  // 0,1,2 = x,y,z: held
  // Adds a lumped mass [kg] to a node (e.g. a rigid tip fitting), before the first step.
  void add_node_mass(int node, double mass) { cd_.add_node_mass(node, mass); }
  // A dead load (#nodes*3 [N], empty = none), e.g. gravity: mechanics::CentralDifference::set_body_force.
  void set_body_force(const std::vector<double>& f) { cd_.set_body_force(f); }
  // mechanics::CentralDifference::set_velocity_filter (the contact model's continuous-collision filter).
  void set_velocity_filter(mechanics::CentralDifference::VelocityFilter fn) { cd_.set_velocity_filter(std::move(fn)); }
  // Elastic forces beside the membrane's (the cables): mechanics::CentralDifference::set_elastic_forces;
  // their energy is booked as strain energy.
  void set_elastic_forces(mechanics::CentralDifference::ElasticForces fn) { cd_.set_elastic_forces(std::move(fn)); }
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
  void restart_from_rest() { cd_.restart_from_rest(); }
  // 1/2 m v.v over the given nodes after the last step [J], with v the half-step velocity BEFORE
  // the latest one (v_{n-1/2} of the step just taken: one step behind
  // fem_reference::ExplicitSolver::kinetic_energy, which reads v_{n+1/2}). Kept so: the
  // cantilever protocol's kinetic-damping restarts were measured with it (papers/hinge_law.md §8).
  double kinetic_energy(const std::vector<int>& nodes) const;

  double time() const { return cd_.time(); }
  long steps_taken() const { return cd_.steps_taken(); }
  double dt() const { return cd_.dt(); }
  double damping_alpha() const { return cd_.damping_alpha(); }
  const std::vector<double>& positions() const { return cd_.positions(); }  // x_n, #nodes*3 [m]
  const std::vector<double>& masses() const { return cd_.masses(); }        // #nodes [kg]
  const Membrane& membrane() const { return membrane_; }
  const EnergyBook& energy() const { return cd_.energy(); }
  // Forces at x_n of the last step (internal + external), #nodes*3 [N].
  const std::vector<double>& last_internal_forces() const { return cd_.f_int(); }
  const std::vector<double>& last_external_forces() const { return cd_.f_ext(); }
  double strain_energy_now() const { return membrane_.strain_energy(positions().data()); }
  bool free_dof(int dof) const { return cd_.free_dof(dof); }
  // |F_int + F_ext + F_extra| / |F_ext| over the free dofs at x_n of the last step (static equilibrium).
  double relative_residual() const { return cd_.relative_residual(); }
  // True once a non-finite value has appeared in any dof (the run has diverged).
  bool non_finite() const { return cd_.non_finite(); }
  // Checkpoint: the integrator is the whole state (the pressures are set again every step).
  void save_state(archive::Writer& w) const { cd_.save_state(w); }
  void load_state(archive::Reader& r) { cd_.load_state(r); }

 private:
  void compute_forces();

  Membrane membrane_;
  mechanics::CentralDifference cd_;
  std::function<void(const double*, const double*, double*)> extra_;
  std::vector<PressureRegion> regions_;
};

}  // namespace springmass
