#include "apps/fem_mpi_run.hpp"

#include "apps/fem_run.hpp"

#include "fem_reference/distributed_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace inflate_app {

namespace fs = std::filesystem;

void check_fem_mpi_scene(const PreparedRun& run) {
  const Scene& sc = run.scene;
  if (sc.has_gas) throw SceneError(sc.file, "gas", "the distributed FE run takes a prescribed pressure only");
  if (sc.has_contact) throw SceneError(sc.file, "contact", "the distributed FE run has no self-contact");
  if (!run.pressure_lids.empty()) throw SceneError(sc.file, "mesh.closures", "the distributed FE run has no lids");
  for (const HingeSpec& h : sc.hinges)
    if (h.drive) throw SceneError(sc.file, "drives.hinges", "inflate_fem_mpi applies no hinge moments (set drive to false, or use inflate run --solver fem)");
  if (sc.membrane.strain != springmass::StrainMeasure::green)
    throw SceneError(sc.file, "membrane.strain", "the FE model is the StVK (Green strain) membrane: use \"green\"");
}

FemMpiRunResult run_fem_mpi(const PreparedRun& run, const std::string& dir_name, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  const Scene& sc = run.scene;
  const fs::path dir(dir_name);
  const auto wall0 = clock::now();
  const int n = run.mesh.num_nodes();
  std::vector<double> x0(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) x0[3 * i + c] = run.initial_positions[i][c];
  // The bound needs the model, the step needs the bound: a provisional step, set before stepping.
  const double dt_scene = sc.time.dt;
  auto ex = std::make_unique<fem_reference::DistributedExplicitSolver>(
      run.mesh, sc.membrane.material, sc.membrane.wrinkling, x0, dt_scene > 0 ? dt_scene : 1.0, sc.damping_alpha);
  const double bound = ex->stable_time_step();
  const double dt = fem_time_step(run, bound);  // the rule and the check of --solver fem
  ex->set_dt(dt);
  const double setup_time = std::chrono::duration<double>(clock::now() - wall0).count();
  for (const PointMassSpec& pm : sc.point_masses) {
    const auto& nodes = run.mesh.node_groups.at(pm.group);
    for (int node : nodes) ex->add_node_mass(node, pm.mass / static_cast<double>(nodes.size()));
  }
  for (const FixedSpec& f : sc.fixed)
    for (int node : run.mesh.node_groups.at(f.group))
      for (int c = 0; c < 3; ++c)
        if (f.components[c]) ex->fix_dof(node, c);
  ex->add_pressure(run.pressure_triangles, 0.0);

  const bool root = ex->rank() == 0;
  if (root) fs::create_directories(dir / "states");
  const std::vector<int> cells = ex->cells_per_rank();
  nlohmann::json summary = summary_start(run, "fem_mpi");
  summary["dt"] = dt;
  summary["dt_stable_bound"] = bound;
  summary["ranks"] = ex->n_ranks();
  summary["cells_per_rank"] = cells;
  summary["min_rank_cell_fraction"] =
      static_cast<double>(*std::min_element(cells.begin(), cells.end())) / run.mesh.num_triangles();
  if (root) write_json_atomically((dir / "summary.json").string(), summary);
  std::ofstream hist;
  if (root) {
    hist.open(dir / "history.csv");
    hist << "time,step,kinetic_energy,strain_energy,gauge_pressure,volume,max_displacement\n" << std::setprecision(10);
  }
  const long n_steps = static_cast<long>(std::ceil(sc.time.end / dt - 1e-9));
  const long output_every = std::max(1L, std::lround(sc.output.interval / dt));
  const long history_every = std::max(1L, std::lround(sc.output.history_interval / dt));
  if (root && !options.quiet)
    std::cerr << "[inflate_fem_mpi] " << sc.name << ": " << n << " nodes, " << run.mesh.num_triangles() << " triangles on "
              << ex->n_ranks() << " ranks, dt = " << dt << " s (FE stable bound " << bound << " s), up to " << n_steps
              << " steps to t = " << sc.time.end << " s\n";
  std::string status = "finished";
  int states = 0, steady_checks = 0;
  double step_time = 0;
  auto last_progress = wall0;
  for (long s = 0; s <= n_steps; ++s) {
    const double t = ex->time();
    const double ramp = sc.pressure.ramp_time > 0 ? std::min(1.0, t / sc.pressure.ramp_time) : 1.0;
    const double p = sc.pressure.gauge * ramp;
    ex->set_gauge_pressure(0, p);
    const bool last = s == n_steps;
    double umax = 0;
    if (s % history_every == 0 || s % output_every == 0 || s % 64 == 0 || last) {
      umax = ex->max_displacement();
      if (!std::isfinite(umax) || ex->non_finite()) {
        status = "diverged";
        break;
      }
    }
    if (s % history_every == 0 || last) {
      const double kin = ex->kinetic_energy(), strain = ex->strain_energy(), vol = ex->volume(0);
      if (root) hist << t << "," << s << "," << kin << "," << strain << "," << p << "," << vol << "," << umax << "\n";
    }
    const bool steady_now = [&] {
      if (!(sc.time.steady_tolerance > 0) || s == 0 || s % 64 != 0 || ramp < 1) return false;
      steady_checks = ex->max_speed() * 2.0 / sc.damping_alpha < sc.time.steady_tolerance * umax ? steady_checks + 1 : 0;
      return steady_checks >= 3;
    }();
    if (sc.output.vtu && (s % output_every == 0 || last || steady_now)) {
      ex->write_state(dir.string());
      ++states;
    }
    if (steady_now) {
      status = "steady";
      break;
    }
    if (last) break;
    const auto t0 = clock::now();
    ex->step();
    step_time += std::chrono::duration<double>(clock::now() - t0).count();
    if (root && !options.quiet && std::chrono::duration<double>(clock::now() - last_progress).count() > 0.5) {
      last_progress = clock::now();
      std::cerr << "[inflate_fem_mpi] t = " << ex->time() << " / " << sc.time.end << " s, step " << s + 1 << " / "
                << n_steps << "\n";
    }
  }
  const std::vector<double> x = ex->positions();
  FemMpiRunResult res;
  res.status = status;
  res.complete = status != "diverged";
  summary["complete"] = res.complete;
  summary["status"] = status;
  if (!res.complete) summary["message"] = "diverged at t = " + std::to_string(ex->time()) + " s: non-finite state";
  summary["steps"] = ex->steps_taken();
  summary["time_reached"] = ex->time();
  summary["setup_wall_time_s"] = setup_time;
  summary["step_wall_time_s"] = step_time;  // rank 0's time inside step() (force assembly, exchange, update)
  summary["steps_per_s"] = step_time > 0 ? ex->steps_taken() / step_time : 0.0;
  const std::array<double, 3> split = ex->step_timings();
  summary["step_force_loop_wall_time_s"] = split[0];  // max over ranks
  summary["step_exchange_wall_time_s"] = split[1];    // max over ranks (includes waiting)
  summary["step_force_loop_cpu_time_s"] = split[2];   // max over ranks
  summary["wall_time_s"] = std::chrono::duration<double>(clock::now() - wall0).count();
  summary["states_written"] = states;
  summary["strain_energy"] = ex->strain_energy();
  summary["volume"] = ex->volume(0);
  for (const auto& pr : probe_nodes(run.mesh))
    for (int c = 0; c < 3; ++c)
      summary["displacement_" + pr.first + "_" + std::string(1, char('x' + c))] =
          x[3 * pr.second + c] - run.mesh.positions[pr.second][c];
  if (root) {
    std::ofstream pos(dir / "positions.csv");
    pos << "node,x,y,z\n" << std::setprecision(17);
    for (int i = 0; i < n; ++i) pos << i << "," << x[3 * i] << "," << x[3 * i + 1] << "," << x[3 * i + 2] << "\n";
    write_json_atomically((dir / "summary.json").string(), summary);
    if (!options.quiet) std::cerr << "[inflate_fem_mpi] " << status << " after " << ex->steps_taken() << " steps\n";
  }
  res.summary = summary;
  return res;
}

}  // namespace inflate_app
