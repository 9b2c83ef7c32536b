// Case `contact_stability_map`: penalty stiffness x time step grid on the sheet-drop scene
// (short runs): stable (finite, energy growth < 10 %) and penetration-free (no intersection,
// penetration < 50 % h*) or not, against the bound k_p <= 0.25 m_min / dt^2 of papers/physics.md §2
// (contact::stable_stiffness). Three damping ratios: 0 (the criterion), 0.5 (papers/physics.md's lower
// end, criterion) and 1 (measured: explicit contact damping is not covered by that bound).

#include "verification/case.hpp"
#include "verification/support/contact_scene.hpp"

#include <cmath>
#include <iostream>

namespace verification {

namespace cs = contact_scene;

CaseResult contact_stability_map_case(const CaseContext& ctx) {
  CaseResult r;
  const double h = 5e-4, growth_limit = 0.1, penetration_limit = 0.5;
  const int n = ctx.full ? 20 : 10;
  const double t_end = 0.02;  // the impact is at ~14 ms
  const cs::Scene sc = cs::sheet_drop(0.2, n, 2 * h, 9.81, h);
  const double dt_membrane = cs::membrane_dt(sc);
  const std::vector<double> masses = cs::contact_masses(sc);
  const double m_min = contact::smallest_mass(masses);
  const std::vector<double> dt_factors = {0.25, 0.5, 0.9};
  const std::vector<double> k_factors = {0.1, 0.3, 0.5, 1, 2, 4, 8, 16, 32};
  const std::vector<double> zetas = {0.0, 0.5, 1.0};

  std::vector<std::vector<double>> rows;
  nlohmann::json points = nlohmann::json::array();
  double wall = 0;
  // per zeta: failing points at or below 0.5 k_stable, failing points above k_stable,
  // largest k / k_stable with every dt stable and penetration-free
  std::vector<int> bad_below(zetas.size(), 0), bad_above(zetas.size(), 0);
  std::vector<double> largest_ok(zetas.size(), 0);
  for (std::size_t iz = 0; iz < zetas.size(); ++iz) {
    std::vector<bool> ok_all(k_factors.size(), true);
    for (double f : dt_factors)
      for (std::size_t ik = 0; ik < k_factors.size(); ++ik) {
        const double c = k_factors[ik];
        cs::RunOptions o;
        o.dir = ctx.out_dir + "/runs/zeta" + std::to_string(zetas[iz]).substr(0, 3) + "_dt" +
                std::to_string(f).substr(0, 4) + "_k" + std::to_string(c).substr(0, 4);
        o.vtu_states = 0;  // 81 short runs: the map is the output
        o.dt = f * dt_membrane;
        const double k_stable = contact::stable_stiffness(masses, o.dt);
        o.stiffness = c * k_stable;
        o.thickness = h;
        o.zeta = zetas[iz];
        o.t_end = t_end;
        o.sample_every = static_cast<int>(std::max(1L, std::lround(t_end / o.dt) / 25));
        o.stop_growth = 1.0;  // far beyond the 10 % limit: stop, the point is unstable
        const cs::RunRecord rec = cs::run(sc, o);
        wall += rec.wall_seconds;
        const bool stable = rec.finite && rec.max_energy_growth < growth_limit;
        const bool pen_free = rec.intersecting_pairs == 0 && rec.max_penetration < penetration_limit;
        const bool ok = stable && pen_free;
        if (!ok) ok_all[ik] = false;
        if (!ok && c <= 0.5) ++bad_below[iz];
        if (!ok && c > 1.0) ++bad_above[iz];
        rows.push_back({zetas[iz], f, c, o.dt, o.stiffness, stable ? 1.0 : 0.0, pen_free ? 1.0 : 0.0,
                        rec.max_energy_growth, rec.max_penetration, static_cast<double>(rec.intersecting_pairs),
                        static_cast<double>(rec.steps), rec.finite ? 1.0 : 0.0});
        points.push_back({{"zeta", zetas[iz]}, {"dt_over_membrane_bound", f}, {"k_over_k_stable", c},
                          {"stable", stable}, {"penetration_free", pen_free},
                          {"energy_growth", rec.max_energy_growth}, {"max_penetration", rec.max_penetration},
                          {"intersecting_pairs", rec.intersecting_pairs}, {"steps", rec.steps}});
        if (!ctx.quiet && !ok)
          std::cerr << "  zeta " << zetas[iz] << ", dt " << f << " x membrane bound, k " << c << " x k_stable: "
                    << (stable ? "" : "unstable ") << (pen_free ? "" : "penetrating ") << "(growth "
                    << rec.max_energy_growth << ", penetration " << rec.max_penetration << ")\n";
      }
    for (std::size_t ik = 0; ik < k_factors.size() && ok_all[ik]; ++ik) largest_ok[iz] = k_factors[ik];
  }
  write_csv(ctx.out_dir + "/map.csv",
            {"zeta", "dt_over_membrane_bound", "k_over_k_stable", "dt", "k_p", "stable", "penetration_free",
             "energy_growth", "max_penetration", "intersections", "steps", "finite"},
            rows);
  r.data["points"] = points;
  r.data["cells_per_side"] = n;
  r.data["h_star_m"] = h;
  r.data["dt_membrane_bound_s"] = dt_membrane;
  r.data["m_min_kg"] = m_min;
  r.data["k_stable_rule"] = "contact::stable_stiffness = 0.25 m_min / dt^2 (papers/physics.md: k_p <~ 0.25 m/dt^2)";
  r.data["stable_definition"] = "finite and max (E - E0)/E0 < 0.1 over 20 ms (E0 = M g (z0 - h*))";
  r.data["penetration_free_definition"] = "0 intersecting pairs at 25 sampled states and max (h* - |d|)/h* < 0.5";
  for (std::size_t iz = 0; iz < zetas.size(); ++iz) {
    const std::string z = "zeta_" + std::to_string(zetas[iz]).substr(0, 3);
    r.data[z + "_failing_points_k_le_0.5"] = bad_below[iz];
    r.data[z + "_failing_points_k_gt_1"] = bad_above[iz];
    r.data[z + "_largest_k_over_k_stable_ok_at_every_dt"] = largest_ok[iz];
  }
  r.data["wall_seconds"] = wall;
  if (!ctx.quiet)
    std::cerr << "  largest k / k_stable fine at every dt: " << largest_ok[0] << " (zeta 0), " << largest_ok[1]
              << " (zeta 0.5), " << largest_ok[2] << " (zeta 1)\n";
  r.at_most("zeta = 0: points with k_p <= 0.5 k_stable unstable or penetrating", bad_below[0], 0.0);
  r.at_least("zeta = 0: points with k_p > k_stable unstable or penetrating (the map shows a boundary)", bad_above[0], 1.0);
  r.at_most("zeta = 0.5: points with k_p <= 0.5 k_stable unstable or penetrating", bad_below[1], 0.0);
  make_figure(r, ctx, "contact_stability_map.py", {ctx.out_dir + "/map.csv", std::to_string(m_min)},
              "contact_stability_map.png");
  return r;
}

INFLATE_REGISTER_CASE(contact_stability_map,
                      "penalty stiffness x time step: stable below 0.25 m/dt^2, boundary above",
                      contact_stability_map_case)

}  // namespace verification
