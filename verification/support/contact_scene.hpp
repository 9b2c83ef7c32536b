#pragma once
// Contact scenes shared by the contact verification cases (contact_sheet_drop, contact_momentum,
// contact_no_intersection, contact_stability_map): membrane sheets built from structured
// rectangles with a body force (gravity or a "throw"), written as an `inflate run` scene
// (DIR/scene.json + DIR/mesh.msh: mesh.shape "file", boundary, body_forces, contact) and run
// through the one run loop (apps/run_loop.hpp) with the penalty self-contact of
// papers/physics.md §2. A per-step observer records energies, gaps, momenta and exact
// intersection checks.
//
// Units SI. Positions / velocities / forces are #nodes*3 flat arrays (node i at [3i..3i+2]).

#include "contact/params.hpp"
#include "geometry/mesh.hpp"
#include "mechanics/material.hpp"

#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <vector>

namespace verification::contact_scene {

// The one-fold-tube film of papers/physics.md §6: 104 um, E = 1.08e8 Pa, nu = 0.3, rho = 910 kg/m^3.
inline mechanics::Material film() {
  mechanics::Material m;
  m.youngs_modulus = 1.08e8;
  m.poisson_ratio = 0.3;
  m.density = 910;
  m.thickness = 104e-6;
  return m;
}

// A scene: one mesh (several sheets = several connected components), reference = initial state
// (stress free), fixed nodes, a body acceleration per node active for t < accel_until.
struct Scene {
  std::string name;
  geometry::Mesh mesh;
  std::vector<int> fixed_nodes;          // all three dofs held
  std::vector<geometry::Vec3> accel;     // #nodes body acceleration [m/s^2] (empty: none)
  double accel_until = std::numeric_limits<double>::infinity();  // [s]
  // Potential energy of the body force at t = 0 [J] (gravity: M g (z_0 - datum)); the potential
  // at x is potential_at_start - sum_i m_i a_i . (x_i - x_i(0)).
  double potential_at_start = 0;
  std::vector<int> upper, lower;  // node sets whose mean z difference is "the gap" [m]
  // The same sets as the scene file names them: element groups whose triangles' nodes are the
  // fixed nodes and the nodes of each body acceleration (checked by write_scene).
  std::string fixed_group;                 // "" = none
  struct Push {
    std::string group;
    geometry::Vec3 acceleration;
  };
  std::vector<Push> pushes;
};

// Sheet drop: a free top sheet (side `side`, n x n cells) at height z0 over a fixed, larger
// bottom sheet (side 1.2 side, with a cell size 1.5x the top one so that no node lies over a
// node) in z = 0; gravity g [m/s^2] on the top sheet; potential datum z = h (the rest height).
Scene sheet_drop(double side, int n, double z0, double g, double h);
// Two free sheets thrown at each other in free space: the lower one flat at z = 0, the upper one
// rotated by 30 deg about z, tilted by `tilt` about x, shifted by (side/7, side/11) and lifted
// to z0; equal and opposite body accelerations +-a (per unit mass: the total force is zero up
// to the mass difference of the two sheets at round-off) until t_throw, then free flight.
Scene thrown_sheets(double side, int n, double z0, double a, double t_throw, double tilt);
// A strip folded in two: width w (y), a lower layer of length l and an upper one of length
// l_up < l; the reference strip [0, l + pi r + l_up] x [0, w] (nx x ny cells) is bent
// isometrically round a half cylinder of radius r at x = l, so that the upper layer lies flat at
// z = 2r over the lower one. The lower layer is fixed, a body acceleration a [m/s^2] on the
// upper layer presses it onto the lower one. Potential datum z = h.
Scene folded_strip(double l, double l_up, double w, double r, int nx, int ny, double a, double h);

struct RunOptions {
  std::string dir;          // the run's folder: scene.json and mesh.msh (inflate run-able), outputs
  int vtu_states = 20;      // .vtu states written over the run (0: none)
  double dt = 0;            // [s]
  double stiffness = 0;     // k_p [N/m]
  double thickness = 5e-4;  // h* [m]
  double zeta = 0;          // contact damping ratio
  double alpha = 0;         // mass damping [1/s]
  double friction = 0;      // Coulomb mu
  double t_end = 0;         // [s]
  int sample_every = 0;     // record a sample (and check intersections) every this many steps
  bool check_intersections = true;
  // also the smallest distance between non-adjacent triangles (search radius 2 h*) at samples
  bool check_distance = false;
  // stop once the total energy exceeds E0 (1 + stop_growth) or the state is non-finite
  double stop_growth = std::numeric_limits<double>::infinity();
};

struct Sample {
  double time = 0;
  double kinetic = 0, strain = 0, penalty = 0, potential = 0, total = 0;
  double mean_gap = 0, min_gap = 0;  // mean z(upper) - mean z(lower); min z(upper) - max z(lower)
  double max_penetration = 0;        // contact stats: max (h* - |d|)/h* over active pairs
  int active_pairs = 0;
  double momentum = 0;         // |sum m v_n| [kg m/s]
  double momentum_scale = 0;   // sum m |v_n|
  double angular = 0;          // |sum m (x_n - c) x v_n| [kg m^2/s]
  double angular_discrete = 0; // |sum m (x_n - c) x v_{n+1/2}| (the scheme's invariant)
  double angular_scale = 0;    // sum m |x_n - c| |v_n|
  int intersections = -1;      // exact test (-1: not checked)
  double min_distance = std::numeric_limits<double>::quiet_NaN();  // smallest non-adjacent
                                                                   // triangle distance [m]
};

struct RunRecord {
  std::vector<Sample> samples;
  long steps = 0;
  bool finite = true;
  bool stopped_early = false;
  double initial_energy = 0;
  double max_energy_growth = 0;     // max (E - E0) / |E0| over every step
  double max_energy_deviation = 0;  // max |E - E0| / |E0|
  double max_penetration = 0;       // max over every step of the contact stats
  double max_momentum = 0, max_momentum_scale = 0;
  double max_angular = 0, max_angular_discrete = 0, max_angular_scale = 0;
  // once the body force is off (or from t = 0 without one): max |L - L_ref|, |J - J_ref| with
  // L_ref, J_ref the values at the first force-free step [kg m^2/s]
  double angular_drift = 0, angular_discrete_drift = 0;
  int states_checked = 0, intersecting_pairs = 0, states_with_intersections = 0;
  double balance_error = 0;  // energy book |balance error| / E0 scale at the end (book check)
  double wall_seconds = 0;
  double k_stable = 0;       // contact::stable_stiffness(masses, dt)
  double m_min = 0;          // smallest free nodal mass [kg]
  int max_active_pairs = 0;
  double min_distance = std::numeric_limits<double>::infinity();  // over the samples [m]
  std::vector<double> final_positions;  // x at the end [m], #nodes*3
};

// Writes the scene (opt.dir/scene.json, opt.dir/mesh.msh), runs it with the spring-mass solver
// through apps::run into opt.dir and records every step; samples every opt.sample_every steps
// (step 0 and the last step included).
RunRecord run(const Scene& sc, const RunOptions& opt);

// The `inflate run` scene of sc with options opt, its mesh in mesh_file (relative to the scene).
nlohmann::json scene_json(const Scene& sc, const RunOptions& opt, const std::string& mesh_file);

// Nodal masses of a scene as the contact model takes them: lumped masses, +inf on fixed nodes [kg].
std::vector<double> contact_masses(const Scene& sc);

// The samples of a run as CSV rows (header sample_header()); gaps over h [-], energies [J] and
// total / E0.
std::vector<std::string> sample_header();
std::vector<std::vector<double>> sample_rows(const RunRecord& r, double h);

// Membrane stable time step of a scene (springmass::stable_time_step on the whole mesh) [s].
double membrane_dt(const Scene& sc);

}  // namespace verification::contact_scene
