#include "apps/fem_run.hpp"

#include "apps/gas_coupling.hpp"

#include "contact/contact_model.hpp"
#include "contact/params.hpp"

#include "fem_reference/explicit_solver.hpp"
#include "fem_reference/membrane_fe.hpp"
#include "fem_reference/pressure_load.hpp"
#include "geometry/vtu_writer.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

namespace {

// The FE step: the scene's dt, or dt_safety x the FE element eigenvalue bound.
double fem_dt(const PreparedRun& run, double bound) {
  return run.scene.time.dt > 0 ? run.scene.time.dt : run.scene.time.dt_safety * bound;
}

void write_state(const fs::path& file, const PreparedRun& run, const fem_reference::MembraneFE& fe,
                 const std::vector<double>& x, const std::vector<double>& v) {
  const int n = run.mesh.num_nodes();
  std::vector<geometry::Vec3> pos(n);
  geometry::VtuField disp{"displacement", 3, {}}, vel{"velocity", 3, {}};
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      pos[i][c] = x[3 * i + c];
      disp.values.push_back(x[3 * i + c] - run.mesh.positions[i][c]);
      vel.values.push_back(v[3 * i + c]);
    }
  geometry::VtuField stress{"stress", 9, {}}, principal{"principal_stress", 2, {}}, wrinkle{"wrinkle_state", 1, {}};
  for (int e = 0; e < fe.num_cells(); ++e) {
    int state = 0;
    const std::array<double, 3> S = fe.element_stress(x.data(), e, &state);
    const auto fr = fe.element_frame(e);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        stress.values.push_back(S[0] * fr[0][i] * fr[0][j] + S[1] * fr[1][i] * fr[1][j] +
                                S[2] * (fr[0][i] * fr[1][j] + fr[1][i] * fr[0][j]));
    const double m = 0.5 * (S[0] + S[1]), r = std::hypot(0.5 * (S[0] - S[1]), S[2]);
    principal.values.push_back(m + r);
    principal.values.push_back(m - r);
    wrinkle.values.push_back(state);
  }
  geometry::write_vtu(file.string(), pos, run.mesh.triangles, {disp, vel}, {stress, principal, wrinkle});
}


}  // namespace

void check_fem_scene(const PreparedRun& run) {
  const Scene& sc = run.scene;
  if (sc.membrane.strain != springmass::StrainMeasure::green)
    throw SceneError(sc.file, "membrane.strain", "--solver fem is the StVK (Green strain) membrane: use \"green\"");
  const fem_reference::MembraneFE fe(run.mesh, sc.membrane.material, sc.membrane.wrinkling);
  fem_time_step(run, fe.stable_time_step());
}

double fem_time_step(const PreparedRun& run, double bound) {
  const Scene& sc = run.scene;
  const double dt = fem_dt(run, bound);
  if (dt > bound && !sc.time.allow_unstable_dt) {
    std::ostringstream m;
    m << std::setprecision(4) << dt << " s exceeds the FE stable bound " << bound
      << " s (element eigenvalue bound with the row-sum mass); lower it or set time.allow_unstable_dt to true";
    throw SceneError(sc.file, "time.dt", m.str());
  }
  return dt;
}

FemRunResult run_fem(const PreparedRun& run, const std::string& dir_name, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  const Scene& sc = run.scene;
  const fs::path dir(dir_name);
  fs::create_directories(dir / "states");
  const auto wall0 = clock::now();
  const fem_reference::MembraneFE fe(run.mesh, sc.membrane.material, sc.membrane.wrinkling);
  // One load per gas compartment (coupled through GasCoupling), or the prescribed pressure.
  std::vector<fem_reference::PressureLoad> loads;
  if (sc.has_gas)
    for (std::size_t j = 0; j < run.compartment_triangles.size(); ++j)
      loads.emplace_back(run.compartment_triangles[j], run.compartment_lids[j]);
  else
    loads.emplace_back(run.pressure_triangles, run.pressure_lids);
  const fem_reference::PressureLoad& load = loads.front();
  std::unique_ptr<GasCoupling> gas_coupling;
  if (sc.has_gas) gas_coupling = std::make_unique<GasCoupling>(sc.gas, sc.integrator);
  std::vector<double> volumes(loads.size());
  std::string message;
  const double dt = fem_dt(run, fe.stable_time_step());
  const int n = run.mesh.num_nodes();
  std::vector<double> X(3 * n), x0(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      X[3 * i + c] = run.mesh.positions[i][c];
      x0[3 * i + c] = run.initial_positions[i][c];
    }
  fem_reference::ExplicitSolver ex(fe, x0, dt, sc.damping_alpha);
  for (const PointMassSpec& pm : sc.point_masses) {
    const auto& nodes = run.mesh.node_groups.at(pm.group);
    for (int node : nodes) ex.add_node_mass(node, pm.mass / static_cast<double>(nodes.size()));
  }
  for (const FixedSpec& f : sc.fixed)
    for (int node : run.mesh.node_groups.at(f.group))
      for (int c = 0; c < 3; ++c)
        if (f.components[c]) ex.fix_dof(node, c);
  for (const auto& l : loads) ex.add_pressure(&l, 0.0);
  // Self-contact: the same module and parameters as springmass; the penalty is capped by the FE
  // stability bound 0.25 m_min / dt^2 (row-sum masses) with the factor prepare_run uses.
  std::unique_ptr<contact::ContactModel> contact_model;
  if (sc.has_contact) {
    contact::ContactParams cp = sc.contact;
    std::vector<double> cm = fe.lumped_masses();
    for (const FixedSpec& f : sc.fixed)
      if (f.components[0] && f.components[1] && f.components[2])
        for (int node : run.mesh.node_groups.at(f.group)) cm[node] = std::numeric_limits<double>::infinity();
    const double k_fe = contact::stable_stiffness(fe.lumped_masses(), dt) * (cp.damping_ratio <= 0.5 ? 1.0 : 0.5);
    cp.stiffness = std::min(cp.stiffness, k_fe);
    contact_model = std::make_unique<contact::ContactModel>(run.mesh, cp);
    contact_model->set_masses(cm);
  }
  // Hinges (physics.md §4), as in the spring-mass run: measured, or driven by the downstream
  // compartment's pressure; the link couples weighted by the row-sum masses with the point masses.
  std::vector<double> node_masses = fe.lumped_masses();
  for (const PointMassSpec& pm : sc.point_masses) {
    const auto& nodes = run.mesh.node_groups.at(pm.group);
    for (int node : nodes) node_masses[node] += pm.mass / static_cast<double>(nodes.size());
  }
  HingeSet hinges = build_hinges(run, x0.data(), node_masses);
  if (contact_model || !hinges.empty()) {
    contact::ContactModel* c = contact_model.get();
    const GasCoupling* gas = gas_coupling.get();
    ex.set_extra_forces([c, &hinges, gas](const double* x, const double* v, double* f) {
      if (c) c->add_forces(x, v, f);
      hinges.add_forces(x, gas, f);
    });
  }
  const std::vector<std::pair<std::string, int>> probes = probe_nodes(run.mesh);
  nlohmann::json summary = summary_start(run, "fem");
  summary["dt"] = dt;
  summary["dt_stable_bound"] = fe.stable_time_step();
  write_json_atomically(dir / "summary.json", summary);

  std::ofstream hist(dir / "history.csv");
  hist << "time,step,kinetic_energy,strain_energy,gauge_pressure,volume,max_displacement";
  if (gas_coupling)
    for (const auto& c : sc.gas.compartments) hist << ",p_gauge_" << c.name << ",V_" << c.name;
  hinges.write_header(hist);
  if (run.mesh.node_groups.count("end_rim")) hist << ",tip_x,tip_y,tip_z,tip_speed,tip_acceleration";
  for (const auto& p : probes) hist << ",u_" << p.first << "_x,u_" << p.first << "_y,u_" << p.first << "_z";
  hist << "\n" << std::setprecision(10);
  geometry::PvdSeries pvd((dir / "series.pvd").string());
  const long n_steps = static_cast<long>(std::ceil(sc.time.end / dt - 1e-9));
  const long output_every = std::max(1L, std::lround(sc.output.interval / dt));
  const long history_every = std::max(1L, std::lround(sc.output.history_interval / dt));
  if (!options.quiet)
    std::cerr << "[inflate run --solver fem] " << sc.name << ": " << n << " nodes, " << run.mesh.num_triangles()
              << " triangles, dt = " << dt << " s (FE stable bound " << fe.stable_time_step() << " s), up to "
              << n_steps << " steps to t = " << sc.time.end << " s\n";
  const std::vector<double>& m = fe.lumped_masses();
  std::string status = "finished";
  int states = 0, steady_checks = 0;
  auto last_progress = wall0;
  for (long s = 0; s <= n_steps; ++s) {
    const double t = ex.time();
    const double ramp = sc.pressure.ramp_time > 0 ? std::min(1.0, t / sc.pressure.ramp_time) : 1.0;
    double p = sc.pressure.gauge * ramp;
    if (gas_coupling) {
      for (std::size_t j = 0; j < loads.size(); ++j) volumes[j] = loads[j].volume(ex.positions().data());
      try {
        gas_coupling->advance(t, dt, s == 0, volumes);
      } catch (const gas::IntegrationFailure& e) {
        status = "diverged";
        message = std::string("gas model: ") + e.what();
        break;
      }
      for (std::size_t j = 0; j < loads.size(); ++j) ex.set_gauge_pressure(static_cast<int>(j), gas_coupling->gauge_pressure(j));
      p = gas_coupling->gauge_pressure(0);
    } else {
      ex.set_gauge_pressure(0, p);
    }
    const std::vector<double>& x = ex.positions();
    const std::vector<double>& v = ex.half_step_velocity();  // v_{n-1/2}
    const bool last = s == n_steps;
    double umax = 0;
    if (s % history_every == 0 || s % output_every == 0 || s % 64 == 0 || last) {
      for (int i = 0; i < n; ++i) {
        double u2 = 0;
        for (int c = 0; c < 3; ++c) u2 += (x[3 * i + c] - X[3 * i + c]) * (x[3 * i + c] - X[3 * i + c]);
        umax = std::max(umax, std::sqrt(u2));
      }
      if (!std::isfinite(umax) || ex.non_finite()) {
        status = "diverged";
        break;
      }
    }
    if (s % history_every == 0 || last) {
      double kin = 0;
      for (int i = 0; i < 3 * n; ++i) kin += 0.5 * m[i / 3] * v[i] * v[i];
      hist << t << "," << s << "," << kin << "," << fe.strain_energy(x.data()) << "," << p << "," << load.volume(x.data())
           << "," << umax;
      if (gas_coupling)
        for (std::size_t j = 0; j < loads.size(); ++j)
          hist << "," << gas_coupling->gauge_pressure(static_cast<int>(j)) << "," << loads[j].volume(x.data());
      hinges.write_columns(hist, x.data());
      // only v_{n-1/2} is at hand: the tip speed from it, the acceleration not available (NaN)
      write_tip_columns(hist, run.mesh, x.data(), v.data(), v.data(), std::nan(""));
      for (const auto& pr : probes)
        for (int c = 0; c < 3; ++c) hist << "," << x[3 * pr.second + c] - run.mesh.positions[pr.second][c];
      hist << "\n";
    }
    const bool steady_now = [&] {
      if (!(sc.time.steady_tolerance > 0) || s == 0 || s % 64 != 0 || ramp < 1) return false;
      steady_checks = ex.max_speed() * 2.0 / sc.damping_alpha < sc.time.steady_tolerance * umax ? steady_checks + 1 : 0;
      return steady_checks >= 3;
    }();
    if (sc.output.vtu && (s % output_every == 0 || last || steady_now)) {
      char name[64];
      std::snprintf(name, sizeof name, "states/state_%04d.vtu", states++);
      write_state(dir / name, run, fe, x, v);
      pvd.add(t, name);
      pvd.write();
    }
    if (steady_now) {
      status = "steady";
      break;
    }
    if (last) break;
    ex.step();
    if (!options.quiet && std::chrono::duration<double>(clock::now() - last_progress).count() > 0.5) {
      last_progress = clock::now();
      std::cerr << "[inflate run --solver fem] t = " << ex.time() << " / " << sc.time.end << " s, step " << s + 1
                << " / " << n_steps << "\n";
    }
  }
  hist.flush();
  FemRunResult res;
  res.status = status;
  res.complete = status != "diverged";
  res.final_positions = ex.positions();
  summary["complete"] = res.complete;
  summary["status"] = status;
  if (!res.complete)
    summary["message"] = "diverged at t = " + std::to_string(ex.time()) + " s: " + (message.empty() ? "non-finite state" : message);
  if (gas_coupling) {
    gas_coupling->add_summary(summary);
    for (std::size_t j = 0; j < loads.size(); ++j) {
      summary["gauge_pressure_" + sc.gas.compartments[j].name] = gas_coupling->gauge_pressure(static_cast<int>(j));
      summary["volume_" + sc.gas.compartments[j].name] = loads[j].volume(res.final_positions.data());
    }
  }
  summary["steps"] = ex.steps_taken();
  summary["time_reached"] = ex.time();
  summary["wall_time_s"] = std::chrono::duration<double>(clock::now() - wall0).count();
  summary["states_written"] = states;
  summary["strain_energy"] = fe.strain_energy(res.final_positions.data());
  summary["volume"] = load.volume(res.final_positions.data());
  for (const auto& p : probes)
    for (int c = 0; c < 3; ++c)
      summary["displacement_" + p.first + "_" + std::string(1, char('x' + c))] =
          res.final_positions[3 * p.second + c] - run.mesh.positions[p.second][c];
  write_json_atomically(dir / "summary.json", summary);
  res.summary = summary;
  if (!options.quiet)
    std::cerr << "[inflate run --solver fem] " << status << " after " << ex.steps_taken() << " steps\n";
  return res;
}

}  // namespace inflate_app
