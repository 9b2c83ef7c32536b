#pragma once
// The model of a run, assembled once from a scene and used by every solver (springmass, FE
// explicit, distributed FE): the mesh and its folded start, the parts with their materials, the
// load regions with their schedules or gas compartments, the held dofs, the point masses, the
// contact parameters and the hinges. Everything that can be wrong with the input is found here
// (or in the solver adapter's constructor), before any output directory exists.

#include "apps/guards.hpp"
#include "apps/scene.hpp"
#include "geometry/mesh.hpp"
#include "geometry/renumber.hpp"
#include "mechanics/cable.hpp"
#include "mechanics/follower_pressure.hpp"
#include "mechanics/material.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace inflate_app {

// One pressure load on a surface of the mesh: a prescribed schedule (compartment < 0) or the
// gauge pressure of gas compartment `compartment` (index into Scene::gas.compartments).
struct LoadRegion {
  std::string name;               // "pressure" (one prescribed load), "pressure_<k>", or the compartment's name
  mechanics::LoadSurface surface; // oriented triangles and lid rings
  int compartment = -1;
  PressureSpec schedule;          // prescribed: gauge, ramp_time, start_time
  double gauge_at(double t) const { return schedule.at(t); }  // [Pa], prescribed loads
};

// A body acceleration resolved to its nodes (Scene::body_forces).
struct BodyForce {
  std::string name;
  std::vector<int> nodes;  // sorted, unique
  geometry::Vec3 acceleration = geometry::Vec3::Zero();  // [m/s^2]
  double start_time = 0, end_time = 0;                     // [s]
  bool active(double t) const { return t >= start_time && t < end_time; }
};

// One stage of a staged run, resolved to nodes (Scene::stages, StageSpec).
struct Stage {
  std::string name;
  std::vector<std::array<int, 2>> fix;                 // (node, component) held from the stage's start
  std::vector<std::pair<int, geometry::Vec3>> forces;  // (node, force [N]) after its ramp: the whole set
  double ramp_time = 0, duration = 0;                  // [s]
  bool until_steady = false, stop_if_unsteady = true;
  HoldSpec hold;
  std::vector<int> watched;                            // the nodes of hold.groups
};

// A cable of the scene resolved to nodes: its segments are Model::cables.segments()
// [first_segment, first_segment + segments), its nodes (ends included, in order) are the node
// group of its name.
struct CableInfo {
  std::string name;
  std::vector<int> nodes;      // segments + 1 nodes from `from` to `to`
  int first_segment = 0, segments = 0;
  double rest_length = 0;      // [m], the whole cable
  double reference_chord = 0;  // |X_to - X_from| [m]
};

// Numbering: the mesh of a model is in the SOLVERS' numbering (solver.node_order: "hilbert" by
// default, geometry/renumber.hpp), and so is everything resolved from it (groups, selections,
// loads, held dofs, point masses, stages, cables, hinges, contact) and every in-process array
// (RunResult::final_positions, the observers' and on_stage_end's views, cell_fields). Files are
// written in the user's numbering (the generated or read mesh's; a cable end's `node` is the
// user's index too): `numbering` maps between the two. The cables' added nodes follow the mesh's
// and keep their index in both numberings.
struct Model {
  Scene scene;                                   // the scene as read; contact.skin/stiffness as given
  geometry::Mesh mesh;                           // reference (rest lengths, masses), solver numbering
  geometry::Numbering numbering;                 // solver <-> user indices (identity for node_order "input")
  std::vector<geometry::Vec3> initial_positions; // x_0: the folded state (or the reference)
  mechanics::MembraneModel membrane;             // strain, wrinkling and each element's part material
  std::vector<std::string> part_names;           // per part
  std::vector<LoadRegion> loads;                 // prescribed loads, or one per gas compartment
  std::vector<std::array<int, 2>> fixed_dofs;    // (node, component) held
  std::vector<char> fully_held;                  // #nodes: 1 where all three dofs are held
  std::vector<std::pair<int, double>> point_masses;  // (node, mass [kg]): each group's mass split equally
  std::vector<BodyForce> body_forces;            // gravity and pushes
  std::vector<Stage> stages;                     // a staged run (empty: one run to time.end)
  std::vector<int> kinetic_damping_nodes;        // watched by damping.kinetic (all nodes if it names none)
  // Tension-only cables (Scene::cables). Their interior nodes and the nodes of `point` and
  // `anchor` ends are appended to the mesh's nodes (mesh.positions and initial_positions, after
  // the membrane's: membrane_nodes), on no triangle; anchors are held in fixed_dofs.
  mechanics::CableNetwork cables;
  std::vector<CableInfo> cable_info;
  int membrane_nodes = 0;                        // nodes of the membrane mesh (the first ones)
  // The membrane's nodes: 0 .. num_membrane_nodes() - 1 (all nodes of a model without cables).
  int num_membrane_nodes() const { return cables.empty() ? mesh.num_nodes() : membrane_nodes; }
  WorkLimits limits;                             // the guards it was assembled under (time_step checks the steps)

  // Prescribed loads (no gas) / gas-coupled loads (load k is compartment k).
  bool gas_coupled() const { return scene.has_gas; }
  // The mesh's material for a scene quantity that assumes one (the hinge law of a tube, the
  // contact thickness check): the part of element e.
  const mechanics::Material& element_material(int e) const { return membrane.element_material(e); }
  // The energy-balance floor [J] (mechanics::EnergyBook::relative_balance_error): the strain
  // energy of the whole membrane strained uniformly by 1e-8, sum_e 1/2 E_e t_e A_e (1e-8)^2.
  // Positions carry 16 digits, so round-off strains are ~1e-16 and their energies ~1e-16 of this
  // floor, while any motion worth computing strains a membrane far beyond 1e-8.
  double energy_floor() const;
  // Flat #nodes*3 copies of the reference and of x_0 [m].
  std::vector<double> reference_flat() const;
  std::vector<double> initial_flat() const;
};

// The body force at time t, f_i = m_i sum_k a_k over the forces active at t (#nodes*3 [N]; empty
// if none acts); masses #nodes [kg] with the point masses.
std::vector<double> body_force_at(const Model& model, const std::vector<double>& masses, double t);

// Builds the mesh and fold, resolves parts, loads, fixed groups, point masses, hinges and gas
// compartments; throws SceneError naming the key. First, from the scene alone, the estimated
// mesh size and a lower bound of the step count are checked against `limits` (apps/guards.hpp).
Model assemble_model(const Scene& scene, const WorkLimits& limits = {});

// The contact parameters for a solver whose lumped masses are `masses` (#nodes [kg], with the
// point masses) at step dt [s]: the skin default max(0.5 h*, l_mean / 4), the stiffness the scene's
// or min(E t A / l^2, the stable penalty 0.25 m_min / dt^2 (x 0.5 for zeta > 0.5)); throws
// SceneError (contact.stiffness) if the scene's exceeds the stable penalty without
// time.allow_unstable_dt. Contact masses: +inf on fully held nodes.
contact::ContactParams contact_parameters(const Model& model, const std::vector<double>& masses, double dt);
std::vector<double> contact_masses(const Model& model, std::vector<double> masses);

// The step of a solver with stable bound `bound` [s]: time.dt, or dt_safety x bound; throws
// SceneError (time.dt) above the bound without time.allow_unstable_dt, and (time.end) if the run
// is shorter than one step or needs more steps than model.limits allow. `what` names the bound
// in the message.
double time_step(const Model& model, double bound, const std::string& what);

}  // namespace inflate_app
