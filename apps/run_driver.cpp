#include "apps/run_driver.hpp"

#include "apps/gas_coupling.hpp"
#include "apps/gas_scene.hpp"
#include "contact/contact_model.hpp"
#include "apps/mesh_builder.hpp"
#include "geometry/dxf_writer.hpp"
#include "geometry/vtu_writer.hpp"
#include "springmass/hinge_drive.hpp"
#include "springmass/pressure.hpp"

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

PreparedRun prepare_run(const Scene& scene) {
  PreparedRun run;
  run.scene = scene;
  run.mesh = build_mesh(scene.mesh, scene.file);
  run.initial_positions = build_folded(run.mesh, scene.mesh, scene.fold, scene.file);
  for (const FixedSpec& f : scene.fixed)
    if (!run.mesh.node_groups.count(f.group)) {
      std::string names;
      for (const auto& [n, g] : run.mesh.node_groups) names += (names.empty() ? "" : ", ") + n;
      throw SceneError(scene.file, "boundary.fixed.group",
                       "the mesh has no node group \"" + f.group + "\" (it has: " + names + ")");
    }
  for (std::size_t i = 0; i < scene.point_masses.size(); ++i)
    if (!run.mesh.node_groups.count(scene.point_masses[i].group))
      throw SceneError(scene.file, "point_masses[" + std::to_string(i) + "].group",
                       "the mesh has no node group \"" + scene.point_masses[i].group + "\"");
  for (std::size_t i = 0; i < scene.hinges.size(); ++i) {
    const HingeSpec& h = scene.hinges[i];
    const std::string key = "drives.hinges[" + std::to_string(i) + "]";
    if (scene.mesh.shape != "tube") throw SceneError(scene.file, key, "hinges are defined on tubes (mesh.shape tube)");
    if (!(h.fold_z < scene.mesh.length)) throw SceneError(scene.file, key + ".fold_z", "must lie inside the tube (0, length)");
    if (h.drive) {
      bool found = false;
      for (const auto& c : scene.gas.compartments) found |= c.name == h.downstream;
      if (!found) throw SceneError(scene.file, key + ".downstream", "no gas compartment \"" + h.downstream + "\"");
    }
  }
  std::set<int> tris;
  if (scene.pressure.groups.empty()) {
    for (int t = 0; t < run.mesh.num_triangles(); ++t) tris.insert(t);
  } else {
    for (const std::string& g : scene.pressure.groups) {
      auto it = run.mesh.element_groups.find(g);
      const auto lid = std::find_if(run.mesh.lids.begin(), run.mesh.lids.end(),
                                    [&](const geometry::Lid& l) { return l.name == g; });
      if (it == run.mesh.element_groups.end() && lid != run.mesh.lids.end()) {
        // oriented as the (first) compartment it closes sees it: outward for an end cap
        const int index = static_cast<int>(lid - run.mesh.lids.begin());
        std::vector<int> ring = lid->ring;
        for (const auto& [name, c] : run.mesh.compartments) {
          const auto k = std::find(c.lids.begin(), c.lids.end(), index);
          if (k == c.lids.end()) continue;
          if (c.lid_sign[k - c.lids.begin()] < 0) std::reverse(ring.begin(), ring.end());
          break;
        }
        run.pressure_lids.push_back(std::move(ring));
        continue;
      }
      if (it == run.mesh.element_groups.end()) {
        std::string names;
        for (const auto& [n, e] : run.mesh.element_groups) names += (names.empty() ? "" : ", ") + n;
        throw SceneError(scene.file, "pressure.groups",
                         "the mesh has no element group \"" + g + "\" (it has: " + names + ")");
      }
      tris.insert(it->second.begin(), it->second.end());
    }
  }
  for (int t : tris) run.pressure_triangles.push_back(run.mesh.triangles[t]);
  if (scene.has_gas) {
    // Each gas compartment takes its volume from the mesh compartment of the same name: V at the
    // folded state to start, V* = the reference (inflated) volume unless given.
    run.pressure_triangles.clear();
    for (std::size_t j = 0; j < run.scene.gas.compartments.size(); ++j) {
      auto& c = run.scene.gas.compartments[j];
      auto it = run.mesh.compartments.find(c.name);
      if (it == run.mesh.compartments.end()) {
        std::string names;
        for (const auto& [n, cc] : run.mesh.compartments) names += (names.empty() ? "" : ", ") + n;
        throw SceneError(scene.file, "gas.compartments[" + std::to_string(j) + "].name",
                         "the mesh has no compartment \"" + c.name + "\" (it has: " + names + ")");
      }
      c.volume = geometry::compartment_volume(run.mesh, it->second, run.initial_positions);
      if (c.deployed_volume <= 0) c.deployed_volume = geometry::compartment_volume(run.mesh, it->second, run.mesh.positions);
      run.compartment_triangles.push_back(geometry::oriented_triangles(run.mesh, it->second));
      run.compartment_lids.push_back(geometry::oriented_lids(run.mesh, it->second));
    }
    validate_gas(run.scene.gas, scene.file);
  }
  // The bound at the start state: a folded start has strained fold zones (stiffer than at rest).
  run.dt_bound = springmass::stable_time_step(run.mesh, scene.membrane.material, run.initial_positions);
  run.dt = scene.time.dt > 0 ? scene.time.dt : scene.time.dt_safety * run.dt_bound;
  if (scene.has_contact) {
    // Penalty stiffness: the scene's, or physics.md's E t A / l^2 capped by the stability bound
    // 0.25 m_min / dt^2 (the default is ~4x the bound at the membrane's own step).
    const auto masses = springmass::lumped_masses(run.mesh, scene.membrane.material.density * scene.membrane.material.thickness);
    // With contact damping the explicit pair damping (lagged velocity, several pairs per node)
    // lowers the stable penalty: case contact_stability_map measures stability up to 8x (zeta 0),
    // 4x (zeta 0.5) and 2x (zeta 1) of 0.25 m_min/dt^2 with the energy-continuous potential; the
    // usable bound keeps a factor 4 below that.
    const double zeta = scene.contact.damping_ratio;
    const double k_stable = contact::stable_stiffness(masses, run.dt) * (zeta <= 0.5 ? 1.0 : 0.5);
    // Verlet skin: the scene's, or max(0.5 h*, l_mean / 4). The list is rebuilt when any node has
    // moved skin/2, and in a deployment the fastest node (the tip, metres per second) sets that
    // pace: 0.5 h* rebuilt every few steps on the Z-folded tube (82 % of the run time in the broad
    // phase); l_mean / 4 (1.5 mm there) ran 3.9x faster with ~6 candidates per node.
    if (run.scene.contact.skin < 0)
      run.scene.contact.skin = std::max(0.5 * scene.contact.thickness, 0.25 * geometry::mean_edge_length(run.mesh));
    if (run.scene.contact.stiffness <= 0)
      run.scene.contact.stiffness = std::min(k_stable, contact::default_stiffness(run.mesh, scene.membrane.material.youngs_modulus,
                                                                                   scene.membrane.material.thickness));
    else if (run.scene.contact.stiffness > k_stable && !scene.time.allow_unstable_dt)
      throw SceneError(scene.file, "contact.stiffness",
                       std::to_string(run.scene.contact.stiffness) + " N/m exceeds the stable penalty (0.25 m_min/dt^2, reduced for contact damping) = " +
                           std::to_string(k_stable) + " N/m at dt = " + std::to_string(run.dt) + " s");
    if (scene.contact.thickness < scene.membrane.material.thickness)
      throw SceneError(scene.file, "contact.thickness", "must be at least the film thickness (physics.md §2: h* >= t)");
  }
  if (run.dt > run.dt_bound && !scene.time.allow_unstable_dt) {
    std::ostringstream msg;
    msg << std::setprecision(4) << run.dt << " s exceeds the stable bound " << run.dt_bound
        << " s (element eigenvalue bound of this mesh); lower it or set time.allow_unstable_dt to true";
    throw SceneError(scene.file, "time.dt", msg.str());
  }
  if (run.dt > scene.time.end) throw SceneError(scene.file, "time.end", "is shorter than one time step");
  return run;
}

void write_json_atomically(const std::string& path_name, const nlohmann::json& j) {
  const fs::path path(path_name);
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << std::setw(2) << j << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::vector<std::pair<std::string, int>> probe_nodes(const geometry::Mesh& mesh) {
  std::vector<std::pair<std::string, int>> probes;
  for (const auto& [name, nodes] : mesh.node_groups)
    if (nodes.size() == 1) probes.emplace_back(name, nodes.front());
  return probes;
}

nlohmann::json summary_start(const PreparedRun& run, const std::string& solver) {
  const Scene& sc = run.scene;
  nlohmann::json summary;
  summary["scene"] = sc.file;
  summary["name"] = sc.name;
  summary["solver"] = solver;
  summary["strain_measure"] = springmass::to_string(sc.membrane.strain);
  summary["wrinkling"] = springmass::to_string(sc.membrane.wrinkling);
  summary["nodes"] = run.mesh.num_nodes();
  summary["triangles"] = run.mesh.num_triangles();
  summary["damping_alpha"] = sc.damping_alpha;
  summary["complete"] = false;
  summary["status"] = "running";
  return summary;
}

namespace {


// Point and cell fields of one state for the .vtu file.
void write_state(const fs::path& file, const PreparedRun& run, const springmass::Simulation& sim,
                 const springmass::StepView& v) {
  const int n = run.mesh.num_nodes();
  std::vector<geometry::Vec3> pos(n);
  geometry::VtuField disp{"displacement", 3, {}}, vel{"velocity", 3, {}}, acc{"acceleration", 3, {}};
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const int d = 3 * i + c;
      pos[i][c] = v.x[d];
      disp.values.push_back(v.x[d] - run.mesh.positions[i][c]);
      vel.values.push_back(v.velocity(d));
      acc.values.push_back(v.acceleration(d));
    }
  }
  geometry::VtuField strain{"strain", 9, {}}, stress{"stress", 9, {}}, principal{"principal_stress", 2, {}},
      wrinkle{"wrinkle_state", 1, {}};
  const springmass::Membrane& mb = sim.membrane();
  for (int e = 0; e < mb.num_elements(); ++e) {
    const springmass::ElementState s = mb.element_state(v.x, e);
    const auto E = springmass::local_to_global(mb.frames()[e], s.strain, true);
    const auto S = springmass::local_to_global(mb.frames()[e], s.stress, false);
    strain.values.insert(strain.values.end(), E.begin(), E.end());
    stress.values.insert(stress.values.end(), S.begin(), S.end());
    const double m = 0.5 * (s.stress[0] + s.stress[1]);
    const double r = std::hypot(0.5 * (s.stress[0] - s.stress[1]), s.stress[2]);
    principal.values.push_back(m + r);
    principal.values.push_back(m - r);
    wrinkle.values.push_back(static_cast<double>(s.state));
  }
  geometry::write_vtu(file.string(), pos, run.mesh.triangles, {disp, vel, acc},
                      {strain, stress, principal, wrinkle});
}

std::string format_seconds(double s) {
  std::ostringstream o;
  if (s < 60) o << std::fixed << std::setprecision(1) << s << " s";
  else o << std::fixed << std::setprecision(1) << s / 60 << " min";
  return o.str();
}

}  // namespace

HingeSet build_hinges(const PreparedRun& run, const double* x0, const std::vector<double>& node_masses) {
  const Scene& sc = run.scene;
  HingeSet set;
  // Nodes whose every dof is held take no part in a link couple.
  std::vector<char> held(run.mesh.num_nodes(), 0);
  for (const FixedSpec& f : sc.fixed)
    if (f.components[0] && f.components[1] && f.components[2])
      for (int node : run.mesh.node_groups.at(f.group)) held[node] = 1;
  std::vector<double> folds;
  for (const HingeSpec& h : sc.hinges) folds.push_back(h.fold_z);
  std::sort(folds.begin(), folds.end());
  for (const HingeSpec& h : sc.hinges) {
    const double scale = h.link_length > 0 ? h.link_length : std::min(h.fold_z, sc.mesh.length - h.fold_z);
    auto ring = [&](double z) {
      return springmass::tube_ring_nodes(run.mesh, std::clamp(z, 0.0, sc.mesh.length), 0.99 * sc.mesh.radius, 1e-9);
    };
    springmass::HingeRings rings{ring(h.fold_z - h.near_fraction * scale), ring(h.fold_z - h.far_fraction * scale),
                                 ring(h.fold_z + h.near_fraction * scale), ring(h.fold_z + h.far_fraction * scale)};
    const geometry::Vec3 da = springmass::ring_centroid(rings.far_a, x0) - springmass::ring_centroid(rings.near_a, x0);
    const geometry::Vec3 db = springmass::ring_centroid(rings.far_b, x0) - springmass::ring_centroid(rings.near_b, x0);
    geometry::Vec3 axis = da.cross(db);
    if (axis.norm() < 1e-6 * da.norm() * db.norm()) axis = da.unitOrthogonal();  // straight start
    springmass::hinge::HingeLaw law;
    law.radius = sc.mesh.radius;
    law.youngs_modulus = sc.membrane.material.youngs_modulus;
    law.thickness = sc.membrane.material.thickness;
    law.cantilever_length = scale;
    law.exponent = h.exponent;
    set.drives.emplace_back(rings, axis, x0, run.mesh.num_nodes(), law);
    if (h.couple_on_links) {
      // The hinge ring: the wall nodes of the node level nearest the fold line (the pin force acts
      // there). Link A from the previous fold line (or the start) up to that level, link B from it
      // to the next fold line (or the end), by reference axial position.
      std::vector<int> hinge_ring = ring(h.fold_z);
      const double level = run.mesh.positions[hinge_ring[0]].z();
      const auto it = std::lower_bound(folds.begin(), folds.end(), h.fold_z);
      const double lo = it == folds.begin() ? -INFINITY : *(it - 1);
      const double hi = it + 1 == folds.end() ? INFINITY : *(it + 1);
      const double tol = 1e-9 * sc.mesh.length;
      // A link with a clamped node passes its share (the reaction) straight to its support: a
      // rigid clamped link would, and applying it to a light clamped link would only whip its
      // flattened fold zone (papers/hinge_law.md §7).
      std::vector<int> link_a, link_b;
      bool clamped_a = false, clamped_b = false;
      for (int i = 0; i < run.mesh.num_nodes(); ++i) {
        const double z = run.mesh.positions[i].z();
        const bool in_a = z > lo + tol && z < level - tol, in_b = z > level + tol && z < hi - tol;
        if (held[i]) {
          clamped_a |= in_a;
          clamped_b |= in_b;
        } else if (in_a) {
          link_a.push_back(i);
        } else if (in_b) {
          link_b.push_back(i);
        }
      }
      if (clamped_a) link_a.clear();
      if (clamped_b) link_b.clear();
      set.drives.back().spread_over_links(std::move(link_a), std::move(link_b), std::move(hinge_ring), node_masses);
    }
    int compartment = -1;
    for (std::size_t j = 0; h.drive && j < sc.gas.compartments.size(); ++j)
      if (sc.gas.compartments[j].name == h.downstream) compartment = static_cast<int>(j);
    set.compartment.push_back(compartment);
  }
  return set;
}

void HingeSet::write_header(std::ostream& out) const {
  for (std::size_t k = 0; k < drives.size(); ++k) out << ",fold_angle_deg_" << k << ",hinge_moment_" << k;
}

void HingeSet::write_columns(std::ostream& out, const double* x) const {
  for (const auto& d : drives) out << "," << d.fold_angle(x) * 180.0 / M_PI << "," << d.last_moment();
}

void HingeSet::add_forces(const double* x, const GasCoupling* gas, double* f) {
  for (std::size_t k = 0; k < drives.size(); ++k) {
    if (compartment[k] >= 0) {
      drives[k].apply(x, gas->gauge_pressure(compartment[k]), f);
    } else {
      drives[k].update_axis(x);
      drives[k].fold_angle(x);
    }
  }
}

void write_tip_columns(std::ostream& out, const geometry::Mesh& mesh, const double* x, const double* v_prev,
                       const double* v_next, double dt) {
  const auto it = mesh.node_groups.find("end_rim");
  if (it == mesh.node_groups.end()) return;
  geometry::Vec3 c(0, 0, 0), vel(0, 0, 0), acc(0, 0, 0);
  for (int node : it->second)
    for (int d = 0; d < 3; ++d) {
      c[d] += x[3 * node + d];
      vel[d] += 0.5 * (v_prev[3 * node + d] + v_next[3 * node + d]);
      acc[d] += (v_next[3 * node + d] - v_prev[3 * node + d]) / dt;
    }
  const double inv = 1.0 / static_cast<double>(it->second.size());
  out << "," << c[0] * inv << "," << c[1] * inv << "," << c[2] * inv << "," << vel.norm() * inv << "," << acc.norm() * inv;
}

RunResult run_springmass(const PreparedRun& run, const std::string& dir_name, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  const Scene& sc = run.scene;
  const fs::path dir(dir_name);
  fs::create_directories(dir / "states");

  RunResult result;
  result.simulation = std::make_unique<springmass::Simulation>(run.mesh, run.initial_positions, sc.membrane,
                                                                run.dt, sc.damping_alpha);
  springmass::Simulation& sim = *result.simulation;
  for (const PointMassSpec& pm : sc.point_masses) {
    const auto& nodes = run.mesh.node_groups.at(pm.group);
    for (int node : nodes) sim.add_node_mass(node, pm.mass / static_cast<double>(nodes.size()));
  }
  // Hinges (physics.md §4): rings on the node levels nearest fold_z -+ near/far fractions of the
  // link length; the axis from the start state (d_A x d_B), re-aligned every step. Link couples
  // are weighted by the node masses with the point masses (a tip fitting turns with its link).
  HingeSet hinges = build_hinges(run, sim.positions().data(), sim.masses());
  for (const FixedSpec& f : sc.fixed)
    for (int node : run.mesh.node_groups.at(f.group))
      for (int c = 0; c < 3; ++c)
        if (f.components[c]) sim.fix_dof(node, c);
  // Pressure: one region for a prescribed pressure, or one per gas compartment.
  int reg = -1;
  std::unique_ptr<GasCoupling> gas_coupling;
  std::vector<double> volumes;
  const int n_comp = static_cast<int>(run.compartment_triangles.size());
  if (sc.has_gas) {
    gas_coupling = std::make_unique<GasCoupling>(sc.gas, sc.integrator);
    for (int j = 0; j < n_comp; ++j) {
      springmass::PressureRegion r;
      r.name = sc.gas.compartments[j].name;
      r.triangles = run.compartment_triangles[j];
      r.lids = run.compartment_lids[j];
      sim.add_pressure_region(r);
    }
  } else {
    springmass::PressureRegion region;
    region.name = "pressure";
    region.triangles = run.pressure_triangles;
    region.lids = run.pressure_lids;
    reg = sim.add_pressure_region(region);
  }

  std::unique_ptr<contact::ContactModel> contact_model;
  if (sc.has_contact) {
    contact_model = std::make_unique<contact::ContactModel>(run.mesh, sc.contact);
    std::vector<double> m = sim.masses();
    for (const FixedSpec& f : sc.fixed)
      if (f.components[0] && f.components[1] && f.components[2])
        for (int node : run.mesh.node_groups.at(f.group)) m[node] = std::numeric_limits<double>::infinity();
    contact_model->set_masses(m);
  }
  // Extra forces: contact and the hinge couples (their work is booked together as contact_work).
  if (contact_model || !hinges.empty()) {
    contact::ContactModel* cm = contact_model.get();
    const GasCoupling* gas = gas_coupling.get();
    sim.set_extra_forces([cm, &hinges, gas](const double* x, const double* v, double* f) {
      if (cm) cm->add_forces(x, v, f);
      hinges.add_forces(x, gas, f);
    });
  }

  const std::vector<std::pair<std::string, int>> probes = probe_nodes(run.mesh);
  nlohmann::json summary = summary_start(run, "springmass");
  summary["dt"] = run.dt;
  summary["dt_stable_bound"] = run.dt_bound;
  summary["dt_lmin_over_cL"] = springmass::characteristic_time_step(run.mesh, sc.membrane.material);
  write_json_atomically(dir / "summary.json", summary);

  std::ofstream hist(dir / "history.csv");
  hist << "time,step,kinetic_energy,strain_energy,external_work,damping_dissipation,energy_balance_error,"
          "gauge_pressure,volume,residual,max_displacement";
  for (int j = 0; j < n_comp; ++j) hist << ",p_gauge_" << sc.gas.compartments[j].name << ",V_" << sc.gas.compartments[j].name;
  if (contact_model) hist << ",contact_pairs,penalty_energy,max_penetration";
  hinges.write_header(hist);
  // The tip: centroid of the end rim (tubes), its speed and acceleration magnitude.
  const std::vector<int>* tip = run.mesh.node_groups.count("end_rim") ? &run.mesh.node_groups.at("end_rim") : nullptr;
  if (tip) hist << ",tip_x,tip_y,tip_z,tip_speed,tip_acceleration";
  for (const auto& p : probes) hist << ",u_" << p.first << "_x,u_" << p.first << "_y,u_" << p.first << "_z";
  hist << "\n" << std::setprecision(10);

  geometry::PvdSeries pvd((dir / "series.pvd").string());
  const long n_steps = static_cast<long>(std::ceil(sc.time.end / run.dt - 1e-9));
  const long output_every = std::max(1L, std::lround(sc.output.interval / run.dt));
  const long history_every = std::max(1L, std::lround(sc.output.history_interval / run.dt));
  int state_index = 0;
  std::vector<std::pair<std::string, std::vector<geometry::Vec3>>> dxf_layers;
  std::string status = "finished", message;
  double residual = std::nan("");
  int steady_checks = 0;
  double max_penetration = 0;
  const auto wall0 = clock::now();
  auto last_progress = wall0;
  if (!options.quiet)
    std::cerr << "[inflate run] " << sc.name << ": " << run.mesh.num_nodes() << " nodes, " << run.mesh.num_triangles()
              << " triangles, dt = " << run.dt << " s (stable bound " << run.dt_bound << " s), up to " << n_steps + 1
              << " steps to t = " << sc.time.end << " s\n";

  std::function<void(const springmass::StepView&)> observer = [&](const springmass::StepView& v) {
    const bool final_step = v.step == n_steps;
    const auto& eb = sim.energy();
    residual = sim.relative_residual();
    double umax = 0, vmax = 0;
    for (int i = 0; i < run.mesh.num_nodes(); ++i) {
      umax = std::max(umax, (geometry::Vec3(v.x[3 * i], v.x[3 * i + 1], v.x[3 * i + 2]) - run.mesh.positions[i]).norm());
      vmax = std::max(vmax, std::sqrt(v.velocity(3 * i) * v.velocity(3 * i) + v.velocity(3 * i + 1) * v.velocity(3 * i + 1) +
                                      v.velocity(3 * i + 2) * v.velocity(3 * i + 2)));
    }
    if (v.step % history_every == 0 || final_step) {
      const double p_main = reg >= 0 ? sim.pressure_region(reg).gauge_pressure : sim.pressure_region(0).gauge_pressure;
      double v_total = 0;
      for (int r = 0; r < sim.num_pressure_regions(); ++r) v_total += springmass::region_volume(sim.pressure_region(r), v.x);
      hist << v.time << "," << v.step << "," << eb.kinetic << "," << eb.strain << "," << eb.external_work << ","
           << eb.damping_dissipation << "," << eb.balance_error() << "," << p_main << "," << v_total << "," << residual
           << "," << umax;
      for (int j = 0; j < n_comp; ++j)
        hist << "," << sim.pressure_region(j).gauge_pressure << ","
             << springmass::region_volume(sim.pressure_region(j), v.x);
      if (contact_model) {
        const auto& cs = contact_model->stats();
        hist << "," << cs.active_pairs() << "," << cs.penalty_energy << "," << cs.max_penetration;
        max_penetration = std::max(max_penetration, cs.max_penetration);
      }
      hinges.write_columns(hist, v.x);
      write_tip_columns(hist, run.mesh, v.x, v.v_prev_half, v.v_next_half, v.dt);
      for (const auto& p : probes)
        for (int c = 0; c < 3; ++c) hist << "," << v.x[3 * p.second + c] - run.mesh.positions[p.second][c];
      hist << "\n";
      hist.flush();
    }
    // The balance is checked once the energies are more than round-off (after a few steps).
    const bool diverged = sim.non_finite() || !std::isfinite(eb.strain) ||
                          (v.step >= 20 && eb.relative_balance_error() > sc.energy_error_limit);
    if ((sc.output.vtu || sc.output.dxf) && (v.step % output_every == 0 || final_step || diverged) &&
        std::isfinite(eb.kinetic)) {
      if (sc.output.vtu) {
        char name[64];
        std::snprintf(name, sizeof name, "states/state_%04d.vtu", state_index);
        write_state(dir / name, run, sim, v);
        pvd.add(v.time, name);
        pvd.write();
      }
      if (options.on_state) options.on_state(v.time, v.x);
      if (sc.output.dxf) {
        std::vector<geometry::Vec3> p(run.mesh.num_nodes());
        for (int i = 0; i < run.mesh.num_nodes(); ++i) p[i] = {v.x[3 * i], v.x[3 * i + 1], v.x[3 * i + 2]};
        dxf_layers.emplace_back(geometry::state_layer_name(state_index, v.time), std::move(p));
      }
      ++state_index;
    }
    if (diverged) {
      status = "diverged";
      std::ostringstream m;
      m << "diverged at t = " << v.time << " s (step " << v.step << "): "
        << (sim.non_finite() ? "non-finite state" : "energy balance error ")
        << (sim.non_finite() ? "" : std::to_string(eb.relative_balance_error()))
        << "; dt = " << run.dt << " s, stable bound " << run.dt_bound << " s";
      message = m.str();
    } else if (sc.time.steady_tolerance > 0 && v.step > 0 && !final_step) {
      // Remaining change of a damped relaxation ~ |v| / (alpha/2); three checks in a row so that
      // a turning point of an oscillation does not count.
      steady_checks = vmax * 2.0 / sc.damping_alpha < sc.time.steady_tolerance * umax ? steady_checks + 1 : 0;
      if (steady_checks >= 3) status = "steady";
    }
    if (final_step || status != "finished") result.final_positions.assign(v.x, v.x + 3 * run.mesh.num_nodes());
  };

  for (long s = 0; s <= n_steps; ++s) {
    const double t = sim.time();
    if (gas_coupling) {
      // Gas coupling (apps/gas_coupling.hpp): V_j at x_n, the gas advanced to t_n, the gauge
      // pressures loaded on the compartments' surfaces.
      volumes.resize(n_comp);
      for (int j = 0; j < n_comp; ++j) volumes[j] = springmass::region_volume(sim.pressure_region(j), sim.positions().data());
      try {
        gas_coupling->advance(t, run.dt, s == 0, volumes);
      } catch (const gas::IntegrationFailure& e) {
        status = "diverged";
        message = std::string("gas model: ") + e.what();
        break;
      }
      for (int j = 0; j < n_comp; ++j) sim.set_gauge_pressure(j, gas_coupling->gauge_pressure(j));
    } else {
      const double ramp = sc.pressure.ramp_time > 0 ? std::min(1.0, t / sc.pressure.ramp_time) : 1.0;
      sim.set_gauge_pressure(reg, sc.pressure.gauge * ramp);
    }
    const bool observe = s % history_every == 0 || s % output_every == 0 || s == n_steps ||
                         (s % 64 == 0 && sc.time.steady_tolerance > 0);
    sim.step(observe ? &observer : nullptr);
    if (!observe && sim.non_finite()) {  // catch a blow-up between samples
      sim.step(&observer);
    }
    if (status != "finished") break;
    if (!options.quiet) {
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() > 0.5) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - wall0).count();
        const double frac = double(s + 1) / double(n_steps + 1);
        std::cerr << "[inflate run] t = " << std::setprecision(4) << sim.time() << " / " << sc.time.end
                  << " s, step " << s + 1 << " / " << n_steps + 1 << " (" << std::fixed << std::setprecision(1)
                  << 100 * frac << " %), ETA " << format_seconds(el * (1 - frac) / frac) << std::defaultfloat
                  << std::setprecision(6) << "\n";
      }
    }
  }
  const double wall = std::chrono::duration<double>(clock::now() - wall0).count();

  const auto& eb = sim.energy();
  result.complete = status != "diverged";
  result.status = status;
  summary["complete"] = result.complete;
  summary["status"] = status;
  if (!message.empty()) summary["message"] = message;
  summary["steps"] = sim.steps_taken();
  summary["time_reached"] = sim.time() - run.dt;  // time of the last observed state
  summary["wall_time_s"] = wall;
  summary["states_written"] = state_index;
  summary["kinetic_energy"] = eb.kinetic;
  summary["strain_energy"] = eb.strain;
  summary["external_work"] = eb.external_work;
  summary["damping_dissipation"] = eb.damping_dissipation;
  summary["energy_balance_error_rel"] = eb.relative_balance_error();
  summary["residual_rel"] = residual;
  if (result.final_positions.empty()) result.final_positions = sim.positions();
  const std::vector<double>& xf = result.final_positions;
  if (reg >= 0) summary["volume"] = springmass::enclosed_volume(run.pressure_triangles, run.pressure_lids, xf.data());
  for (int j = 0; j < n_comp; ++j) {
    const std::string& name = sc.gas.compartments[j].name;
    summary["volume_" + name] = springmass::region_volume(sim.pressure_region(j), xf.data());
    summary["deployed_volume_" + name] = sc.gas.compartments[j].deployed_volume;
    summary["gauge_pressure_" + name] = sim.pressure_region(j).gauge_pressure;
  }
  if (contact_model) {
    summary["contact_stiffness"] = sc.contact.stiffness;
    summary["contact_thickness"] = sc.contact.thickness;
    summary["contact_max_penetration_sampled"] = max_penetration;
    summary["contact_work"] = sim.energy().contact_work;
  }
  if (gas_coupling) gas_coupling->add_summary(summary);
  for (const auto& p : probes)
    for (int c = 0; c < 3; ++c)
      summary["displacement_" + p.first + "_" + std::string(1, char('x' + c))] =
          xf[3 * p.second + c] - run.mesh.positions[p.second][c];
  if (sc.output.dxf && !dxf_layers.empty()) {
    geometry::write_dxf((dir / "states.dxf").string(), run.mesh.triangles, dxf_layers);
    summary["dxf_layers"] = dxf_layers.size();
  }
  if (options.annotate && result.complete) options.annotate(summary, run, sim);
  write_json_atomically(dir / "summary.json", summary);
  result.summary = summary;
  if (!options.quiet) {
    std::cerr << "[inflate run] " << status << " after " << sim.steps_taken() << " steps in "
              << format_seconds(wall) << (message.empty() ? "" : ": " + message) << "\n";
  }
  return result;
}

}  // namespace inflate_app
