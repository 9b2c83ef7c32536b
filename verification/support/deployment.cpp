// Folded-tube deployments shared by `zfold_tube` and `curvefold_tube` (see deployment.hpp).

#include "verification/support/deployment.hpp"

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "geometry/proximity.hpp"
#include "mechanics/hinge_drive.hpp"
#include "mechanics/follower_pressure.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace verification::deployment {

namespace {

geometry::Vec3 centroid(const std::vector<int>& nodes, const double* x) {
  geometry::Vec3 c(0, 0, 0);
  for (int n : nodes) c += geometry::Vec3(x[3 * n], x[3 * n + 1], x[3 * n + 2]);
  return c / static_cast<double>(nodes.size());
}

double end_to_end(const geometry::Mesh& mesh, const double* x) {
  return (centroid(mesh.node_groups.at("end_rim"), x) - centroid(mesh.node_groups.at("start_rim"), x)).norm();
}

}  // namespace

Outcome run(const CaseContext& ctx, const nlohmann::json& scene, const std::vector<double>& rings_z, CaseResult& r) {
  namespace ia = inflate_app;
  Outcome o;
  const ia::Model dep = ia::assemble_model(ia::parse_scene(scene.dump(), ctx.id + "/scene.json"));
  const geometry::Mesh& mesh = dep.mesh;

  // 1. The deployment, with the exact intersection test on every written state.
  ia::RunOptions opt;
  opt.quiet = ctx.quiet;
  opt.on_state = [&](double t, const double* x) {
    const geometry::IntersectionReport rep = geometry::find_self_intersections(mesh, x, 1000);
    ++o.states;
    o.intersecting_pairs += static_cast<long>(rep.pairs.size());
    if (!rep.pairs.empty()) {
      ++o.states_with_intersections;
      if (!ctx.quiet) std::cerr << "  t = " << t << " s: " << rep.pairs.size() << " intersecting triangle pairs\n";
    }
  };
  const std::string dep_dir = ctx.out_dir + "/deployment";
  const ia::RunResult res = ia::run_solver(dep, "springmass", dep_dir, opt);
  o.complete = res.complete;
  o.status = res.status;
  o.time_reached = res.summary.value("time_reached", 0.0);
  o.wall_seconds = res.summary.value("wall_time_s", 0.0);
  o.energy_balance_error_rel = res.summary.value("energy_balance_error_rel", 0.0);
  o.min_gap_over_thickness = res.summary.value("contact_min_gap_over_thickness", 1.0);
  const double* xf = res.final_positions.data();
  double p_mean = 0;
  for (const ia::LoadRegion& load : dep.loads) {
    o.final_gauge_pressures.push_back(res.summary.at("gauge_pressure_" + load.name).get<double>());
    p_mean += o.final_gauge_pressures.back() / static_cast<double>(dep.loads.size());
  }

  // 2. The inflated reference: the unfolded tube under the final gauge pressure on its outer
  //    surface (bulkheads carry equal pressure on both sides), damped to steady state.
  nlohmann::json ref = scene;
  for (const char* key : {"fold", "gas", "integrator", "contact"}) ref.erase(key);
  ref["name"] = scene.value("name", ctx.id) + "_reference_inflated";
  ref["pressure"] = {{"gauge", p_mean}, {"ramp_time", 0.01}, {"groups", {"wall", "cap_start", "cap_end"}}};
  ref["damping"] = {{"alpha", 300.0}};
  ref["time"] = {{"end", 0.5}, {"dt_safety", 0.9}, {"steady_tolerance", 1e-6}};
  ref["output"] = {{"interval", 0.05}};
  const ia::Model refrun = ia::assemble_model(ia::parse_scene(ref.dump(), ctx.id + "/reference_inflated"));
  ia::RunOptions ropt;
  ropt.quiet = true;
  const ia::RunResult rres = ia::run_solver(refrun, "springmass", ctx.out_dir + "/reference_inflated", ropt);
  const double* xr = rres.final_positions.data();
  o.reference_pressure = p_mean;
  o.length = end_to_end(mesh, xf);
  o.length_reference = end_to_end(mesh, xr);
  o.volume = mechanics::enclosed_volume(refrun.loads.front().surface, xf);
  o.volume_reference = mechanics::enclosed_volume(refrun.loads.front().surface, xr);
  if (rres.status != "steady" && !ctx.quiet)
    std::cerr << "  warning: the reference inflation did not reach steady state (" << rres.status << ")\n";

  // 3. Included angles at the fold rings (180 deg = straight).
  const double radius = scene.at("mesh").at("radius").get<double>();
  std::vector<std::vector<int>> rings = {mesh.node_groups.at("start_rim")};
  for (double z : rings_z) rings.push_back(mechanics::tube_ring_nodes(mesh, z, 0.99 * radius, 1e-9));
  rings.push_back(mesh.node_groups.at("end_rim"));
  for (std::size_t k = 1; k + 1 < rings.size(); ++k) {
    const geometry::Vec3 a = centroid(rings[k], xf) - centroid(rings[k - 1], xf);
    const geometry::Vec3 b = centroid(rings[k + 1], xf) - centroid(rings[k], xf);
    o.fold_angles_deg.push_back(180.0 - std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI);
  }

  // 4. Figures: six snapshots from the written states, and the chamber pressures.
  make_figure(r, ctx, "deployment_snapshots.py", {dep_dir + "/series.pvd", "6"}, "snapshots.png");
  make_figure(r, ctx, "deployment_pressures.py", {dep_dir + "/history.csv"}, "pressures.png");
  r.data["deployment_dir"] = "deployment";
  r.data["states_pvd"] = "deployment/series.pvd";
  if (std::filesystem::exists(dep_dir + "/states.dxf")) r.data["states_dxf"] = "deployment/states.dxf";
  return o;
}

void judge(const Outcome& o, CaseResult& r) {
  r.data["status"] = o.status;
  r.data["time_reached_s"] = o.time_reached;
  r.data["wall_seconds"] = o.wall_seconds;
  r.data["energy_balance_error_rel"] = o.energy_balance_error_rel;
  r.data["contact_min_gap_over_h_every_step"] = o.min_gap_over_thickness;
  r.data["states_checked"] = o.states;
  r.data["intersecting_pairs_total"] = o.intersecting_pairs;
  r.data["length_m"] = o.length;
  r.data["length_reference_m"] = o.length_reference;
  r.data["volume_m3"] = o.volume;
  r.data["volume_reference_m3"] = o.volume_reference;
  r.data["reference_gauge_pressure_pa"] = o.reference_pressure;
  r.data["fold_angles_deg"] = o.fold_angles_deg;
  r.data["final_gauge_pressures_pa"] = o.final_gauge_pressures;
  r.at_least("deployment ran to its end (1 = complete)", o.complete ? 1.0 : 0.0, 1.0);
  r.at_most("|length / inflated reference length - 1|", std::abs(o.length / o.length_reference - 1), 0.01);
  r.at_most("|volume / inflated reference volume - 1|", std::abs(o.volume / o.volume_reference - 1), 0.01);
  r.at_most("intersecting triangle pairs, all written states (" + std::to_string(o.states) + ")",
            static_cast<double>(o.intersecting_pairs), 0.0);
}

}  // namespace verification::deployment
