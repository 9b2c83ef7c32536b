#include "apps/hinges.hpp"

#include "apps/gas_coupling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace inflate_app {

namespace {

// The first triangle that has `node` as a vertex (its part's material is the wall's there).
int element_at(const geometry::Mesh& mesh, int node) {
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] == node) return t;
  return 0;
}

}  // namespace

HingeSet build_hinges(const Model& run, const double* x0, const std::vector<double>& node_masses) {
  const Scene& sc = run.scene;
  HingeSet set;
  // Nodes whose every dof is held take no part in a link couple.
  const std::vector<char>& held = run.fully_held;
  std::vector<double> folds;
  for (const HingeSpec& h : sc.hinges) folds.push_back(h.fold_z);
  std::sort(folds.begin(), folds.end());
  // The tube's own nodes (not the cables'): rings and links are found among them.
  const int n_wall = run.num_membrane_nodes();
  geometry::Mesh wall;
  wall.positions.assign(run.mesh.positions.begin(), run.mesh.positions.begin() + n_wall);
  for (const HingeSpec& h : sc.hinges) {
    const double scale = h.link_length > 0 ? h.link_length : std::min(h.fold_z, sc.mesh.length - h.fold_z);
    auto ring = [&](double z) {
      return mechanics::tube_ring_nodes(wall, std::clamp(z, 0.0, sc.mesh.length), 0.99 * sc.mesh.radius, 1e-9);
    };
    mechanics::HingeRings rings{ring(h.fold_z - h.near_fraction * scale), ring(h.fold_z - h.far_fraction * scale),
                                 ring(h.fold_z + h.near_fraction * scale), ring(h.fold_z + h.far_fraction * scale)};
    const geometry::Vec3 da = mechanics::ring_centroid(rings.far_a, x0) - mechanics::ring_centroid(rings.near_a, x0);
    const geometry::Vec3 db = mechanics::ring_centroid(rings.far_b, x0) - mechanics::ring_centroid(rings.near_b, x0);
    geometry::Vec3 axis = da.cross(db);
    if (axis.norm() < 1e-6 * da.norm() * db.norm()) axis = da.unitOrthogonal();  // straight start
    const mechanics::Material& wall = run.element_material(element_at(run.mesh, rings.near_a.front()));
    mechanics::hinge::HingeLaw law;
    law.radius = sc.mesh.radius;
    law.youngs_modulus = wall.youngs_modulus;
    law.thickness = wall.thickness;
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
      for (int i = 0; i < n_wall; ++i) {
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

}  // namespace inflate_app
