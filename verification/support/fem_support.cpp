#include "verification/support/fem_support.hpp"

#include "fem_reference/static_solver.hpp"

#include <chrono>
#include <stdexcept>

namespace verification {

FemProblem make_fem_problem(const inflate_app::Model& run) {
  const auto t0 = std::chrono::steady_clock::now();
  FemProblem p;
  const inflate_app::Scene& sc = run.scene;
  p.model = std::make_unique<fem_reference::MembraneFE>(run.mesh, sc.parts.front().material, sc.membrane.wrinkling);
  p.load = std::make_unique<fem_reference::PressureLoad>(run.loads.front().surface);
  p.fixed = run.fixed_dofs;  // resolved once by the model (node or element groups)
  const int n = run.mesh.num_nodes();
  p.reference.resize(3 * n);
  p.initial.resize(3 * n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      p.reference[3 * i + c] = run.mesh.positions[i][c];
      p.initial[3 * i + c] = run.initial_positions[i][c];
    }
  p.setup_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

FemOutcome run_fem_static(const inflate_app::Model& run, FemProblem& p) {
  const auto t0 = std::chrono::steady_clock::now();
  fem_reference::StaticSolver newton(*p.model, *p.load);
  for (const auto& f : p.fixed) newton.fix_dof(f[0], f[1]);
  const double pg = run.scene.pressure.front().gauge;
  FemOutcome o;
  o.x = newton.prestressed_start(pg, p.initial);
  const fem_reference::NewtonReport rep = newton.solve(pg, o.x);
  o.status = rep.converged ? "converged" : "failed: " + rep.message;
  o.steps = rep.iterations;
  o.load_steps = rep.load_steps;
  o.residual = rep.residual;
  o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

FemOutcome run_fem_explicit(const inflate_app::Model& run, const std::string& dir, bool quiet) {
  inflate_app::RunOptions opt;
  opt.quiet = quiet;
  const inflate_app::RunResult res = inflate_app::run_solver(run, "fem", dir, opt);
  FemOutcome o;
  o.x = res.final_positions;
  o.status = res.status;
  o.steps = res.summary.value("steps", 0L);
  o.wall_time = res.summary.value("wall_time_s", 0.0);
  o.dt = res.summary.value("dt", 0.0);
  return o;
}

}  // namespace verification
