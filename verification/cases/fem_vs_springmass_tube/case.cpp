// Case `fem_vs_springmass_tube` (issue #6): the folded one-fold tube inflated by a prescribed
// pressure with self-contact, run by both solvers from the same scene and the same mesh
// (springmass::Simulation via `inflate run`, fem_reference::ExplicitSolver via `inflate run
// --solver fem`); the final shapes compared node by node and the final volumes.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "mechanics/follower_pressure.hpp"
#include "verification/case.hpp"

#include <cmath>
#include <fstream>
#include <iostream>

namespace verification {

CaseResult fem_vs_springmass_tube_case(const CaseContext& ctx) {
  namespace ia = inflate_app;
  CaseResult r;
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(ctx.case_dir + "/scene.json"));
  if (ctx.full) scene["mesh"]["edge_length"] = 0.004;
  const ia::Model run = ia::assemble_model(ia::parse_scene(scene.dump(), ctx.id + "/scene.json"));
  ia::RunOptions opt;
  opt.quiet = ctx.quiet;
  const ia::RunResult sm = ia::run_solver(run, "springmass", ctx.out_dir + "/springmass", opt);
  const ia::RunResult fe = ia::run_solver(run, "fem", ctx.out_dir + "/fem", opt);
  const double radius = scene["mesh"]["radius"].get<double>();
  double dmax = 0, umax = 0;
  int worst = -1;
  for (int i = 0; i < run.mesh.num_nodes(); ++i) {
    double d2 = 0, u2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double a = sm.final_positions[3 * i + c], b = fe.final_positions[3 * i + c];
      d2 += (a - b) * (a - b);
      u2 += (a - run.initial_positions[i][c]) * (a - run.initial_positions[i][c]);
    }
    if (std::sqrt(d2) > dmax) dmax = std::sqrt(d2), worst = i;
    umax = std::max(umax, std::sqrt(u2));
  }
  const mechanics::LoadSurface& surface = run.loads.front().surface;
  const double v_sm = mechanics::enclosed_volume(surface, sm.final_positions.data());
  const double v_fe = mechanics::enclosed_volume(surface, fe.final_positions.data());
  const double v_ref = mechanics::enclosed_volume(surface, run.mesh.positions[0].data());
  r.data["max_node_distance_m"] = dmax;
  r.data["worst_node"] = worst;
  r.data["max_deployment_displacement_m"] = umax;
  r.data["volume_springmass_m3"] = v_sm;
  r.data["volume_fem_m3"] = v_fe;
  r.data["volume_reference_mesh_m3"] = v_ref;
  r.data["wall_springmass_s"] = sm.summary.value("wall_time_s", 0.0);
  r.data["wall_fem_s"] = fe.summary.value("wall_time_s", 0.0);
  r.data["steps_springmass"] = sm.summary.value("steps", 0);
  r.data["steps_fem"] = fe.summary.value("steps", 0);
  // the closest contact gap over every step of each run (the velocity filter's floor is 0.05 h*)
  r.data["contact_min_gap_over_h_every_step_springmass"] = sm.summary.value("contact_min_gap_over_thickness", NAN);
  r.data["contact_min_gap_over_h_every_step_fem"] = fe.summary.value("contact_min_gap_over_thickness", NAN);
  if (!ctx.quiet)
    std::cerr << "  max node distance " << dmax << " m (" << dmax / radius << " r) after a deployment of up to " << umax
              << " m; volumes " << v_sm << " / " << v_fe << " m^3\n";
  r.at_least("both runs complete (1 = yes)", sm.complete && fe.complete ? 1.0 : 0.0, 1.0);
  r.at_most("max node distance springmass - FE / tube radius", dmax / radius, 1e-3);
  r.at_most("|V_springmass / V_FE - 1|", std::abs(v_sm / v_fe - 1), 1e-4);
  return r;
}

INFLATE_REGISTER_CASE(fem_vs_springmass_tube,
                      "folded tube inflated with contact by both solvers: shapes node by node, volumes",
                      fem_vs_springmass_tube_case)

}  // namespace verification
