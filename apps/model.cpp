#include "apps/model.hpp"

#include "apps/gas_scene.hpp"
#include "apps/mesh_builder.hpp"
#include "contact/contact_model.hpp"
#include "springmass/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace inflate_app {

namespace {

template <class Map>
std::string names_of(const Map& map) {
  std::string names;
  for (const auto& [n, v] : map) names += (names.empty() ? "" : ", ") + n;
  return names;
}

// Parts: each element in exactly one part; one part without groups covers every element.
void resolve_parts(Model& m) {
  const Scene& sc = m.scene;
  m.membrane.strain = sc.membrane.strain;
  m.membrane.wrinkling = sc.membrane.wrinkling;
  for (const PartSpec& p : sc.parts) m.part_names.push_back(p.name);
  if (sc.parts.empty()) {
    // no membrane (mesh.shape none, cables only): a valid material that no element uses
    m.membrane.material = mechanics::Material{1.0, 0.0, 1.0, 1.0};
    return;
  }
  if (sc.parts.size() == 1 && sc.parts[0].groups.empty()) {
    m.membrane.material = sc.parts[0].material;  // the one-part shorthand: no per-element table
    return;
  }
  const int n_tri = m.mesh.num_triangles();
  std::vector<int> part(n_tri, -1);
  for (std::size_t k = 0; k < sc.parts.size(); ++k) {
    m.membrane.parts.push_back(sc.parts[k].material);
    const std::string key = "parts[" + std::to_string(k) + "].groups";
    for (const std::string& g : sc.parts[k].groups) {
      const auto it = m.mesh.element_groups.find(g);
      if (it == m.mesh.element_groups.end())
        throw SceneError(sc.file, key, "the mesh has no element group \"" + g + "\" (it has: " + names_of(m.mesh.element_groups) + ")");
      for (int t : it->second) {
        if (part[t] >= 0 && part[t] != static_cast<int>(k))
          throw SceneError(sc.file, key, "element group \"" + g + "\" shares triangle " + std::to_string(m.numbering.to_user_triangle(t)) + " with part \"" +
                                             sc.parts[part[t]].name + "\": every triangle belongs to one part");
        part[t] = static_cast<int>(k);
      }
    }
  }
  const long unclaimed = std::count(part.begin(), part.end(), -1);
  if (unclaimed > 0)
    throw SceneError(sc.file, "parts", std::to_string(unclaimed) + " of " + std::to_string(n_tri) +
                                           " triangles belong to no part (first: triangle " +
                                           std::to_string(m.numbering.to_user_triangle(static_cast<int>(std::find(part.begin(), part.end(), -1) - part.begin()))) + ")");
  m.membrane.element_part = std::move(part);
  m.membrane.material = sc.parts[0].material;
}

// The surface of one prescribed load: the listed element groups and lids (all triangles if none),
// or a compartment's oriented closed surface.
mechanics::LoadSurface prescribed_surface(const Model& m, const PressureSpec& p, const std::string& key) {
  const Scene& sc = m.scene;
  mechanics::LoadSurface s;
  if (!p.compartment.empty()) {
    const auto it = m.mesh.compartments.find(p.compartment);
    if (it == m.mesh.compartments.end())
      throw SceneError(sc.file, key + ".compartment", "the mesh has no compartment \"" + p.compartment +
                                                          "\" (it has: " + names_of(m.mesh.compartments) + ")");
    s.triangles = geometry::oriented_triangles(m.mesh, it->second);
    s.lids = geometry::oriented_lids(m.mesh, it->second);
    return s;
  }
  std::set<int> tris;
  if (p.groups.empty())
    for (int t = 0; t < m.mesh.num_triangles(); ++t) tris.insert(t);
  for (const std::string& g : p.groups) {
    const auto it = m.mesh.element_groups.find(g);
    const auto lid = std::find_if(m.mesh.lids.begin(), m.mesh.lids.end(), [&](const geometry::Lid& l) { return l.name == g; });
    if (it == m.mesh.element_groups.end() && lid != m.mesh.lids.end()) {
      // oriented as the (first) compartment it closes sees it: outward for an end cap
      const int index = static_cast<int>(lid - m.mesh.lids.begin());
      std::vector<int> ring = lid->ring;
      for (const auto& [name, c] : m.mesh.compartments) {
        const auto k = std::find(c.lids.begin(), c.lids.end(), index);
        if (k == c.lids.end()) continue;
        if (c.lid_sign[k - c.lids.begin()] < 0) std::reverse(ring.begin(), ring.end());
        break;
      }
      s.lids.push_back(std::move(ring));
      continue;
    }
    if (it == m.mesh.element_groups.end())
      throw SceneError(sc.file, key + ".groups", "the mesh has no element group \"" + g + "\" (it has: " + names_of(m.mesh.element_groups) + ")");
    tris.insert(it->second.begin(), it->second.end());
  }
  for (int t : tris) s.triangles.push_back(m.mesh.triangles[t]);
  return s;
}

void resolve_loads(Model& m) {
  const Scene& sc = m.scene;
  if (sc.has_gas) {
    // Each gas compartment takes its volume from the mesh compartment of the same name: V at the
    // folded state to start, V* = the reference (inflated) volume unless given.
    for (std::size_t j = 0; j < sc.gas.compartments.size(); ++j) {
      auto& c = m.scene.gas.compartments[j];
      const auto it = m.mesh.compartments.find(c.name);
      if (it == m.mesh.compartments.end())
        throw SceneError(sc.file, "gas.compartments[" + std::to_string(j) + "].name",
                         "the mesh has no compartment \"" + c.name + "\" (it has: " + names_of(m.mesh.compartments) + ")");
      c.volume = geometry::compartment_volume(m.mesh, it->second, m.initial_positions);
      if (c.deployed_volume <= 0) c.deployed_volume = geometry::compartment_volume(m.mesh, it->second, m.mesh.positions);
      LoadRegion r;
      r.name = c.name;
      r.surface.triangles = geometry::oriented_triangles(m.mesh, it->second);
      r.surface.lids = geometry::oriented_lids(m.mesh, it->second);
      r.compartment = static_cast<int>(j);
      m.loads.push_back(std::move(r));
    }
    validate_gas(m.scene.gas, sc.file);
    return;
  }
  // Without a pressure section the run has one unloaded region over every triangle (its volume
  // is reported); with several loads each has its own name.
  std::vector<PressureSpec> specs = sc.pressure;
  if (specs.empty()) specs.emplace_back();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const std::string key = sc.pressure.size() > 1 ? "pressure[" + std::to_string(k) + "]" : "pressure";
    LoadRegion r;
    r.name = specs.size() == 1 ? "pressure" : "pressure_" + std::to_string(k);
    r.surface = prescribed_surface(m, specs[k], key);
    r.schedule = specs[k];
    m.loads.push_back(std::move(r));
  }
}

// The nodes a group names: a node group, or else an element group's triangles' nodes (sorted).
std::vector<int> nodes_of_group(const Model& m, const std::string& group, const std::string& key) {
  const auto nodes = m.mesh.node_groups.find(group);
  if (nodes != m.mesh.node_groups.end()) return nodes->second;
  const auto elements = m.mesh.element_groups.find(group);
  if (elements == m.mesh.element_groups.end())
    throw SceneError(m.scene.file, key, "the mesh has no node or element group \"" + group + "\" (node groups: " +
                                            names_of(m.mesh.node_groups) + "; element groups: " + names_of(m.mesh.element_groups) + ")");
  std::set<int> set;
  for (int t : elements->second) set.insert(m.mesh.triangles[t].begin(), m.mesh.triangles[t].end());
  return {set.begin(), set.end()};
}

// The union of the nodes of several groups (sorted); `all_if_empty`: every node when none is named.
std::vector<int> nodes_of_groups(const Model& m, const std::vector<std::string>& groups, const std::string& key,
                                 bool all_if_empty) {
  std::set<int> nodes;
  if (groups.empty() && all_if_empty)
    for (int i = 0; i < m.mesh.num_nodes(); ++i) nodes.insert(i);
  for (const std::string& g : groups) {
    const std::vector<int> v = nodes_of_group(m, g, key);
    nodes.insert(v.begin(), v.end());
  }
  return {nodes.begin(), nodes.end()};
}

// Scene::selections as node groups of the mesh, in the order given (a selection may use an
// earlier one).
void resolve_selections(Model& m) {
  const Scene& sc = m.scene;
  for (std::size_t i = 0; i < sc.selections.size(); ++i) {
    const SelectionSpec& s = sc.selections[i];
    const std::string key = "selections[" + std::to_string(i) + "]";
    if (m.mesh.node_groups.count(s.name) || m.mesh.element_groups.count(s.name))
      throw SceneError(sc.file, key + ".name", "\"" + s.name + "\" is already a group of the mesh");
    std::vector<int> inside;
    for (int node : nodes_of_groups(m, s.groups, key + ".groups", true)) {
      const geometry::Vec3& q = m.mesh.positions[node];
      bool in = true;
      for (int c = 0; c < 3; ++c) in &= q[c] >= s.box_min[c] && q[c] <= s.box_max[c];
      if (in) inside.push_back(node);
    }
    if (inside.empty()) throw SceneError(sc.file, key, "selects no node");
    m.mesh.node_groups[s.name] = std::move(inside);
  }
}

// (node, component) pairs of a list of held groups; `mark`: record the fully held nodes (held from
// the start: the contact model treats them as of infinite mass).
std::vector<std::array<int, 2>> held_dofs(Model& m, const std::vector<FixedSpec>& fixed, const std::string& key, bool mark) {
  std::vector<std::array<int, 2>> dofs;
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    const FixedSpec& f = fixed[i];
    for (int node : nodes_of_group(m, f.group, key + "[" + std::to_string(i) + "].group")) {
      for (int c = 0; c < 3; ++c)
        if (f.components[c]) dofs.push_back({node, c});
      if (mark && f.components[0] && f.components[1] && f.components[2]) m.fully_held[node] = 1;
    }
  }
  return dofs;
}

// Scene::stages: held dofs, the nodal forces (each stage's whole set: a stage that sets none keeps
// the previous one's), the watched nodes; and the nodes damping.kinetic watches.
void resolve_stages(Model& m) {
  const Scene& sc = m.scene;
  std::vector<std::pair<int, geometry::Vec3>> forces;
  for (std::size_t k = 0; k < sc.stages.size(); ++k) {
    const StageSpec& spec = sc.stages[k];
    const std::string key = "stages[" + std::to_string(k) + "]";
    Stage st;
    st.name = spec.name;
    st.fix = held_dofs(m, spec.fix, key + ".fix", false);
    if (spec.sets_forces) {
      std::map<int, geometry::Vec3> sum;
      for (std::size_t j = 0; j < spec.forces.size(); ++j) {
        const NodalForceSpec& nf = spec.forces[j];
        const std::vector<int> nodes = nodes_of_groups(m, nf.groups, key + ".nodal_forces[" + std::to_string(j) + "].groups", false);
        const geometry::Vec3 share = geometry::Vec3(nf.force[0], nf.force[1], nf.force[2]) / static_cast<double>(nodes.size());
        for (int node : nodes) {
          auto it = sum.emplace(node, geometry::Vec3::Zero()).first;
          it->second += share;
        }
      }
      forces.assign(sum.begin(), sum.end());
    }
    st.forces = forces;
    st.ramp_time = spec.ramp_time;
    st.duration = spec.duration;
    st.until_steady = spec.until_steady;
    st.stop_if_unsteady = spec.stop_if_unsteady;
    st.hold = spec.hold;
    if (spec.until_steady) st.watched = nodes_of_groups(m, spec.hold.groups, key + ".until_steady.groups", false);
    m.stages.push_back(std::move(st));
  }
  if (sc.kinetic_damping.on)
    m.kinetic_damping_nodes = nodes_of_groups(m, sc.kinetic_damping.groups, "damping.kinetic.groups", true);
}

void resolve_supports(Model& m) {
  const Scene& sc = m.scene;
  m.fully_held.assign(m.mesh.num_nodes(), 0);
  m.fixed_dofs = held_dofs(m, sc.fixed, "boundary.fixed", true);
  for (std::size_t i = 0; i < sc.point_masses.size(); ++i) {
    const PointMassSpec& pm = sc.point_masses[i];
    const std::vector<int> nodes = nodes_of_group(m, pm.group, "point_masses[" + std::to_string(i) + "].group");
    for (int node : nodes) m.point_masses.emplace_back(node, pm.mass / static_cast<double>(nodes.size()));
  }
}

// Cables: each end resolved to a node (mesh node, single-node group, or a node added at a
// point or an anchor), the interior nodes added on the straight line between the ends (reference
// and start state alike), the segments of equal rest length; anchors held. Before the supports,
// so that the added nodes are in fully_held.
void resolve_cables(Model& m, std::vector<int>& anchors) {
  const Scene& sc = m.scene;
  m.membrane_nodes = m.mesh.num_nodes();
  std::map<std::array<double, 3>, int> points;  // nodes added at `point` ends, shared
  auto add_node = [&](const geometry::Vec3& X, const geometry::Vec3& x0) {
    m.mesh.positions.push_back(X);
    m.initial_positions.push_back(x0);
    return m.mesh.num_nodes() - 1;
  };
  auto end_node = [&](const CableEndSpec& e, const std::string& key) {
    const geometry::Vec3 p(e.point[0], e.point[1], e.point[2]);
    switch (e.kind) {
      case CableEndSpec::Kind::node:  // the user's index (the mesh as generated or read)
        if (e.node >= m.membrane_nodes)
          throw SceneError(sc.file, key + ".node", std::to_string(e.node) + " is not a mesh node (the mesh has " +
                                                       std::to_string(m.membrane_nodes) + ")");
        return m.numbering.to_solver_node(e.node);
      case CableEndSpec::Kind::group: {
        const auto it = m.mesh.node_groups.find(e.group);
        if (it == m.mesh.node_groups.end() || it->second.size() != 1)
          throw SceneError(sc.file, key + ".group", "\"" + e.group + "\" is not a node group of one node (node groups: " +
                                                        names_of(m.mesh.node_groups) + ")");
        return it->second.front();
      }
      case CableEndSpec::Kind::near: {
        if (m.membrane_nodes == 0) throw SceneError(sc.file, key + ".near", "the scene has no mesh nodes");
        // the nearest node; of equidistant ones the first in the user's numbering (whatever the
        // solvers' numbering)
        int best = 0;
        for (int i = 1; i < m.membrane_nodes; ++i) {
          const double d = (m.mesh.positions[i] - p).squaredNorm(), d_best = (m.mesh.positions[best] - p).squaredNorm();
          if (d < d_best || (d == d_best && m.numbering.to_user_node(i) < m.numbering.to_user_node(best))) best = i;
        }
        return best;
      }
      case CableEndSpec::Kind::point: {
        const auto it = points.find(e.point);
        if (it != points.end()) return it->second;
        return points[e.point] = add_node(p, p);
      }
      case CableEndSpec::Kind::anchor:
        anchors.push_back(add_node(p, p));
        return anchors.back();
    }
    return -1;
  };
  for (std::size_t k = 0; k < sc.cables.size(); ++k) {
    const CableSpec& c = sc.cables[k];
    const std::string key = "cables[" + std::to_string(k) + "]";
    CableInfo info;
    info.name = c.name;
    if (m.mesh.node_groups.count(c.name))
      throw SceneError(sc.file, key + ".name", "\"" + c.name + "\" is already a node group of the mesh");
    const int a = end_node(c.from, key + ".from"), b = end_node(c.to, key + ".to");
    if (a == b) throw SceneError(sc.file, key + ".to", "is the same node as from");
    const geometry::Vec3 Xa = m.mesh.positions[a], Xb = m.mesh.positions[b];
    const geometry::Vec3 xa = m.initial_positions[a], xb = m.initial_positions[b];
    info.reference_chord = (Xb - Xa).norm();
    info.rest_length = c.length > 0 ? c.length : info.reference_chord / (1 + c.prestrain);
    if (!(info.rest_length > 0))
      throw SceneError(sc.file, key, "the ends coincide in the reference state: give the cable's length");
    info.nodes.push_back(a);
    for (int j = 1; j < c.segments; ++j) {
      const double s = static_cast<double>(j) / c.segments;
      info.nodes.push_back(add_node(Xa + s * (Xb - Xa), xa + s * (xb - xa)));
    }
    info.nodes.push_back(b);
    info.first_segment = static_cast<int>(m.cables.segments().size());
    info.segments = c.segments;
    for (int j = 0; j < c.segments; ++j) {
      mechanics::CableSegment seg;
      seg.a = info.nodes[j];
      seg.b = info.nodes[j + 1];
      seg.rest_length = info.rest_length / c.segments;
      seg.axial_stiffness = c.material.axial_stiffness();
      seg.mass_per_length = c.material.mass_per_length();
      seg.wave_speed = c.material.wave_speed();
      seg.cable = static_cast<int>(k);
      m.cables.add_segment(seg);
    }
    std::vector<int> group = info.nodes;
    std::sort(group.begin(), group.end());
    m.mesh.node_groups[c.name] = group;
    m.cable_info.push_back(std::move(info));
  }
}

void resolve_body_forces(Model& m) {
  for (const BodyForceSpec& b : m.scene.body_forces) {
    BodyForce f;
    f.name = b.name;
    f.acceleration = geometry::Vec3(b.acceleration[0], b.acceleration[1], b.acceleration[2]);
    f.start_time = b.start_time;
    f.end_time = b.end_time;
    f.nodes = nodes_of_groups(m, b.groups, b.name + ".groups", true);
    m.body_forces.push_back(std::move(f));
  }
}

void check_hinges(const Model& m) {
  const Scene& sc = m.scene;
  for (std::size_t i = 0; i < sc.hinges.size(); ++i) {
    const HingeSpec& h = sc.hinges[i];
    const std::string key = "drives.hinges[" + std::to_string(i) + "]";
    if (sc.mesh.shape != "tube") throw SceneError(sc.file, key, "hinges are defined on tubes (mesh.shape tube)");
    if (!(h.fold_z < sc.mesh.length)) throw SceneError(sc.file, key + ".fold_z", "must lie inside the tube (0, length)");
    if (h.drive) {
      bool found = false;
      for (const auto& c : sc.gas.compartments) found |= c.name == h.downstream;
      if (!found) throw SceneError(sc.file, key + ".downstream", "no gas compartment \"" + h.downstream + "\"");
    }
  }
}

void check_contact(const Model& m) {
  const Scene& sc = m.scene;
  if (!sc.has_contact) return;
  double t_max = 0;
  for (int k = 0; k < m.membrane.num_parts(); ++k) t_max = std::max(t_max, m.membrane.part_material(k).thickness);
  if (sc.contact.thickness < t_max)
    throw SceneError(sc.file, "contact.thickness", "must be at least the film thickness (papers/physics.md §2: h* >= t)");
}

// The steps a run will take at least, from the scene alone (before the mesh exists): time.dt if
// given, else dt_safety x edge_length / c_L of the stiffest part, c_L = sqrt(E / (rho (1 - nu^2))).
// The element eigenvalue bound is below edge_length / c_L (0.54 x on the CLI disc), so the count
// is a lower bound and a scene refused here would be refused after meshing too, only later.
void check_step_estimate(const Scene& sc, const WorkLimits& limits) {
  double dt = sc.time.dt;
  std::ostringstream given;
  given << std::setprecision(4) << "time.dt = " << dt << " s";
  std::string how = given.str();
  if (!(dt > 0)) {
    // no edge_length (the paper's counts, a mesh file): known after meshing (time_step)
    if (sc.mesh.preset == "paper" || sc.mesh.shape == "file" || sc.mesh.shape == "none") return;
    double c_max = 0;
    for (const PartSpec& p : sc.parts) {
      const mechanics::Material& m = p.material;
      c_max = std::max(c_max, std::sqrt(m.youngs_modulus / (m.density * (1 - m.poisson_ratio * m.poisson_ratio))));
    }
    dt = sc.time.dt_safety * sc.mesh.edge_length / c_max;
    std::ostringstream o;
    o << std::setprecision(3) << "dt <= " << dt << " s: dt_safety x edge_length / wave speed " << c_max << " m/s";
    how = o.str();
  }
  check_steps(step_count(sc.time.end, dt), sc.file, "time.end", how, limits, !(sc.time.dt > 0));
}

}  // namespace

double Model::energy_floor() const {
  constexpr double strain = 1e-8;
  double e = 0;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const mechanics::Material& mat = element_material(t);
    e += 0.5 * mat.youngs_modulus * mat.thickness * geometry::triangle_area(mesh, t) * strain * strain;
  }
  return e;
}

std::vector<double> Model::reference_flat() const { return geometry::flat_positions(mesh.positions); }
std::vector<double> Model::initial_flat() const { return geometry::flat_positions(initial_positions); }

// The table of contents of a model: mesh and fold, parts, loads, supports and masses, drives, contact.
Model assemble_model(const Scene& scene, const WorkLimits& limits) {
  check_mesh_size(scene.mesh, scene.file, limits);
  check_cable_size(scene.cables, scene.file, limits);
  check_step_estimate(scene, limits);
  Model m;
  m.scene = scene;
  m.limits = limits;
  m.mesh = build_mesh(scene.mesh, scene.file, limits);
  m.initial_positions = build_folded(m.mesh, scene.mesh, scene.fold, scene.file);
  // Once, for every solver: the nodes along a Hilbert curve, the triangles sorted (issue #17).
  if (scene.node_order == "hilbert") {
    m.numbering = geometry::hilbert_numbering(m.mesh);
    m.mesh = geometry::renumbered(m.mesh, m.numbering);
    m.initial_positions = geometry::to_solver_order(m.initial_positions, m.numbering);
  }
  resolve_parts(m);
  std::vector<int> anchors;
  resolve_cables(m, anchors);
  geometry::append_nodes(m.numbering, m.mesh.num_nodes());  // the cables' nodes: the same index in both numberings
  resolve_selections(m);
  resolve_supports(m);
  for (int node : anchors) {
    for (int c = 0; c < 3; ++c) m.fixed_dofs.push_back({node, c});
    m.fully_held[node] = 1;
  }
  resolve_stages(m);
  resolve_body_forces(m);
  check_hinges(m);
  resolve_loads(m);
  check_contact(m);
  return m;
}

std::vector<double> body_force_at(const Model& model, const std::vector<double>& masses, double t) {
  std::vector<double> f;
  for (const BodyForce& b : model.body_forces) {
    if (!b.active(t)) continue;
    if (f.empty()) f.assign(3 * model.mesh.num_nodes(), 0.0);
    for (int i : b.nodes)
      for (int c = 0; c < 3; ++c) f[3 * i + c] += masses[i] * b.acceleration[c];
  }
  return f;
}

std::vector<double> contact_masses(const Model& model, std::vector<double> masses) {
  for (int i = 0; i < model.mesh.num_nodes(); ++i)
    if (model.fully_held[i]) masses[i] = std::numeric_limits<double>::infinity();
  return masses;
}

contact::ContactParams contact_parameters(const Model& model, const std::vector<double>& masses, double dt) {
  const Scene& sc = model.scene;
  contact::ContactParams cp = sc.contact;
  // With contact damping the explicit pair damping (lagged velocity, several pairs per node)
  // lowers the stable penalty: case contact_stability_map measures stability up to 8x (zeta 0),
  // 4x (zeta 0.5) and 2x (zeta 1) of 0.25 m_min/dt^2 with the energy-continuous potential; the
  // usable bound keeps a factor 4 below that.
  const double k_stable = contact::stable_stiffness(masses, dt) * (cp.damping_ratio <= 0.5 ? 1.0 : 0.5);
  // Verlet skin: the scene's, or max(0.5 h*, l_mean / 2). The list is rebuilt when any node has
  // moved skin/2, and in a deployment the fastest node (the tip, metres per second) sets that
  // pace: 0.5 h* rebuilt every few steps on the Z-folded tube (82 % of the run time in the broad
  // phase); l_mean / 4 (1.5 mm there) ran 3.9x faster with ~6 candidates per node, and with the
  // tree broad phase l_mean / 2 halved the rebuilds again (2236 -> 1047, contact 10.8 -> 9.9 s,
  // papers/benchmarks.md "Issue #14 (fourth part)").
  // Not given: that is the largest skin, and the list chooses its own below it at every rebuild
  // (ContactParams::adaptive_skin): on the stowed reflector lens (edges 0.3 m, h* 0.25 mm, layers
  // 1 mm apart) a fixed l_mean / 4 = 75 mm stored ~90 terms per triangle.
  if (cp.skin < 0) {
    cp.skin = std::max(0.5 * cp.thickness, 0.5 * geometry::mean_edge_length(model.mesh));
    cp.adaptive_skin = true;
  }
  // A skin or thickness of the mesh's size makes nearly every pair a candidate (memory ~ n^2):
  // refused before any list is built (apps/guards.hpp).
  check_contact_candidates(estimate_contact(model.initial_positions, model.mesh.triangles, cp.thickness + cp.skin),
                           cp.thickness, cp.skin, sc.file, sc.contact.skin > cp.thickness ? "contact.skin" : "contact.thickness",
                           model.limits);
  // The penalty of papers/physics.md §2, E t A / l^2, of the stiffest part.
  double et_max = 0;
  int stiffest = 0;
  for (int k = 0; k < model.membrane.num_parts(); ++k) {
    const mechanics::Material& mat = model.membrane.part_material(k);
    if (mat.youngs_modulus * mat.thickness > et_max) et_max = mat.youngs_modulus * mat.thickness, stiffest = k;
  }
  const mechanics::Material& mat = model.membrane.part_material(stiffest);
  if (cp.stiffness <= 0) {
    cp.stiffness = std::min(k_stable, contact::default_stiffness(model.mesh, mat.youngs_modulus, mat.thickness));
  } else if (cp.stiffness > k_stable && !sc.time.allow_unstable_dt) {
    throw SceneError(sc.file, "contact.stiffness",
                     std::to_string(cp.stiffness) + " N/m exceeds the stable penalty (0.25 m_min/dt^2, reduced for contact damping) = " +
                         std::to_string(k_stable) + " N/m at dt = " + std::to_string(dt) + " s");
  }
  return cp;
}

double time_step(const Model& model, double bound, const std::string& what) {
  const Scene& sc = model.scene;
  const double dt = sc.time.dt > 0 ? sc.time.dt : sc.time.dt_safety * bound;
  if (dt > bound && !sc.time.allow_unstable_dt) {
    std::ostringstream msg;
    msg << std::setprecision(4) << dt << " s exceeds the stable bound " << bound << " s (" << what
        << "); lower it or set time.allow_unstable_dt to true";
    throw SceneError(sc.file, "time.dt", msg.str());
  }
  if (dt > sc.time.end) throw SceneError(sc.file, "time.end", "is shorter than one time step");
  std::ostringstream how;
  how << std::setprecision(4) << "dt = " << dt << " s" << (sc.time.dt > 0 ? "" : ", dt_safety x the " + what);
  check_steps(step_count(sc.time.end, dt), sc.file, "time.end", how.str(), model.limits);
  return dt;
}

}  // namespace inflate_app
