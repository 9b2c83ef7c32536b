// inflate: the command-line program (README "The program").
// Exit codes: 0 success, 1 a run that failed (diverged, criterion missed), 2 bad input, 3 a run
// stopped by SIGINT/SIGTERM after writing its checkpoint (`inflate run --resume DIR` continues it).

#include "apps/checkpoint.hpp"
#include "apps/gas_driver.hpp"
#include "apps/guards.hpp"
#include "apps/mesh_builder.hpp"
#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "mechanics/parallel.hpp"
#include "verification/case.hpp"
#include "verification/exact/hencky_summary.hpp"

#include <CLI/CLI.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

namespace {

// The kernels' threads (mechanics/parallel.hpp) wait between parallel loops by sleeping, not
// spinning, unless the user sets OMP_WAIT_POLICY: on this shared 2-core machine (other jobs on
// every core) libgomp's default spin (GOMP_SPINCOUNT 300000 iterations before sleeping) made a
// 2-thread step 10-40x slower than one thread (papers/benchmarks.md, issue #17).
// Why a restart: the wait policy (OpenMP's wait-policy-var) has no setter routine, only the
// environment variable, and libgomp reads its environment once, when the dynamic loader maps it,
// before main() (checked: a setenv("OMP_NUM_THREADS", "5") at the top of main leaves
// omp_get_max_threads() at the core count). So the program sets the variable and replaces itself
// once: execv of /proc/self/exe with its own argv unchanged (no shell, nothing re-parsed), the
// variable now set stops a second restart. If setenv or execv fails it runs on with libgomp's
// default policy, which costs speed only. Children (inflate_fem_mpi, the plot scripts) inherit it.
void restart_with_passive_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only if it failed
}

// SIGINT and SIGTERM during `inflate run`: the run loop sees the number at the end of the step,
// writes its checkpoint and stops (exit 3). SA_RESETHAND: a second signal ends the program at
// once, as without the handler (a user who presses Ctrl-C twice means it).
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void request_stop(int sig) { stop_signal = sig; }

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = request_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_passive_wait(argv);
  CLI::App app{"inflate: deployment simulation of inflatable membrane structures (spring-mass method)"};
  app.require_subcommand(1);

  std::string scene_path, out_dir, solver = "springmass";
  bool quiet = false;
  // Guards before work (apps/guards.hpp): above the machine's memory or 1e9 steps a scene is
  // refused with exit 2; --allow-large runs it anyway.
  inflate_app::WorkLimits limits;
  const char* allow_large_help = "run a scene above the memory or step limits (estimates are printed when it is refused)";
  auto* run = app.add_subcommand("run", "run a scene (a deployment) and write series.pvd, history.csv, summary.json");
  run->add_option("scene", scene_path, "scene file (JSON); with --resume, by default DIR/scene.json");
  auto* out_opt = run->add_option("-o,--output", out_dir, "output directory");
  auto* solver_opt = run->add_option("--solver", solver, "springmass | fem")->check(CLI::IsMember({"springmass", "fem"}));
  std::string resume_dir;
  long stop_after_step = -1;
  run->add_option("--resume", resume_dir, "continue the run in DIR from its checkpoint (DIR/checkpoint.bin)");
  // For the tests: the run stops after this step as if SIGTERM had come (checkpoint, exit 3).
  run->add_option("--stop-after-step", stop_after_step, "")->group("")->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", quiet, "no progress on stderr");
  run->add_flag("--allow-large", limits.allow_large, allow_large_help);

  // Threads of the kernels (mechanics/parallel.hpp): results are bit-identical for any count.
  int threads = 0;
  long parallel_min = mechanics::parallel_min();
  const char* threads_help = "threads of the membrane, pressure, volume and node-update kernels (0 = every core); "
                             "the results are the same bytes for any count";
  const char* parallel_min_help = "smallest loop (elements, nodes) run on several threads (0 = every loop)";
  run->add_option("--threads", threads, threads_help)->check(CLI::Range(0, 1024));
  run->add_option("--parallel-min", parallel_min, parallel_min_help)->check(CLI::NonNegativeNumber);

  auto* mesh_cmd = app.add_subcommand("mesh", "reference and folded meshes: .msh v4.1, .vtu, summary.json");
  mesh_cmd->add_option("scene", scene_path, "scene file (JSON) with a mesh section (and a fold section)")->required();
  mesh_cmd->add_option("-o,--output", out_dir, "output directory")->required();
  mesh_cmd->add_flag("--allow-large", limits.allow_large, allow_large_help);

  std::string integrator;
  auto* gas_cmd = app.add_subcommand("gas", "the gas model alone: gas.csv, summary.json, pressures.png");
  gas_cmd->add_option("scene", scene_path, "scene file (JSON) with a gas section")->required();
  gas_cmd->add_option("-o,--output", out_dir, "output directory")->required();
  gas_cmd->add_option("--integrator", integrator, "override integrator.name (rk2 rk4 rkf45 rkck rk8pd msadams msbdf "
                                                  "cvode_bdf cvode_adams arkode_erk)");
  gas_cmd->add_flag("--quiet", quiet, "no progress on stderr");
  gas_cmd->add_flag("--allow-large", limits.allow_large, allow_large_help);

  std::vector<std::string> cases;
  std::string verify_dir = "verification_results";
  bool full = false, list = false;
  auto* verify = app.add_subcommand("verify", "run verification cases, write result.json per case and report.md");
  verify->add_option("cases", cases, "case ids (all if none)");
  verify->add_option("-o,--output", verify_dir, "output directory");
  verify->add_flag("--full", full, "full resolution (not CI resolution)");
  verify->add_flag("--list", list, "list the cases and exit");
  verify->add_flag("--quiet", quiet, "no progress on stderr");
  std::string part;
  verify->add_option("--part", part, "run one part of a case that runs in parts (cases/<id>/ctest_parts.txt)");
  verify->add_option("--threads", threads, threads_help)->check(CLI::Range(0, 1024));
  verify->add_option("--parallel-min", parallel_min, parallel_min_help)->check(CLI::NonNegativeNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  mechanics::set_threads(threads);
  mechanics::set_parallel_min(parallel_min);
  try {
    if (*run) {
      // Everything is validated (model, solver, time step; a checkpoint to resume) before DIR
      // exists or, resuming, before any file of it changes.
      std::optional<inflate_app::Checkpoint> checkpoint;
      if (!resume_dir.empty()) {
        if (out_opt->count() > 0) throw inflate_app::SceneError("-o", "", "not with --resume (the run continues in its DIR)");
        checkpoint = inflate_app::read_checkpoint(resume_dir);
        if (scene_path.empty()) scene_path = (std::filesystem::path(resume_dir) / "scene.json").string();
        if (solver_opt->count() == 0) solver = checkpoint->header.solver;
        out_dir = resume_dir;
      } else if (scene_path.empty()) {
        throw inflate_app::SceneError("scene", "", "required (or --resume DIR)");
      } else if (out_opt->count() == 0) {
        throw inflate_app::SceneError("-o", "", "required: the output directory");
      }
      const inflate_app::Model model = inflate_app::assemble_model(inflate_app::load_scene(scene_path), limits);
      const auto adapter = inflate_app::make_adapter(model, solver);
      if (checkpoint) inflate_app::check_checkpoint(*checkpoint, model, solver, adapter->supports_resume());
      inflate_app::check_output_dir(out_dir);
      inflate_app::RunOptions opt;
      opt.quiet = quiet;
      opt.annotate = [quiet](nlohmann::json& summary, const inflate_app::Model& m) { verification::annotate_hencky(summary, m, quiet); };
      opt.checkpoints = true;
      opt.stop_signal = &stop_signal;
      opt.stop_after_step = stop_after_step;
      opt.resume = checkpoint ? &*checkpoint : nullptr;
      catch_stop_signals();
      const auto result = inflate_app::run(model, *adapter, out_dir, opt);
      if (result.status == "interrupted") {
        std::cerr << "inflate run: " << result.summary.value("message", std::string("interrupted")) << "\n";
        return 3;
      }
      if (!result.complete) {
        std::cerr << "inflate run" << (solver == "fem" ? " --solver fem" : "") << ": "
                  << result.summary.value("message", std::string("run failed")) << "; outputs so far kept in " << out_dir
                  << " (summary.json: complete = false)\n";
        return 1;
      }
      return 0;
    }
    if (*mesh_cmd) {
      const inflate_app::MeshScene scene = inflate_app::load_mesh_scene(scene_path);
      // Build (and so validate) everything before the directory exists.
      const geometry::Mesh reference = inflate_app::build_mesh(scene.mesh, scene.file, limits);
      const auto folded = inflate_app::build_folded(reference, scene.mesh, scene.fold, scene.file);
      inflate_app::check_output_dir(out_dir);
      const auto summary = inflate_app::write_mesh_outputs(scene, reference, folded, out_dir);
      std::cerr << "[inflate mesh] " << summary["nodes"] << " nodes, " << summary["triangles"] << " triangles; fold strain max "
                << summary["fold_edge_strain_max_abs"] << ", intersecting pairs " << summary["intersecting_triangle_pairs"]
                << ", envelope radius " << summary["envelope_radius_about_z"] << " m, height " << summary["envelope_height"]
                << " m\n";
      return 0;
    }
    if (*gas_cmd) {
      inflate_app::GasScene scene = inflate_app::load_gas_scene(scene_path);
      if (!integrator.empty()) {
        const auto& names = gas::integrator_names();
        if (std::find(names.begin(), names.end(), integrator) == names.end())
          throw inflate_app::SceneError("--integrator", "", "\"" + integrator + "\" is not an integrator");
        if (scene.integrator.fixed_step > 0 &&
            (integrator == "msadams" || integrator == "msbdf" || integrator.rfind("cvode", 0) == 0))
          throw inflate_app::SceneError(scene_path, "integrator.fixed_step", integrator + " is adaptive only");
        scene.integrator.name = integrator;
      }
      inflate_app::check_gas_work(scene, limits);
      inflate_app::check_output_dir(out_dir);
      const auto result = inflate_app::run_gas(scene, out_dir, quiet, limits);
      if (!result.complete) {
        std::cerr << "inflate gas: " << result.trajectory.failure << "; outputs so far kept in " << out_dir << "\n";
        return 1;
      }
      return 0;
    }
    if (*verify) {
      if (list) {
        for (const auto& c : verification::all_cases()) std::cout << c.id << "\t" << c.summary << "\n";
        return 0;
      }
      inflate_app::check_output_dir(verify_dir);
      return verification::run_cases(cases, verify_dir, full, quiet, part);
    }
  } catch (const inflate_app::SceneError& e) {
    std::cerr << "inflate: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "inflate: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "inflate: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
