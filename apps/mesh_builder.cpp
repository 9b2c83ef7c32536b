#include "apps/mesh_builder.hpp"

#include "apps/json_section.hpp"
#include "geometry/components.hpp"
#include "geometry/folding.hpp"
#include "geometry/msh_io.hpp"
#include "geometry/proximity.hpp"
#include "geometry/shapes.hpp"
#include "geometry/vtu_writer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <new>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

std::string mesh_file_defect(const geometry::Mesh& mesh) {
  if (mesh.triangles.empty()) return "holds no triangles (3-node triangles on physical or elementary surfaces)";
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (!mesh.positions[i].allFinite()) return "node " + std::to_string(i) + " has a non-finite coordinate";
  std::vector<char> used(mesh.positions.size(), 0);
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const auto& v = mesh.triangles[t];
    for (int k : v) used[k] = 1;
    const geometry::Vec3 a = mesh.positions[v[1]] - mesh.positions[v[0]], b = mesh.positions[v[2]] - mesh.positions[v[0]];
    const double longest = std::max({a.squaredNorm(), b.squaredNorm(), (b - a).squaredNorm()});
    // the spring-mass and FE elements need an area well above round-off (springmass/membrane.cpp)
    if (!(0.5 * a.cross(b).norm() > 1e-12 * longest) || !std::isfinite(longest))
      return "triangle " + std::to_string(t) + " (nodes " + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
             std::to_string(v[2]) + ") is degenerate: no area";
  }
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (!used[i]) return "node " + std::to_string(i) + " belongs to no triangle (it would have no mass)";
  return "";
}

namespace {

// mesh.shape "file": gmsh's reader, then what the solvers need of a mesh. Whatever the reader
// throws for this file (gmsh's text, std::bad_alloc for sizes it cannot hold) is bad input.
geometry::Mesh read_mesh_file(const MeshSpec& s, const std::string& file) {
  geometry::Mesh mesh;
  try {
    mesh = geometry::read_msh(s.file);
  } catch (const std::bad_alloc&) {
    throw SceneError(file, "mesh.file", "\"" + s.file + "\": gmsh ran out of memory reading it (sizes in the file beyond this machine)");
  } catch (const std::exception& e) {
    throw SceneError(file, "mesh.file", "\"" + s.file + "\": not a readable triangle mesh: " + e.what());
  }
  const std::string defect = mesh_file_defect(mesh);
  if (!defect.empty()) throw SceneError(file, "mesh.file", "\"" + s.file + "\": " + defect);
  return mesh;
}

}  // namespace

geometry::Mesh build_mesh(const MeshSpec& s, const std::string& file, const WorkLimits& limits) {
  check_mesh_size(s, file, limits);
  const bool paper = s.preset == "paper";
  if (s.shape == "file") return read_mesh_file(s, file);
  try {
    if (s.shape == "none") return geometry::Mesh{};  // cables only (the model adds their nodes)
    if (s.shape == "disc") return geometry::make_disc(s.radius, s.edge_length);
    if (s.shape == "capped_cylinder") return geometry::make_capped_cylinder(s.radius, s.length, s.edge_length, s.structured);
    if (s.shape == "sphere") return geometry::make_sphere(s.radius, s.edge_length);
    if (s.shape == "tube")
      return paper ? geometry::make_open_tube_structured(s.radius, s.length, 5, 6)
                   : s.lids ? geometry::make_lidded_tube(s.radius, s.length, s.edge_length, s.compartments)
                            : geometry::make_tube(s.radius, s.length, s.edge_length, s.compartments, s.structured);
    if (s.shape == "torus")
      return paper ? geometry::make_torus_structured(s.major_radius, s.minor_radius, geometry::paper_torus_n_major,
                                                     geometry::paper_torus_n_minor)
                   : geometry::make_torus(s.major_radius, s.minor_radius, s.edge_length, s.compartments);
    if (s.shape == "reflector")
      return paper ? geometry::make_reflector_structured(s.aperture_diameter, s.focal_length, s.canopy_focal_length,
                                                         geometry::paper_reflector_rings,
                                                         geometry::paper_reflector_sectors)
                   : geometry::make_reflector(s.aperture_diameter, s.focal_length, s.canopy_focal_length, s.edge_length);
  } catch (const std::invalid_argument& e) {
    throw SceneError(file, "mesh", e.what());
  } catch (const std::runtime_error& e) {
    throw SceneError(file, "mesh", std::string("gmsh could not produce this mesh: ") + e.what());
  }
  throw SceneError(file, "mesh.shape", "unknown shape \"" + s.shape + "\"");
}

namespace {

geometry::LensSection read_lens(Section& f) {
  geometry::LensSection l;
  l.lens_radius = f.number("lens_radius", l.lens_radius);
  l.layer_gap = f.number("layer_gap", l.layer_gap);
  return l;
}

// The fold's counts and signs (links, gores, directions): whole numbers within +-10^6 before the
// conversion to int (a fold of more links than that has no mesh to resolve it); the fold classes
// check their own ranges.
int whole(Section& f, const std::string& key, int fallback) {
  return static_cast<int>(f.integer(key, fallback, -1000000, 1000000));
}

}  // namespace

std::vector<geometry::Vec3> build_folded(const geometry::Mesh& mesh, const MeshSpec& spec, const json& fold,
                                         const std::string& file) {
  if (fold.is_null()) return mesh.positions;
  Section f(fold, "fold", file);
  const std::string pattern = f.text("pattern", "", true);
  try {
    if (pattern == "zfold" || pattern == "curve") {
      if (spec.shape != "tube" && spec.shape != "capped_cylinder")
        f.fail("pattern", pattern + " folds a tube (mesh.shape tube or capped_cylinder)");
      if (pattern == "zfold") {
        geometry::ZFoldParams p;
        p.radius = spec.radius;
        p.length = spec.length;
        p.links = whole(f, "links", p.links);
        p.fold_positions = f.numbers("fold_positions", {});
        p.fold_angles_deg = f.numbers("fold_angles_deg", p.fold_angles_deg);
        p.section = read_lens(f);
        p.flatten_half_length = f.number("flatten_half_length", p.flatten_half_length);
        p.bend_radius = f.number("bend_radius", p.bend_radius);
        p.max_bend_strain = f.number("max_bend_strain", p.max_bend_strain);
        p.tip_azimuth_deg = f.number("tip_azimuth_deg", p.tip_azimuth_deg);
        p.first_direction = whole(f, "first_direction", p.first_direction);
        f.finish();
        return geometry::ZFold(p).apply(mesh.positions);
      }
      geometry::CurveFoldParams p;
      p.radius = spec.radius;
      p.length = spec.length;
      p.a = f.number("a", p.a);
      p.b = f.number("b", p.b);
      p.section = read_lens(f);
      p.tip_azimuth_deg = f.number("tip_azimuth_deg", p.tip_azimuth_deg);
      p.direction = whole(f, "direction", p.direction);
      f.finish();
      return geometry::CurveFold(p).apply(mesh.positions);
    }
    if (pattern == "torus") {
      if (spec.shape != "torus") f.fail("pattern", "torus folds a torus (mesh.shape torus)");
      geometry::TorusFoldParams p;
      p.axis_radius = spec.major_radius;
      p.tube_radius = spec.minor_radius;
      p.links = whole(f, "links", p.links);
      p.fold_angle_deg = f.number("fold_angle_deg", p.fold_angle_deg);
      p.phase_deg = f.number("phase_deg", p.phase_deg);
      p.flatten = f.boolean("flatten", p.flatten);
      p.section = read_lens(f);
      p.section_scale = f.number("section_scale", p.section_scale);
      p.tips_on_hinges = f.boolean("tips_on_hinges", p.tips_on_hinges);
      p.tip_poloidal_deg = f.number("tip_poloidal_deg", p.tip_poloidal_deg);
      f.finish();
      return geometry::TorusFold(p).apply(mesh.positions);
    }
    if (pattern == "reflector") {
      if (spec.shape != "reflector") f.fail("pattern", "reflector folds a reflector (mesh.shape reflector)");
      geometry::ReflectorFoldParams p;
      p.aperture_diameter = spec.aperture_diameter;
      p.focal_length = spec.focal_length;
      p.gores = whole(f, "gores", p.gores);
      p.radius_ratio = f.number("radius_ratio", p.radius_ratio);
      p.parallel_folds = whole(f, "parallel_folds", p.parallel_folds);
      p.phase_deg = f.number("phase_deg", p.phase_deg);
      p.canopy_gap = f.number("canopy_gap", p.canopy_gap);
      p.canopy_side = whole(f, "canopy_side", p.canopy_side);
      p.surface_tolerance = f.number("surface_tolerance", p.surface_tolerance);
      f.finish();
      return geometry::ReflectorFold(p).apply(mesh.positions);
    }
  } catch (const std::invalid_argument& e) {
    // The fold classes name their parameter ("zfold.fold_angles_deg[1]: ...").
    throw SceneError(file, "fold", e.what());
  }
  f.fail("pattern", "\"" + pattern + "\" is not a fold pattern (zfold, curve, torus, reflector)");
}

MeshScene load_mesh_scene(const std::string& path) { return parse_mesh_scene(read_scene_file(path), path); }

MeshScene parse_mesh_scene(const std::string& text, const std::string& path) {
  json root = parse_scene_json(text, path);
  MeshScene sc;
  sc.file = path;
  Section top(root, "", sc.file);
  sc.name = top.text("name", "mesh");
  {
    Section m = top.section("mesh", true);
    sc.mesh = parse_mesh_section(m);
    if (sc.mesh.shape == "none") m.fail("shape", "\"none\" has no mesh to write (a scene of cables alone)");
  }
  if (top.has("fold")) sc.fold = top.raw("fold");
  for (const char* run_key : {"material", "membrane", "pressure", "boundary", "damping", "time", "output", "solver",
                              "gas", "integrator", "contact", "cables"})
    if (top.has(run_key)) top.raw(run_key);  // belongs to `inflate run`; not read here
  top.finish();
  return sc;
}

std::vector<std::string> disjoint_element_groups(const geometry::Mesh& mesh) {
  std::vector<std::pair<std::size_t, std::string>> by_size;
  for (const auto& [name, tris] : mesh.element_groups) by_size.emplace_back(tris.size(), name);
  std::sort(by_size.begin(), by_size.end());
  std::vector<char> taken(mesh.triangles.size(), 0);
  std::vector<std::string> out;
  for (const auto& [size, name] : by_size) {
    const auto& tris = mesh.element_groups.at(name);
    if (std::any_of(tris.begin(), tris.end(), [&](int t) { return taken[t] != 0; })) continue;
    for (int t : tris) taken[t] = 1;
    out.push_back(name);
  }
  return out;
}

json mesh_report(const geometry::Mesh& mesh, const std::vector<geometry::Vec3>& folded) {
  json j;
  j["nodes"] = mesh.num_nodes();
  j["triangles"] = mesh.num_triangles();
  geometry::Mesh fm = mesh;
  fm.positions = folded;
  j["area_reference"] = geometry::total_area(mesh);
  j["area_folded"] = geometry::total_area(fm);
  for (const auto& [name, c] : mesh.compartments) {
    j["volume_reference_" + name] = geometry::compartment_volume(mesh, c, mesh.positions);
    j["volume_folded_" + name] = geometry::compartment_volume(mesh, c, folded);
  }
  const auto stats = geometry::summarize_strains(geometry::edge_strains(mesh, folded));
  j["fold_edge_strain_max_abs"] = stats.max_abs;
  j["fold_edge_strain_max_tension"] = stats.max_tension;
  j["fold_edge_strain_max_compression"] = stats.max_compression;
  j["fold_edge_strain_mean_abs"] = stats.mean_abs;
  std::vector<double> x;
  x.reserve(3 * folded.size());
  for (const auto& p : folded) x.insert(x.end(), {p.x(), p.y(), p.z()});
  const auto inter = geometry::find_self_intersections(mesh, x.data(), 100);
  j["intersecting_triangle_pairs"] = inter.pairs.size();
  j["intersections_truncated"] = inter.truncated;
  double rmax = 0, zmin = INFINITY, zmax = -INFINITY;
  geometry::Vec3 lo = folded.front(), hi = folded.front();
  for (const auto& p : folded) {
    rmax = std::max(rmax, std::hypot(p.x(), p.y()));
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // The closest non-adjacent pair within 5 % of the box diagonal. Searched outward from two mean
  // edge lengths, doubling: every pair closer than the radius is a candidate of that search, so
  // the first radius that finds one gives the same pair as the widest search, at the cost of
  // the pairs within a few edges instead of within 5 % of the mesh (73 576-triangle disc: 58 s -> 7 s).
  const double cap = 0.05 * (hi - lo).norm() + 1e-12;
  double edge_sum = 0;
  long edge_count = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k, ++edge_count) edge_sum += (folded[t[k]] - folded[t[(k + 1) % 3]]).norm();
  double search = std::min(cap, edge_count > 0 ? 2 * edge_sum / edge_count : cap);
  auto close = geometry::closest_nonadjacent_pair(mesh, x.data(), search);
  while (!std::isfinite(close.distance) && search < cap) {
    search = std::min(cap, 2 * search);
    close = geometry::closest_nonadjacent_pair(mesh, x.data(), search);
  }
  j["min_nonadjacent_distance"] = std::isfinite(close.distance) ? json(close.distance) : json(nullptr);
  j["min_nonadjacent_search_radius"] = search;
  j["envelope_radius_about_z"] = rmax;
  j["envelope_height"] = zmax - zmin;
  j["bounding_box_min"] = {lo.x(), lo.y(), lo.z()};
  j["bounding_box_max"] = {hi.x(), hi.y(), hi.z()};
  return j;
}

json write_mesh_outputs(const MeshScene& sc, const geometry::Mesh& mesh, const std::vector<geometry::Vec3>& folded,
                        const std::string& dir_name) {
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  const auto groups = disjoint_element_groups(mesh);
  geometry::write_msh(mesh, (dir / "reference.msh").string(), groups);
  geometry::Mesh fm = mesh;
  fm.positions = folded;
  geometry::write_msh(fm, (dir / "folded.msh").string(), groups);
  std::vector<geometry::VtuField> cell;
  geometry::VtuField group{"element_group", 1, std::vector<double>(mesh.num_triangles(), -1)};
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (int t : mesh.element_groups.at(groups[g])) group.values[t] = double(g);
  geometry::VtuField strain{"fold_edge_strain_max", 1, std::vector<double>(mesh.num_triangles(), 0)};
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      const double L = (mesh.positions[b] - mesh.positions[a]).norm(), l = (folded[b] - folded[a]).norm();
      strain.values[t] = std::max(strain.values[t], std::abs(l / L - 1));
    }
  geometry::write_vtu((dir / "reference.vtu").string(), mesh.positions, mesh.triangles, {}, {group});
  geometry::write_vtu((dir / "folded.vtu").string(), folded, mesh.triangles, {}, {group, strain});
  json j = mesh_report(mesh, folded);
  j["scene"] = sc.file;
  j["name"] = sc.name;
  j["shape"] = sc.mesh.shape;
  j["fold_pattern"] = sc.fold.is_null() ? "none" : sc.fold.value("pattern", "");
  j["msh_physical_surfaces"] = groups;
  std::ofstream(dir / "summary.json") << std::setw(2) << j << "\n";
  return j;
}

}  // namespace inflate_app
