#pragma once
// Runs a scene with the spring-mass solver and writes the outputs of `inflate run`:
// DIR/series.pvd + DIR/states/*.vtu, DIR/history.csv, DIR/summary.json.

#include "apps/scene.hpp"
#include "geometry/mesh.hpp"
#include "springmass/hinge_drive.hpp"
#include "springmass/simulation.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <ostream>
#include <memory>
#include <string>

namespace inflate_app {

// A scene checked against its mesh: everything that can be wrong with the input is found here,
// before any output directory exists.
struct PreparedRun {
  Scene scene;
  geometry::Mesh mesh;                          // reference (rest lengths, masses)
  std::vector<geometry::Vec3> initial_positions;  // x_0: the folded state (or the reference)
  double dt = 0;            // step used [s]
  double dt_bound = 0;      // stable bound l_min / c_L [s]
  std::vector<std::array<int, 3>> pressure_triangles;              // prescribed pressure
  std::vector<std::vector<int>> pressure_lids;                     // lids loaded by it (oriented rings)
  std::vector<std::vector<std::array<int, 3>>> compartment_triangles;  // gas: per compartment, outward
  std::vector<std::vector<std::vector<int>>> compartment_lids;         // gas: per compartment, outward
};

PreparedRun prepare_run(const Scene& scene);     // throws SceneError

struct RunOptions {
  bool quiet = false;
  // Adds keys to summary.json at the end of the run (e.g. an exact solution to compare with).
  std::function<void(nlohmann::json& summary, const PreparedRun&, const springmass::Simulation&)> annotate;
  // Called with each written state (time [s], #nodes*3 positions [m]), e.g. to check invariants
  // on every state a user will see.
  std::function<void(double time, const double* x)> on_state;
};

struct RunResult {
  bool complete = false;
  std::string status;  // "finished", "steady", "diverged"
  nlohmann::json summary;
  std::unique_ptr<springmass::Simulation> simulation;  // the solver after the run
  std::vector<double> final_positions;  // #nodes*3 [m]: the last written state (t = time_reached)
};

// Shared by the solvers' run drivers: JSON written to "<path>.tmp" then renamed; single-node groups
// (e.g. the disc's "centre") as probes (name, node); the summary keys every run starts with.
void write_json_atomically(const std::string& path, const nlohmann::json& j);
std::vector<std::pair<std::string, int>> probe_nodes(const geometry::Mesh& mesh);
nlohmann::json summary_start(const PreparedRun& run, const std::string& solver);

RunResult run_springmass(const PreparedRun& run, const std::string& dir, const RunOptions& options = {});

class GasCoupling;

// The scene's hinges (drives.hinges, physics.md §4) for either solver: one HingeDrive per fold line
// and the gas compartment whose gauge pressure drives it (-1: only measured).
struct HingeSet {
  std::vector<springmass::HingeDrive> drives;
  std::vector<int> compartment;
  bool empty() const { return drives.empty(); }
  // Per step (extra forces): driven hinges add their couple M(theta, p_downstream) to f, measured
  // ones update their axis and angle. gas may be null when no hinge is driven.
  void add_forces(const double* x, const GasCoupling* gas, double* f);
  // history.csv: ",fold_angle_deg_k,hinge_moment_k" per hinge; the values at x (angle [deg], the
  // moment of the last add_forces [N m]).
  void write_header(std::ostream& out) const;
  void write_columns(std::ostream& out, const double* x) const;
};
// Built on the run's tube, oriented at positions x0 (#nodes*3 [m]); node_masses (#nodes [kg], with
// the point masses: a rigid tip fitting turns with its link) weight the couple of hinges with
// "couple": "links".
HingeSet build_hinges(const PreparedRun& run, const double* x0, const std::vector<double>& node_masses);
// history.csv columns tip_x, tip_y, tip_z, tip_speed, tip_acceleration (end-rim centroid) for a
// mesh with an "end_rim" group (nothing otherwise); velocities v_{n-1/2}, v_{n+1/2} [m/s].
void write_tip_columns(std::ostream& out, const geometry::Mesh& mesh, const double* x, const double* v_prev,
                       const double* v_next, double dt);

}  // namespace inflate_app
