// Case `fem_mpi` (issue #6 item 4): the FE reference's explicit solver on 2 MPI ranks
// (fem_reference::DistributedExplicitSolver on a fully distributed triangulation, run by the worker
// inflate_fem_mpi under mpirun) against the serial run of the same scene (`inflate run --solver
// fem`, fem_reference::ExplicitSolver): final positions node by node and the enclosed volume after a
// few thousand steps of a large-deflection inflation with the tension field, fixed rim and a centre
// point mass; plus the partition (every rank owns >= 30 % of the cells) and the parallel output.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "fem_reference/membrane_fe.hpp"
#include "verification/case.hpp"
#include "process/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <sstream>

#ifndef INFLATE_MPIEXEC
#define INFLATE_MPIEXEC "mpirun"
#endif
#ifndef INFLATE_FEM_MPI_WORKER
#define INFLATE_FEM_MPI_WORKER "inflate_fem_mpi"
#endif

namespace verification {

namespace {

// positions.csv of inflate_fem_mpi: node,x,y,z -> #nodes*3 [m].
std::vector<double> read_positions(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<double> x;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string field;
    std::getline(s, field, ',');
    for (int c = 0; c < 3; ++c) {
      std::getline(s, field, ',');
      x.push_back(std::stod(field));
    }
  }
  return x;
}

// $INFLATE_MPIEXEC / $INFLATE_FEM_MPI_WORKER override the configured paths.
std::string from_env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

struct MpiRun {
  int exit_code = -1;
  nlohmann::json summary;
  std::vector<double> x;
};

MpiRun run_worker(const CaseContext& ctx, int ranks, const std::string& scene, const std::string& dir) {
  // By argv (process/run.hpp), no shell.
  std::vector<std::string> argv = {from_env("INFLATE_MPIEXEC", INFLATE_MPIEXEC), "-np", std::to_string(ranks),
                                   "--allow-run-as-root", "--oversubscribe",
                                   from_env("INFLATE_FEM_MPI_WORKER", INFLATE_FEM_MPI_WORKER), scene, "-o", dir};
  process::Options opt;
  if (ctx.quiet) {
    argv.push_back("--quiet");
    opt.stdout_path = opt.stderr_path = dir + ".log";
  } else {
    std::cerr << " ";
    for (const std::string& a : argv) std::cerr << " " << a;
    std::cerr << "\n";
  }
  std::filesystem::create_directories(std::filesystem::path(dir).parent_path());
  MpiRun r;
  r.exit_code = process::run(argv, opt);
  if (r.exit_code == 0) {
    r.summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
    r.x = read_positions(dir + "/positions.csv");  // the user's numbering
  }
  return r;
}

}  // namespace

CaseResult fem_mpi_case(const CaseContext& ctx) {
  namespace ia = inflate_app;
  namespace fs = std::filesystem;
  CaseResult r;
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(ctx.case_dir + "/scene.json"));
  const long steps = ctx.full ? 5000 : 3000;
  if (ctx.full) scene["mesh"]["edge_length"] = 0.001;
  // A fixed step count: dt = 0.9 x the FE bound of this mesh, end = steps x dt, written into the
  // scene both runs read (JSON keeps every digit of dt).
  {
    const ia::Model probe = ia::assemble_model(ia::parse_scene(scene.dump(), ctx.id + "/scene.json"));
    const fem_reference::MembraneFE fe(probe.mesh, probe.membrane);
    const double dt = 0.9 * fe.stable_time_step();
    scene["time"]["dt"] = dt;
    scene["time"]["end"] = steps * dt;
    scene["output"]["interval"] = steps * dt / 4;
    scene["output"]["history_interval"] = steps * dt / 100;
  }
  const std::string scene_path = ctx.out_dir + "/scene.json";
  std::ofstream(scene_path) << scene.dump(2) << "\n";
  const ia::Model run = ia::assemble_model(ia::load_scene(scene_path));
  ia::RunOptions opt;
  opt.quiet = ctx.quiet;
  const ia::RunResult serial = ia::run_solver(run, "fem", ctx.out_dir + "/serial", opt);
  r.at_most("serial run complete (0 = yes)", serial.complete ? 0.0 : 1.0, 0.0);
  const MpiRun one = run_worker(ctx, 1, scene_path, ctx.out_dir + "/ranks_1");
  const MpiRun two = run_worker(ctx, 2, scene_path, ctx.out_dir + "/ranks_2");
  r.at_most("mpirun -np 1 inflate_fem_mpi exit code", one.exit_code, 0);
  r.at_most("mpirun -np 2 inflate_fem_mpi exit code", two.exit_code, 0);
  const int n = run.mesh.num_nodes();
  // the solvers' numbering -> the user's numbering of positions.csv
  const std::vector<double> xs = geometry::node_data_to_user(serial.final_positions, 3, run.numbering);
  const std::vector<geometry::Vec3> ref_user = geometry::positions_to_user(run.mesh.positions, run.numbering);
  double umax = 0;
  for (int i = 0; i < n; ++i) {
    double u2 = 0;
    for (int c = 0; c < 3; ++c) u2 += std::pow(xs[3 * i + c] - ref_user[i][c], 2);
    umax = std::max(umax, std::sqrt(u2));
  }
  const double radius = scene["mesh"]["radius"].get<double>();
  const double v_serial = serial.summary.value("volume", std::nan(""));
  // max_i |x_i - x_i(serial)| / max_i |u_i(serial)| (nan if the run did not finish)
  auto node_difference = [&](const MpiRun& m) {
    if (m.x.size() != xs.size()) return std::nan("");
    double d = 0;
    for (int i = 0; i < n; ++i) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += std::pow(m.x[3 * i + c] - xs[3 * i + c], 2);
      d = std::max(d, std::sqrt(d2));
    }
    return d / umax;
  };
  auto volume_difference = [&](const MpiRun& m) {
    return std::abs(m.summary.value("volume", std::nan("")) - v_serial) / std::abs(v_serial);
  };
  const double d1 = node_difference(one), d2 = node_difference(two);
  const double dv1 = volume_difference(one), dv2 = volume_difference(two);
  r.at_least("steps (a nontrivial run)", double(serial.summary.value("steps", 0L)), double(steps));
  r.at_least("max displacement / radius (large deflection)", umax / radius, 0.01);
  r.at_least("2-rank run: ranks", two.summary.value("ranks", 0), 2);
  r.at_least("2-rank run: smallest share of the cells owned by one rank", two.summary.value("min_rank_cell_fraction", 0.0), 0.3);
  r.at_most("1 rank vs serial: max node distance / max displacement", std::isnan(d1) ? 1.0 : d1, 1e-10);
  r.at_most("2 ranks vs serial: max node distance / max displacement", std::isnan(d2) ? 1.0 : d2, 1e-10);
  r.at_most("2 ranks vs serial: |volume difference| / volume", std::isnan(dv2) ? 1.0 : dv2, 1e-10);
  // The parallel output: one .vtu per rank and state, a .pvtu per state, the .pvd of them all.
  int pieces = 0, records = 0;
  const int states = two.summary.value("states_written", 0);
  for (int s = 0; s < states; ++s) {
    char name[64];
    std::snprintf(name, sizeof name, "state_%04d", s);
    const fs::path base = fs::path(ctx.out_dir) / "ranks_2" / "states";
    records += fs::exists(base / (std::string(name) + ".pvtu"));
    for (int k = 0; k < 2; ++k) pieces += fs::exists(base / (std::string(name) + "." + std::to_string(k) + ".vtu"));
  }
  int pvd_entries = 0;
  {
    std::ifstream pvd(ctx.out_dir + "/ranks_2/series.pvd");
    std::string line;
    while (std::getline(pvd, line)) pvd_entries += line.find(".pvtu") != std::string::npos;
  }
  r.at_least("2-rank run: states written", states, 5);
  r.at_most("2-rank run: states missing a .pvtu, a rank's .vtu or the .pvd entry", (states - records) + (2 * states - pieces) + (states - pvd_entries), 0);
  // The same fields as the serial solver's .vtu: the last state's cell data of the two pieces
  // against the serial one, order-free (sums over the cells of each component).
  auto cell_sums = [](const std::vector<std::string>& files, const std::string& field) {
    std::vector<double> sums;
    for (const std::string& f : files) {
      std::ifstream in(f);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const std::size_t cells = text.find("<CellData>");
      const std::size_t at = text.find("Name=\"" + field + "\"", cells);
      if (cells == std::string::npos || at == std::string::npos) return std::vector<double>{};
      const std::size_t nc = text.find("NumberOfComponents=\"", at) + 20;
      const int comps = std::stoi(text.substr(nc));
      std::istringstream values(text.substr(text.find('>', at) + 1, text.find("</DataArray>", at) - text.find('>', at) - 1));
      sums.resize(comps, 0.0);
      double v = 0;
      for (int k = 0; values >> v; k = (k + 1) % comps) sums[k] += v;
    }
    return sums;
  };
  char last[64];
  std::snprintf(last, sizeof last, "state_%04d", states - 1);
  const std::string two_dir = ctx.out_dir + "/ranks_2/states/" + last;
  double field_mismatch = 0;
  for (const char* field : {"strain", "stress", "principal_stress", "wrinkle_state"}) {
    const auto a = cell_sums({ctx.out_dir + "/serial/states/" + last + ".vtu"}, field);
    const auto b = cell_sums({two_dir + ".0.vtu", two_dir + ".1.vtu"}, field);
    if (a.empty() || a.size() != b.size()) {
      field_mismatch = 1;
      continue;
    }
    double scale = 0;
    for (double x : a) scale = std::max(scale, std::abs(x));
    for (std::size_t k = 0; k < a.size(); ++k) field_mismatch = std::max(field_mismatch, std::abs(a[k] - b[k]) / std::max(scale, 1e-300));
  }
  r.at_most("2-rank .vtu cell fields (strain, stress, principal_stress, wrinkle_state) vs serial: max |sum difference| / scale",
            field_mismatch, 1e-8);
  const double sps1 = one.summary.value("steps_per_s", std::nan("")), sps2 = two.summary.value("steps_per_s", std::nan(""));
  r.data = {{"triangles", run.mesh.num_triangles()},
            {"nodes", n},
            {"steps", steps},
            {"dt_s", run.scene.time.dt},
            {"max_displacement_m", umax},
            {"volume_serial_m3", v_serial},
            {"node_difference_1_rank", d1},
            {"node_difference_2_ranks", d2},
            {"node_difference_2_ranks_over_radius", d2 * umax / radius},
            {"volume_difference_1_rank", dv1},
            {"volume_difference_2_ranks", dv2},
            {"cells_per_rank", two.summary.value("cells_per_rank", nlohmann::json::array())},
            {"serial_wall_time_s", serial.summary.value("wall_time_s", std::nan(""))},
            {"ranks_1_steps_per_s", sps1},
            {"ranks_2_steps_per_s", sps2},
            {"speed_up_2_over_1", sps2 / sps1},
            {"ranks_1_wall_time_s", one.summary.value("wall_time_s", std::nan(""))},
            {"ranks_2_wall_time_s", two.summary.value("wall_time_s", std::nan(""))}};
  write_csv(ctx.out_dir + "/comparison.csv",
            {"ranks", "max_node_distance_over_max_displacement", "volume_relative_difference", "steps_per_s"},
            {{1, d1, dv1, sps1}, {2, d2, dv2, sps2}});
  if (!ctx.quiet)
    std::cerr << "  " << run.mesh.num_triangles() << " triangles, " << steps << " steps; vs serial: 1 rank " << d1 << ", 2 ranks "
              << d2 << " (max node distance / max displacement " << umax << " m), volume " << dv2 << "; steps/s "
              << sps1 << " (1 rank), " << sps2 << " (2 ranks)\n";
  return r;
}

INFLATE_REGISTER_CASE(fem_mpi,
                      "FE explicit solver on 2 MPI ranks (fully distributed triangulation) = the serial run to 1e-10",
                      fem_mpi_case)

}  // namespace verification
