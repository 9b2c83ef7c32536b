// Case `contact_stress` (issue #14): the one-fold tube driven far harder than its design — 4x the
// design pressure (supply 4 x 35 kPa gauge), an 8x larger supply throat (a fast opening) and a
// finer mesh (5 mm, --full 3 mm) — with the exact CGAL triangle-triangle test on the state of
// every step (geometry::IntersectionMonitor), not only on the written states. Two parts
// (ctest_parts.txt): the penalty contact of the deployment cases, and the same with the
// continuous-collision velocity filter (contact.separation 0.1, contact/README.md §7).

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "geometry/proximity.hpp"
#include "verification/case.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace verification {

namespace {

namespace ia = inflate_app;

struct Variant {
  std::string name;
  bool filter = false;
  double end = 0;  // [s]
  bool must_deploy = false;
  nlohmann::json data;
  bool complete = false;
  long intersecting_pairs = 0;
  double min_gap = 0, angle_max = 0, frozen = 0;
};

// The fold angle over the run: (final, largest) of the history column of the undriven hinge.
std::pair<double, double> fold_angles(const std::string& history) {
  const std::vector<double> angle = read_csv_columns(history, {"fold_angle_deg_0"})[0];
  if (angle.empty()) throw std::runtime_error(history + ": no rows");
  return {angle.back(), *std::max_element(angle.begin(), angle.end())};
}

void run_variant(const CaseContext& ctx, nlohmann::json scene, Variant& v) {
  scene["contact"]["separation"] = v.filter ? 0.1 : 0.0;  // the penalty part: the filter off
  scene["time"]["end"] = v.end;
  scene["name"] = "contact_stress_" + v.name;
  const std::string dir = ctx.out_dir + "/" + v.name;
  // A part finished by this build (its ctest entry) is read back, not rerun.
  if (finished_run(dir, scene) && std::filesystem::exists(dir + "/variant.json")) {
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir + "/variant.json"));
    v.data = j.at("data");
    v.complete = j.at("complete").get<bool>();
    v.intersecting_pairs = j.at("intersecting_pairs").get<long>();
    v.min_gap = j.at("min_gap").get<double>();
    v.angle_max = j.at("angle_max").get<double>();
    v.frozen = j.at("frozen").get<double>();
    return;
  }
  const ia::Model model = ia::assemble_model(ia::parse_scene(scene.dump(), ctx.id + "/" + v.name));
  const geometry::Mesh& mesh = model.mesh;
  const double h = scene["contact"]["thickness"].get<double>();
  // Every step: the exact test on x_n through a list of the pairs whose boxes come within
  // 2.5 mm (geometry::IntersectionMonitor: the answers of find_self_intersections at a fraction
  // of its cost), the largest node step |v_{n+1/2}| dt / h*, the closest approach of the contact
  // terms; rows every 200 steps for the figure.
  geometry::IntersectionMonitor monitor(mesh, 2.5e-3);
  long steps_checked = 0, steps_with_intersections = 0;
  double first_intersection_time = NAN, max_step_over_h = 0, row_min_gap = 1, row_max_step = 0;
  std::pair<int, int> first_pair{-1, -1};
  std::vector<std::vector<double>> rows;
  ia::RunOptions opt;
  opt.quiet = ctx.quiet;
  opt.on_step = [&](const ia::StepContext& c) {
    const geometry::IntersectionReport rep = monitor.check(c.view.x, 100);
    ++steps_checked;
    if (!rep.pairs.empty()) {
      ++steps_with_intersections;
      v.intersecting_pairs += static_cast<long>(rep.pairs.size());
      if (std::isnan(first_intersection_time)) {
        first_intersection_time = c.view.time;
        first_pair = rep.pairs.front();
      }
    }
    double step2 = 0;
    for (int i = 0; i < mesh.num_nodes(); ++i) {
      const double* u = c.view.v_next_half + 3 * i;
      step2 = std::max(step2, u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    }
    const double step_over_h = std::sqrt(step2) * c.view.dt / h;
    max_step_over_h = std::max(max_step_over_h, step_over_h);
    row_max_step = std::max(row_max_step, step_over_h);
    if (c.contact) row_min_gap = std::min(row_min_gap, 1 - c.contact->max_penetration);
    if (c.view.step % 200 == 0 || c.final_step) {
      rows.push_back({c.view.time, row_min_gap, row_max_step, static_cast<double>(rep.pairs.size()),
                      static_cast<double>(v.intersecting_pairs)});
      row_min_gap = 1, row_max_step = 0;
    }
    return true;
  };
  const ia::RunResult res = ia::run_solver(model, "springmass", dir, opt);
  const nlohmann::json& s = res.summary;
  const auto [angle_final, angle_max] = fold_angles(dir + "/history.csv");
  const long steps = s.value("steps", 0L);
  v.complete = res.complete && steps_checked >= steps;
  v.min_gap = s.value("contact_min_gap_over_thickness", 0.0);
  v.angle_max = angle_max;
  v.frozen = s.value("contact_filter_frozen_nodes", 0.0);
  const double filter_s = s.value("contact_filter_wall_time_s", 0.0), contact_s = s.value("contact_wall_time_s", 0.0);
  const double wall = s.value("wall_time_s", 0.0);
  nlohmann::json& d = v.data;
  d["velocity_filter"] = v.filter;
  d["end_time_s"] = v.end;
  d["triangles"] = mesh.num_triangles();
  d["steps"] = steps;
  d["steps_checked_exactly"] = steps_checked;
  d["steps_with_intersections"] = steps_with_intersections;
  d["intersecting_pairs_over_every_step"] = v.intersecting_pairs;
  d["first_intersection_time_s"] = first_intersection_time;
  if (first_pair.first >= 0) {  // the first intersecting pair and the element groups of its triangles
    d["first_intersecting_pair"] = {first_pair.first, first_pair.second};
    for (const auto& [name, els] : mesh.element_groups)
      for (int t : {first_pair.first, first_pair.second})
        if (std::find(els.begin(), els.end(), t) != els.end()) d["first_intersecting_pair_groups"].push_back(name);
  }
  d["contact_min_gap_over_h_every_step"] = v.min_gap;
  d["max_node_step_over_h"] = max_step_over_h;
  d["fold_angle_final_deg"] = angle_final;
  d["fold_angle_max_deg"] = angle_max;
  d["final_gauge_pressure_c0_pa"] = s.value("gauge_pressure_c0", 0.0);
  d["opening_time_s"] = s.contains("gas_events") && !s["gas_events"].empty() ? s["gas_events"][0].value("time", NAN) : NAN;
  for (const char* k : {"contact_filter_steps_acting", "contact_filter_impulses", "contact_filter_impact_zones",
                        "contact_filter_zone_nodes", "contact_filter_frozen_nodes", "contact_filter_kinetic_change",
                        "contact_broad_phase_rebuilds"})
    if (s.contains(k)) d[k] = s[k];
  d["monitor_rebuilds"] = monitor.rebuilds();
  d["wall_time_s"] = wall;
  d["contact_forces_share_of_run"] = wall > 0 ? contact_s / wall : NAN;
  d["velocity_filter_share_of_run"] = wall > 0 ? filter_s / wall : NAN;
  if (!ctx.quiet)
    std::cerr << "  " << v.name << ": " << mesh.num_triangles() << " triangles, " << steps << " steps, every one checked: "
              << v.intersecting_pairs << " intersecting pairs; min gap " << v.min_gap << " h*, largest node step "
              << max_step_over_h << " h*; fold " << angle_final << " deg (max " << angle_max << "); contact " << contact_s
              << " s + filter " << filter_s << " s of " << wall << " s\n";
  write_csv(dir + "/steps.csv", {"time", "min_gap_over_h", "max_node_step_over_h", "intersecting_pairs", "intersecting_pairs_so_far"},
            rows);
  std::ofstream(dir + "/variant.json") << nlohmann::json{{"data", v.data},         {"complete", v.complete},
                                                         {"intersecting_pairs", v.intersecting_pairs},
                                                         {"min_gap", v.min_gap}, {"angle_max", v.angle_max},
                                                         {"frozen", v.frozen}}.dump(1);
}

}  // namespace

CaseResult contact_stress_case(const CaseContext& ctx) {
  CaseResult r;
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(ctx.case_dir + "/scene.json"));
  if (ctx.full) scene["mesh"]["edge_length"] = 0.003;
  // penalty: the contact of the deployment cases, filter off — the control: at this stress the
  // two-sided penalty lets layers pass (the first crossing at 3 ms, between the links at the
  // fold); under --full it runs the whole opening (to straight).
  // filter: the continuous-collision filter on (separation 0.1 h*), which bounds the gap by
  // construction; the whole opening (0.5 s) in CI and under --full: the layers it holds apart
  // must still slide, so that the tube opens as the penalty run does.
  std::vector<Variant> vs(2);
  vs[0].name = "penalty", vs[0].end = ctx.full ? 0.5 : 0.05, vs[0].must_deploy = ctx.full;
  vs[1].name = "filter", vs[1].filter = true, vs[1].end = 0.5, vs[1].must_deploy = true;
  bool ran = false;
  for (Variant& v : vs) {
    if (!ctx.part.empty() && ctx.part != v.name) continue;
    ran = true;
    run_variant(ctx, scene, v);
    r.data[v.name] = v.data;
    const std::string n = v.name + ": ";
    r.at_least(n + "ran to its end, every step checked (1 = yes)", v.complete ? 1.0 : 0.0, 1.0);
    if (v.filter) {
      r.at_most(n + "intersecting triangle pairs summed over every step (exact test)", static_cast<double>(v.intersecting_pairs), 0.0);
      // the floor is separation h* / 2 = 0.05 h* (contact::filter_floor; d_n / 2 for a pair
      // that starts inside it), less round-off
      r.at_least(n + "smallest gap of the contact terms over every step / h*", v.min_gap, 0.05 * (1 - 1e-9));
      r.at_most(n + "nodes stopped by the filter's last resort (momentum kept)", v.frozen, 0.0);
    } else {
      // The control: the stress is real, the penalty alone does not keep the layers apart (so
      // the exact test can fail, and the filter's 0 means something).
      r.at_least(n + "control: intersecting triangle pairs summed over every step (exact test), penalty alone",
                 static_cast<double>(v.intersecting_pairs), 1.0);
    }
    // the stress was real: the tube opened from 40 deg to nearly straight
    if (v.must_deploy) r.at_least(n + "largest fold angle reached [deg]", v.angle_max, 170.0);
  }
  if (!ran) throw std::invalid_argument("contact_stress has no part \"" + ctx.part + "\" (see ctest_parts.txt)");
  if (ctx.part.empty())
    make_figure(r, ctx, "contact_stress.py",
                {ctx.out_dir + "/penalty/steps.csv", ctx.out_dir + "/penalty/history.csv", ctx.out_dir + "/filter/steps.csv",
                 ctx.out_dir + "/filter/history.csv"},
                ctx.id + ".png");
  return r;
}

INFLATE_REGISTER_CASE(contact_stress,
                      "one-fold tube at 4x pressure, fast opening, finer mesh, filter on: exact intersection test at every step",
                      contact_stress_case)

}  // namespace verification
