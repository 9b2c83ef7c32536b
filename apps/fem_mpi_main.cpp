// inflate_fem_mpi: the distributed FE run (issue #6 item 4), the worker that runs under mpirun:
//   mpirun -np N inflate_fem_mpi SCENE -o DIR [--quiet] [--allow-large]
// (as root add --allow-run-as-root; --oversubscribe for more ranks than cores). Same scenes as
// `inflate run SCENE --solver fem` (pressure-driven; no gas, contact or lids), outputs described
// in apps/fem_mpi_run.hpp. Exit codes as inflate's: 0 success, 1 a failed run, 2 bad input.
// Without mpirun it runs on one rank (MPI singleton).

#include "apps/fem_mpi_run.hpp"
#include "apps/model.hpp"
#include "verification/exact/hencky_summary.hpp"
#include "fem_reference/distributed_solver.hpp"
#include "mechanics/parallel.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

int main(int argc, char** argv) {
  fem_reference::MpiSession mpi(argc, argv);
  const bool root = mpi.rank() == 0;
  CLI::App app{"inflate_fem_mpi: the FE reference's explicit solver on the ranks of mpirun (fully distributed triangulation)"};
  std::string scene_path, out_dir;
  bool quiet = false;
  inflate_app::WorkLimits limits;  // apps/guards.hpp, as `inflate run`
  app.add_option("scene", scene_path, "scene file (JSON), pressure-driven")->required();
  app.add_option("-o,--output", out_dir, "output directory")->required();
  app.add_flag("--quiet", quiet, "no progress on stderr");
  app.add_flag("--allow-large", limits.allow_large, "run a scene above the memory or step limits");
  int threads = 1;  // one per rank: the ranks are the parallelism
  app.add_option("--threads", threads, "threads per rank of the kernels (0 = every core; default 1)")->check(CLI::Range(0, 1024));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = root ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    return rc == 0 ? 0 : 2;
  }
  mechanics::set_threads(threads);
  try {
    // validated (model, solver, time step) before DIR exists
    const inflate_app::Model model = inflate_app::assemble_model(inflate_app::load_scene(scene_path), limits);
    const auto adapter = inflate_app::make_fem_mpi_adapter(model);
    inflate_app::check_output_dir(out_dir);  // on every rank: a rank that threw alone would leave the others waiting
    inflate_app::RunOptions opt;
    opt.quiet = quiet;
    opt.annotate = [quiet, root](nlohmann::json& summary, const inflate_app::Model& m) {
      verification::annotate_hencky(summary, m, quiet || !root);
    };
    const auto result = inflate_app::run(model, *adapter, out_dir, opt);
    if (root) {  // the final positions at 17 digits (case fem_mpi compares them node by node)
      std::ofstream pos(std::filesystem::path(out_dir) / "positions.csv");
      pos << "node,x,y,z\n" << std::setprecision(17);
      // in the user's numbering (the mesh as generated or read), like every file
      const std::vector<double> x = geometry::node_data_to_user(result.final_positions, 3, model.numbering);
      for (std::size_t i = 0; 3 * i < x.size(); ++i) pos << i << "," << x[3 * i] << "," << x[3 * i + 1] << "," << x[3 * i + 2] << "\n";
    }
    if (!result.complete) {
      if (root)
        std::cerr << "inflate_fem_mpi: " << result.summary.value("message", std::string("run failed"))
                  << "; outputs so far kept in " << out_dir << " (summary.json: complete = false)\n";
      return 1;
    }
  } catch (const inflate_app::SceneError& e) {
    if (root) std::cerr << "inflate_fem_mpi: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    if (root) std::cerr << "inflate_fem_mpi: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    if (root) std::cerr << "inflate_fem_mpi: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
