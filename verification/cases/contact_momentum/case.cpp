// Case `contact_momentum`: two free sheets thrown at each other in free space collide through
// the penalty self-contact (papers/physics.md §2: +F n on A, -w_m F n on the triangle nodes). The total
// linear momentum must stay at its initial value 0 to round-off; angular momentum drift reported.

#include "verification/case.hpp"
#include "verification/support/contact_scene.hpp"

#include <cmath>
#include <iostream>

namespace verification {

namespace {

namespace cs = contact_scene;

nlohmann::json summary(const cs::RunRecord& r, double mu) {
  return {{"friction_mu", mu},
          {"steps", r.steps},
          {"finite", r.finite},
          {"max_momentum_kg_m_per_s", r.max_momentum},
          {"max_momentum_scale_kg_m_per_s", r.max_momentum_scale},
          {"max_momentum_over_scale", r.max_momentum / r.max_momentum_scale},
          {"angular_scale_kg_m2_per_s", r.max_angular_scale},
          {"angular_drift_vn_over_scale", r.angular_drift / r.max_angular_scale},
          {"angular_drift_discrete_over_scale", r.angular_discrete_drift / r.max_angular_scale},
          {"max_active_pairs", r.max_active_pairs},
          {"max_penetration_over_h", r.max_penetration},
          {"states_checked", r.states_checked},
          {"intersecting_pairs", r.intersecting_pairs},
          {"wall_seconds", r.wall_seconds}};
}

}  // namespace

CaseResult contact_momentum_case(const CaseContext& ctx) {
  CaseResult r;
  const double h = 5e-4, side = 0.2;
  const int n = ctx.full ? 20 : 10;
  const double z0 = 3 * h, accel = 100, t_throw = 2e-3, tilt = 0.3 * M_PI / 180, t_end = 12e-3;
  const cs::Scene sc = cs::thrown_sheets(side, n, z0, accel, t_throw, tilt);
  const double dt = 0.9 * cs::membrane_dt(sc);
  const double k_stable = contact::stable_stiffness(cs::contact_masses(sc), dt);
  const double k_factor = 0.5, zeta = 0.5;
  auto options = [&](const std::string& label, double mu) {
    cs::RunOptions o;
    o.dir = ctx.out_dir + "/runs/" + label;
    o.dt = dt;
    o.stiffness = k_factor * k_stable;
    o.thickness = h;
    o.zeta = zeta;
    o.friction = mu;
    o.t_end = t_end;
    o.sample_every = static_cast<int>(std::max(1L, std::lround(t_end / dt) / 100));
    return o;
  };
  const cs::RunRecord frictionless = cs::run(sc, options("frictionless", 0));
  const cs::RunRecord friction = cs::run(sc, options("friction_0.3", 0.3));
  write_csv(ctx.out_dir + "/frictionless.csv", cs::sample_header(), cs::sample_rows(frictionless, h));
  write_csv(ctx.out_dir + "/friction.csv", cs::sample_header(), cs::sample_rows(friction, h));

  r.data["sheet_side_m"] = side;
  r.data["cells_per_side"] = n;
  r.data["h_star_m"] = h;
  r.data["dt_s"] = dt;
  r.data["k_over_k_stable"] = k_factor;
  r.data["zeta"] = zeta;
  r.data["throw"] = {{"acceleration_m_per_s2", accel}, {"duration_s", t_throw},
                     {"approach_speed_each_m_per_s", accel * t_throw}};
  r.data["frictionless"] = summary(frictionless, 0);
  r.data["friction_0.3"] = summary(friction, 0.3);
  r.data["wall_seconds"] = frictionless.wall_seconds + friction.wall_seconds;
  const double p_rel = frictionless.max_momentum / frictionless.max_momentum_scale;
  const double p_rel_f = friction.max_momentum / friction.max_momentum_scale;
  const double j_rel = frictionless.angular_discrete_drift / frictionless.max_angular_scale;
  if (!ctx.quiet)
    std::cerr << "  max |P| / max sum m|v|: " << p_rel << " (mu = 0), " << p_rel_f << " (mu = 0.3); angular drift "
              << frictionless.angular_drift / frictionless.max_angular_scale << " (v_n), " << j_rel
              << " (discrete); active pairs up to " << frictionless.max_active_pairs << "\n";
  r.at_least("sheets came into contact: max active pairs (mu = 0)", frictionless.max_active_pairs, 1.0);
  r.at_most("runs finite (0 = yes)", frictionless.finite && friction.finite ? 0.0 : 1.0, 0.0);
  r.at_most("max |sum m v| / max sum m |v|, mu = 0", p_rel, 1e-12);
  r.at_most("max |sum m v| / max sum m |v|, mu = 0.3", p_rel_f, 1e-12);
  r.at_most("discrete angular momentum sum m x_n x v_{n+1/2}: drift / scale after the throw, mu = 0", j_rel, 1e-12);
  r.at_most("intersecting triangle pairs, sampled states of both runs",
            frictionless.intersecting_pairs + friction.intersecting_pairs, 0.0);
  make_figure(r, ctx, "contact_momentum.py", {ctx.out_dir + "/frictionless.csv", ctx.out_dir + "/friction.csv"},
              "contact_momentum.png");
  return r;
}

INFLATE_REGISTER_CASE(contact_momentum,
                      "two sheets thrown at each other: linear momentum conserved to round-off",
                      contact_momentum_case)

}  // namespace verification
