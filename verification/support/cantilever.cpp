// The wrinkling-cantilever protocol (papers/hinge_law.md §8), shared by cases
// `cantilever_springmass` and `cantilever_fem`.

#include "verification/support/cantilever.hpp"

#include "apps/run_loop.hpp"
#include "mechanics/hinge_drive.hpp"
#include "mechanics/hinge_law.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <tuple>

namespace verification {

namespace {
using geometry::Vec3;
namespace hinge = mechanics::hinge;

// The tension-field model wrinkles where the smaller principal STRESS reaches 0 (Miller-Hedgepeth),
// i.e. the stress criterion, for which the section law is Eq 26-28 with nu = 0 (onset T = 1/2,
// papers/hinge_law.md §8). papers/physics.md's (1 - 2 nu)/2 belongs to the strain criterion.
constexpr double nu_stress_criterion = 0.0;

struct Setup {
  // L/r = 20: the exact law is a slender-beam result (a section law in the moment alone); at
  // L/r = 10 the transverse shear creases the wrinkled wall at the clamp (papers/hinge_law.md §8).
  double radius = 0.012, length = 0.24;  // reference tube [m]
  double edge = 0.0025;                  // target edge length [m] (30 nodes around)
  double pressure = 5e3;                 // gauge pressure [Pa]: hoop strain 0.45 %, tan psi <= 0.05
  // Quasi-static stages by dynamic relaxation: undamped central differences with kinetic damping
  // (a restart from rest at every kinetic-energy peak, papers/hinge_law.md §8). Viscous damping
  // tuned to mode 1 is overdamped for the softening modes near collapse (the tangent compliance
  // at the base is 71x the elastic one at T = 0.9) and leaves a creep the steady test mistakes
  // for collapse; kinetic damping adapts to whichever mode carries the energy.
  double alpha = 0;                      // mass-proportional damping [1/s]
  bool kinetic_damping = true;
  int kinetic_damping_falling = 3;       // restart after this many steps of falling kinetic energy
  double inflation_time = 0.03;          // zero-load inflation [s]
  double ramp_time = 4e-3;               // load ramp between stages [s]
  double max_hold = 0.3;                 // longest hold per stage [s]
  // Steady (a stage's until_steady): over one window the tip rim's centroid moved less than
  // settle_tol x its displacement from the reference, and the static residual
  // |F_int + F_p + F_tip| / |F_ext| is below residual_tol.
  double settle_window = 2e-3;           // [s]
  double settle_tol = 2e-4;
  double residual_tol = 1e-6;
  // A tip displacement beyond which the tube has collapsed (the stage ends at once): L / 2, a
  // section rotation of ~30 deg about the base, far beyond the largest steady stage.
  double runaway_displacement = 0.12;    // [m]
  mechanics::Material material{1.08e8, 0.3, 910, 104e-6};  // the one-fold-tube film (papers/physics.md §6)
};

Vec3 node(const std::vector<double>& x, int i) { return Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]); }

// Least-squares plane z = a + b y + c x through a ring's nodes (tip load along +y, bending
// about x): returns (a, b, c); the section rotation is tan psi = -b.
Eigen::Vector3d ring_plane(const std::vector<int>& nodes, const std::vector<double>& x) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i : nodes) {
    const Eigen::Vector3d row(1.0, x[3 * i + 1], x[3 * i]);
    A += row * row.transpose();
    b += row * x[3 * i + 2];
  }
  return A.ldlt().solve(b);
}
double ring_tan_psi(const std::vector<int>& nodes, const std::vector<double>& x) { return -ring_plane(nodes, x)[1]; }

// Flattening of a ring in the bending plane: the cos 2 theta Fourier coefficient of its radius
// about its centroid, in its least-squares plane, theta measured from the bending axis x, over
// the mean radius [-]. > 0: narrower in the bending plane (y) than across it (Brazier).
double ring_flattening(const std::vector<int>& nodes, const std::vector<double>& x) {
  const Eigen::Vector3d pl = ring_plane(nodes, x);
  const Vec3 n = Vec3(-pl[2], -pl[1], 1.0).normalized();
  const Vec3 ex = (Vec3::UnitX() - n.x() * n).normalized(), ey = n.cross(ex);
  Vec3 c = Vec3::Zero();
  for (int i : nodes) c += node(x, i);
  c /= static_cast<double>(nodes.size());
  double mean = 0, a2 = 0;
  for (int i : nodes) {
    const Vec3 d = node(x, i) - c;
    const double u = d.dot(ex), v = d.dot(ey), rho = std::hypot(u, v), th = std::atan2(v, u);
    mean += rho;
    a2 += rho * std::cos(2 * th);
  }
  return 2 * a2 / mean;
}

struct StagePoint {
  double T_target = 0, T = 0, slope = 0, exact = 0, exact_strain = 0, hold = 0;
  double segment = 0, segment_exact = 0;  // Y'(xi) - Y'(xi_inner), measured and exact
  double wrinkled_min_T = NAN;  // smallest local T of a wrinkled interior wall element
  double interior_max_T = 0;    // largest local T of any interior wall element
  int wrinkled = 0;
  double residual = 0;  // |F_int + F_p + F_tip| / |F_p| at the end of the stage
  long restarts = 0;    // kinetic-damping restarts during the stage
  double crease = 0;  // axial displacement of the first wall ring's compressed extreme since inflation [m]
  bool steady = false;
};

// Profile rings: section rotation and flattening along the tube, at z = factor * r.
constexpr double profile_z_over_r[] = {0.5, 1, 2, 3, 4, 6, 8};

// Path of the other cantilever case's points in the sibling results folder ("" if absent).
std::string sibling_points(const CaseContext& ctx, const std::string& other) {
  const std::filesystem::path p = std::filesystem::path(ctx.out_dir).parent_path() / other / "cantilever_points.csv";
  return std::filesystem::exists(p) ? p.string() : std::string();
}

// The protocol as an `inflate run` scene (papers/hinge_law.md §8): the capped tube; while it
// inflates the base cap stays in its plane z = 0 (no section rotation) but follows the tube
// radially, rigid in-plane motion held at the four rim points on the axes; kinetic damping; then
// the stages: inflate at zero load, clamp (all dofs of the base cap and rim held: a rigid end
// fitting in its inflated shape, so the shear reaction spreads over the whole rim), and one stage
// per tip load (total [N] along +y shared by the tip rim nodes, a dead load), each ramped and held
// until steady.
nlohmann::json cantilever_scene(const Setup& s, const std::string& name, const std::vector<double>& tip_loads) {
  using nlohmann::json;
  const double tiny = 1e-9 * s.radius, far = 10.0;  // [m]
  json j;
  j["name"] = name;
  j["mesh"] = {{"shape", "tube"}, {"radius", s.radius}, {"length", s.length}, {"edge_length", s.edge},
               {"compartments", 1}, {"structured", true}};
  j["material"] = {{"youngs_modulus", s.material.youngs_modulus}, {"poisson_ratio", s.material.poisson_ratio},
                   {"density", s.material.density}, {"thickness", s.material.thickness}};
  j["membrane"] = {{"strain", "green"}, {"wrinkling", "tension_field"}};
  j["pressure"] = {{"gauge", s.pressure}};
  j["selections"] = json::array(
      {{{"name", "base_on_x_axis"}, {"groups", {"start_rim"}}, {"box", {{"min", {-far, -tiny, -far}}, {"max", {far, tiny, far}}}}},
       {{"name", "base_on_y_axis"}, {"groups", {"start_rim"}}, {"box", {{"min", {-tiny, -far, -far}}, {"max", {tiny, far, far}}}}},
       // Kinetic damping watches the wall's motion away from the ends: the slack outer annuli of
       // the flat end caps flap with ~1e-12 J and, counted in, trigger a restart every few steps,
       // which turns the relaxation into a crawl (residual stuck at 3e-4 after 0.1 s).
       {{"name", "wall_interior"}, {"groups", {"wall"}},
        {"box", {{"min", {-far, -far, s.radius * (1 + 1e-9)}}, {"max", {far, far, s.length - s.radius * (1 + 1e-9)}}}}}});
  j["boundary"] = {{"fixed", json::array({{{"group", "cap_start"}, {"components", "z"}},
                                          {{"group", "base_on_x_axis"}, {"components", "y"}},
                                          {{"group", "base_on_y_axis"}, {"components", "x"}}})}};
  // A restart once the watched energy has fallen for kinetic_damping_falling steps: at h = 1.5 mm
  // the spring-mass wall's energy has a per-step ripple which, taken for peaks, restarted it
  // every ~6 steps (papers/hinge_law.md §8).
  j["damping"] = {{"alpha", s.alpha}};
  if (s.kinetic_damping) j["damping"]["kinetic"] = {{"groups", {"wall_interior"}}, {"falling_steps", s.kinetic_damping_falling}};
  json stages = json::array({{{"name", "inflate"}, {"duration", s.inflation_time}},
                             {{"name", "clamp"}, {"fix", json::array({{{"group", "cap_start"}, {"components", "xy"}}})}}});
  for (std::size_t k = 0; k < tip_loads.size(); ++k)
    stages.push_back({{"name", "load_" + std::to_string(k)},
                      {"nodal_forces", json::array({{{"groups", {"end_rim"}}, {"force", {0.0, tip_loads[k], 0.0}}}})},
                      {"ramp_time", s.ramp_time},
                      {"until_steady", {{"max_time", s.max_hold}, {"window", s.settle_window}, {"groups", {"end_rim"}},
                                        {"tolerance", s.settle_tol}, {"residual", s.residual_tol},
                                        {"max_displacement", s.runaway_displacement}}}});
  j["stages"] = stages;
  j["time"] = {{"dt_safety", 0.9}};
  j["output"] = {{"interval", 0.1}, {"history_interval", 1e-3}};
  return j;
}

// The wrinkle state of every element at x (cell field "wrinkle_state": 0 taut, 1 wrinkled, 2 slack).
std::vector<double> wrinkle_states(const inflate_app::SolverAdapter& solver, const double* x) {
  for (geometry::VtuField& f : solver.cell_fields(x))
    if (f.name == "wrinkle_state") return std::move(f.values);
  throw std::logic_error("the solver writes no wrinkle_state cell field");
}

// The inflated radius (mean over the middle half of the wall) and length (tip rim centroid z) [m].
std::pair<double, double> inflated_size(const geometry::Mesh& mesh, const Setup& s, const double* x) {
  double radius = 0;
  int count = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vec3& q = mesh.positions[i];
    if (std::hypot(q.x(), q.y()) > 0.99 * s.radius && q.z() > 0.25 * s.length && q.z() < 0.75 * s.length) {
      radius += std::hypot(x[3 * i], x[3 * i + 1]);
      ++count;
    }
  }
  const std::vector<int>& tip_rim = mesh.node_groups.at("end_rim");
  double z = 0;
  for (int i : tip_rim) z += x[3 * i + 2];
  return {radius / count, z / static_cast<double>(tip_rim.size())};
}
}  // namespace

CaseResult run_cantilever(const CaseContext& ctx, const std::string& solver, const std::string& solver_label) {
  namespace ia = inflate_app;
  const auto wall0 = std::chrono::steady_clock::now();
  CaseResult r;
  Setup s;
  if (ctx.full) s.edge *= 0.6;
  const double E = s.material.youngs_modulus, t = s.material.thickness, nu = s.material.poisson_ratio;
  auto model_of = [&](const nlohmann::json& scene, const std::string& dir) {
    return ia::assemble_model(ia::parse_scene(scene.dump(), dir + "/scene.json"));
  };

  // 1. Inflate at zero load (the scene's first stages alone): the inflated radius and length
  //    define T and Y, and so the tip loads of the stages.
  double radius = 0, length = 0;
  {
    const std::string dir = ctx.out_dir + "/runs/inflation";
    const ia::Model model = model_of(cantilever_scene(s, ctx.id + "_inflation", {}), dir);
    ia::RunOptions opt;
    opt.quiet = true;
    opt.on_stage_end = [&](const ia::StageEnd& e) {
      if (e.index == 0) std::tie(radius, length) = inflated_size(model.mesh, s, e.view.x);
    };
    const ia::RunResult res = ia::run_solver(model, solver, dir, opt);
    if (!res.complete || !(radius > 0)) throw std::runtime_error("cantilever inflation: " + res.status);
  }
  const double p = s.pressure, mmax = M_PI * p * radius * radius * radius;
  // The load ladder: fine (0.025) across the wrinkling onset, which the onset bracket resolves;
  // under --full also fine along the wrinkled branch and towards the collapse. At CI resolution
  // the wrinkled branch and the approach to collapse go by 0.05 (20 stages, not 28): every
  // criterion is measured on the same stages, the collapse T to 0.05 instead of 0.025.
  std::vector<double> targets;
  if (ctx.full) {
    targets = {0.1, 0.2, 0.3, 0.4};
    for (int k = 0; k <= 14; ++k) targets.push_back(0.45 + 0.025 * k);
    for (double T : {0.85, 0.9, 0.925, 0.95, 0.975, 1.0, 1.025, 1.05, 1.1}) targets.push_back(T);
  } else {
    targets = {0.1, 0.25, 0.4};
    for (int k = 0; k <= 6; ++k) targets.push_back(0.45 + 0.025 * k);
    for (double T : {0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1}) targets.push_back(T);
  }
  std::vector<double> loads;  // [N]
  for (double T : targets) loads.push_back(T * mmax / length);

  // 2. The whole protocol: the same inflation, the clamp, the load stages.
  const std::string dir = ctx.out_dir + "/runs/cantilever";
  const nlohmann::json scene = cantilever_scene(s, ctx.id, loads);
  const ia::Model model = model_of(scene, dir);
  const geometry::Mesh& mesh = model.mesh;
  const std::vector<int>& tip_rim = mesh.node_groups.at("end_rim");
  const int n_tip = static_cast<int>(tip_rim.size());
  // The section rotation is read one radius inside the tip: the rim itself is distorted by the
  // nodal loads (papers/hinge_law.md §8).
  const double z_meas_ref = s.length - s.radius;
  const std::vector<int> meas_ring = mechanics::tube_ring_nodes(mesh, z_meas_ref, 0.99 * s.radius);
  const double z_meas = mesh.positions[meas_ring[0]].z();
  // A second ring 2 r from the base: the rotation between the two rings is free of the clamp's
  // own rotation.
  const std::vector<int> inner_ring = mechanics::tube_ring_nodes(mesh, 2 * s.radius, 0.99 * s.radius);
  const double z_inner = mesh.positions[inner_ring[0]].z();
  std::vector<std::vector<int>> profile_rings;
  std::vector<double> profile_z;
  for (double f : profile_z_over_r) {
    profile_rings.push_back(mechanics::tube_ring_nodes(mesh, f * s.radius, 0.99 * s.radius));
    profile_z.push_back(mesh.positions[profile_rings.back()[0]].z());
  }
  // The first wall ring beside the clamp: its axial displacement shows the crease (§8).
  double z_first = s.length;
  for (const Vec3& q : mesh.positions)
    if (std::hypot(q.x(), q.y()) > 0.99 * s.radius && q.z() > 1e-9) z_first = std::min(z_first, q.z());
  const std::vector<int> first_wall_ring = mechanics::tube_ring_nodes(mesh, z_first, 0.99 * s.radius);
  const double slope_scale = E * t / (p * length);  // Y' = slope_scale tan psi
  const double xi = z_meas / s.length, xi_inner = z_inner / s.length;

  // Measured at the end of each stage.
  double inflation_residual = NAN, tan0 = 0, tan0_inner = 0;
  std::vector<double> x_inflated, tan0_profile, flat0_profile;
  std::vector<StagePoint> pts;
  std::vector<std::vector<double>> profile_rows;
  long restarts_total = 0;
  ia::RunOptions opt;
  opt.quiet = true;
  opt.on_stage_end = [&](const ia::StageEnd& e) {
    const double* x = e.view.x;
    if (e.index == 0) {  // inflated: the zero of the slopes and flattenings
      const auto [rad, len] = inflated_size(mesh, s, x);
      if (rad != radius || len != length) throw std::logic_error("cantilever: the two inflations differ");
      inflation_residual = e.solver.relative_residual();
      x_inflated.assign(x, x + 3 * mesh.num_nodes());
      tan0 = ring_tan_psi(meas_ring, x_inflated);
      tan0_inner = ring_tan_psi(inner_ring, x_inflated);
      for (const auto& ring : profile_rings) {
        tan0_profile.push_back(ring_tan_psi(ring, x_inflated));
        flat0_profile.push_back(ring_flattening(ring, x_inflated));
      }
      if (!ctx.quiet)
        std::cerr << "  " << mesh.num_nodes() << " nodes, dt " << e.view.dt << " s; inflated r = " << radius << " m, L = "
                  << length << " m (residual " << inflation_residual << "); slope read at xi = " << xi << "\n";
      return;
    }
    if (e.index < 2) return;  // the clamp
    const std::size_t k = static_cast<std::size_t>(e.index - 2);
    const double load = loads[k];
    const std::vector<double> xs(x, x + 3 * mesh.num_nodes());
    // Wall moment at a section z [N m]: the tip load about the section centroid (the pressure on
    // the part beyond a cut acts through the cut's centroid).
    auto moment_at = [&](double z) {
      double m = 0;
      for (int i : tip_rim) m += (xs[3 * i + 2] - z) * load / n_tip;
      return m;
    };
    StagePoint sp;
    sp.T_target = targets[k];
    sp.steady = e.report.at("steady").get<bool>();
    sp.hold = e.report.at("hold_time").get<double>();
    sp.residual = e.report.at("relative_residual").get<double>();
    sp.restarts = e.report.value("kinetic_damping_restarts", 0L);
    restarts_total += sp.restarts;
    sp.slope = slope_scale * (ring_tan_psi(meas_ring, xs) - tan0);
    sp.T = moment_at(0.0) / mmax;
    for (int i : first_wall_ring) sp.crease = std::min(sp.crease, xs[3 * i + 2] - x_inflated[3 * i + 2]);
    sp.segment = sp.slope - slope_scale * (ring_tan_psi(inner_ring, xs) - tan0_inner);
    if (sp.T < 1) {
      sp.segment_exact = hinge::slope_at(sp.T, xi, nu_stress_criterion) - hinge::slope_at(sp.T, xi_inner, nu_stress_criterion);
      sp.exact = hinge::slope_at(sp.T, xi, nu_stress_criterion);
      sp.exact_strain = hinge::slope_at(sp.T, xi, nu);
    }
    // Along the tube: ring slope vs exact, and the flattening of the section against the
    // elastic Brazier estimate of a pressurised membrane ring, zeta = F^2 (p r / E t) / 4
    // (papers/hinge_law.md §8), with the exact local curvature F(T_local).
    for (std::size_t j = 0; j < profile_rings.size(); ++j) {
      const double zx = profile_z[j] / s.length, T_local = moment_at(profile_z[j]) / mmax;
      const double F_local = T_local < 1 ? hinge::curvature(T_local, nu_stress_criterion) : NAN;
      profile_rows.push_back({sp.T, profile_z[j] / s.radius, slope_scale * (ring_tan_psi(profile_rings[j], xs) - tan0_profile[j]),
                              sp.T < 1 ? hinge::slope_at(sp.T, zx, nu_stress_criterion) : NAN, T_local,
                              ring_flattening(profile_rings[j], xs) - flat0_profile[j],
                              F_local * F_local * p * radius / (4 * E * t), sp.steady ? 1.0 : 0.0});
    }
    // Wrinkling in the interior (2 r from either end) against the local moment.
    const std::vector<double> state = wrinkle_states(e.solver, x);
    for (int el : mesh.element_groups.at("wall")) {
      const auto& tri = mesh.triangles[el];
      const double zc = (mesh.positions[tri[0]].z() + mesh.positions[tri[1]].z() + mesh.positions[tri[2]].z()) / 3;
      if (zc < 2 * s.radius || zc > s.length - 2 * s.radius) continue;
      const double local = moment_at(zc) / mmax;
      sp.interior_max_T = std::max(sp.interior_max_T, local);
      if (state[el] != 1.0) continue;
      ++sp.wrinkled;
      if (!(local >= sp.wrinkled_min_T)) sp.wrinkled_min_T = local;
    }
    if (!ctx.quiet)
      std::cerr << "  T " << sp.T << "  Y'(xi) " << sp.slope << "  exact " << sp.exact << "  segment/exact " << sp.segment / sp.segment_exact
                << "  wrinkled " << sp.wrinkled << "  hold " << sp.hold << " s, restarts " << sp.restarts << ", wall "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() << " s"
                << (sp.steady ? "" : "  (not steady: collapsed)") << "\n";
    pts.push_back(sp);
  };
  const ia::RunResult res = ia::run_solver(model, solver, dir, opt);
  const double dt = res.summary.at("dt").get<double>();
  // The load level without equilibrium is the stage's target (the measured T of a collapsing tube
  // falls as its tip swings in and shortens the lever arm); a run that diverged in a stage
  // collapsed at that stage's target.
  double collapse_T = NAN;
  if (!pts.empty() && !pts.back().steady) collapse_T = pts.back().T_target;
  else if (res.status == "diverged" && pts.size() < targets.size()) collapse_T = targets[pts.size()];
  if (!ctx.quiet) std::cerr << "  run " << res.status << (res.summary.contains("message") ? ": " + res.summary["message"].get<std::string>() : "") << "\n";

  // 3. Criteria.
  // Onset bracket: the last stage without interior wrinkles bounds it from below by its largest
  // interior local T, the first stage with wrinkles from above by its smallest wrinkled local T.
  double onset_lo = NAN, onset_hi = NAN;
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (pts[k].wrinkled > 0) {
      onset_hi = pts[k].wrinkled_min_T;
      onset_lo = k > 0 ? pts[k - 1].interior_max_T : 0.0;
      break;
    }
  const double onset_ref = hinge::onset_moment_ratio(nu_stress_criterion);
  double worst_residual = 0;
  double worst = 0, worst_strain = 0, worst_elastic = 0, worst_segment = 0, highest_steady = 0;
  std::vector<std::vector<double>> rows;
  for (const auto& sp : pts) {
    rows.push_back({sp.T, sp.slope, sp.exact, sp.exact_strain, sp.steady ? 1.0 : 0.0, static_cast<double>(sp.wrinkled),
                    sp.segment, sp.segment_exact, sp.crease, sp.residual, static_cast<double>(sp.restarts), sp.T_target});
    if (!sp.steady) continue;
    highest_steady = std::max(highest_steady, sp.T_target);
    worst_residual = std::max(worst_residual, sp.residual);
    if (sp.T > 0.9 + 1e-9) continue;
    worst = std::max(worst, std::abs(sp.slope / sp.exact - 1));
    worst_segment = std::max(worst_segment, std::abs(sp.segment / sp.segment_exact - 1));
    if (sp.T < 0.45 + 1e-9) worst_elastic = std::max(worst_elastic, std::abs(sp.slope / sp.exact - 1));
    worst_strain = std::max(worst_strain, std::abs(sp.slope / sp.exact_strain - 1));
  }
  write_csv(ctx.out_dir + "/cantilever_points.csv", {"T", "slope", "slope_exact", "slope_exact_strain_criterion", "steady", "wrinkled_elements", "segment", "segment_exact", "first_ring_min_axial_displacement_m", "relative_residual", "restarts", "T_target"}, rows);
  write_csv(ctx.out_dir + "/cantilever_profile.csv",
            {"T", "z_over_r", "slope", "slope_exact", "T_local", "flattening", "flattening_brazier_estimate", "steady"}, profile_rows);
  std::vector<std::vector<double>> curve;
  for (int k = 0; k <= 400; ++k) {
    const double T = 0.995 * k / 400;
    curve.push_back({T, hinge::slope_at(T, xi, nu_stress_criterion), hinge::tip_slope(T, nu_stress_criterion),
                     hinge::slope_at(T, xi, nu)});
  }
  write_csv(ctx.out_dir + "/cantilever_exact.csv", {"T", "slope_xi", "tip_slope", "slope_xi_strain_criterion"}, curve);

  r.data["solver"] = solver_label;
  r.data["nodes"] = mesh.num_nodes();
  r.data["dt_s"] = dt;
  r.data["inflated_radius_m"] = radius;
  r.data["inflated_length_m"] = length;
  r.data["inflation_residual"] = inflation_residual;
  r.data["xi_measured"] = xi;
  r.data["onset_bracket"] = {onset_lo, onset_hi};
  r.data["onset_strain_criterion"] = hinge::onset_moment_ratio(nu);
  r.data["max_relative_slope_error_T_le_0.45"] = worst_elastic;
  r.data["max_relative_slope_error_T_le_0.9"] = worst;
  r.data["max_relative_slope_error_vs_strain_criterion_curve"] = worst_strain;
  r.data["collapse_T"] = collapse_T;  // target T of the first stage without equilibrium
  r.data["last_steady_T"] = NAN;
  for (const auto& sp : pts)
    if (sp.steady) r.data["last_steady_T"] = sp.T;
  r.data["xi_inner"] = xi_inner;
  r.data["max_relative_segment_rotation_error_T_le_0.9"] = worst_segment;
  r.data["highest_steady_target_T"] = highest_steady;
  r.data["max_relative_residual_steady_stages"] = worst_residual;
  r.data["kinetic_damping_restarts"] = restarts_total;
  r.data["run_status"] = res.status;
  // The clamp zone at the last steady stage with T <= 0.9 (papers/hinge_law.md §8): excess ring
  // slope over the exact one along the tube, and the section flattening beside its Brazier estimate.
  for (std::size_t k = pts.size(); k-- > 0;)
    if (pts[k].steady && pts[k].T <= 0.9 + 1e-9) {
      nlohmann::json zone = {{"T", pts[k].T}};
      for (std::size_t j = 0; j < profile_rings.size(); ++j) {
        const std::vector<double>& row = profile_rows[k * profile_rings.size() + j];
        zone["z_over_r"].push_back(row[1]);
        zone["slope_minus_exact"].push_back(row[2] - row[3]);
        zone["flattening"].push_back(row[5]);
        zone["flattening_brazier_estimate"].push_back(row[6]);
      }
      zone["slope_minus_exact_at_xi"] = pts[k].slope - pts[k].exact;
      zone["first_ring_z_m"] = mesh.positions[first_wall_ring[0]].z();
      zone["first_ring_min_axial_displacement_m"] = pts[k].crease;
      r.data["clamp_zone"] = zone;
      break;
    }
  r.data["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double onset_mid = 0.5 * (onset_lo + onset_hi);
  r.at_most("wrinkling onset (bracket midpoint) vs stress-criterion 1/2: |T_on / 0.5 - 1|",
            std::isfinite(onset_mid) ? std::abs(onset_mid / onset_ref - 1) : 1.0, 0.10);
  r.at_most("onset bracket width (resolution of the measurement)", std::isfinite(onset_mid) ? onset_hi - onset_lo : 1.0, 0.05);
  // Below the onset the tube is an elastic beam; the O(h) error of the faceted wall is 3.0 % at
  // h = 2.5 mm and 1.6 % at h = 1.5 mm (README).
  r.at_most("elastic range (T <= 0.45): max |Y'/Y'_exact - 1|", worst_elastic, 0.05);
  // (Stage targets: the measured T of a stage is slightly lower, the deflected tip's lever arm
  // being shorter than L.)
  r.at_least("highest stage target T reaching equilibrium", highest_steady, 0.9);
  // The whole clamped cantilever, clamp included. At L/r = 10 it fails (17.7 % at T = 0.9): the
  // transverse shear creases the wrinkled wall at the rigid clamp (papers/hinge_law.md §8).
  r.at_most("clamped cantilever: max |Y'/Y'_exact - 1| over steady stages with T <= 0.9", worst, 0.10);
  // The rotation between the ring 2 r from the base and the measuring ring, against the exact
  // difference of Y'(xi): the same beam law without the crease at the clamp.
  r.at_most("interior segment (ring 2 r from the base .. measuring ring): max |rotation / exact - 1| over steady stages with T <= 0.9",
            worst_segment, 0.10);
  r.at_most("collapse T (target of the first stage without equilibrium)", std::isfinite(collapse_T) ? collapse_T : 2.0, 1.05);
  // One figure with this solver's points and, when present, those of the other cantilever case.
  std::vector<std::string> args = {ctx.out_dir + "/cantilever_exact.csv", std::to_string(xi), solver_label,
                                   ctx.out_dir + "/cantilever_points.csv"};
  for (const auto& [other, label] : {std::pair<std::string, std::string>{"cantilever_springmass", "spring-mass"},
                                     {"cantilever_fem", "FE reference"}}) {
    if (other == ctx.id) continue;
    const std::string path = sibling_points(ctx, other);
    if (!path.empty()) args.insert(args.end(), {label, path});
  }
  make_figure(r, ctx, "cantilever.py", args, ctx.id + ".png");
  return r;
}

}  // namespace verification
