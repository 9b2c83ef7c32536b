#include "geometry/shapes.hpp"

#include "geometry/gmsh_meshing.hpp"
#include "geometry/gmsh_session.hpp"

#include <gmsh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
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
using detail::require_edge_not_larger;
using detail::require_positive;
using detail::set_uniform_meshing_options;

}  // namespace

Mesh make_disc(double radius, double edge_length) {
  require_positive(radius, "radius", "make_disc");
  require_positive(edge_length, "edge_length", "make_disc");
  require_edge_not_larger(edge_length, radius, "radius", "make_disc");
  const std::string context = "gmsh could not mesh the disc (radius=" + num(radius) +
                              ", edge_length=" + num(edge_length) + ")";
  detail::GmshSession session("disc");
  GmshTriangles g;
  std::size_t centre_tag = 0;
  detail::gmsh_call(context, [&] {
    namespace geo = gmsh::model::geo;
    const double h = edge_length, r = radius;
    const int c = geo::addPoint(0, 0, 0, h);
    const int p1 = geo::addPoint(r, 0, 0, h), p2 = geo::addPoint(0, r, 0, h);
    const int p3 = geo::addPoint(-r, 0, 0, h), p4 = geo::addPoint(0, -r, 0, h);
    const int a1 = geo::addCircleArc(p1, c, p2), a2 = geo::addCircleArc(p2, c, p3);
    const int a3 = geo::addCircleArc(p3, c, p4), a4 = geo::addCircleArc(p4, c, p1);
    const int loop = geo::addCurveLoop({a1, a2, a3, a4});
    const int surface = geo::addPlaneSurface({loop});
    geo::synchronize();
    gmsh::model::mesh::embed(0, {c}, 2, surface);  // the centre is always a mesh node
    set_uniform_meshing_options(h);
    gmsh::model::mesh::generate(2);
    g = collect_triangles();
    std::vector<std::size_t> tags;
    std::vector<double> xyz, uv;
    gmsh::model::mesh::getNodes(tags, xyz, uv, 0, c, false, false);
    if (tags.size() != 1) throw std::string("the embedded centre point has no mesh node");
    centre_tag = tags[0];
  });
  Mesh mesh = std::move(g.mesh);
  // +z normals (a plane surface mesh is consistently oriented; fix each triangle regardless)
  for (auto& tri : mesh.triangles) {
    const Vec3 n = (mesh.positions[tri[1]] - mesh.positions[tri[0]])
                       .cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
    if (n.z() < 0.0) std::swap(tri[1], tri[2]);
  }
  auto centre = g.index_of_tag.find(centre_tag);
  if (centre == g.index_of_tag.end())
    throw std::runtime_error(context + ": the centre node is not used by any triangle");
  mesh.node_groups["centre"] = {centre->second};
  mesh.boundary_curves["rim"] = chain_edges(boundary_edges(mesh));
  mesh.node_groups["rim"] = edge_nodes(mesh.boundary_curves["rim"]);
  mesh.element_groups["membrane"] = all_indices(mesh.num_triangles());
  return mesh;
}

Mesh make_capped_cylinder(double radius, double length, double edge_length, bool structured_wall) {
  require_positive(radius, "radius", "make_capped_cylinder");
  require_positive(length, "length", "make_capped_cylinder");
  require_positive(edge_length, "edge_length", "make_capped_cylinder");
  require_edge_not_larger(edge_length, radius, "radius", "make_capped_cylinder");
  require_edge_not_larger(edge_length, length, "length", "make_capped_cylinder");
  const std::string context = "gmsh could not mesh the capped cylinder (radius=" + num(radius) +
                              ", length=" + num(length) + ", edge_length=" + num(edge_length) + ")";
  detail::GmshSession session("capped_cylinder");
  GmshTriangles g;
  detail::gmsh_call(context, [&] {
    if (!structured_wall) {
      gmsh::model::occ::addCylinder(0, 0, 0, 0, 0, length, radius);
      gmsh::model::occ::synchronize();
      set_uniform_meshing_options(edge_length);
      gmsh::model::mesh::generate(2);  // surfaces only: the volume stays unmeshed
      g = collect_triangles();
      return;
    }
    // Built-in kernel: two rims of four quarter arcs, four straight generators, four transfinite
    // wall patches, two unstructured caps sharing the rim nodes.
    namespace geo = gmsh::model::geo;
    const double h = edge_length, r = radius;
    int centre[2], rim[2][4], arc[2][4];
    for (int k = 0; k < 2; ++k) {
      const double z = k * length;
      centre[k] = geo::addPoint(0, 0, z, h);
      for (int i = 0; i < 4; ++i)
        rim[k][i] = geo::addPoint(r * std::cos(0.5 * M_PI * i), r * std::sin(0.5 * M_PI * i), z, h);
      for (int i = 0; i < 4; ++i) arc[k][i] = geo::addCircleArc(rim[k][i], centre[k], rim[k][(i + 1) % 4]);
    }
    int line[4];
    for (int i = 0; i < 4; ++i) line[i] = geo::addLine(rim[0][i], rim[1][i]);
    const int n_theta = std::max(2, static_cast<int>(std::ceil(0.5 * M_PI * r / h))) + 1;
    const int n_z = std::max(1, static_cast<int>(std::ceil(length / h))) + 1;
    std::vector<int> walls;
    for (int i = 0; i < 4; ++i) {
      const int loop = geo::addCurveLoop({arc[0][i], line[(i + 1) % 4], -arc[1][i], -line[i]});
      walls.push_back(geo::addSurfaceFilling({loop}));
    }
    const int bottom = geo::addPlaneSurface({geo::addCurveLoop({arc[0][0], arc[0][1], arc[0][2], arc[0][3]})});
    const int top = geo::addPlaneSurface({geo::addCurveLoop({arc[1][0], arc[1][1], arc[1][2], arc[1][3]})});
    (void)bottom;
    (void)top;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 4; ++i) geo::mesh::setTransfiniteCurve(arc[k][i], n_theta);
    for (int i = 0; i < 4; ++i) geo::mesh::setTransfiniteCurve(line[i], n_z);
    for (int w : walls) geo::mesh::setTransfiniteSurface(w, "Left");  // uniform diagonals: every node of valence 6
    geo::synchronize();
    set_uniform_meshing_options(h);
    gmsh::model::mesh::generate(2);
    g = collect_triangles();
  });
  Mesh mesh = std::move(g.mesh);
  orient_outward(mesh);

  // classify each gmsh surface by the z-extent of its nodes
  std::map<int, std::pair<double, double>> z_range;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    auto it = z_range.emplace(g.surface_of_triangle[t],
                              std::make_pair(+INFINITY, -INFINITY)).first;
    for (int v : mesh.triangles[t]) {
      it->second.first = std::min(it->second.first, mesh.positions[v].z());
      it->second.second = std::max(it->second.second, mesh.positions[v].z());
    }
  }
  std::map<int, std::string> name_of_surface;
  const double flat = 1e-9 * length;
  for (const auto& [surface, range] : z_range) {
    if (range.second - range.first > flat)
      name_of_surface[surface] = "wall";
    else
      name_of_surface[surface] = (range.first < 0.5 * length) ? "cap_bottom" : "cap_top";
  }
  for (const char* name : {"wall", "cap_bottom", "cap_top"}) mesh.element_groups[name];
  for (int t = 0; t < mesh.num_triangles(); ++t)
    mesh.element_groups[name_of_surface[g.surface_of_triangle[t]]].push_back(t);
  for (const char* name : {"wall", "cap_bottom", "cap_top"})
    if (mesh.element_groups[name].empty())
      throw std::runtime_error(context + ": gmsh returned no triangles for the " + name);
  mesh.element_groups["all"] = all_indices(mesh.num_triangles());
  return mesh;
}

Mesh make_sphere(double radius, double edge_length) {
  require_positive(radius, "radius", "make_sphere");
  require_positive(edge_length, "edge_length", "make_sphere");
  require_edge_not_larger(edge_length, radius, "radius", "make_sphere");
  const std::string context = "gmsh could not mesh the sphere (radius=" + num(radius) +
                              ", edge_length=" + num(edge_length) + ")";
  detail::GmshSession session("sphere");
  GmshTriangles g;
  detail::gmsh_call(context, [&] {
    // Built-in kernel, eight octant patches (spherical transfinite fillings bounded by great-circle
    // arcs): no degenerate poles, so triangles are as good as on the cylinder (an OCC sphere
    // gives slivers of 6-16 degrees near its poles).
    namespace geo = gmsh::model::geo;
    const double h = edge_length, r = radius;
    const int c = geo::addPoint(0, 0, 0, h);
    const double axis[6][3] = {{r, 0, 0}, {0, r, 0}, {0, 0, r}, {-r, 0, 0}, {0, -r, 0}, {0, 0, -r}};
    int p[6];
    for (int i = 0; i < 6; ++i) p[i] = geo::addPoint(axis[i][0], axis[i][1], axis[i][2], h);
    std::map<std::pair<int, int>, int> arc;  // (from, to) -> curve tag
    auto signed_arc = [&](int i, int j) {
      if (auto it = arc.find({i, j}); it != arc.end()) return it->second;
      if (auto it = arc.find({j, i}); it != arc.end()) return -it->second;
      return arc[{i, j}] = geo::addCircleArc(p[i], c, p[j]);
    };
    for (int x : {0, 3})
      for (int y : {1, 4})
        for (int z : {2, 5}) {
          const int loop = geo::addCurveLoop({signed_arc(x, y), signed_arc(y, z), signed_arc(z, x)});
          geo::addSurfaceFilling({loop}, -1, c);
        }
    geo::synchronize();
    set_uniform_meshing_options(h);
    gmsh::model::mesh::generate(2);
    g = collect_triangles();
  });
  Mesh mesh = std::move(g.mesh);
  orient_outward(mesh);
  mesh.element_groups["surface"] = all_indices(mesh.num_triangles());
  return mesh;
}

Mesh make_structured_rectangle(double lx, double ly, int nx, int ny) {
  require_positive(lx, "lx", "make_structured_rectangle");
  require_positive(ly, "ly", "make_structured_rectangle");
  if (nx < 1)
    throw std::invalid_argument("make_structured_rectangle: nx must be >= 1 (got " +
                                std::to_string(nx) + ")");
  if (ny < 1)
    throw std::invalid_argument("make_structured_rectangle: ny must be >= 1 (got " +
                                std::to_string(ny) + ")");
  Mesh mesh;
  auto node = [nx](int i, int j) { return j * (nx + 1) + i; };
  mesh.positions.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)  // lx * (i / nx) is exactly lx at i = nx
      mesh.positions.emplace_back(lx * (static_cast<double>(i) / nx),
                                  ly * (static_cast<double>(j) / ny), 0.0);
  mesh.triangles.reserve(2 * static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = node(i, j), b = node(i + 1, j), c = node(i + 1, j + 1), d = node(i, j + 1);
      if ((i + j) % 2 == 0) {  // diagonal a-c
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {  // diagonal b-d: union-jack pattern, no preferred direction
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  // boundary curves, each traversed counter-clockwise around the rectangle (as in the triangles)
  auto& bottom = mesh.boundary_curves["bottom"];
  auto& right = mesh.boundary_curves["right"];
  auto& top = mesh.boundary_curves["top"];
  auto& left = mesh.boundary_curves["left"];
  for (int i = 0; i < nx; ++i) bottom.push_back({node(i, 0), node(i + 1, 0)});
  for (int j = 0; j < ny; ++j) right.push_back({node(nx, j), node(nx, j + 1)});
  for (int i = nx; i > 0; --i) top.push_back({node(i, ny), node(i - 1, ny)});
  for (int j = ny; j > 0; --j) left.push_back({node(0, j), node(0, j - 1)});
  for (const auto& [name, edges] : mesh.boundary_curves) mesh.node_groups[name] = edge_nodes(edges);
  mesh.element_groups["membrane"] = all_indices(mesh.num_triangles());
  return mesh;
}

}  // namespace geometry
