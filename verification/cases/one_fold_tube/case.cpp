// Case `one_fold_tube` (issue #7, paper §6, Fig 12-13): the one-fold tube with its tip column, two
// chambers separated at the fold (a lid), nitrogen from a regulated reservoir through a calibrated
// inlet, in the three variants of the issue: (a) moment-driven spring-mass — the paper's hinge
// moment M(theta, p_c1) (corrected Eq 33, driven by the downstream chamber's gauge pressure) on
// top of the pressure on the membrane; (b) pressure-driven spring-mass (pressure on the membrane,
// contact at the fold, no moment law); (c) the pressure-driven FE reference (`inflate run --solver
// fem`: the same scene, mesh, gas coupling and contact); (a) is also run with the FE reference
// (the same couple on the other solver). In (a) the couple acts on the whole links,
// mass-weighted (drives.hinges couple "links"): on the node rings beside the fold line, which lie
// in the flattened fold zone, it crushes the lens and diverges (README, papers/hinge_law.md §7).

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "verification/case.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace verification {

namespace {

struct Variant {
  std::string name;
  std::vector<double> t, p0, p1, angle, tip_speed, tip_acc;
  double opening = std::nan("");
  bool complete = false;
  double wall = 0;
  double min_gap = 1;  // smallest contact gap / h* over every step
};

// The history columns the case needs, by name.
void read_history(const std::string& path, Variant& v) {
  auto c = read_csv_columns(path, {"time", "p_gauge_c0", "p_gauge_c1", "fold_angle_deg_0", "tip_speed", "tip_acceleration"});
  v.t = std::move(c[0]), v.p0 = std::move(c[1]), v.p1 = std::move(c[2]), v.angle = std::move(c[3]);
  v.tip_speed = std::move(c[4]), v.tip_acc = std::move(c[5]);
}

// First time the fold angle reaches `deg` and stays above it for the rest of the run (NaN if never).
double time_passing(const Variant& v, double deg) {
  double t = std::nan("");
  for (std::size_t i = 0; i < v.t.size(); ++i) {
    if (v.angle[i] >= deg && std::isnan(t)) t = v.t[i];
    if (v.angle[i] < deg) t = std::nan("");
  }
  return t;
}

double value_at(const std::vector<double>& t, const std::vector<double>& y, double when) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] >= when) return y[i - 1] + (y[i] - y[i - 1]) * (when - t[i - 1]) / (t[i] - t[i - 1]);
  return y.back();
}

// Runs a variant, or reads it back if this build has finished it (a ctest part, see ctest_parts.txt).
Variant run_variant(const CaseContext& ctx, const std::string& name, const nlohmann::json& scene, bool fem) {
  namespace ia = inflate_app;
  Variant v;
  v.name = name;
  const std::string dir = ctx.out_dir + "/" + name;
  nlohmann::json summary;
  if (finished_run(dir, scene)) {
    summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
    v.complete = true;
  } else {
    const ia::Model run = ia::assemble_model(ia::parse_scene(scene.dump(), ctx.id + "/" + name));
    ia::RunOptions opt;
    opt.quiet = ctx.quiet;
    const ia::RunResult res = ia::run_solver(run, fem ? "fem" : "springmass", dir, opt);
    v.complete = res.complete;
    summary = res.summary;
  }
  v.wall = summary.value("wall_time_s", 0.0);
  v.min_gap = summary.value("contact_min_gap_over_thickness", 1.0);
  for (const auto& e : summary.value("gas_events", nlohmann::json::array()))
    if (std::isnan(v.opening)) v.opening = e.at("time").get<double>();
  read_history(dir + "/history.csv", v);
  return v;
}

}  // namespace

CaseResult one_fold_tube_case(const CaseContext& ctx) {
  CaseResult r;
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(ctx.case_dir + "/scene.json"));
  if (ctx.full) scene["mesh"]["edge_length"] = 0.004;
  // (a): the scene with its fold line driven by the moment law (l = the whole link, free end).
  nlohmann::json moment_scene = scene;
  moment_scene["drives"]["hinges"][0] = {{"fold_z", 0.1}, {"drive", true}, {"link_length", 0.1},
                                         {"downstream", "c1"}, {"couple", "links"}};
  // The moment drive is also run with the FE reference: the same couple on the other solver.
  struct Setup {
    std::string name;
    const nlohmann::json* scene;
    bool fem;
  };
  const std::vector<Setup> setups = {{"moment_springmass", &moment_scene, false},
                                     {"moment_fem", &moment_scene, true},
                                     {"pressure_springmass", &scene, false},
                                     {"pressure_fem", &scene, true}};
  std::vector<Variant> vs;
  for (const Setup& s : setups)
    if (ctx.part.empty() || ctx.part == s.name) vs.push_back(run_variant(ctx, s.name, *s.scene, s.fem));
  if (vs.empty()) throw std::invalid_argument("one_fold_tube has no part \"" + ctx.part + "\" (see ctest_parts.txt)");

  std::vector<std::vector<double>> rows;
  nlohmann::json table = nlohmann::json::object();
  std::vector<double> t175;
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Variant& v = vs[k];
    for (std::size_t i = 0; i < v.t.size(); ++i)
      rows.push_back({double(k), v.t[i], v.p0[i], v.p1[i], v.angle[i], v.tip_speed[i], v.tip_acc[i]});
    const double a90 = time_passing(v, 90), a150 = time_passing(v, 150), a175 = time_passing(v, 175);
    t175.push_back(a175);
    table[v.name] = {{"complete", v.complete},       {"opening_time_s", v.opening},
                     {"contact_min_gap_over_h_every_step", v.min_gap},
                     {"final_gauge_c0_pa", v.p0.back()}, {"final_gauge_c1_pa", v.p1.back()},
                     {"angle_initial_deg", v.angle.front()}, {"angle_at_0.9s_deg", value_at(v.t, v.angle, 0.9)},
                     {"angle_final_deg", v.angle.back()}, {"t_90_s", a90}, {"t_150_s", a150}, {"t_175_s", a175},
                     {"wall_s", v.wall}};
    if (!ctx.quiet)
      std::cerr << "  " << v.name << ": opening " << v.opening << " s, final " << v.p0.back() << " / " << v.p1.back()
                << " Pa, angle " << v.angle.front() << " -> " << v.angle.back() << " deg; 90/150/175 deg at " << a90
                << " / " << a150 << " / " << a175 << " s (" << v.wall << " s wall)\n";
    const std::string n = v.name + ": ";
    r.at_least(n + "ran to its end (1 = complete)", v.complete ? 1.0 : 0.0, 1.0);
    r.at_most(n + "|opening time - 0.9 s| [s]", std::abs(v.opening - 0.9), 0.05);
    r.at_most(n + "|final p_c0 / 35 kPa - 1|", std::abs(v.p0.back() / 35e3 - 1), 0.02);
    r.at_most(n + "|final p_c1 / 35 kPa - 1|", std::abs(v.p1.back() / 35e3 - 1), 0.02);
    r.at_most(n + "|initial fold angle - 40 deg|", std::abs(v.angle.front() - 40), 2.0);
    r.at_most(n + "|final fold angle - 180 deg|", std::abs(v.angle.back() - 180), 2.0);
  }
  r.data["variants"] = table;
  if (!ctx.part.empty()) return r;  // one part: its own criteria; the whole case draws the figures
  // Spread between the variants (largest minus smallest); (a) is the paper's method, (b) and (c)
  // the same pressure-driven physics in two discretisations.
  auto spread = [&](const std::vector<double>& v, std::size_t from, std::size_t to) {
    const auto [lo, hi] = std::minmax_element(v.begin() + from, v.begin() + to);
    return *hi - *lo;
  };
  std::vector<double> openings;
  for (const Variant& v : vs) openings.push_back(v.opening);
  r.data["spread_t_175_s_all"] = spread(t175, 0, 4);
  r.data["spread_t_175_s_moment_driven"] = spread(t175, 0, 2);
  r.data["spread_t_175_s_pressure_driven"] = spread(t175, 2, 4);
  r.data["spread_opening_s_all"] = spread(openings, 0, 4);
  r.data["spread_opening_s_moment_driven"] = spread(openings, 0, 2);
  r.data["spread_opening_s_pressure_driven"] = spread(openings, 2, 4);
  write_csv(ctx.out_dir + "/one_fold_tube.csv",
            {"variant", "time", "p_gauge_c0", "p_gauge_c1", "fold_angle_deg", "tip_speed", "tip_acceleration"}, rows);
  const std::string csv = ctx.out_dir + "/one_fold_tube.csv";
  make_figure(r, ctx, "one_fold_tube.py", {csv, "pressures"}, "fig12_pressures.png");
  make_figure(r, ctx, "one_fold_tube.py", {csv, "angle"}, "fig13_fold_angle.png");
  make_figure(r, ctx, "one_fold_tube.py", {csv, "tip"}, "tip_history.png");
  return r;
}

INFLATE_REGISTER_CASE(one_fold_tube,
                      "paper Fig 12-13: opening at 0.9 s, 35 kPa, fold angle 40 -> 180 deg (pressure-driven spring-mass)",
                      one_fold_tube_case)

}  // namespace verification
