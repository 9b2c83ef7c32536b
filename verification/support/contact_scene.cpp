#include "verification/support/contact_scene.hpp"

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "contact/contact_model.hpp"
#include "geometry/msh_io.hpp"
#include "geometry/proximity.hpp"
#include "geometry/shapes.hpp"
#include "springmass/membrane.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <stdexcept>

namespace verification::contact_scene {

namespace fs = std::filesystem;

namespace {

// Appends b's nodes and triangles to a (node groups of b are not copied); returns b's node offset.
int append(geometry::Mesh& a, const geometry::Mesh& b) {
  const int off = a.num_nodes();
  for (const auto& p : b.positions) a.positions.push_back(p);
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return off;
}

// Structured square sheet of side `side` [m], n x n cells, centred at (cx, cy), rotated by
// `rot_z` about its centre's vertical axis and then by `tilt_x` about the x axis through its
// centre, lifted to height z (at the centre) [m, rad].
geometry::Mesh sheet(double side, int n, double cx, double cy, double z, double rot_z = 0,
                            double tilt_x = 0) {
  geometry::Mesh m = geometry::make_structured_rectangle(side, side, n, n);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(rot_z, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  for (auto& p : m.positions) {
    const geometry::Vec3 q(p.x() - 0.5 * side, p.y() - 0.5 * side, 0.0);
    p = r * q + geometry::Vec3(cx, cy, z);
  }
  return m;
}

std::vector<int> range(int begin, int end) {
  std::vector<int> v;
  for (int i = begin; i < end; ++i) v.push_back(i);
  return v;
}

// The element groups of a two-sheet scene: "lower" = the first n_lower triangles, "upper" the
// rest, "membrane" all.
void name_groups(Scene& s, int n_lower) {
  s.mesh.element_groups["membrane"] = range(0, s.mesh.num_triangles());
  s.mesh.element_groups["lower"] = range(0, n_lower);
  s.mesh.element_groups["upper"] = range(n_lower, s.mesh.num_triangles());
}

// The nodes of an element group's triangles, sorted.
std::vector<int> group_nodes(const geometry::Mesh& mesh, const std::string& group) {
  std::set<int> nodes;
  for (int t : mesh.element_groups.at(group)) nodes.insert(mesh.triangles[t].begin(), mesh.triangles[t].end());
  return {nodes.begin(), nodes.end()};
}

// The scene file must hold what the scene means: the fixed group's nodes are the fixed nodes,
// each push's group's nodes carry exactly that acceleration.
void check_groups(const Scene& sc) {
  std::vector<int> fixed = sc.fixed_nodes;
  std::sort(fixed.begin(), fixed.end());
  if ((sc.fixed_group.empty() ? std::vector<int>{} : group_nodes(sc.mesh, sc.fixed_group)) != fixed)
    throw std::logic_error(sc.name + ": group \"" + sc.fixed_group + "\" does not hold the fixed nodes");
  std::vector<geometry::Vec3> a(sc.mesh.num_nodes(), geometry::Vec3::Zero());
  for (const Scene::Push& p : sc.pushes)
    for (int i : group_nodes(sc.mesh, p.group)) a[i] += p.acceleration;
  for (int i = 0; i < sc.mesh.num_nodes(); ++i)
    if (a[i] != (sc.accel.empty() ? geometry::Vec3::Zero() : sc.accel[i]))
      throw std::logic_error(sc.name + ": the body-force groups do not give node " + std::to_string(i) + "'s acceleration");
}

}  // namespace

Scene sheet_drop(double side, int n, double z0, double g, double h) {
  Scene s;
  s.name = "sheet_drop";
  const int nb = std::max(1, static_cast<int>(std::lround(n / 1.5)));
  s.mesh = sheet(1.2 * side, nb, 0, 0, 0);
  const int n_lower = s.mesh.num_triangles();
  const int off = append(s.mesh, sheet(side, n, 0, 0, z0));
  s.lower = range(0, off);
  s.upper = range(off, s.mesh.num_nodes());
  s.fixed_nodes = s.lower;
  s.accel.assign(s.mesh.num_nodes(), geometry::Vec3::Zero());
  for (int i : s.upper) s.accel[i] = geometry::Vec3(0, 0, -g);
  const auto m = springmass::lumped_masses(s.mesh, film().density * film().thickness);
  double top_mass = 0;
  for (int i : s.upper) top_mass += m[i];
  s.potential_at_start = top_mass * g * (z0 - h);
  name_groups(s, n_lower);
  s.fixed_group = "lower";
  s.pushes = {{"upper", geometry::Vec3(0, 0, -g)}};
  return s;
}

Scene thrown_sheets(double side, int n, double z0, double a, double t_throw, double tilt) {
  Scene s;
  s.name = "thrown_sheets";
  s.mesh = sheet(side, n, 0, 0, 0);
  const int n_lower = s.mesh.num_triangles();
  const int off = append(s.mesh, sheet(side, n, side / 7, side / 11, z0, M_PI / 6, tilt));
  s.lower = range(0, off);
  s.upper = range(off, s.mesh.num_nodes());
  s.accel.assign(s.mesh.num_nodes(), geometry::Vec3::Zero());
  for (int i : s.lower) s.accel[i] = geometry::Vec3(0, 0, a);
  for (int i : s.upper) s.accel[i] = geometry::Vec3(0, 0, -a);
  s.accel_until = t_throw;
  name_groups(s, n_lower);
  s.pushes = {{"lower", geometry::Vec3(0, 0, a)}, {"upper", geometry::Vec3(0, 0, -a)}};
  return s;
}

Scene folded_strip(double l, double l_up, double w, double r, int nx, int ny, double a, double h) {
  Scene s;
  s.name = "folded_strip";
  const double len = l + M_PI * r + l_up;
  geometry::Mesh flat = geometry::make_structured_rectangle(len, w, nx, ny);
  s.mesh.triangles = flat.triangles;
  s.mesh.positions.resize(flat.positions.size());
  s.accel.assign(flat.positions.size(), geometry::Vec3::Zero());
  for (int i = 0; i < flat.num_nodes(); ++i) {
    const double u = flat.positions[i].x(), y = flat.positions[i].y();
    geometry::Vec3 p;
    if (u <= l) {
      p = {u, y, 0};
      s.fixed_nodes.push_back(i);
      s.lower.push_back(i);
    } else if (u < l + M_PI * r) {
      const double th = (u - l) / r;
      p = {l + r * std::sin(th), y, r - r * std::cos(th)};  // the fold: free, unloaded
    } else {
      p = {l - (u - l - M_PI * r), y, 2 * r};
      s.accel[i] = {0, 0, -a};
      s.upper.push_back(i);
    }
    s.mesh.positions[i] = p;
  }
  const auto m = springmass::lumped_masses(s.mesh, film().density * film().thickness);
  for (int i = 0; i < s.mesh.num_nodes(); ++i)
    if (s.accel[i].z() != 0) s.potential_at_start += m[i] * a * (s.mesh.positions[i].z() - h);
  // The layers as element groups: the triangles all of whose nodes are held (pushed). A node on
  // the last column of a layer also has a triangle of that layer to its side, so their nodes are
  // the node sets above (write_scene checks it).
  s.mesh.element_groups["membrane"] = range(0, s.mesh.num_triangles());
  std::vector<char> held(s.mesh.num_nodes(), 0), pushed(s.mesh.num_nodes(), 0);
  for (int i : s.lower) held[i] = 1;
  for (int i : s.upper) pushed[i] = 1;
  for (int t = 0; t < s.mesh.num_triangles(); ++t) {
    const auto& tri = s.mesh.triangles[t];
    if (held[tri[0]] && held[tri[1]] && held[tri[2]]) s.mesh.element_groups["lower_layer"].push_back(t);
    if (pushed[tri[0]] && pushed[tri[1]] && pushed[tri[2]]) s.mesh.element_groups["upper_layer"].push_back(t);
  }
  s.fixed_group = "lower_layer";
  s.pushes = {{"upper_layer", geometry::Vec3(0, 0, -a)}};
  return s;
}


nlohmann::json scene_json(const Scene& sc, const RunOptions& opt, const std::string& mesh_file) {
  const mechanics::Material f = film();
  // Steps: the loop takes steps 0..n with n = ceil(end/dt): end = (steps - 1) dt gives
  // round(t_end/dt) steps, as many as the cases were designed with.
  const long steps = std::lround(opt.t_end / opt.dt);
  nlohmann::json j = {
      {"name", sc.name},
      {"mesh", {{"shape", "file"}, {"file", mesh_file}}},
      {"material", {{"youngs_modulus", f.youngs_modulus}, {"poisson_ratio", f.poisson_ratio},
                    {"density", f.density}, {"thickness", f.thickness}}},
      {"contact", {{"thickness", opt.thickness}, {"stiffness", opt.stiffness}, {"damping_ratio", opt.zeta},
                   {"friction", opt.friction}, {"skin", 0.0}}},
      {"damping", {{"alpha", opt.alpha}}},
      // The case chooses dt and k_p itself (some beyond the bounds, to map them).
      {"time", {{"end", static_cast<double>(steps - 1) * opt.dt}, {"dt", opt.dt}, {"allow_unstable_dt", true}}},
      {"output", {{"vtu", opt.vtu_states > 0},
                  {"interval", opt.t_end / std::max(1, opt.vtu_states)},
                  {"history_interval", opt.t_end / 100}}},
      // The growth of the total energy is the case's own stop rule (stop_growth).
      {"solver", {{"energy_error_limit", 1e30}}}};
  if (!sc.fixed_group.empty()) j["boundary"] = {{"fixed", {{{"group", sc.fixed_group}}}}};
  for (const Scene::Push& p : sc.pushes) {
    nlohmann::json b = {{"groups", {p.group}}, {"acceleration", {p.acceleration.x(), p.acceleration.y(), p.acceleration.z()}}};
    if (std::isfinite(sc.accel_until)) b["end_time"] = sc.accel_until;
    j["body_forces"].push_back(b);
  }
  return j;
}

RunRecord run(const Scene& sc, const RunOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  check_groups(sc);
  const fs::path dir(opt.dir);
  fs::create_directories(dir);
  geometry::write_msh(sc.mesh, (dir / "mesh.msh").string());
  {
    std::ofstream out(dir / "scene.json");
    out << std::setw(2) << scene_json(sc, opt, "mesh.msh") << "\n";
  }
  const inflate_app::Model model = inflate_app::assemble_model(inflate_app::load_scene((dir / "scene.json").string()));
  const auto solver = inflate_app::make_adapter(model, "springmass");
  const int n = sc.mesh.num_nodes();
  const std::vector<double> cm = inflate_app::contact_masses(model, solver->node_masses());
  // This analysis indexes the scene's own mesh (sc.mesh, sc.upper, ...): the user's numbering.
  // The run loop's views are in the solvers' numbering (Model::numbering): mapped back per step.
  const geometry::Numbering& num = model.numbering;
  const std::vector<double> m = geometry::node_data_to_user(solver->node_masses(), 1, num);
  std::vector<char> held(n, 0);
  for (int i = 0; i < n; ++i) held[num.to_user_node(i)] = model.fully_held[i];
  std::vector<double> x_user(3 * n), v_prev_user(3 * n), v_next_user(3 * n);

  RunRecord rec;
  rec.k_stable = contact::stable_stiffness(cm, opt.dt);
  rec.m_min = contact::smallest_mass(cm);
  const bool has_accel = !sc.accel.empty();
  geometry::Vec3 centre = geometry::Vec3::Zero();
  double total_mass = 0;
  for (int i = 0; i < n; ++i) {
    centre += m[i] * sc.mesh.positions[i];
    total_mass += m[i];
  }
  centre /= total_mass;
  rec.initial_energy = std::numeric_limits<double>::quiet_NaN();
  double work_accel_potential = 0;  // - sum m a . (x - x0) while the body force acts
  bool have_ref = false;
  geometry::Vec3 l_ref = geometry::Vec3::Zero(), j_ref = geometry::Vec3::Zero();

  inflate_app::RunOptions ro;
  ro.quiet = true;
  ro.on_step = [&](const inflate_app::StepContext& c) {
    mechanics::StepView v = c.view;
    for (int i = 0; i < n; ++i) {
      const int u = num.to_user_node(i);
      for (int k = 0; k < 3; ++k) {
        x_user[3 * u + k] = v.x[3 * i + k];
        v_prev_user[3 * u + k] = v.v_prev_half[3 * i + k];
        v_next_user[3 * u + k] = v.v_next_half[3 * i + k];
      }
    }
    v.x = x_user.data();
    v.v_prev_half = v_prev_user.data();
    v.v_next_half = v_next_user.data();
    Sample s;
    s.time = v.time;
    s.kinetic = c.energy.kinetic;
    s.strain = c.energy.strain;
    s.penalty = c.contact->penalty_energy;
    s.max_penetration = c.contact->max_penetration;
    s.active_pairs = c.contact->active_pairs();
    // potential of the body force (frozen once it is switched off)
    double pot = 0;
    if (has_accel) {
      if (v.time < sc.accel_until) {
        for (int i = 0; i < n; ++i)
          for (int k = 0; k < 3; ++k) pot -= m[i] * sc.accel[i][k] * (v.x[3 * i + k] - sc.mesh.positions[i][k]);
        work_accel_potential = pot;
      } else {
        pot = work_accel_potential;
      }
    }
    s.potential = sc.potential_at_start + pot;
    s.total = s.kinetic + s.strain + s.penalty + s.potential;
    double zu = 0, zl = 0, zu_min = std::numeric_limits<double>::infinity(),
           zl_max = -std::numeric_limits<double>::infinity();
    for (int i : sc.upper) {
      zu += v.x[3 * i + 2];
      zu_min = std::min(zu_min, v.x[3 * i + 2]);
    }
    for (int i : sc.lower) {
      zl += v.x[3 * i + 2];
      zl_max = std::max(zl_max, v.x[3 * i + 2]);
    }
    s.mean_gap = zu / sc.upper.size() - zl / sc.lower.size();
    s.min_gap = zu_min - zl_max;
    geometry::Vec3 P = geometry::Vec3::Zero(), L = geometry::Vec3::Zero(), J = geometry::Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      if (held[i]) continue;
      const geometry::Vec3 vn(v.velocity(3 * i), v.velocity(3 * i + 1), v.velocity(3 * i + 2));
      const geometry::Vec3 vh(v.v_next_half[3 * i], v.v_next_half[3 * i + 1], v.v_next_half[3 * i + 2]);
      const geometry::Vec3 r = geometry::Vec3(v.x[3 * i], v.x[3 * i + 1], v.x[3 * i + 2]) - centre;
      P += m[i] * vn;
      L += m[i] * r.cross(vn);
      J += m[i] * r.cross(vh);
      s.momentum_scale += m[i] * vn.norm();
      s.angular_scale += m[i] * r.norm() * vn.norm();
    }
    if (!has_accel || v.time >= sc.accel_until) {
      if (!have_ref) {
        l_ref = L;
        j_ref = J;
        have_ref = true;
      }
      rec.angular_drift = std::max(rec.angular_drift, (L - l_ref).norm());
      rec.angular_discrete_drift = std::max(rec.angular_discrete_drift, (J - j_ref).norm());
    }
    s.momentum = P.norm();
    s.angular = L.norm();
    s.angular_discrete = J.norm();
    if (!(std::isfinite(s.total))) rec.finite = false;
    if (v.step == 0) rec.initial_energy = s.total;
    const double e0 = std::abs(rec.initial_energy);
    if (e0 > 0) {
      rec.max_energy_growth = std::max(rec.max_energy_growth, (s.total - rec.initial_energy) / e0);
      rec.max_energy_deviation = std::max(rec.max_energy_deviation, std::abs(s.total - rec.initial_energy) / e0);
    }
    rec.max_penetration = std::max(rec.max_penetration, s.max_penetration);
    rec.max_active_pairs = std::max(rec.max_active_pairs, s.active_pairs);
    rec.max_momentum = std::max(rec.max_momentum, s.momentum);
    rec.max_momentum_scale = std::max(rec.max_momentum_scale, s.momentum_scale);
    rec.max_angular = std::max(rec.max_angular, s.angular);
    rec.max_angular_discrete = std::max(rec.max_angular_discrete, s.angular_discrete);
    rec.max_angular_scale = std::max(rec.max_angular_scale, s.angular_scale);
    const bool stop = !std::isfinite(s.total) || (e0 > 0 && s.total > rec.initial_energy + opt.stop_growth * e0);
    if (opt.sample_every > 0 && (v.step % opt.sample_every == 0 || c.final_step || stop)) {
      if (opt.check_intersections && rec.finite) {
        const auto rep = geometry::find_self_intersections(sc.mesh, v.x, 1000);
        s.intersections = static_cast<int>(rep.pairs.size());
        ++rec.states_checked;
        rec.intersecting_pairs += s.intersections;
        if (s.intersections > 0) ++rec.states_with_intersections;
      }
      if (opt.check_distance && rec.finite) {
        s.min_distance = geometry::min_nonadjacent_distance(sc.mesh, v.x, 2 * opt.thickness);
        rec.min_distance = std::min(rec.min_distance, s.min_distance);
      }
      rec.samples.push_back(s);
    }
    if (stop) rec.stopped_early = true;
    return !stop;
  };
  const inflate_app::RunResult result = inflate_app::run(model, *solver, opt.dir, ro);
  rec.steps = solver->steps_taken();
  if (result.status == "diverged") rec.finite = false;  // a non-finite state (the energy limit is off)
  rec.final_positions = geometry::node_data_to_user(result.final_positions, 3, num);
  const double scale = std::max(std::abs(rec.initial_energy), 1e-300);
  rec.balance_error = std::abs(solver->energy().balance_error()) / scale;
  rec.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return rec;
}

std::vector<double> contact_masses(const Scene& sc) {
  std::vector<double> m = springmass::lumped_masses(sc.mesh, film().density * film().thickness);
  for (int i : sc.fixed_nodes) m[i] = std::numeric_limits<double>::infinity();
  return m;
}

std::vector<std::string> sample_header() {
  return {"time",          "mean_gap_over_h", "min_gap_over_h", "kinetic",     "strain",
          "penalty",       "potential",       "total",          "total_over_E0_minus_1", "max_penetration",
          "active_pairs",  "momentum",        "momentum_scale", "angular",     "angular_discrete",
          "angular_scale", "intersections",   "min_distance_over_h"};
}

std::vector<std::vector<double>> sample_rows(const RunRecord& r, double h) {
  std::vector<std::vector<double>> rows;
  const double e0 = std::abs(r.initial_energy) > 0 ? std::abs(r.initial_energy) : 1.0;
  for (const Sample& s : r.samples)
    rows.push_back({s.time, s.mean_gap / h, s.min_gap / h, s.kinetic, s.strain, s.penalty, s.potential, s.total,
                    (s.total - r.initial_energy) / e0, s.max_penetration, static_cast<double>(s.active_pairs),
                    s.momentum, s.momentum_scale, s.angular, s.angular_discrete, s.angular_scale,
                    static_cast<double>(s.intersections), s.min_distance / h});
  return rows;
}

double membrane_dt(const Scene& sc) { return springmass::stable_time_step(sc.mesh, film()); }

}  // namespace verification::contact_scene
