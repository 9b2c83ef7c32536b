// Case `cable_catenary`: a cable hanging under gravity between two supports at different heights
// (mechanics/cable.hpp, Eq C1-C5), relaxed to rest by mass-proportional damping through `inflate
// run` (the scene of this folder, mesh.shape "none"), against the exact elastic catenary
// (verification/exact/elastic_catenary.hpp, Eq C6-C7, papers/cables.md §3) at 4 ... 128 segments
// (--full: to 512): sag of the material midpoint, horizontal tension, both vertical support
// reactions and the largest node position error, with their observed orders in the number of
// segments. The lumped chain is the midpoint rule of Eq C6-C7 (papers/cables.md §4): order 2.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "apps/scene.hpp"
#include "verification/case.hpp"
#include "verification/exact/elastic_catenary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

namespace verification {

namespace {

namespace ia = inflate_app;

struct Level {
  int segments = 0;
  double err_sag = 0, err_H = 0, err_VA = 0, err_VB = 0, err_pos = 0;
  double H = 0, VA = 0, VB = 0, sag = 0;
  double balance = 0, dt = 0, dt_bound = 0, dt_expected = 0, wall = 0;
  long steps = 0;
  bool steady = false;
};

}  // namespace

CaseResult cable_catenary_case(const CaseContext& ctx) {
  CaseResult r;
  const ia::Scene base = ia::load_scene(ctx.case_dir + "/scene.json");
  const ia::CableSpec& spec = base.cables.at(0);
  const double g = 9.81;
  ElasticCatenary exact;
  exact.span = spec.to.point[0] - spec.from.point[0];
  exact.height = spec.to.point[2] - spec.from.point[2];
  exact.length = spec.length;
  exact.axial_stiffness = spec.material.axial_stiffness();
  exact.weight = spec.material.mass_per_length() * g;
  exact.solve();
  const double sag_exact = exact.sag(0.5 * exact.length);
  r.data["exact"] = {{"H_N", exact.H}, {"V_A_N", exact.V}, {"V_B_N", exact.reaction_b()},
                     {"midpoint_sag_m", sag_exact}, {"max_strain", exact.tension(exact.length) / exact.axial_stiffness}};
  if (!ctx.quiet)
    std::cerr << "  exact elastic catenary: H = " << exact.H << " N, V_A = " << exact.V << " N, V_B = " << exact.reaction_b()
              << " N, midpoint sag " << sag_exact << " m\n";

  std::vector<int> counts = {4, 8, 16, 32, 64, 128};
  if (ctx.full) counts.insert(counts.end(), {256, 512});
  std::vector<Level> levels;
  std::vector<std::vector<double>> shape_rows;
  for (int n : counts) {
    nlohmann::json cables = base.source.at("cables");
    cables[0]["segments"] = n;
    const ia::Scene sc = ia::patched(base, {{"cables", cables}});
    const ia::Model m = ia::assemble_model(sc);
    ia::RunOptions opt;
    opt.quiet = true;
    const ia::RunResult res = ia::run_solver(m, "springmass", ctx.out_dir + "/segments_" + std::to_string(n), opt);
    const std::vector<int>& nodes = m.cable_info.at(0).nodes;
    const std::vector<double>& x = res.final_positions;
    Level L;
    L.segments = n;
    L.steady = res.status == "steady";
    L.steps = res.summary.value("steps", 0L);
    L.balance = res.summary.value("energy_balance_error_rel", 1.0);
    L.dt = res.summary.value("dt", 0.0);
    L.dt_bound = res.summary.value("dt_stable_bound", 0.0);
    L.dt_expected = spec.length / n / spec.material.wave_speed();
    L.wall = res.summary.value("wall_time_s", 0.0);
    // Reactions: the support holds the end segment's pull and the end node's own lumped weight
    // (rho A L/2n g), which the held node never passes on.
    const std::vector<double> t = m.cables.tensions(x.data());
    const double m_end = 0.5 * spec.material.mass_per_length() * spec.length / n;
    auto unit = [&](int a, int b, int c) {
      const double dx = x[3 * b] - x[3 * a], dz = x[3 * b + 2] - x[3 * a + 2];
      return (c == 0 ? dx : dz) / std::hypot(dx, dz);
    };
    const int a0 = nodes[0], a1 = nodes[1], b0 = nodes[n], b1 = nodes[n - 1];
    L.H = t[0] * unit(a0, a1, 0);
    L.VA = -t[0] * unit(a0, a1, 2) + m_end * g;
    L.VB = -t[n - 1] * unit(b0, b1, 2) + m_end * g;
    for (int j = 0; j <= n; ++j) {
      const auto p = exact.position(exact.length * j / n);
      L.err_pos = std::max(L.err_pos, std::hypot(x[3 * nodes[j]] - p[0], x[3 * nodes[j] + 2] - p[1]) / exact.span);
      if (n == counts.front() || n == 16) shape_rows.push_back({double(n), x[3 * nodes[j]], x[3 * nodes[j] + 2]});
    }
    const int mid = nodes[n / 2];
    L.sag = x[3 * mid] * exact.height / exact.span - x[3 * mid + 2];
    L.err_sag = std::abs(L.sag / sag_exact - 1);
    L.err_H = std::abs(L.H / exact.H - 1);
    L.err_VA = std::abs(L.VA / exact.V - 1);
    L.err_VB = std::abs(L.VB / exact.reaction_b() - 1);
    if (!ctx.quiet)
      std::cerr << "  " << n << " segments: " << res.status << " after " << L.steps << " steps; errors sag " << L.err_sag
                << ", H " << L.err_H << ", V_A " << L.err_VA << ", V_B " << L.err_VB << ", position " << L.err_pos << "\n";
    levels.push_back(L);
  }

  std::vector<std::vector<double>> rows;
  std::vector<double> h, e_sag, e_H, e_VA, e_VB, e_pos;
  nlohmann::json table = nlohmann::json::array();
  for (const Level& L : levels) {
    rows.push_back({double(L.segments), exact.length / L.segments, L.sag, L.H, L.VA, L.VB, L.err_sag, L.err_H, L.err_VA,
                    L.err_VB, L.err_pos, double(L.steps), L.wall});
    h.push_back(exact.length / L.segments);
    e_sag.push_back(L.err_sag), e_H.push_back(L.err_H), e_VA.push_back(L.err_VA), e_VB.push_back(L.err_VB);
    e_pos.push_back(L.err_pos);
    table.push_back({{"segments", L.segments}, {"sag_m", L.sag}, {"H_N", L.H}, {"V_A_N", L.VA}, {"V_B_N", L.VB},
                     {"error_sag", L.err_sag}, {"error_H", L.err_H}, {"error_V_A", L.err_VA}, {"error_V_B", L.err_VB},
                     {"error_position_over_span", L.err_pos}, {"steps", L.steps}, {"status_steady", L.steady},
                     {"energy_balance_error_rel", L.balance}, {"wall_s", L.wall}});
  }
  r.data["levels"] = table;
  const std::string csv = ctx.out_dir + "/convergence.csv";
  write_csv(csv, {"segments", "segment_length", "sag", "H", "V_A", "V_B", "error_sag", "error_H", "error_V_A", "error_V_B",
                  "error_position", "steps", "wall_s"},
            rows);
  write_csv(ctx.out_dir + "/nodes.csv", {"segments", "x", "z"}, shape_rows);
  std::vector<std::vector<double>> exact_rows;
  for (int k = 0; k <= 200; ++k) {
    const auto p = exact.position(exact.length * k / 200);
    exact_rows.push_back({p[0], p[1]});
  }
  write_csv(ctx.out_dir + "/exact.csv", {"x", "z"}, exact_rows);

  const double p_sag = fitted_order(h, e_sag), p_H = fitted_order(h, e_H), p_VA = fitted_order(h, e_VA),
               p_VB = fitted_order(h, e_VB), p_pos = fitted_order(h, e_pos);
  r.data["fitted_orders"] = {{"sag", p_sag}, {"H", p_H}, {"V_A", p_VA}, {"V_B", p_VB}, {"position", p_pos}};
  r.data["observed_orders_sag"] = observed_orders(h, e_sag);
  r.data["observed_orders_H"] = observed_orders(h, e_H);
  if (!ctx.quiet)
    std::cerr << "  fitted orders: sag " << p_sag << ", H " << p_H << ", V_A " << p_VA << ", V_B " << p_VB << ", position "
              << p_pos << "\n";

  int steady = 0;
  double worst_balance = 0, worst_bound = 0;
  for (const Level& L : levels) {
    steady += L.steady;
    worst_balance = std::max(worst_balance, L.balance);
    worst_bound = std::max(worst_bound, std::abs(L.dt_bound / L.dt_expected - 1));
  }
  const Level& fine = levels.back();
  // The energy balance is an identity of central differences for linear forces only; here the
  // slack start snaps segments taut (a kink in the force), so the balance error is the scheme's and
  // shrinks with the step: the finest level is run again at a third of the step. (The scene's
  // dt_safety is 0.7: at 0.9 the snap of the 512-segment chain gains 10 % and trips the
  // divergence guard; papers/cables.md §4.) The cable stores
  // 2.3 % of the work done by gravity at rest (0.40 J of 16.9 J): a cable energy missing from the
  // book would be an error of 2.3e-2; 1e-3 allows 2x the worst measured (4.6e-4, 4 segments).
  double balance_third = 1;
  {
    nlohmann::json cables = base.source.at("cables");
    cables[0]["segments"] = fine.segments;
    const ia::Model m = ia::assemble_model(ia::patched(base, {{"cables", cables}, {"time", {{"dt_safety", base.time.dt_safety / 3}}}}));
    ia::RunOptions opt;
    opt.quiet = true;
    const ia::RunResult res = ia::run_solver(m, "springmass", ctx.out_dir + "/segments_" + std::to_string(fine.segments) + "_dt_third", opt);
    balance_third = res.summary.value("energy_balance_error_rel", 1.0);
    r.data["cable_strain_energy_over_external_work_finest"] =
        res.summary.value("cable_strain_energy", 0.0) / res.summary.value("external_work", 1.0);
  }
  r.data["energy_balance_finest"] = fine.balance;
  r.data["energy_balance_finest_third_of_the_step"] = balance_third;
  if (!ctx.quiet)
    std::cerr << "  energy balance at the finest level: " << fine.balance << " (dt), " << balance_third << " (dt/3)\n";
  r.at_least("levels relaxed to steady", steady, static_cast<double>(levels.size()));
  r.at_most("max energy-balance error (relative) over the levels", worst_balance, 1e-3);
  r.at_most("energy-balance error at dt/3 over that at dt, finest level (the scheme's error shrinks)", balance_third / fine.balance, 0.5);
  // Second order (midpoint rule, papers/cables.md §4): the fitted slopes within 0.2 of 2.
  for (auto [name, p] : {std::pair<const char*, double>{"sag", p_sag}, {"H", p_H}, {"V_A", p_VA}, {"V_B", p_VB}, {"position", p_pos}}) {
    r.at_least(std::string("fitted order, ") + name, p, 1.8);
    r.at_most(std::string("fitted order, ") + name, p, 2.2);
  }
  // The finest level's errors: C h^2 with the constants of the coarse levels (papers/cables.md §4).
  r.at_most("error of the midpoint sag at the finest level", fine.err_sag, 2e-4 * std::pow(64.0 / fine.segments, 2));
  r.at_most("error of H at the finest level", fine.err_H, 2e-4 * std::pow(64.0 / fine.segments, 2));
  r.at_most("max node position error / span at the finest level", fine.err_pos, 2e-4 * std::pow(64.0 / fine.segments, 2));

  make_figure(r, ctx, "series_loglog.py",
              {"Elastic catenary: lumped cable vs exact (Irvine)", "segment length L0/n [m]", "relative error", "--slope", "2",
               csv, "segment_length", "error_sag", "midpoint sag", csv, "segment_length", "error_H", "horizontal tension H",
               csv, "segment_length", "error_V_A", "reaction V_A", csv, "segment_length", "error_V_B", "reaction V_B", csv,
               "segment_length", "error_position", "max node position / span"},
              "cable_catenary_convergence.png");
  make_figure(r, ctx, "cable_catenary_shape.py", {ctx.out_dir + "/nodes.csv", ctx.out_dir + "/exact.csv"},
              "cable_catenary_shape.png");
  return r;
}

INFLATE_REGISTER_CASE(cable_catenary, "cable under gravity between two supports vs the exact elastic catenary (Irvine), order in segments", cable_catenary_case)

}  // namespace verification
