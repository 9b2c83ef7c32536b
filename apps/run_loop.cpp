#include "apps/run_loop.hpp"

#include "apps/checkpoint.hpp"
#include "apps/gas_coupling.hpp"
#include "apps/guards.hpp"
#include "apps/hinges.hpp"
#include "contact/contact_model.hpp"
#include "geometry/dxf_writer.hpp"
#include "mechanics/kinetic_damping.hpp"
#include "mechanics/steady_state.hpp"
#include "springmass/membrane.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  std::ostringstream out;
  out << std::setw(2) << j << "\n";
  geometry::write_file_atomically(path, out.str(), "write_json_atomically");
}

void SolverAdapter::save_state(archive::Writer&) const {
  throw std::logic_error("the " + name() + " solver has no checkpoint");
}
void SolverAdapter::load_state(archive::Reader&) { throw std::logic_error("the " + name() + " solver has no checkpoint"); }

std::string SolverAdapter::write_state(const std::string& dir, int index, const mechanics::StepView& view) {
  char name[64];
  std::snprintf(name, sizeof name, "states/state_%04d.vtu", index);
  write_serial_state((fs::path(dir) / name).string(), model_, view);
  return name;
}

void SolverAdapter::write_serial_state(const std::string& file, const Model& model, const mechanics::StepView& v) const {
  const int n = model.mesh.num_nodes();
  geometry::VtuField disp{"displacement", 3, {}}, vel{"velocity", 3, {}}, acc{"acceleration", 3, {}};
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const int d = 3 * i + c;
      disp.values.push_back(v.x[d] - model.mesh.positions[i][c]);
      vel.values.push_back(v.velocity(d));
      acc.values.push_back(v.acceleration(d));
    }
  // In the user's numbering (Model::numbering): the solvers' order stays inside the solvers.
  const geometry::Numbering& num = model.numbering;
  std::vector<geometry::VtuField> cells = cell_fields(v.x);
  if (!num.identity()) {
    for (geometry::VtuField* f : {&disp, &vel, &acc}) f->values = geometry::node_data_to_user(f->values, 3, num);
    for (geometry::VtuField& f : cells) f.values = geometry::triangle_data_to_user(f.values, f.components, num);
  }
  const std::vector<geometry::Vec3> points = geometry::positions_to_user(model.mesh.positions, num);
  const std::vector<std::array<int, 3>> triangles = geometry::triangles_to_user(model.mesh.triangles, num);
  if (model.cables.empty()) {
    geometry::write_vtu(file, points, triangles, {disp, vel, acc}, cells);
    return;
  }
  // Cable segments as line cells after the triangles, in the scene's order: the membrane fields
  // are 0 on them, the cell field cable_tension (Eq C1 of mechanics/cable.hpp) [N] is 0 on the
  // triangles.
  std::vector<std::array<int, 2>> lines;
  for (const mechanics::CableSegment& sg : model.cables.segments()) lines.push_back({num.to_user_node(sg.a), num.to_user_node(sg.b)});
  for (geometry::VtuField& f : cells) f.values.resize(f.values.size() + lines.size() * f.components, 0.0);
  geometry::VtuField tension{"cable_tension", 1, std::vector<double>(model.mesh.num_triangles(), 0.0)};
  for (double t : model.cables.tensions(v.x)) tension.values.push_back(t);
  cells.push_back(std::move(tension));
  geometry::write_vtu(file, points, triangles, lines, {disp, vel, acc}, cells);
}

namespace {

std::string format_seconds(double s) {
  std::ostringstream o;
  if (s < 60) o << std::fixed << std::setprecision(1) << s << " s";
  else o << std::fixed << std::setprecision(1) << s / 60 << " min";
  return o.str();
}

std::string progress_label(const std::string& solver) {
  if (solver == "fem") return "[inflate run --solver fem]";
  if (solver == "fem_mpi") return "[inflate_fem_mpi]";
  return "[inflate run]";
}

// history.csv columns tip_x, tip_y, tip_z, tip_speed, tip_acceleration (end-rim centroid) for a
// mesh with an "end_rim" group (nothing otherwise); velocities v_{n-1/2}, v_{n+1/2} [m/s].
void write_tip_columns(std::ostream& out, const std::vector<int>& rim, const mechanics::StepView& v) {
  geometry::Vec3 c(0, 0, 0), vel(0, 0, 0), acc(0, 0, 0);
  for (int node : rim)
    for (int d = 0; d < 3; ++d) {
      c[d] += v.x[3 * node + d];
      vel[d] += 0.5 * (v.v_prev_half[3 * node + d] + v.v_next_half[3 * node + d]);
      acc[d] += (v.v_next_half[3 * node + d] - v.v_prev_half[3 * node + d]) / v.dt;
    }
  const double inv = 1.0 / static_cast<double>(rim.size());
  out << "," << c[0] * inv << "," << c[1] * inv << "," << c[2] * inv << "," << vel.norm() * inv << "," << acc.norm() * inv;
}

// The most recent observed state with finite values: a run that blows up between two samples
// still writes the last state it had (README: a diverging run writes its last state).
struct KeptState {
  std::vector<double> x, v_prev, v_next;
  mechanics::StepView view;
  bool valid = false, written = false;
  void keep(const mechanics::StepView& v, std::size_t ndof, bool already_written) {
    x.assign(v.x, v.x + ndof);
    v_prev.assign(v.v_prev_half, v.v_prev_half + ndof);
    v_next.assign(v.v_next_half, v.v_next_half + ndof);
    view = v;
    view.x = x.data(), view.v_prev_half = v_prev.data(), view.v_next_half = v_next.data();
    valid = true, written = already_written;
  }
  template <class A>
  void state(A& a, std::size_t ndof) {
    a.section("kept_state");
    a.io(valid).io(written);
    const long long n = valid ? static_cast<long long>(ndof) : -1;
    a.key("x").io(x, n).key("v_prev").io(v_prev, n).key("v_next").io(v_next, n);
    a.key("view").io(view.time).io(view.step).io(view.dt);
    view.x = x.data(), view.v_prev_half = v_prev.data(), view.v_next_half = v_next.data();
  }
};

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

class RunLoop {
 public:
  RunLoop(const Model& model, SolverAdapter& solver, const std::string& dir, const RunOptions& options)
      : model_(model), sc_(model.scene), solver_(solver), dir_(dir), options_(options), root_(solver.root()) {}

  // The table of contents of a run.
  RunResult run() {
    set_up_forces();
    const long first = options_.resume ? resume(*options_.resume) : 0;
    if (!options_.resume) set_up_outputs();
    last_checkpoint_ = clock::now();
    for (long s = first; s <= n_steps_; ++s) {
      if (!apply_loads(s)) break;
      step(s);
      if (status_ != "finished" || stages_over_) break;
      after_step();
      report_progress(s);
      if (options_.checkpoints && s < n_steps_ && checkpoint(s)) break;
    }
    return finish();
  }

 private:
  // Contact (contact::ContactModel) and the hinge couples as the solver's extra forces.
  void set_up_forces() {
    const double dt = solver_.dt();
    const std::vector<double>& masses = solver_.node_masses();
    if (sc_.has_gas) gas_ = std::make_unique<GasCoupling>(sc_.gas, sc_.integrator);
    // Hinges (papers/physics.md §4): rings on the node levels nearest fold_z -+ near/far fractions of
    // the link length; the axis from the start state (d_A x d_B), re-aligned every step. Link
    // couples are weighted by the node masses with the point masses.
    hinges_ = build_hinges(model_, solver_.positions(), masses);
    if (sc_.has_contact) {
      contact_params_ = contact_parameters(model_, masses, dt);
      contact_ = std::make_unique<contact::ContactModel>(model_.mesh, contact_params_);
      contact_->set_masses(contact_masses(model_, masses));
      // No layer passes through another: the continuous-collision filter on every step
      // (contact/README.md §7), its figures summed for summary.json.
      if (contact_params_.separation > 0) {
        contact::ContactModel* cm = contact_.get();
        FilterTotals* totals = &filter_totals_;
        solver_.set_velocity_filter([cm, totals](const double* x, double* v, double dt) {
          const contact::FilterStats& fs = cm->filter_velocities(x, v, dt);
          totals->add(fs);
        });
      }
    }
    // Their work is booked together as contact_work.
    if (contact_ || !hinges_.empty()) {
      contact::ContactModel* cm = contact_.get();
      HingeSet* hinges = &hinges_;
      const GasCoupling* gas = gas_.get();
      solver_.set_extra_forces([cm, hinges, gas](const double* x, const double* v, double* f) {
        if (cm) cm->add_forces(x, v, f);
        hinges->add_forces(x, gas, f);
      });
    }
    if (sc_.time.steady_tolerance > 0) steady_.emplace(sc_.time.steady_tolerance, sc_.damping_alpha);
    gauges_.assign(model_.loads.size(), 0.0);
    volumes_.assign(model_.loads.size(), 0.0);
    const auto it = model_.mesh.node_groups.find("end_rim");
    if (it != model_.mesh.node_groups.end()) tip_ = &it->second;
    for (const auto& [name, nodes] : model_.mesh.node_groups)
      if (nodes.size() == 1) probes_.emplace_back(name, nodes.front());
    n_steps_ = static_cast<long>(step_count(sc_.time.end, dt));  // time_step refused counts a long cannot hold
    if (sc_.kinetic_damping.on) kinetic_.emplace(sc_.kinetic_damping.falling_steps);
    if (!model_.stages.empty()) {
      // As long as the stages need at most: each stage after the first starts one step after
      // the check that ended the last.
      n_steps_ = 0;
      for (const Stage& st : model_.stages) {
        const StageSteps c = stage_steps(st, dt);
        n_steps_ += c.ramp + c.hold + 1;
      }
      const std::size_t ndof = 3 * static_cast<std::size_t>(model_.mesh.num_nodes());
      nodal_from_.assign(ndof, 0.0);
      nodal_to_.assign(ndof, 0.0);
      dead_load_.assign(ndof, 0.0);
      summary_["stages"] = nlohmann::json::array();
      enter_stage(0, false);
    }
    output_every_ = steps_between(sc_.output.interval, dt, n_steps_);
    history_every_ = steps_between(sc_.output.history_interval, dt, n_steps_);
    energy_floor_ = model_.energy_floor();
  }

  void set_up_outputs() {
    summary_["scene"] = sc_.file;
    summary_["name"] = sc_.name;
    summary_["solver"] = solver_.name();
    summary_["strain_measure"] = mechanics::to_string(sc_.membrane.strain);
    summary_["wrinkling"] = mechanics::to_string(sc_.membrane.wrinkling);
    summary_["parts"] = model_.part_names;
    if (!model_.body_forces.empty()) {
      summary_["body_forces"] = nlohmann::json::array();
      for (const BodyForce& b : model_.body_forces) summary_["body_forces"].push_back(b.name);
    }
    summary_["nodes"] = model_.mesh.num_nodes();
    if (!model_.cables.empty()) {
      summary_["cables"] = nlohmann::json::array();
      for (const CableInfo& c : model_.cable_info) summary_["cables"].push_back(c.name);
      summary_["cable_segments"] = model_.cables.segments().size();
      summary_["cable_nodes_added"] = model_.mesh.num_nodes() - model_.membrane_nodes;
      summary_["dt_cable_bound"] = model_.cables.stable_time_step();
    }
    summary_["triangles"] = model_.mesh.num_triangles();
    summary_["node_order"] = sc_.node_order;  // the solvers' numbering; files are in the user's
    summary_["damping_alpha"] = sc_.damping_alpha;
    summary_["complete"] = false;
    summary_["status"] = "running";
    summary_["dt"] = solver_.dt();
    summary_["dt_stable_bound"] = solver_.stable_bound();
    summary_["dt_lmin_over_cL"] = springmass::characteristic_time_step(model_.mesh, model_.membrane);
    solver_.add_summary(summary_);
    if (!root_) return;
    remove_previous_run_outputs(dir_);  // a reused DIR: no stale state beside the new series
    fs::create_directories(fs::path(dir_) / "states");
    // The scene as run: `inflate run DIR/scene.json` reruns it.
    if (!sc_.source.is_null()) write_json_atomically((fs::path(dir_) / "scene.json").string(), sc_.source);
    write_json_atomically((fs::path(dir_) / "summary.json").string(), summary_);
    pvd_ = std::make_unique<geometry::PvdSeries>((fs::path(dir_) / "series.pvd").string());
    hist_.open(fs::path(dir_) / "history.csv");
    write_history_header();
    announce();
  }

  void announce() const {
    if (!options_.quiet)
      std::cerr << progress_label(solver_.name()) << " " << sc_.name << ": " << model_.mesh.num_nodes() << " nodes, "
                << model_.mesh.num_triangles() << " triangles, dt = " << solver_.dt() << " s (stable bound "
                << solver_.stable_bound() << " s), up to " << n_steps_ + 1 << " steps to t = " << sc_.time.end << " s\n";
  }

  void write_history_header() {
    hist_ << "time,step,kinetic_energy,strain_energy,external_work,damping_dissipation,energy_balance_error,"
             "gauge_pressure,volume,residual,max_displacement";
    if (per_load_columns())
      for (const LoadRegion& r : model_.loads) hist_ << ",p_gauge_" << r.name << ",V_" << r.name;
    if (contact_) hist_ << ",contact_pairs,penalty_energy,max_penetration";
    if (!model_.cables.empty()) {
      hist_ << ",cable_strain_energy,cable_max_tension";
      for (const CableInfo& c : model_.cable_info) hist_ << ",tension_max_" << c.name;
    }
    hinges_.write_header(hist_);
    if (tip_) hist_ << ",tip_x,tip_y,tip_z,tip_speed,tip_acceleration";
    for (const auto& p : probes_) hist_ << ",u_" << p.first << "_x,u_" << p.first << "_y,u_" << p.first << "_z";
    hist_ << "\n" << std::setprecision(10);
  }

  // ---- checkpoint and resume (apps/checkpoint.hpp) ----

  // After step s: a checkpoint if a stop is requested (then the run stops: returns true) or the
  // wall-time interval has passed since the last one. The clock decides only when; what is
  // written, and so the results, do not depend on it.
  bool checkpoint(long s) {
    int stop = options_.stop_signal ? static_cast<int>(*options_.stop_signal) : 0;
    if (stop == 0 && s == options_.stop_after_step) stop = -1;
    const double interval = sc_.output.checkpoint_interval_s;
    const auto now = clock::now();
    if (stop == 0 && !(interval > 0 && std::chrono::duration<double>(now - last_checkpoint_).count() >= interval)) return false;
    const std::size_t bytes = write_checkpoint_now(s + 1);
    last_checkpoint_ = clock::now();
    const double took = std::chrono::duration<double>(last_checkpoint_ - now).count();
    checkpoint_seconds_ += took;
    if (!options_.quiet)
      std::cerr << progress_label(solver_.name()) << " checkpoint after step " << s << " (t = " << solver_.time()
                << " s): " << bytes << " bytes in " << std::fixed << std::setprecision(3) << took << " s"
                << std::defaultfloat << std::setprecision(6) << "\n";
    if (stop == 0) return false;
    status_ = "interrupted";
    std::ostringstream m;
    m << (stop > 0 ? "stopped by " + signal_name(stop) : "stopped after step " + std::to_string(s) + " (--stop-after-step)")
      << " at t = " << solver_.time() << " s; checkpoint " << checkpoint_file(dir_) << ": `inflate run --resume "
      << dir_ << "` continues the run";
    message_ = m.str();
    return true;
  }

  std::size_t write_checkpoint_now(long next) {
    hist_.flush();
    archive::Writer w;
    Saved saved{next, static_cast<std::uint64_t>(hist_.tellp()), pvd_->entries()};
    state(w, saved);
    CheckpointHeader h;
    h.scene_hash = checkpoint_scene_hash(sc_);
    h.model_hash = checkpoint_model_hash(model_);
    h.solver = solver_.name();
    h.step = next;
    h.wall_time_s = wall_before_ + std::chrono::duration<double>(clock::now() - wall0_).count();
    return write_checkpoint(dir_, h, w.bytes());
  }

  // What a checkpoint holds beside the loop's members: the next step and the outputs so far.
  struct Saved {
    long next = 0;
    std::uint64_t history_bytes = 0;                 // history.csv's length
    std::vector<std::pair<double, std::string>> pvd;  // series.pvd's entries
  };

  // Everything the next steps and the outputs depend on, listed once (archive/binary.hpp): a
  // Writer saves it, a Reader loads it into a loop set up as for a fresh start (set_up_forces),
  // every count checked against this model.
  template <class A>
  void state(A& a, Saved& saved) {
    a.section("run_loop");
    long n_steps = n_steps_, output_every = output_every_, history_every = history_every_;
    a.key("steps").io(saved.next).io(n_steps).io(output_every).io(history_every);
    if (n_steps != n_steps_ || output_every != output_every_ || history_every != history_every_ || saved.next < 1 ||
        saved.next > n_steps_)
      a.fail("step counts of another run (step " + std::to_string(saved.next) + " of " + std::to_string(n_steps) + ")");
    std::string summary = A::reading ? std::string() : summary_.dump();
    a.key("summary").io(summary);
    if (A::reading) {
      summary_ = nlohmann::json::parse(summary, nullptr, false);
      if (summary_.is_discarded()) a.fail("not JSON");
    }
    a.key("scalars").io(states_).io(status_).io(message_).io(residual_).io(max_penetration_).io(contact_seconds_);
    a.io(contact_stored_max_).io(cable_max_tension_).io(last_observed_time_).io(filter_totals_);
    a.section("stages");
    a.io(stage_).io(stage_steps_).io(ramp_steps_).io(hold_steps_).io(window_steps_).io(stage_start_time_);
    a.io(stage_restarts0_).io(stages_over_).io(stage_forces_changed_);
    if (stage_ > model_.stages.size()) a.fail("stage " + std::to_string(stage_) + " of " + std::to_string(model_.stages.size()));
    for (geometry::Vec3* v : {&watched_reference_, &watched_start_, &watched_previous_}) a.io_doubles(v->data(), 3);
    a.section("loads");
    const long long ndof = 3LL * model_.mesh.num_nodes(), staged = model_.stages.empty() ? 0 : ndof;
    const long long loads = static_cast<long long>(model_.loads.size());
    a.key("nodal_from").io(nodal_from_, staged).key("nodal_to").io(nodal_to_, staged).key("dead_load").io(dead_load_, staged);
    a.key("body_base").io(body_base_);
    if (!body_base_.empty() && static_cast<long long>(body_base_.size()) != ndof) a.fail("a body force of another mesh");
    a.key("gauges").io(gauges_, loads).key("volumes").io(volumes_, loads);
    a.key("body_active").io(body_active_);
    if (body_active_.size() > model_.body_forces.size()) a.fail("more body forces than the scene has");
    kept_.state(a, static_cast<std::size_t>(ndof));
    a.section("outputs");
    a.key("history_bytes").io(saved.history_bytes);
    std::uint64_t n_pvd = saved.pvd.size();
    a.key("pvd").io(n_pvd);
    if (sc_.output.vtu && n_pvd != static_cast<std::uint64_t>(states_))
      a.fail(std::to_string(n_pvd) + " entries for " + std::to_string(states_) + " states");
    saved.pvd.resize(n_pvd);
    for (auto& [t, file] : saved.pvd) a.io(t).io(file);
    std::uint64_t n_dxf = dxf_layers_.size();
    a.key("dxf_layers").io(n_dxf);
    if (n_dxf > static_cast<std::uint64_t>(states_)) a.fail(std::to_string(n_dxf) + " layers for " + std::to_string(states_) + " states");
    dxf_layers_.resize(n_dxf);
    for (auto& [name, points] : dxf_layers_) {
      std::uint64_t n = model_.mesh.num_nodes();
      a.io(name).io(n);
      if (n != static_cast<std::uint64_t>(model_.mesh.num_nodes())) a.fail("a layer of another mesh");
      points.resize(n);
      for (geometry::Vec3& p : points) a.io_doubles(p.data(), 3);
    }
    a.section("solver");
    if constexpr (A::reading) solver_.load_state(a);
    else solver_.save_state(a);
    if (gas_) {
      if constexpr (A::reading) gas_->load_state(a);
      else gas_->save_state(a);
    }
    hinges_.state(a);
    if (contact_) {
      if constexpr (A::reading) contact_->load_state(a);
      else contact_->save_state(a);
    }
    if (kinetic_) kinetic_->state(a);
    if (steady_) steady_->state(a);
    a.section("end");
  }

  // Resumes: the state from the checkpoint, then the outputs as they were when it was written
  // (history.csv cut back to its rows then, the states written after it removed, the series
  // rewritten), appended to from here. Everything is checked before any file changes.
  long resume(const Checkpoint& c) {
    archive::Reader r(c.payload.data(), c.payload.size());
    Saved out;
    try {
      state(r, out);
      if (!r.at_end()) r.fail(std::to_string(r.left()) + " bytes after the end");
    } catch (const archive::Error& e) {
      throw SceneError(c.file, e.key(), e.problem());
    }
    const long next = out.next;
    const fs::path dir(dir_), history = dir / "history.csv";
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(history, ec);
    if (ec || size < out.history_bytes)
      throw SceneError(history.string(), "", ec ? "missing: the run's outputs are not beside its checkpoint"
                                                : "shorter (" + std::to_string(size) + " bytes) than at the checkpoint (" +
                                                      std::to_string(out.history_bytes) + " bytes)");
    for (const auto& e : out.pvd)
      if (!fs::is_regular_file(dir / e.second, ec))
        throw SceneError((dir / e.second).string(), "", "missing: a state written before the checkpoint");
    wall_before_ = c.header.wall_time_s;
    fs::resize_file(history, out.history_bytes);
    remove_state_files(dir_, states_);
    pvd_ = std::make_unique<geometry::PvdSeries>((dir / "series.pvd").string());
    pvd_->set_entries(std::move(out.pvd));
    if (sc_.output.vtu) pvd_->write();
    // Opened at its end, not in append mode: tellp (the next checkpoint's history_bytes) is then
    // the file's length even before the first row, where an append stream may say 0.
    hist_.open(history, std::ios::in | std::ios::out);
    hist_.seekp(0, std::ios::end);
    hist_ << std::setprecision(10);
    announce();
    if (!options_.quiet)
      std::cerr << progress_label(solver_.name()) << " resuming " << dir_ << " at step " << next << " (t = " << solver_.time()
                << " s)\n";
    return next;
  }

  // Per-load history columns: every gas compartment, or each of several prescribed loads.
  bool per_load_columns() const { return model_.gas_coupled() || model_.loads.size() > 1; }

  // The gauge pressure of every load at t_n: the gas model advanced to t_n with the volumes at x_n
  // (apps/gas_coupling.hpp), or the prescribed schedules. False if the gas integrator failed.
  bool apply_loads(long s) {
    const double t = solver_.time();
    if (gas_) {
      const double* x = solver_.positions();
      for (std::size_t j = 0; j < model_.loads.size(); ++j) volumes_[j] = mechanics::enclosed_volume(model_.loads[j].surface, x);
      try {
        gas_->advance(t, solver_.dt(), s == 0, volumes_);
      } catch (const gas::IntegrationFailure& e) {
        status_ = "diverged";
        message_ = std::string("gas model: ") + e.what();
        return false;
      }
      for (std::size_t j = 0; j < model_.loads.size(); ++j) gauges_[j] = gas_->gauge_pressure(static_cast<int>(j));
    } else {
      for (std::size_t k = 0; k < model_.loads.size(); ++k) gauges_[k] = model_.loads[k].gauge_at(t);
    }
    for (std::size_t k = 0; k < model_.loads.size(); ++k) solver_.set_gauge_pressure(static_cast<int>(k), gauges_[k]);
    apply_body_forces(t);
    return true;
  }

  // The dead loads, handed to the solver again only when one switches on or off.
  // No allocation on the steps where nothing switches.
  // With stages: plus the stage's nodal forces, f = f_from + min(1, k / n_ramp) (f_to - f_from) at
  // the k-th step of the stage (k = 1, 2, ...), handed over at every step of a ramp.
  void apply_body_forces(double t) {
    bool changed = body_active_.size() != model_.body_forces.size();
    body_active_.resize(model_.body_forces.size(), 0);
    for (std::size_t k = 0; k < body_active_.size(); ++k) {
      const char on = model_.body_forces[k].active(t);
      changed |= on != body_active_[k];
      body_active_[k] = on;
    }
    if (model_.stages.empty()) {
      if (changed) solver_.set_body_force(body_force_at(model_, solver_.node_masses(), t));
      return;
    }
    if (changed) body_base_ = body_force_at(model_, solver_.node_masses(), t);
    const bool ramping = stage_steps_ < ramp_steps_;
    if (!changed && !ramping && !stage_forces_changed_) return;
    const double f = ramp_steps_ > 0 ? std::min(1.0, double(stage_steps_ + 1) / double(ramp_steps_)) : 1.0;
    for (std::size_t i = 0; i < dead_load_.size(); ++i)
      dead_load_[i] = (body_base_.empty() ? 0.0 : body_base_[i]) + nodal_from_[i] + f * (nodal_to_[i] - nodal_from_[i]);
    solver_.set_body_force(dead_load_);
    stage_forces_changed_ = false;
  }

  // Enters stage k (or ends the stages at k = #stages): its held dofs from now on, its forces
  // ramped from the last stage's, its step counts. mid_step: entered in the observer of a step
  // that still carries the last stage's loads, so the stage's first step is the next one.
  void enter_stage(std::size_t k, bool mid_step) {
    stage_ = k;
    stage_steps_ = mid_step ? -1 : 0;
    if (k >= model_.stages.size()) return;
    const Stage& st = model_.stages[k];
    const double dt = solver_.dt();
    for (const auto& d : st.fix) solver_.fix_dof(d[0], d[1]);
    nodal_from_ = nodal_to_;
    std::fill(nodal_to_.begin(), nodal_to_.end(), 0.0);
    for (const auto& [node, force] : st.forces)
      for (int c = 0; c < 3; ++c) nodal_to_[3 * node + c] += force[c];
    stage_forces_changed_ = true;
    const StageSteps c = stage_steps(st, dt);
    ramp_steps_ = c.ramp;
    hold_steps_ = c.hold;
    window_steps_ = c.window;
    if (st.until_steady) {
      watched_reference_ = geometry::Vec3::Zero();
      for (int i : st.watched) watched_reference_ += model_.mesh.positions[i];
      watched_reference_ /= static_cast<double>(st.watched.size());
      watched_start_ = centroid(st.watched, solver_.positions());
    }
    stage_start_time_ = solver_.time() + (mid_step ? dt : 0.0);
    stage_restarts0_ = kinetic_ ? kinetic_->restarts() : 0;
  }

  // A stage's step counts at step dt: the ramp, the hold (duration, or the longest until_steady
  // hold in whole windows) and the window.
  struct StageSteps {
    long ramp = 0, hold = 0, window = 1;
  };
  static StageSteps stage_steps(const Stage& st, double dt) {
    StageSteps c;
    c.ramp = static_cast<long>(std::ceil(st.ramp_time / dt));
    if (!st.until_steady) {
      c.hold = static_cast<long>(std::ceil(st.duration / dt));
      return c;
    }
    c.window = std::max(1L, static_cast<long>(std::ceil(st.hold.window / dt)));
    c.hold = c.window * static_cast<long>(std::ceil(st.hold.max_time / (static_cast<double>(c.window) * dt)));
    return c;
  }

  geometry::Vec3 centroid(const std::vector<int>& nodes, const double* x) const {
    geometry::Vec3 c = geometry::Vec3::Zero();
    for (int i : nodes) c += geometry::Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    return c / static_cast<double>(nodes.size());
  }

  // This step's state is a stage's check: its end, or a window boundary of an until_steady hold.
  bool stage_check_due() const {
    if (stage_ >= model_.stages.size()) return false;
    if (!model_.stages[stage_].until_steady) return stage_steps_ == ramp_steps_ + hold_steps_;
    // until_steady: hold_steps_ is the longest hold, a whole number of windows
    return stage_steps_ >= ramp_steps_ && (stage_steps_ - ramp_steps_) % window_steps_ == 0;
  }

  // At a due check (in the observer, with the state at t_n): ends the stage if its time is up,
  // it is steady or it ran away, reports it and enters the next (zero-length stages end at once).
  // Returns true if a stage ended here.
  bool check_stage(const mechanics::StepView& v) {
    bool ended = false;
    while (stage_check_due()) {
      const Stage& st = model_.stages[stage_];
      nlohmann::json report = {{"name", st.name}, {"start_time", stage_start_time_}, {"end_time", v.time},
                               {"steps", stage_steps_}};
      if (st.until_steady) {
        const geometry::Vec3 c = centroid(st.watched, v.x);
        // The scale of the change: the displacement from the reference, or over the stage
        // where that is larger (a release back towards the reference).
        const double moved = (c - watched_reference_).norm(), scale = std::max(moved, (c - watched_start_).norm());
        const long held = stage_steps_ - ramp_steps_;
        const bool first = held == 0;
        const double change = (c - watched_previous_).norm();
        watched_previous_ = c;
        const double residual = solver_.relative_residual();
        const bool runaway = moved > st.hold.max_displacement;
        const bool steady = !first && !runaway && change <= st.hold.tolerance * scale &&
                            (st.hold.residual <= 0 || residual <= st.hold.residual);
        if (!steady && !runaway && held < hold_steps_) return ended;  // hold on
        report["steady"] = steady;
        report["hold_time"] = held * solver_.dt();
        report["relative_residual"] = residual;
        report["watched_displacement"] = moved;
        report["watched_change_over_window"] = change;
        if (runaway) report["runaway"] = true;
        if (!steady && st.stop_if_unsteady) {
          stages_over_ = true;
          std::ostringstream m;
          m << "stage \"" << st.name << "\" " << (runaway ? "ran away (watched displacement " : "did not settle in ")
            << (runaway ? moved : held * solver_.dt()) << (runaway ? " m)" : " s") << ": the staged run ends there (stop_if_unsteady)";
          message_ = m.str();
        }
      }
      if (kinetic_) report["kinetic_damping_restarts"] = kinetic_->restarts() - stage_restarts0_;
      summary_["stages"].push_back(report);
      if (options_.on_stage_end) options_.on_stage_end(StageEnd{static_cast<int>(stage_), st, v, solver_, summary_["stages"].back()});
      ended = true;
      if (stages_over_) return ended;
      enter_stage(stage_ + 1, true);
      if (stage_ >= model_.stages.size()) stages_over_ = true;
    }
    return ended;
  }

  // After each step: the stage's step count, and kinetic damping (a restart from rest at a peak
  // of the watched nodes' kinetic energy).
  void after_step() {
    ++stage_steps_;
    if (kinetic_) kinetic_->after_step(solver_, model_.kinetic_damping_nodes);
  }

  // One step, observed on history, output and steady-check steps and at the end.
  void step(long s) {
    const bool observe = options_.on_step || s % history_every_ == 0 || s % output_every_ == 0 || s == n_steps_ ||
                         (steady_ && s % mechanics::SteadyRule::interval == 0) || stage_check_due();
    solver_.step(observe ? &observer_ : nullptr);
    if (!observe && solver_.non_finite()) solver_.step(&observer_);  // catch a blow-up between samples
    // The closest approach of every step, not only of the observed ones (the forces of x_n).
    if (contact_) {
      const contact::ContactStats& cs = contact_->stats();
      max_penetration_ = std::max(max_penetration_, cs.max_penetration);
      contact_seconds_ += cs.broad_phase_seconds + cs.narrow_phase_seconds;
      contact_stored_max_ = std::max(contact_stored_max_, cs.stored_point_triangle_candidates + cs.stored_edge_edge_candidates);
    }
  }

  bool loads_fully_applied(double t) const {
    for (const LoadRegion& r : model_.loads)
      if (r.compartment < 0 && t < r.schedule.start_time + r.schedule.ramp_time) return false;
    return true;
  }

  void observe(const mechanics::StepView& v) {
    const bool stage_ended = check_stage(v);
    const bool final_step = v.step == n_steps_ || stages_over_;
    const mechanics::EnergyBook& eb = solver_.energy();
    residual_ = solver_.relative_residual();
    double umax = 0, vmax = 0;
    for (int i = 0; i < model_.mesh.num_nodes(); ++i) {
      umax = std::max(umax, (geometry::Vec3(v.x[3 * i], v.x[3 * i + 1], v.x[3 * i + 2]) - model_.mesh.positions[i]).norm());
      vmax = std::max(vmax, std::sqrt(v.velocity(3 * i) * v.velocity(3 * i) + v.velocity(3 * i + 1) * v.velocity(3 * i + 1) +
                                      v.velocity(3 * i + 2) * v.velocity(3 * i + 2)));
    }
    if (v.step % history_every_ == 0 || final_step) write_history_row(v, umax);
    const bool diverged = check_divergence(v);
    if (!diverged && !final_step) check_steady(v, umax, vmax);
    if (options_.on_step && status_ == "finished" &&
        !options_.on_step(StepContext{v, eb, solver_.node_masses(), contact_ ? &contact_->stats() : nullptr, final_step})) {
      status_ = "stopped";
      message_ = "stopped by the caller at t = " + std::to_string(v.time) + " s (step " + std::to_string(v.step) + ")";
    }
    const bool last = final_step || status_ != "finished";
    const bool finite = std::isfinite(eb.kinetic) && !solver_.non_finite();
    if ((sc_.output.vtu || sc_.output.dxf) && (v.step % output_every_ == 0 || last || stage_ended) && finite) {
      write_state(v);
      kept_.written = true;
    } else if ((sc_.output.vtu || sc_.output.dxf) && last && kept_.valid && !kept_.written) {
      write_state(kept_.view);  // blew up: the last finite state instead of a non-finite one
      summary_["last_state_time"] = kept_.view.time;
    }
    if ((sc_.output.vtu || sc_.output.dxf) && finite && !last && solver_.writes_given_state())
      kept_.keep(v, 3 * static_cast<std::size_t>(model_.mesh.num_nodes()), v.step % output_every_ == 0);
    last_observed_time_ = v.time;
    if (last) final_positions_.assign(v.x, v.x + 3 * model_.mesh.num_nodes());
  }

  void write_history_row(const mechanics::StepView& v, double umax) {
    const mechanics::EnergyBook& eb = solver_.energy();
    double v_total = 0;
    for (std::size_t k = 0; k < model_.loads.size(); ++k) {
      volumes_[k] = mechanics::enclosed_volume(model_.loads[k].surface, v.x);
      v_total += volumes_[k];
    }
    if (!root_) return;
    hist_ << v.time << "," << v.step << "," << eb.kinetic << "," << eb.strain << "," << eb.external_work << ","
          << eb.damping_dissipation << "," << eb.balance_error() << "," << (gauges_.empty() ? 0.0 : gauges_[0]) << ","
          << v_total << "," << residual_ << "," << umax;
    if (per_load_columns())
      for (std::size_t k = 0; k < model_.loads.size(); ++k) hist_ << "," << gauges_[k] << "," << volumes_[k];
    if (contact_) {
      const auto& cs = contact_->stats();
      hist_ << "," << cs.active_pairs() << "," << cs.penalty_energy << "," << cs.max_penetration;
    }
    if (!model_.cables.empty()) write_cable_columns(v.x);
    hinges_.write_columns(hist_, v.x);
    if (tip_) write_tip_columns(hist_, *tip_, v);
    for (const auto& p : probes_)
      for (int c = 0; c < 3; ++c) hist_ << "," << v.x[3 * p.second + c] - model_.mesh.positions[p.second][c];
    hist_ << "\n";
    hist_.flush();
  }

  // Cables (mechanics/cable.hpp): their strain energy [J], the largest axial force of all and of
  // each cable [N] at x_n; the largest over the observed steps goes to summary.json.
  void write_cable_columns(const double* x) {
    const std::vector<double> per_cable = model_.cables.max_tension_per_cable(x);
    double t_max = 0;
    for (double t : per_cable) t_max = std::max(t_max, t);
    cable_max_tension_ = std::max(cable_max_tension_, t_max);
    hist_ << "," << model_.cables.strain_energy(x) << "," << t_max;
    for (double t : per_cable) hist_ << "," << t;
  }

  // Diverged: a non-finite value in any dof, or (after the first steps, once the energies are
  // more than round-off) an energy-balance error above solver.energy_error_limit.
  bool check_divergence(const mechanics::StepView& v) {
    const mechanics::EnergyBook& eb = solver_.energy();
    const bool non_finite = solver_.non_finite() || !std::isfinite(eb.strain);
    if (!non_finite && !(v.step >= 20 && eb.relative_balance_error(energy_floor_) > sc_.energy_error_limit)) return false;
    status_ = "diverged";
    std::ostringstream m;
    m << "diverged at t = " << v.time << " s (step " << v.step << "): "
      << (non_finite ? "non-finite state" : "energy balance error " + std::to_string(eb.relative_balance_error(energy_floor_)))
      << "; dt = " << solver_.dt() << " s, stable bound " << solver_.stable_bound() << " s";
    message_ = m.str();
    return true;
  }

  // mechanics::SteadyRule on its own cadence, once every prescribed load is fully applied.
  void check_steady(const mechanics::StepView& v, double umax, double vmax) {
    if (!steady_ || !steady_->due(v.step) || !loads_fully_applied(v.time)) return;
    if (steady_->check(vmax, umax)) status_ = "steady";
  }

  void write_state(const mechanics::StepView& v) {
    if (sc_.output.vtu) {
      const std::string file = solver_.write_state(dir_, states_, v);
      if (root_) {
        pvd_->add(v.time, file);
        pvd_->write();
      }
    }
    if (options_.on_state) options_.on_state(v.time, v.x);
    if (sc_.output.dxf && root_) {
      std::vector<geometry::Vec3> p(model_.mesh.num_nodes());
      for (int i = 0; i < model_.mesh.num_nodes(); ++i) p[i] = {v.x[3 * i], v.x[3 * i + 1], v.x[3 * i + 2]};
      dxf_layers_.emplace_back(geometry::state_layer_name(states_, v.time), geometry::positions_to_user(p, model_.numbering));
    }
    ++states_;
  }

  void report_progress(long s) {
    if (options_.quiet || !root_) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() <= 0.5) return;
    last_progress_ = now;
    const double el = std::chrono::duration<double>(now - wall0_).count();
    const double frac = double(s + 1) / double(n_steps_ + 1);
    std::cerr << progress_label(solver_.name()) << " t = " << std::setprecision(4) << solver_.time() << " / "
              << sc_.time.end << " s, step " << s + 1 << " / " << n_steps_ + 1 << " (" << std::fixed
              << std::setprecision(1) << 100 * frac << " %), ETA " << format_seconds(el * (1 - frac) / frac)
              << std::defaultfloat << std::setprecision(6) << "\n";
  }

  RunResult finish() {
    // A resumed run's wall time includes its earlier parts.
    const double wall = wall_before_ + std::chrono::duration<double>(clock::now() - wall0_).count();
    const mechanics::EnergyBook& eb = solver_.energy();
    RunResult result;
    result.complete = status_ != "diverged" && status_ != "stopped" && status_ != "interrupted";
    result.status = status_;
    if (final_positions_.empty()) {
      const double* x = solver_.positions();
      final_positions_.assign(x, x + 3 * model_.mesh.num_nodes());
    }
    const std::vector<double>& xf = final_positions_;
    nlohmann::json& s = summary_;
    s["complete"] = result.complete;
    s["status"] = status_;
    if (!message_.empty()) s["message"] = message_;
    s["steps"] = solver_.steps_taken();
    s["time_reached"] = last_observed_time_;  // time of the last observed state
    s["wall_time_s"] = wall;
    s["checkpoint_wall_time_s"] = checkpoint_seconds_;  // this part's writes (every solver: the same keys)
    s["states_written"] = states_;
    s["kinetic_energy"] = eb.kinetic;
    s["strain_energy"] = eb.strain;
    s["external_work"] = eb.external_work;
    s["damping_dissipation"] = eb.damping_dissipation;
    s["contact_work"] = eb.contact_work;
    s["energy_balance_error_rel"] = eb.relative_balance_error(energy_floor_);
    s["residual_rel"] = residual_;
    if (kinetic_) {
      s["kinetic_damping_restarts"] = kinetic_->restarts();
      s["kinetic_damping_dissipation"] = eb.kinetic_damping_dissipation;
    }
    if (!model_.stages.empty()) s["stages_completed"] = s["stages"].size();
    double v_total = 0;
    for (const LoadRegion& r : model_.loads) v_total += mechanics::enclosed_volume(r.surface, xf.data());
    s["volume"] = v_total;
    for (std::size_t k = 0; per_load_columns() && k < model_.loads.size(); ++k) {
      const std::string& name = model_.loads[k].name;
      s["volume_" + name] = mechanics::enclosed_volume(model_.loads[k].surface, xf.data());
      s["gauge_pressure_" + name] = gauges_[k];
      if (model_.loads[k].compartment >= 0)
        s["deployed_volume_" + name] = sc_.gas.compartments[model_.loads[k].compartment].deployed_volume;
    }
    if (contact_) {
      s["contact_stiffness"] = contact_params_.stiffness;
      s["contact_thickness"] = contact_params_.thickness;
      // over every step: max (h* - |d|) / h* of the active pairs, and the smallest gap / h*
      s["contact_max_penetration"] = max_penetration_;
      s["contact_min_gap_over_thickness"] = 1 - max_penetration_;
      // The cost: the force evaluations (the velocity filter's own time is beside it) and
      // the broad-phase rebuilds of the Verlet list.
      s["contact_wall_time_s"] = contact_seconds_;
      s["contact_broad_phase_rebuilds"] = contact_->broad_phase_rebuilds();
      s["contact_stored_candidates_max"] = contact_stored_max_;
      if (contact_params_.separation > 0) {
        s["contact_filter_separation"] = contact_params_.separation;
        s["contact_filter_steps_acting"] = filter_totals_.steps_acting;
        s["contact_filter_flagged_pairs"] = filter_totals_.flagged_pairs;
        s["contact_filter_impulses"] = filter_totals_.impulses;
        s["contact_filter_unresolved_pairs"] = filter_totals_.unresolved;
        s["contact_filter_unresolved_receding"] = filter_totals_.unresolved_receding;
        s["contact_filter_impact_zones"] = filter_totals_.impact_zones;
        s["contact_filter_zone_nodes"] = filter_totals_.zone_nodes;
        s["contact_filter_frozen_nodes"] = filter_totals_.frozen_nodes;
        s["contact_filter_candidate_rebuilds"] = filter_totals_.rebuilds;
        s["contact_filter_kinetic_change"] = filter_totals_.kinetic_change;
        s["contact_filter_wall_time_s"] = filter_totals_.seconds;
      }
    }
    if (!model_.cables.empty()) {
      // at the final state, and the largest axial force of the history rows
      const std::vector<double> t = model_.cables.max_tension_per_cable(xf.data());
      s["cable_strain_energy"] = model_.cables.strain_energy(xf.data());
      s["cable_max_tension_over_run"] = cable_max_tension_;
      double t_max = 0;
      for (std::size_t k = 0; k < t.size(); ++k) {
        s["cable_max_tension_" + model_.cable_info[k].name] = t[k];
        t_max = std::max(t_max, t[k]);
      }
      s["cable_max_tension"] = t_max;
    }
    if (gas_) gas_->add_summary(s);
    solver_.add_final_summary(s);
    for (const auto& p : probes_)
      for (int c = 0; c < 3; ++c)
        s["displacement_" + p.first + "_" + std::string(1, char('x' + c))] = xf[3 * p.second + c] - model_.mesh.positions[p.second][c];
    if (sc_.output.dxf && root_ && !dxf_layers_.empty()) {
      geometry::write_dxf((fs::path(dir_) / "states.dxf").string(),
                          geometry::triangles_to_user(model_.mesh.triangles, model_.numbering), dxf_layers_);
      s["dxf_layers"] = dxf_layers_.size();
    }
    // An annotation (e.g. the exact Hencky deflection) that fails must not lose the run it annotates.
    if (options_.annotate && result.complete) try {
        options_.annotate(s, model_);
      } catch (const std::exception& e) {
        s["annotation_error"] = e.what();
      }
    if (root_) write_json_atomically((fs::path(dir_) / "summary.json").string(), s);
    // Only an interrupted run is continued; any other end leaves no checkpoint to resume.
    if (options_.checkpoints && root_ && status_ != "interrupted") {
      std::error_code ec;
      fs::remove(checkpoint_file(dir_), ec);
    }
    result.summary = s;
    result.final_positions = final_positions_;
    if (!options_.quiet && root_)
      std::cerr << progress_label(solver_.name()) << " " << status_ << " after " << solver_.steps_taken() << " steps in "
                << format_seconds(wall) << (message_.empty() ? "" : ": " + message_) << "\n";
    return result;
  }

  using clock = std::chrono::steady_clock;
  const Model& model_;
  const Scene& sc_;
  SolverAdapter& solver_;
  std::string dir_;
  const RunOptions& options_;
  const bool root_;

  const SolverAdapter::Observer observer_ = [this](const mechanics::StepView& v) { observe(v); };  // made once
  std::unique_ptr<GasCoupling> gas_;
  HingeSet hinges_;
  std::unique_ptr<contact::ContactModel> contact_;
  contact::ContactParams contact_params_;
  // The continuous-collision filter over the run.
  struct FilterTotals {
    long steps_acting = 0, flagged_pairs = 0, impulses = 0, unresolved = 0, unresolved_receding = 0, impact_zones = 0, zone_nodes = 0, frozen_nodes = 0, rebuilds = 0;
    double kinetic_change = 0, seconds = 0;
    void add(const contact::FilterStats& f) {
      steps_acting += f.flagged_pairs > 0;
      flagged_pairs += f.flagged_pairs;
      impulses += f.impulses;
      unresolved += f.unresolved_pairs;
      unresolved_receding += f.unresolved_receding;
      impact_zones += f.impact_zones;
      zone_nodes += f.zone_nodes;
      frozen_nodes += f.frozen_nodes;
      rebuilds += f.candidates_rebuilt;
      kinetic_change += f.kinetic_change;
      seconds += f.seconds;
    }
  } filter_totals_;
  std::optional<mechanics::SteadyRule> steady_;
  std::optional<mechanics::KineticDamping> kinetic_;
  // The staged protocol (Model::stages).
  std::size_t stage_ = 0;        // the current stage (#stages: all done)
  long stage_steps_ = 0;         // steps taken in it
  long ramp_steps_ = 0, hold_steps_ = 0, window_steps_ = 1;  // StageSteps of the current stage
  double stage_start_time_ = 0;
  long stage_restarts0_ = 0;
  bool stages_over_ = false, stage_forces_changed_ = false;
  geometry::Vec3 watched_reference_ = geometry::Vec3::Zero(), watched_start_ = geometry::Vec3::Zero(),
                 watched_previous_ = geometry::Vec3::Zero();
  std::vector<double> nodal_from_, nodal_to_, body_base_, dead_load_;  // #nodes*3 [N]
  std::vector<double> gauges_, volumes_;                 // per load [Pa], [m^3]
  std::vector<char> body_active_;                        // per body force: on at the last step
  const std::vector<int>* tip_ = nullptr;                // end-rim nodes (tubes)
  std::vector<std::pair<std::string, int>> probes_;      // single-node groups (the disc's centre)
  long n_steps_ = 0, output_every_ = 1, history_every_ = 1;

  nlohmann::json summary_;
  std::ofstream hist_;
  std::unique_ptr<geometry::PvdSeries> pvd_;
  std::vector<std::pair<std::string, std::vector<geometry::Vec3>>> dxf_layers_;
  int states_ = 0;
  std::string status_ = "finished", message_;
  double residual_ = std::nan("");
  double max_penetration_ = 0;
  double contact_seconds_ = 0;         // contact forces over the run (broad + narrow phase) [s]
  std::size_t contact_stored_max_ = 0;  // largest stored candidate list (point-triangle + edge-edge)
  double cable_max_tension_ = 0;  // [N] over the history rows
  double energy_floor_ = 0;  // [J] Model::energy_floor(), the balance error's smallest scale
  double last_observed_time_ = 0;
  std::vector<double> final_positions_;
  KeptState kept_;
  const clock::time_point wall0_ = clock::now();
  double wall_before_ = 0;               // [s] of the earlier parts of a resumed run
  clock::time_point last_checkpoint_ = wall0_;
  double checkpoint_seconds_ = 0;        // [s] writing checkpoints
  clock::time_point last_progress_ = wall0_;
};

}  // namespace

RunResult run(const Model& model, SolverAdapter& solver, const std::string& dir, const RunOptions& options) {
  return RunLoop(model, solver, dir, options).run();
}

RunResult run_solver(const Model& model, const std::string& solver, const std::string& dir, const RunOptions& options) {
  const std::unique_ptr<SolverAdapter> adapter = make_adapter(model, solver);
  return run(model, *adapter, dir, options);
}

}  // namespace inflate_app
