#pragma once
// The one run loop of `inflate run` (and of inflate_fem_mpi and the verification cases): the
// rules of a run live here, once, for every solver. A solver enters through a thin adapter
// (SolverAdapter: springmass, FE explicit, distributed FE, apps/solver_adapters.hpp). Phases:
//   set up outputs -> per step: apply loads, step, observe (history, states), check divergence,
//   check steady -> finish (summary.json).
// Outputs: DIR/series.pvd + DIR/states/*.vtu (reference points with the displacement field,
// the deal.II habit: ParaView's Warp By Vector shows the deformed state), DIR/history.csv,
// DIR/summary.json, optionally DIR/states.dxf (deformed positions, one layer per state).

#include "apps/checkpoint.hpp"
#include "apps/model.hpp"
#include "archive/binary.hpp"
#include "contact/contact_model.hpp"
#include "geometry/vtu_writer.hpp"
#include "mechanics/central_difference.hpp"

#include <nlohmann/json.hpp>

#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace inflate_app {

// The solver seen by the run loop. Every method that the loop calls on all ranks is collective
// for the distributed adapter; root() says which rank writes.
class SolverAdapter {
 public:
  using Observer = std::function<void(const mechanics::StepView&)>;
  using ExtraForces = std::function<void(const double* x, const double* v, double* f)>;
  virtual ~SolverAdapter() = default;

  virtual std::string name() const = 0;       // summary.json "solver": springmass | fem | fem_mpi
  virtual double dt() const = 0;              // [s]
  virtual double stable_bound() const = 0;    // the solver's stable step bound [s]
  virtual const std::vector<double>& node_masses() const = 0;  // #nodes lumped + point masses [kg]
  virtual bool supports_extra_forces() const { return true; }  // contact, hinge couples
  virtual void set_extra_forces(ExtraForces fn) = 0;
  virtual void set_gauge_pressure(int load, double p) = 0;     // load k of Model::loads [Pa]
  // The dead load (gravity, pushes, a stage's nodal forces) from now on (#nodes*3 [N], empty =
  // none), booked as external work. Copied: a call with the same size allocates nothing.
  virtual void set_body_force(const std::vector<double>& f) = 0;
  // Holds a dof from now on at its current position (a stage's `fix`).
  virtual void fix_dof(int node, int component) = 0;
  // Kinetic damping (mechanics::KineticDamping): the kinetic energy of these nodes with the
  // latest half-step velocities [J], and a restart from rest at the current positions.
  virtual double kinetic_energy(const std::vector<int>& nodes) const = 0;
  virtual void restart_from_rest() = 0;
  // Changes v_{n+1/2} after each velocity update (the contact model's continuous-collision filter).
  virtual void set_velocity_filter(mechanics::CentralDifference::VelocityFilter filter) = 0;
  // One step; the observer (if set) sees the whole mesh's state at t_n (x_n, v_{n-1/2}, v_{n+1/2}).
  virtual void step(const Observer* observer) = 0;
  virtual const mechanics::EnergyBook& energy() const = 0;     // at t_n of the last step
  virtual bool non_finite() const = 0;                          // any dof of any rank
  virtual double relative_residual() const = 0;                 // |F| / |F_ext| at x_n of the last step
  virtual double time() const = 0;                              // t_n of the next step [s]
  virtual long steps_taken() const = 0;
  // x_n of every node (#nodes*3 [m]); the distributed adapter gathers it (collective).
  virtual const double* positions() = 0;
  // Cell fields of a state at x (same names for every solver): strain (3x3, Green-Lagrange or
  // small strain) and stress (3x3, 2nd Piola-Kirchhoff) in reference coordinates,
  // principal_stress (2), wrinkle_state (0 taut, 1 wrinkled, 2 slack).
  virtual std::vector<geometry::VtuField> cell_fields(const double* x) const = 0;
  virtual bool root() const { return true; }
  // Writes one state; the serial adapters use write_serial_state, the distributed one a .pvtu.
  // Returns the file written relative to dir ("" if this rank writes none).
  virtual std::string write_state(const std::string& dir, int index, const mechanics::StepView& view);
  // False if write_state writes the solver's current state whatever the view (the distributed
  // adapter): then an earlier, kept state cannot be written.
  virtual bool writes_given_state() const { return true; }
  // Checkpoint (apps/checkpoint.hpp): the solver's whole state between two steps. A solver
  // without it cannot resume (the distributed FE solver: `--resume` is refused with exit 2).
  virtual bool supports_resume() const { return false; }
  virtual void save_state(archive::Writer& w) const;
  virtual void load_state(archive::Reader& r);
  virtual void add_summary(nlohmann::json& summary) const {}        // at the start of the run
  virtual void add_final_summary(nlohmann::json& summary) const {}  // at the end
  // The .vtu of one state from full arrays: reference points, point data displacement, velocity,
  // acceleration, and cell_fields(view.x).
  void write_serial_state(const std::string& file, const Model& model, const mechanics::StepView& view) const;

 protected:
  explicit SolverAdapter(const Model& model) : model_(model) {}
  const Model& model_;
};

// What a per-step observer (RunOptions::on_step) sees at t_n.
struct StepContext {
  const mechanics::StepView& view;          // x_n, v_{n-1/2}, v_{n+1/2}
  const mechanics::EnergyBook& energy;      // at t_n
  const std::vector<double>& masses;        // #nodes [kg], with the point masses
  const contact::ContactStats* contact;     // of the last force evaluation (null: no contact)
  bool final_step;                          // the last step of the run
};

// What RunOptions::on_stage_end sees at the end of a stage of a staged run, at t_n.
struct StageEnd {
  int index;                            // into Model::stages
  const Stage& stage;
  const mechanics::StepView& view;      // x_n, v_{n-1/2}, v_{n+1/2}
  const SolverAdapter& solver;          // e.g. cell_fields(view.x), relative_residual()
  const nlohmann::json& report;         // the stage's entry of summary.json "stages"
};

struct RunOptions {
  bool quiet = false;
  // Adds keys to summary.json at the end of a complete run (e.g. an exact solution to compare with).
  std::function<void(nlohmann::json& summary, const Model&)> annotate;
  // Called with each written state (time [s], #nodes*3 positions [m]), e.g. to check invariants
  // on every state a user will see.
  std::function<void(double time, const double* x)> on_state;
  // Called at every step (every step is then observed), after the loop's own checks; returning
  // false stops the run (status "stopped", complete: false), e.g. a study that has seen enough.
  std::function<bool(const StepContext&)> on_step;
  // Called at the end of every stage of a staged run (Model::stages), e.g. to measure a
  // quasi-static state.
  std::function<void(const StageEnd&)> on_stage_end;
  // Checkpoints (apps/checkpoint.hpp), which `inflate run` turns on (in-process runs such as the
  // verification cases leave them off): DIR/checkpoint.bin between two steps every
  // output.checkpoint_interval_s of wall time and when a stop is requested, removed when the run
  // ends otherwise than interrupted.
  bool checkpoints = false;
  // Set to a signal's number by the program's SIGINT/SIGTERM handler: at the end of the step the
  // run writes a checkpoint and stops (status "interrupted", complete: false, the reason).
  const volatile std::sig_atomic_t* stop_signal = nullptr;
  long stop_after_step = -1;  // tests: as if a stop were requested during this step
  // Continue from this checkpoint (read_checkpoint + check_checkpoint) instead of starting.
  const Checkpoint* resume = nullptr;
};

struct RunResult {
  bool complete = false;
  // "finished", "steady", "diverged", "stopped" (by RunOptions::on_step), "interrupted" (a stop
  // request: a checkpoint was written)
  std::string status;
  nlohmann::json summary;
  std::vector<double> final_positions;  // #nodes*3 [m]: the last observed state (t = time_reached)
};

// Makes the adapter of a solver ("springmass" | "fem"; the distributed one comes from
// make_fem_mpi_adapter in apps/fem_mpi_run.hpp); throws SceneError for what the solver cannot
// run or a time step above its bound, before anything is written.
std::unique_ptr<SolverAdapter> make_adapter(const Model& model, const std::string& solver);

// Runs the model with the solver into dir. Throws only for bad input found before dir exists
// (resuming: a checkpoint or outputs that do not fit, before any file of dir is changed).
RunResult run(const Model& model, SolverAdapter& solver, const std::string& dir, const RunOptions& options = {});

// make_adapter + run: the model with the named solver ("springmass" | "fem") into dir.
RunResult run_solver(const Model& model, const std::string& solver, const std::string& dir,
                     const RunOptions& options = {});

// JSON written to "<path>.tmp" then renamed.
void write_json_atomically(const std::string& path, const nlohmann::json& j);

}  // namespace inflate_app
