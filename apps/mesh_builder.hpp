#pragma once
// Reference meshes and folded states from a scene's "mesh" and "fold" sections, and the outputs
// of `inflate mesh` (reference/folded .msh v4.1 and .vtu, summary.json).

#include "apps/guards.hpp"
#include "apps/scene.hpp"
#include "geometry/mesh.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace inflate_app {

// Throws SceneError (key "mesh") for sizes gmsh or the builders reject, and (mesh.edge_length)
// for a mesh estimated above `limits` (apps/guards.hpp) before gmsh is called: gmsh's parallel
// meshing cannot be stopped once it runs out of memory.
geometry::Mesh build_mesh(const MeshSpec& spec, const std::string& file = "", const WorkLimits& limits = {});

// What makes a mesh read from a file (mesh.shape "file") unusable by the solvers: no triangles, a
// non-finite coordinate, a triangle without area, a node of no triangle; "" if none. build_mesh
// raises it as SceneError(file, "mesh.file", ...).
std::string mesh_file_defect(const geometry::Mesh& mesh);

// The folded (initial) positions, #nodes; the reference positions if `fold` is null.
// Throws SceneError naming "fold.<key>" for impossible folds.
std::vector<geometry::Vec3> build_folded(const geometry::Mesh& reference, const MeshSpec& spec,
                                         const nlohmann::json& fold, const std::string& file);

struct MeshScene {
  std::string file, name;
  MeshSpec mesh;
  nlohmann::json fold;
};
// Reads name, mesh and fold; the sections a run needs (material, time, ...) may be present and
// are not read here; any other key is an error.
MeshScene load_mesh_scene(const std::string& path);
// The same from the scene's text; `path` names the file in messages and is the folder a
// mesh.file is relative to.
MeshScene parse_mesh_scene(const std::string& text, const std::string& path);

// Element groups that partition the triangles (the finest first): what .msh physical surfaces
// and FE material ids are made of.
std::vector<std::string> disjoint_element_groups(const geometry::Mesh& mesh);

// Geometric report of a reference/folded pair: counts, areas, compartment volumes, fold strain,
// closest approach of non-adjacent triangles, intersections, envelope (flat keys, SI).
nlohmann::json mesh_report(const geometry::Mesh& reference, const std::vector<geometry::Vec3>& folded);

// `inflate mesh`: writes DIR/reference.msh, folded.msh, reference.vtu, folded.vtu, summary.json
// of the scene's reference mesh and folded positions (built, and so validated, before DIR exists).
nlohmann::json write_mesh_outputs(const MeshScene& scene, const geometry::Mesh& mesh,
                                  const std::vector<geometry::Vec3>& folded, const std::string& dir);

}  // namespace inflate_app
