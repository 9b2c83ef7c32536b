#include "geometry/components.hpp"

#include "geometry/gmsh_meshing.hpp"
#include "geometry/gmsh_session.hpp"
#include "geometry/shapes.hpp"

#include <gmsh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace geometry {

namespace {

using detail::all_indices;
using detail::collect_triangles;
using detail::GmshTriangles;
using detail::num;
using detail::require_count;
using detail::require_edge_not_larger;
using detail::require_positive;
using detail::set_uniform_meshing_options;

// Sorted mesh indices of the nodes gmsh placed on entity (dim, tag), its boundary included.
std::vector<int> nodes_on_entity(const GmshTriangles& g, int dim, int tag) {
  std::vector<std::size_t> tags;
  std::vector<double> xyz, uv;
  gmsh::model::mesh::getNodes(tags, xyz, uv, dim, tag, true, false);
  std::set<int> out;
  for (std::size_t t : tags)
    if (auto it = g.index_of_tag.find(t); it != g.index_of_tag.end()) out.insert(it->second);
  return {out.begin(), out.end()};
}


std::vector<int> merged(const std::vector<const std::vector<int>*>& lists) {
  std::vector<int> out;
  for (const auto* l : lists) out.insert(out.end(), l->begin(), l->end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Sets mesh.compartments["c<k>"] from the triangle lists; first orients each triangle as its
// owner compartment (owner[t] = index of the compartment whose outward normal it takes) sees it.
void build_compartments(Mesh& mesh, const std::vector<std::vector<int>>& triangles_of,
                        const std::vector<int>& owner) {
  for (std::size_t k = 0; k < triangles_of.size(); ++k) {
    const Compartment c = make_compartment(mesh, triangles_of[k]);
    for (std::size_t i = 0; i < c.triangles.size(); ++i) {
      const int t = c.triangles[i];
      if (owner[t] == static_cast<int>(k) && c.sign[i] < 0)
        std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    }
  }
  mesh.compartments.clear();
  for (std::size_t k = 0; k < triangles_of.size(); ++k)
    mesh.compartments["c" + std::to_string(k)] = make_compartment(mesh, triangles_of[k]);
}

int cells_for(double length, double h, int minimum) {
  return std::max(minimum, static_cast<int>(std::ceil(length / h - 1e-9)));
}

// Rings j = 0..rings-1 of `sectors` nodes at z_j = L j / (rings - 1), node j*sectors + i at angle
// 2 pi i / sectors (structured tube walls).
void add_tube_rings(Mesh& mesh, double radius, double length, int rings, int sectors) {
  for (int j = 0; j < rings; ++j) {
    const double z = (j == rings - 1) ? length : length * (static_cast<double>(j) / (rings - 1));
    for (int i = 0; i < sectors; ++i) {
      const double a = 2.0 * M_PI * i / sectors;
      mesh.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
  }
}

// Boundary curves and node groups "start_rim" (z < L/2) and "end_rim" of an open tube wall.
void set_tube_rims(Mesh& mesh, double length) {
  auto& start = mesh.boundary_curves["start_rim"];
  auto& end = mesh.boundary_curves["end_rim"];
  for (const auto& e : boundary_edges(mesh)) (mesh.positions[e[0]].z() < 0.5 * length ? start : end).push_back(e);
  start = chain_edges(start);
  end = chain_edges(end);
  mesh.node_groups["start_rim"] = edge_nodes(start);
  mesh.node_groups["end_rim"] = edge_nodes(end);
}

}  // namespace

// ------------------------------------------------------------------------------------ tubes

Mesh make_tube(double radius, double length, double edge_length, int compartments,
               bool structured_wall) {
  const char* fn = "make_tube";
  require_positive(radius, "radius", fn);
  require_positive(length, "length", fn);
  require_positive(edge_length, "edge_length", fn);
  require_count(compartments, 1, "compartments", fn);
  require_edge_not_larger(edge_length, radius, "radius", fn);
  const int n = compartments;
  const double segment = length / n;
  if (segment < 2.0 * edge_length)
    throw std::invalid_argument(std::string(fn) + ": compartments (" + std::to_string(n) +
                                "): more compartments than the mesh can hold (compartment length " +
                                num(segment) + " < 2 edge_length = " + num(2.0 * edge_length) + ")");
  const std::string context = "gmsh could not mesh the tube (radius=" + num(radius) +
                              ", length=" + num(length) + ", edge_length=" + num(edge_length) +
                              ", compartments=" + std::to_string(n) + ")";
  detail::GmshSession session("tube");
  GmshTriangles g;
  std::vector<std::vector<int>> arc(n + 1, std::vector<int>(4));
  std::vector<std::vector<int>> wall(n, std::vector<int>(4));
  std::vector<int> disc(n + 1), centre(n + 1);
  std::vector<int> start_rim, end_rim, end_centre;
  detail::gmsh_call(context, [&] {
    namespace geo = gmsh::model::geo;
    const double h = edge_length, r = radius;
    std::vector<std::vector<int>> rim(n + 1, std::vector<int>(4));
    for (int k = 0; k <= n; ++k) {
      const double z = (k == n) ? length : length * (static_cast<double>(k) / n);
      centre[k] = geo::addPoint(0, 0, z, h);
      for (int i = 0; i < 4; ++i)
        rim[k][i] = geo::addPoint(r * std::cos(0.5 * M_PI * i), r * std::sin(0.5 * M_PI * i), z, h);
      for (int i = 0; i < 4; ++i) arc[k][i] = geo::addCircleArc(rim[k][i], centre[k], rim[k][(i + 1) % 4]);
    }
    std::vector<std::vector<int>> line(n, std::vector<int>(4));
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < 4; ++i) line[k][i] = geo::addLine(rim[k][i], rim[k + 1][i]);
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < 4; ++i) {
        const int loop = geo::addCurveLoop({arc[k][i], line[k][(i + 1) % 4], -arc[k + 1][i], -line[k][i]});
        wall[k][i] = geo::addSurfaceFilling({loop});
      }
    for (int k = 0; k <= n; ++k)
      disc[k] = geo::addPlaneSurface({geo::addCurveLoop({arc[k][0], arc[k][1], arc[k][2], arc[k][3]})});
    if (structured_wall) {
      const int n_theta = cells_for(0.5 * M_PI * r, h, 2) + 1;
      const int n_z = cells_for(segment, h, 1) + 1;
      for (int k = 0; k <= n; ++k)
        for (int i = 0; i < 4; ++i) geo::mesh::setTransfiniteCurve(arc[k][i], n_theta);
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < 4; ++i) geo::mesh::setTransfiniteCurve(line[k][i], n_z);
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < 4; ++i) geo::mesh::setTransfiniteSurface(wall[k][i], "Alternate");
    }
    geo::synchronize();
    gmsh::model::mesh::embed(0, {centre[n]}, 2, disc[n]);  // end-cap centre is a mesh node
    set_uniform_meshing_options(h);
    gmsh::model::mesh::generate(2);
    g = collect_triangles();
    for (int i = 0; i < 4; ++i) {
      const auto s = nodes_on_entity(g, 1, arc[0][i]);
      const auto e = nodes_on_entity(g, 1, arc[n][i]);
      start_rim.insert(start_rim.end(), s.begin(), s.end());
      end_rim.insert(end_rim.end(), e.begin(), e.end());
    }
    end_centre = nodes_on_entity(g, 0, centre[n]);
  });
  Mesh mesh = std::move(g.mesh);

  std::map<int, std::string> name_of_surface;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 4; ++i) name_of_surface[wall[k][i]] = "wall_" + std::to_string(k);
  name_of_surface[disc[0]] = "cap_start";
  name_of_surface[disc[n]] = "cap_end";
  for (int k = 1; k < n; ++k) name_of_surface[disc[k]] = "bulkhead_" + std::to_string(k - 1);
  for (const auto& [tag, name] : name_of_surface) mesh.element_groups[name];
  mesh.element_groups["wall"];
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const auto it = name_of_surface.find(g.surface_of_triangle[t]);
    if (it == name_of_surface.end())
      throw std::runtime_error(context + ": triangle on unknown surface " +
                               std::to_string(g.surface_of_triangle[t]));
    mesh.element_groups[it->second].push_back(t);
    if (it->second.rfind("wall_", 0) == 0) mesh.element_groups["wall"].push_back(t);
  }
  for (const auto& [name, tris] : mesh.element_groups)
    if (tris.empty()) throw std::runtime_error(context + ": gmsh returned no triangles for " + name);

  // compartment k: wall_k, the disc below (cap_start or bulkhead_{k-1}), the disc above
  // (bulkhead_k or cap_end); every disc is owned by the compartment below it (normal +z) except
  // cap_start (owned by c0, normal -z).
  std::vector<std::vector<int>> triangles_of(n);
  std::vector<int> owner(mesh.num_triangles(), -1);
  auto disc_group = [&](int k) -> const std::vector<int>& {
    if (k == 0) return mesh.element_groups.at("cap_start");
    if (k == n) return mesh.element_groups.at("cap_end");
    return mesh.element_groups.at("bulkhead_" + std::to_string(k - 1));
  };
  for (int k = 0; k < n; ++k) {
    const auto& w = mesh.element_groups.at("wall_" + std::to_string(k));
    triangles_of[k] = merged({&w, &disc_group(k), &disc_group(k + 1)});
    for (int t : w) owner[t] = k;
    for (int t : disc_group(k + 1)) owner[t] = k;
  }
  for (int t : disc_group(0)) owner[t] = 0;
  build_compartments(mesh, triangles_of, owner);

  std::sort(start_rim.begin(), start_rim.end());
  start_rim.erase(std::unique(start_rim.begin(), start_rim.end()), start_rim.end());
  std::sort(end_rim.begin(), end_rim.end());
  end_rim.erase(std::unique(end_rim.begin(), end_rim.end()), end_rim.end());
  mesh.node_groups["start_rim"] = start_rim;
  mesh.node_groups["end_rim"] = end_rim;
  if (end_centre.size() == 1) mesh.node_groups["end_centre"] = end_centre;
  return mesh;
}

Mesh make_open_tube_structured(double radius, double length, int rings, int sectors) {
  const char* fn = "make_open_tube_structured";
  require_positive(radius, "radius", fn);
  require_positive(length, "length", fn);
  require_count(rings, 2, "rings", fn);
  require_count(sectors, 3, "sectors", fn);
  Mesh mesh;
  auto node = [sectors](int i, int j) { return j * sectors + (i % sectors); };
  add_tube_rings(mesh, radius, length, rings, sectors);
  const bool alternate = sectors % 2 == 0;
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < sectors; ++i) {
      // counter-clockwise seen from outside: (i,j) -> (i+1,j) -> (i+1,j+1) -> (i,j+1)
      const int a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
      if (!alternate || (i + j) % 2 == 0) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  set_tube_rims(mesh, length);
  mesh.element_groups["wall"] = all_indices(mesh.num_triangles());
  return mesh;
}

Mesh make_lidded_tube(double radius, double length, double edge_length, int compartments) {
  const char* fn = "make_lidded_tube";
  require_positive(radius, "radius", fn);
  require_positive(length, "length", fn);
  require_positive(edge_length, "edge_length", fn);
  require_count(compartments, 1, "compartments", fn);
  if (edge_length > radius) throw std::invalid_argument(std::string(fn) + ": edge_length > radius");
  const int sectors = std::max(8, 4 * cells_for(2 * M_PI * radius / 4, edge_length, 2));
  const int per = cells_for(length / compartments, edge_length, 1), rings = compartments * per + 1;
  Mesh mesh;
  auto node = [sectors](int i, int j) { return j * sectors + (i % sectors); };
  add_tube_rings(mesh, radius, length, rings, sectors);
  mesh.element_groups["wall"];
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < sectors; ++i) {
      // counter-clockwise seen from outside: (i,j) -> (i+1,j) -> (i+1,j+1) -> (i,j+1)
      const int a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
      for (const std::array<int, 3>& t : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
        mesh.element_groups["wall_" + std::to_string(j / per)].push_back(mesh.num_triangles());
        mesh.element_groups["wall"].push_back(mesh.num_triangles());
        mesh.triangles.push_back(t);
      }
    }
  set_tube_rims(mesh, length);
  auto ring = [&](int j) {
    std::vector<int> r(sectors);
    for (int i = 0; i < sectors; ++i) r[i] = node(i, j);
    return r;
  };
  mesh.lids.push_back({"cap_start", ring(0)});
  for (int k = 1; k < compartments; ++k) mesh.lids.push_back({"bulkhead_" + std::to_string(k - 1), ring(k * per)});
  mesh.lids.push_back({"cap_end", ring(rings - 1)});
  for (int k = 0; k < compartments; ++k) {
    Compartment c;
    c.triangles = mesh.element_groups.at("wall_" + std::to_string(k));
    c.sign.assign(c.triangles.size(), 1);
    c.lids = {k, k + 1};  // lid k lies below compartment k (its +z fan points inward), lid k+1 above
    c.lid_sign = {-1, +1};
    mesh.compartments["c" + std::to_string(k)] = std::move(c);
  }
  return mesh;
}

// ------------------------------------------------------------------------------------ torus

Mesh make_torus(double major_radius, double minor_radius, double edge_length, int compartments) {
  const char* fn = "make_torus";
  require_positive(major_radius, "major_radius", fn);
  require_positive(minor_radius, "minor_radius", fn);
  require_positive(edge_length, "edge_length", fn);
  require_count(compartments, 0, "compartments", fn);
  if (minor_radius >= major_radius)
    throw std::invalid_argument(std::string(fn) + ": minor_radius (" + num(minor_radius) +
                                ") must be smaller than major_radius (" + num(major_radius) + ")");
  require_edge_not_larger(edge_length, minor_radius, "minor_radius", fn);
  const int n = std::max(1, compartments);
  const bool bulkheads = n >= 2;
  const int steps_per_compartment = std::max(1, static_cast<int>(std::ceil(4.0 / n - 1e-12)));
  const double step_angle = 2.0 * M_PI / (n * steps_per_compartment);
  const std::string context = "gmsh could not mesh the torus (major_radius=" + num(major_radius) +
                              ", minor_radius=" + num(minor_radius) + ", edge_length=" +
                              num(edge_length) + ", compartments=" + std::to_string(compartments) +
                              ")";
  detail::GmshSession session("torus");
  GmshTriangles g;
  std::map<int, std::string> name_of_surface;
  detail::gmsh_call(context, [&] {
    namespace geo = gmsh::model::geo;
    const double h = edge_length, R = major_radius, r = minor_radius;
    const int c = geo::addPoint(R, 0, 0, h);
    int p[4];
    for (int i = 0; i < 4; ++i)
      p[i] = geo::addPoint(R + r * std::cos(0.5 * M_PI * i), 0, r * std::sin(0.5 * M_PI * i), h);
    gmsh::vectorpair section;  // the four quarter arcs of the current section circle
    std::vector<int> first_section;
    const int n_theta = cells_for(0.5 * M_PI * r, h, 2) + 1;
    for (int i = 0; i < 4; ++i) {
      const int a = geo::addCircleArc(p[i], c, p[(i + 1) % 4]);
      geo::mesh::setTransfiniteCurve(a, n_theta);
      section.push_back({1, a});
      first_section.push_back(a);
    }
    const int layers = cells_for(step_angle * R, h, 1);
    std::vector<std::vector<int>> section_of_plane;  // section arcs at phi_1, ..., phi_n
    for (int k = 0; k < n; ++k) {
      for (int s = 0; s < steps_per_compartment; ++s) {
        gmsh::vectorpair out;
        geo::revolve(section, 0, 0, 0, 0, 0, 1, step_angle, out, {layers});
        // per input curve: top curve, extruded surface, two lateral curves
        if (out.size() != 4 * section.size())
          throw std::string("unexpected revolve output (" + std::to_string(out.size()) +
                            " entities for " + std::to_string(section.size()) + " curves)");
        gmsh::vectorpair next;
        for (std::size_t i = 0; i < section.size(); ++i) {
          next.push_back(out[4 * i]);
          name_of_surface[out[4 * i + 1].second] = "wall_" + std::to_string(k);
        }
        section = next;
      }
      std::vector<int> arcs;
      for (const auto& [dim, tag] : section) arcs.push_back(tag);
      section_of_plane.push_back(arcs);
    }
    if (bulkheads)
      for (int k = 0; k < n; ++k) {
        // bulkhead_k at phi_{k+1}; the last one closes at phi = 2 pi = 0 (gmsh's coherence merges
        // the final revolved section with the first one)
        const auto& arcs = (k == n - 1) ? first_section : section_of_plane[k];
        const int loop = geo::addCurveLoop(arcs);
        name_of_surface[geo::addPlaneSurface({loop})] = "bulkhead_" + std::to_string(k);
      }
    geo::synchronize();
    set_uniform_meshing_options(h);
    gmsh::model::mesh::generate(2);
    g = collect_triangles();
  });
  Mesh mesh = std::move(g.mesh);
  for (const auto& [tag, name] : name_of_surface) mesh.element_groups[name];
  mesh.element_groups["wall"];
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const auto it = name_of_surface.find(g.surface_of_triangle[t]);
    if (it == name_of_surface.end())
      throw std::runtime_error(context + ": triangle on unknown surface " +
                               std::to_string(g.surface_of_triangle[t]));
    mesh.element_groups[it->second].push_back(t);
    if (it->second.rfind("wall_", 0) == 0) mesh.element_groups["wall"].push_back(t);
  }
  for (const auto& [name, tris] : mesh.element_groups)
    if (tris.empty()) throw std::runtime_error(context + ": gmsh returned no triangles for " + name);

  std::vector<std::vector<int>> triangles_of(n);
  std::vector<int> owner(mesh.num_triangles(), -1);
  if (!bulkheads) {
    triangles_of[0] = all_indices(mesh.num_triangles());
    std::fill(owner.begin(), owner.end(), 0);
    mesh.element_groups.erase("wall_0");
  } else {
    for (int k = 0; k < n; ++k) {
      const auto& w = mesh.element_groups.at("wall_" + std::to_string(k));
      const auto& below = mesh.element_groups.at("bulkhead_" + std::to_string((k + n - 1) % n));
      const auto& above = mesh.element_groups.at("bulkhead_" + std::to_string(k));
      triangles_of[k] = merged({&w, &below, &above});
      for (int t : w) owner[t] = k;
      for (int t : above) owner[t] = k;
    }
  }
  build_compartments(mesh, triangles_of, owner);
  return mesh;
}

Mesh make_torus_structured(double major_radius, double minor_radius, int n_major, int n_minor) {
  const char* fn = "make_torus_structured";
  require_positive(major_radius, "major_radius", fn);
  require_positive(minor_radius, "minor_radius", fn);
  if (minor_radius >= major_radius)
    throw std::invalid_argument(std::string(fn) + ": minor_radius (" + num(minor_radius) +
                                ") must be smaller than major_radius (" + num(major_radius) + ")");
  require_count(n_major, 3, "n_major", fn);
  require_count(n_minor, 3, "n_minor", fn);
  Mesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(n_major) * n_minor);
  for (int i = 0; i < n_major; ++i) {
    const double phi = 2.0 * M_PI * i / n_major;
    for (int j = 0; j < n_minor; ++j) {
      const double theta = 2.0 * M_PI * j / n_minor;
      const double rho = major_radius + minor_radius * std::cos(theta);
      mesh.positions.emplace_back(rho * std::cos(phi), rho * std::sin(phi),
                                  minor_radius * std::sin(theta));
    }
  }
  auto node = [&](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  const bool alternate = n_major % 2 == 0 && n_minor % 2 == 0;
  mesh.triangles.reserve(2 * static_cast<std::size_t>(n_major) * n_minor);
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      // d/dphi x d/dtheta points outward: (i,j) -> (i+1,j) -> (i+1,j+1) -> (i,j+1)
      const int a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
      if (!alternate || (i + j) % 2 == 0) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  mesh.element_groups["wall"] = all_indices(mesh.num_triangles());
  mesh.compartments["c0"] = make_compartment(mesh, all_indices(mesh.num_triangles()));
  return mesh;
}

// -------------------------------------------------------------------------------- reflector

namespace {

void check_reflector_sizes(double D, double f, double fc, const char* fn) {
  require_positive(D, "aperture_diameter", fn);
  require_positive(f, "focal_length", fn);
  if (!(fc > 0.0) || std::isnan(fc))
    throw std::invalid_argument(std::string(fn) + ": canopy_focal_length must be positive (got " +
                                num(fc) + ")");
}

double canopy_height(double D, double fc) {  // h_c = D^2 / (16 fc); 0 for a flat canopy
  return std::isinf(fc) ? 0.0 : D * D / (16.0 * fc);
}

}  // namespace

double reflector_lens_volume(double aperture_diameter, double focal_length,
                             double canopy_focal_length) {
  check_reflector_sizes(aperture_diameter, focal_length, canopy_focal_length,
                        "reflector_lens_volume");
  const double a = 0.5 * aperture_diameter;
  const double h = aperture_diameter * aperture_diameter / (16.0 * focal_length);
  return 0.5 * M_PI * a * a * (h + canopy_height(aperture_diameter, canopy_focal_length));
}

Mesh make_reflector(double aperture_diameter, double focal_length, double canopy_focal_length,
                    double edge_length) {
  const char* fn = "make_reflector";
  check_reflector_sizes(aperture_diameter, focal_length, canopy_focal_length, fn);
  require_positive(edge_length, "edge_length", fn);
  const double a = 0.5 * aperture_diameter;
  require_edge_not_larger(edge_length, a, "aperture radius D/2", fn);
  const double h = aperture_diameter * aperture_diameter / (16.0 * focal_length);
  const double hc = canopy_height(aperture_diameter, canopy_focal_length);

  Mesh disc;
  try {
    disc = make_disc(a, edge_length);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("gmsh could not mesh the reflector (aperture_diameter=" +
                             num(aperture_diameter) + ", edge_length=" + num(edge_length) +
                             "): " + e.what());
  }
  const int nd = disc.num_nodes();
  const auto& rim = node_group(disc, "rim");
  std::vector<char> on_rim(nd, 0);
  for (int v : rim) on_rim[v] = 1;

  Mesh mesh;
  // reflector nodes keep the disc numbering; canopy interior nodes follow
  std::vector<int> canopy_index(nd, -1);
  mesh.positions.resize(nd);
  for (int v = 0; v < nd; ++v) {
    Vec3 p = disc.positions[v];
    p.z() = 0.0;
    if (on_rim[v]) {
      p *= a / p.norm();
      mesh.positions[v] = Vec3(p.x(), p.y(), h);
      canopy_index[v] = v;
    } else {
      const double rho2 = p.squaredNorm();
      mesh.positions[v] = Vec3(p.x(), p.y(), rho2 / (4.0 * focal_length));
    }
  }
  for (int v = 0; v < nd; ++v)
    if (!on_rim[v]) {
      const Vec3& p = mesh.positions[v];
      const double rho2 = p.x() * p.x() + p.y() * p.y();
      canopy_index[v] = mesh.num_nodes();
      mesh.positions.emplace_back(p.x(), p.y(), h + hc * (1.0 - rho2 / (a * a)));
    }
  // the disc's triangles point +z: the reflector (bottom of the bag) takes them reversed
  for (const auto& t : disc.triangles) mesh.triangles.push_back({t[0], t[2], t[1]});
  const int nr = mesh.num_triangles();
  for (const auto& t : disc.triangles)
    mesh.triangles.push_back({canopy_index[t[0]], canopy_index[t[1]], canopy_index[t[2]]});
  std::vector<int> reflector(nr), canopy(nr);
  for (int t = 0; t < nr; ++t) {
    reflector[t] = t;
    canopy[t] = nr + t;
  }
  mesh.element_groups["reflector"] = reflector;
  mesh.element_groups["canopy"] = canopy;
  mesh.node_groups["rim"] = rim;
  const int centre = node_group(disc, "centre").at(0);
  mesh.positions[centre] = Vec3::Zero();
  mesh.node_groups["reflector_centre"] = {centre};
  mesh.node_groups["canopy_centre"] = {canopy_index[centre]};
  mesh.positions[canopy_index[centre]] = Vec3(0.0, 0.0, h + hc);
  mesh.compartments["c0"] = make_compartment(mesh, all_indices(mesh.num_triangles()));
  return mesh;
}

Mesh make_reflector_structured(double aperture_diameter, double focal_length,
                               double canopy_focal_length, int rings, int sectors) {
  const char* fn = "make_reflector_structured";
  check_reflector_sizes(aperture_diameter, focal_length, canopy_focal_length, fn);
  require_count(rings, 1, "rings", fn);
  require_count(sectors, 3, "sectors", fn);
  const double a = 0.5 * aperture_diameter;
  const double h = aperture_diameter * aperture_diameter / (16.0 * focal_length);
  const double hc = canopy_height(aperture_diameter, canopy_focal_length);
  const int s = sectors;
  const int n_nodes = 2 + s * (2 * rings - 1);
  Mesh mesh;
  mesh.positions.reserve(n_nodes);
  auto ring_point = [&](int j, int i) {  // (x, y) of ring j, node i; j = rings is the rim
    const double rho = (j == rings) ? a : a * (static_cast<double>(j) / rings);
    const double angle = 2.0 * M_PI * (i + ((j % 2) ? 0.5 : 0.0)) / s;
    return std::pair<double, double>(rho * std::cos(angle), rho * std::sin(angle));
  };
  mesh.positions.emplace_back(0.0, 0.0, 0.0);  // reflector centre (vertex)
  for (int j = 1; j <= rings; ++j)
    for (int i = 0; i < s; ++i) {
      const auto [x, y] = ring_point(j, i);
      const double z = (j == rings) ? h : (x * x + y * y) / (4.0 * focal_length);
      mesh.positions.emplace_back(x, y, z);
    }
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < s; ++i) {
      const auto [x, y] = ring_point(j, i);
      mesh.positions.emplace_back(x, y, h + hc * (1.0 - (x * x + y * y) / (a * a)));
    }
  mesh.positions.emplace_back(0.0, 0.0, h + hc);  // canopy centre
  const int canopy_centre = n_nodes - 1;

  // node of ring j (0 = centre), sector i, on the reflector (canopy = false) or the canopy
  auto node = [&](bool canopy, int j, int i) {
    i = ((i % s) + s) % s;
    if (j == 0) return canopy ? canopy_centre : 0;
    if (j == rings || !canopy) return 1 + (j - 1) * s + i;
    return 1 + (rings + j - 1) * s + i;
  };
  // triangles with normals +z (seen from above, counter-clockwise); the reflector's are reversed
  auto add_surface = [&](bool canopy) {
    auto add = [&](int p, int q, int r) {
      if (canopy)
        mesh.triangles.push_back({p, q, r});
      else
        mesh.triangles.push_back({p, r, q});
    };
    for (int i = 0; i < s; ++i) add(node(canopy, 0, 0), node(canopy, 1, i), node(canopy, 1, i + 1));
    for (int j = 1; j < rings; ++j)
      for (int i = 0; i < s; ++i) {
        const int a0 = node(canopy, j, i), a1 = node(canopy, j, i + 1);
        const int b0 = node(canopy, j + 1, i), b1 = node(canopy, j + 1, i + 1);
        if (j % 2) {  // ring j staggered by +1/2: outer node b1 lies between a0 and a1
          add(a0, b1, a1);
          add(a0, b0, b1);
        } else {  // outer ring staggered: inner node a1 lies between b0 and b1
          add(a0, b0, a1);
          add(a1, b0, b1);
        }
      }
  };
  add_surface(false);
  const int nr = mesh.num_triangles();
  add_surface(true);
  std::vector<int> reflector, canopy;
  for (int t = 0; t < mesh.num_triangles(); ++t) (t < nr ? reflector : canopy).push_back(t);
  mesh.element_groups["reflector"] = reflector;
  mesh.element_groups["canopy"] = canopy;
  std::vector<int> rim;
  for (int i = 0; i < s; ++i) rim.push_back(node(false, rings, i));
  mesh.node_groups["rim"] = rim;
  mesh.node_groups["reflector_centre"] = {0};
  mesh.node_groups["canopy_centre"] = {canopy_centre};
  mesh.compartments["c0"] = make_compartment(mesh, all_indices(mesh.num_triangles()));
  return mesh;
}

}  // namespace geometry
