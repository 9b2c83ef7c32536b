// Case `contact_no_intersection`: the invariant of papers/physics.md §2 — no triangle pair of the mesh
// ever intersects — checked with the exact CGAL triangle-triangle test on every written state of
// three contact scenes: the sheet drop, the thrown sheets and a folded strip pressed flat.

#include "verification/case.hpp"
#include "verification/support/contact_scene.hpp"

#include <cmath>
#include <iostream>

namespace verification {

namespace {

namespace cs = contact_scene;

struct SceneRun {
  std::string name;
  cs::RunRecord rec;
  double k_over_bound, zeta, alpha, dt;
  int triangles;
};

SceneRun run_scene(const std::string& dir, const cs::Scene& sc, double h, double k_factor, double zeta, double alpha, double t_end,
                   int states) {
  SceneRun s;
  s.name = sc.name;
  s.k_over_bound = k_factor;
  s.zeta = zeta;
  s.alpha = alpha;
  s.triangles = sc.mesh.num_triangles();
  cs::RunOptions o;
  o.dir = dir + "/runs/" + sc.name;
  o.dt = 0.9 * cs::membrane_dt(sc);
  o.stiffness = k_factor * contact::stable_stiffness(cs::contact_masses(sc), o.dt);
  o.thickness = h;
  o.zeta = zeta;
  o.alpha = alpha;
  o.t_end = t_end;
  o.sample_every = static_cast<int>(std::max(1L, std::lround(t_end / o.dt) / states));
  o.check_distance = true;
  s.dt = o.dt;
  s.rec = cs::run(sc, o);
  return s;
}

}  // namespace

CaseResult contact_no_intersection_case(const CaseContext& ctx) {
  CaseResult r;
  const double h = 5e-4;
  const int n = ctx.full ? 20 : 10;
  const int states = ctx.full ? 200 : 50;
  std::vector<SceneRun> runs;
  // 1. the resting sheet drop of contact_sheet_drop
  runs.push_back(run_scene(ctx.out_dir, cs::sheet_drop(0.2, n, 2 * h, 9.81, h), h, 0.1, 1.0, 30, 0.1, states));
  // 2. the thrown sheets of contact_momentum
  runs.push_back(run_scene(ctx.out_dir, cs::thrown_sheets(0.2, n, 3 * h, 100, 2e-3, 0.3 * M_PI / 180), h, 0.5, 0.5, 0, 12e-3, states));
  // 3. a strip folded in two (fold radius 2 mm, layers 40 / 30 mm, 40 mm wide) pressed flat by a
  //    body force of 200 m/s^2 on the upper layer; ~1.3 mm cells along the strip
  const int nx = ctx.full ? 122 : 61, ny = ctx.full ? 16 : 8;
  runs.push_back(run_scene(ctx.out_dir, cs::folded_strip(0.04, 0.03, 0.04, 2e-3, nx, ny, 200, h), h, 0.1, 1.0, 100, 0.02, states));

  std::vector<std::vector<double>> rows;
  int total_pairs = 0, total_states = 0, min_states = 1 << 30;
  double wall = 0;
  nlohmann::json scenes = nlohmann::json::object();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const SceneRun& s = runs[k];
    for (const auto& smp : s.rec.samples)
      rows.push_back({static_cast<double>(k), smp.time, static_cast<double>(smp.intersections), smp.min_distance / h,
                      smp.mean_gap / h, static_cast<double>(smp.active_pairs), smp.max_penetration});
    total_pairs += s.rec.intersecting_pairs;
    total_states += s.rec.states_checked;
    min_states = std::min(min_states, s.rec.states_checked);
    wall += s.rec.wall_seconds;
    scenes[s.name] = {{"triangles", s.triangles},
                      {"dt_s", s.dt},
                      {"steps", s.rec.steps},
                      {"k_over_k_stable", s.k_over_bound},
                      {"zeta", s.zeta},
                      {"alpha_per_s", s.alpha},
                      {"finite", s.rec.finite},
                      {"states_checked", s.rec.states_checked},
                      {"intersecting_pairs", s.rec.intersecting_pairs},
                      {"states_with_intersections", s.rec.states_with_intersections},
                      {"min_nonadjacent_distance_over_h", s.rec.min_distance / h},
                      {"max_penetration_over_h", s.rec.max_penetration},
                      {"max_active_pairs", s.rec.max_active_pairs},
                      {"final_mean_gap_over_h", s.rec.samples.back().mean_gap / h},
                      {"wall_seconds", s.rec.wall_seconds}};
  }
  write_csv(ctx.out_dir + "/states.csv",
            {"scene", "time", "intersections", "min_distance_over_h", "mean_gap_over_h", "active_pairs",
             "max_penetration"},
            rows);
  r.data["scenes"] = scenes;
  r.data["scene_index"] = {"0 sheet_drop", "1 thrown_sheets", "2 folded_strip"};
  r.data["h_star_m"] = h;
  r.data["summary"] = "intersections: " + std::to_string(total_pairs) + " in " + std::to_string(total_states) + " states";
  r.data["wall_seconds"] = wall;
  if (!ctx.quiet) std::cerr << "  intersections: " << total_pairs << " in " << total_states << " states\n";
  bool finite = true;
  for (const auto& s : runs) finite = finite && s.rec.finite;
  r.at_most("runs finite (0 = yes)", finite ? 0.0 : 1.0, 0.0);
  r.at_most("intersecting triangle pairs, every written state of every scene", total_pairs, 0.0);
  r.at_least("states checked per scene (smallest)", min_states, 20.0);
  make_figure(r, ctx, "contact_no_intersection.py", {ctx.out_dir + "/states.csv"}, "contact_no_intersection.png");
  return r;
}

INFLATE_REGISTER_CASE(contact_no_intersection,
                      "contact scenes: 0 intersecting triangle pairs in every written state",
                      contact_no_intersection_case)

}  // namespace verification
