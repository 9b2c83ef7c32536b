#include "apps/gas_driver.hpp"
#include "process/run.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

void check_gas_work(const GasScene& sc, const WorkLimits& limits) {
  const double rows = std::max(1.0, std::round(sc.end / sc.output_interval));
  std::ostringstream how;
  how << std::setprecision(4) << "time.end " << sc.end << " s / output.interval " << sc.output_interval << " s";
  check_steps(rows, sc.file, "output.interval", how.str(), limits, false, "output rows");
  // The trajectory keeps every row: 2 doubles per compartment and the time, with vector overhead.
  const double bytes = rows * (16.0 * sc.network.compartments.size() + 64);
  const double memory = WorkLimits::memory_bytes();
  if (!limits.allow_large && bytes > memory) {
    std::ostringstream m;
    m << std::setprecision(3) << rows << " output rows need ~" << bytes / 1e9 << " GB, more than this machine's "
      << memory / 1e9 << " GB; raise it, or pass --allow-large to try anyway";
    throw SceneError(sc.file, "output.interval", m.str());
  }
  if (sc.integrator.fixed_step > 0) {
    std::ostringstream f;
    f << std::setprecision(4) << "time.end " << sc.end << " s / integrator.fixed_step " << sc.integrator.fixed_step << " s";
    check_steps(step_count(sc.end, sc.integrator.fixed_step), sc.file, "integrator.fixed_step", f.str(), limits);
  }
}

GasRunResult run_gas(const GasScene& sc, const std::string& dir_name, bool quiet, const WorkLimits& limits) {
  check_gas_work(sc, limits);
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  // A reused DIR: a pressures.png of an earlier run must not pass for this run's if the plot fails.
  std::error_code ec;
  fs::remove(dir / "pressures.png", ec);
  gas::GasModel model(sc.network);
  std::vector<double> times;
  const long n = static_cast<long>(std::max(1.0, std::round(sc.end / sc.output_interval)));  // bounded above
  for (long i = 0; i <= n; ++i) times.push_back(sc.end * double(i) / double(n));
  GasRunResult res;
  res.trajectory = gas::integrate(model, sc.integrator, times);
  const gas::Trajectory& tr = res.trajectory;
  res.complete = tr.complete;

  const auto& comps = sc.network.compartments;
  std::ofstream csv(dir / "gas.csv");
  csv << "time";
  for (const auto& c : comps) csv << ",P_" << c.name << ",T_" << c.name << ",m_" << c.name << ",V_" << c.name << ",Vdot_" << c.name;
  for (const auto& k : sc.network.connections)
    csv << ",mdot_" << comps[k.a].name << "_" << comps[k.b].name << ",area_" << comps[k.a].name << "_" << comps[k.b].name;
  if (sc.network.supply.kind != gas::SupplySpec::Kind::none) csv << ",mdot_supply";
  for (const auto& v : sc.network.vents) csv << ",mdot_vent_" << comps[v.from].name;
  csv << "\n" << std::setprecision(12);
  gas::GasState last;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    const gas::GasState s = model.evaluate(tr.t[i], tr.y[i].data());
    csv << tr.t[i];
    for (std::size_t j = 0; j < comps.size(); ++j)
      csv << "," << s.P[j] << "," << s.T[j] << "," << s.m[j] << "," << s.V[j] << "," << s.Vdot[j];
    for (std::size_t k = 0; k < s.connection_flow.size(); ++k) csv << "," << s.connection_flow[k] << "," << s.connection_area[k];
    if (sc.network.supply.kind != gas::SupplySpec::Kind::none) csv << "," << s.supply_flow;
    for (double f : s.vent_flow) csv << "," << f;
    csv << "\n";
    last = s;
  }
  csv.close();

  nlohmann::json j;
  j["scene"] = sc.file;
  j["name"] = sc.name;
  j["integrator"] = sc.integrator.name;
  j["rtol"] = sc.integrator.rtol;
  j["atol"] = sc.integrator.atol;
  j["fixed_step"] = sc.integrator.fixed_step;
  j["complete"] = tr.complete;
  if (!tr.complete) j["message"] = tr.failure;
  j["time_reached"] = tr.t.back();
  j["ambient_pressure"] = sc.network.ambient_pressure;
  j["rhs_evaluations"] = tr.counters.rhs;
  j["jacobian_evaluations"] = tr.counters.jacobian;
  j["steps"] = tr.counters.steps;
  j["wall_time_s"] = tr.wall_time_s;
  j["compartments"] = nlohmann::json::array();
  for (std::size_t c = 0; c < comps.size(); ++c) {
    j["compartments"].push_back(comps[c].name);
    j["final_pressure_" + comps[c].name] = last.P[c];
    j["final_gauge_pressure_" + comps[c].name] = last.P[c] - sc.network.ambient_pressure;
    j["final_temperature_" + comps[c].name] = last.T[c];
    j["final_mass_" + comps[c].name] = last.m[c];
    j["final_volume_" + comps[c].name] = last.V[c];
  }
  j["events"] = nlohmann::json::array();
  for (const auto& e : tr.events) {
    j["events"].push_back({{"name", e.name}, {"time", e.time}});
    std::string key = e.name;
    for (char& ch : key)
      if (ch == ' ' || ch == '-') ch = '_';
    if (!j.contains("time_" + key)) j["time_" + key] = e.time;
  }
  std::ofstream(dir / "summary.json") << std::setw(2) << j << "\n";
  res.summary = j;

  // The plot by argv (process/run.hpp): DIR is one argument, never shell text.
  process::Options plot;
  plot.environment = {"MPLBACKEND=Agg"};
  plot.stderr_path = "/dev/null";
  if (process::run({INFLATE_PYTHON, std::string(INFLATE_SOURCE_DIR) + "/apps/plots/gas_pressures.py", (dir / "gas.csv").string(),
                    (dir / "summary.json").string(), (dir / "pressures.png").string()},
                   plot) != 0 &&
      !quiet)
    std::cerr << "[inflate gas] pressures.png was not drawn\n";
  if (!quiet) {
    std::cerr << "[inflate gas] " << sc.integrator.name << ": " << (tr.complete ? "finished" : "FAILED") << " at t = "
              << tr.t.back() << " s, " << tr.counters.steps << " steps, " << tr.counters.rhs << " RHS and "
              << tr.counters.jacobian << " Jacobian evaluations, " << tr.wall_time_s << " s\n";
    for (const auto& e : tr.events) std::cerr << "[inflate gas] event: " << e.name << " at t = " << e.time << " s\n";
    if (!tr.complete) std::cerr << "[inflate gas] " << tr.failure << "\n";
  }
  return res;
}

}  // namespace inflate_app
