// Case `capped_cylinder`: closed cylinder with flat caps under internal pressure; membrane stresses
// away from the caps vs the thin-wall values sigma_theta = p r / t, sigma_x = p r / (2 t).

#include "apps/run_driver.hpp"
#include "verification/case.hpp"

#include <cmath>
#include <iostream>

namespace verification {

CaseResult capped_cylinder_case(const CaseContext& ctx) {
  CaseResult r;
  inflate_app::Scene sc = inflate_app::load_scene(ctx.case_dir + "/scene.json");
  if (ctx.full) sc.mesh.edge_length *= 0.5;
  const inflate_app::PreparedRun run = inflate_app::prepare_run(sc);
  inflate_app::RunOptions opt;
  opt.quiet = ctx.quiet;
  inflate_app::RunResult res = inflate_app::run_springmass(run, ctx.out_dir + "/run", opt);
  const auto& sim = *res.simulation;
  const double R = sc.mesh.radius, L = sc.mesh.length, p = sc.pressure.gauge, t = sc.membrane.material.thickness;
  const double hoop_exact = p * R / t, axial_exact = p * R / (2 * t);
  const auto& wall = run.mesh.element_groups.at("wall");
  double worst_hoop = 0, worst_axial = 0, mean_hoop = 0, mean_axial = 0;
  int count = 0;
  std::vector<std::vector<double>> rows;
  for (int e : wall) {
    const auto& tri = run.mesh.triangles[e];
    const geometry::Vec3 c =
        (run.mesh.positions[tri[0]] + run.mesh.positions[tri[1]] + run.mesh.positions[tri[2]]) / 3.0;
    const springmass::ElementState s = sim.membrane().element_state(sim.positions().data(), e);
    const auto S = springmass::local_to_global(sim.membrane().frames()[e], s.stress, false);
    const geometry::Vec3 th = geometry::Vec3(-c.y(), c.x(), 0).normalized();
    double s_hoop = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s_hoop += th[i] * S[3 * i + j] * th[j];
    const double s_axial = S[8];
    rows.push_back({c.z(), s_hoop / hoop_exact, s_axial / axial_exact});
    if (c.z() < 0.25 * L || c.z() > 0.75 * L) continue;  // away from the caps: > 4 radii
    const double eh = std::abs(s_hoop / hoop_exact - 1), ea = std::abs(s_axial / axial_exact - 1);
    worst_hoop = std::max(worst_hoop, eh);
    worst_axial = std::max(worst_axial, ea);
    mean_hoop += eh;
    mean_axial += ea;
    ++count;
  }
  mean_hoop /= count;
  mean_axial /= count;
  write_csv(ctx.out_dir + "/wall_stress.csv", {"z", "hoop_over_exact", "axial_over_exact"}, rows);
  r.data["elements_compared"] = count;
  r.data["mean_hoop_error"] = mean_hoop;
  r.data["mean_axial_error"] = mean_axial;
  r.data["status"] = res.status;
  r.data["steps"] = sim.steps_taken();
  if (!ctx.quiet)
    std::cerr << "  hoop: max error " << worst_hoop << ", axial: max error " << worst_axial << " over " << count
              << " elements\n";
  r.at_most("reached steady state (0 = yes)", res.status == "steady" ? 0.0 : 1.0, 0.0);
  r.at_most("max |sigma_theta / (p r/t) - 1| for z in [L/4, 3L/4]", worst_hoop, 0.01);
  r.at_most("max |sigma_x / (p r/2t) - 1| for z in [L/4, 3L/4]", worst_axial, 0.01);
  make_figure(r, ctx, "cylinder_stress.py", {ctx.out_dir + "/wall_stress.csv", std::to_string(L)},
              "capped_cylinder_stress.png");
  return r;
}

}  // namespace verification
