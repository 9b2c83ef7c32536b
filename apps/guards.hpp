#pragma once
// Guards before work (issue #16): what a scene will cost, estimated from the scene alone, and
// the limits above which `inflate` refuses it with exit 2 before anything is computed or written.
//   - mesh size: nodes and triangles from the surface area and the target edge length, memory
//     from those counts; refused above the machine's memory (lifted by --allow-large) and, always,
//     above what the int numbering of the mesh holds;
//   - steps: time.end / dt, counted in double before any integer conversion; refused above
//     WorkLimits::max_steps (1e9, lifted by --allow-large) and, always, above 2^53 (no longer
//     countable exactly);
//   - the output folder: a path that is empty, or that cannot be created or written, before any
//     work.
// Messages name the key, the estimate and the flag that lifts the limit.

#include "apps/scene.hpp"
#include "geometry/mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace inflate_app {

struct WorkLimits {
  bool allow_large = false;       // --allow-large: only the hard limits below apply
  double max_steps = 1e9;         // explicit steps of one run (or rows of one gas output)
  // Hard limits, never lifted: the mesh is numbered by int (edges ~1.5 x triangles), and a step
  // count above 2^53 cannot be held exactly by the double the loop counts time with.
  static constexpr double hard_max_triangles = 1e9;
  static constexpr double hard_max_steps = 9007199254740992.0;  // 2^53
  // The memory a run may use [bytes]: the machine's physical memory, or the cgroup's limit if
  // lower (a container).
  static double memory_bytes();
};

// What a mesh section will produce, estimated before gmsh runs.
struct MeshEstimate {
  double area = 0;       // reference surface area [m^2]
  double triangles = 0;  // ~ area / (sqrt(3)/4 edge_length^2): equilateral triangles of the target size
  double nodes = 0;      // ~ triangles / 2 (closed surfaces; a disc adds its rim)
  double memory = 0;     // [bytes] of `inflate run` / `inflate mesh` with that mesh
};
MeshEstimate estimate_mesh(const MeshSpec& spec);

// Throws SceneError(file, "mesh.edge_length" or "mesh", ...) for a mesh above the limits.
void check_mesh_size(const MeshSpec& spec, const std::string& file, const WorkLimits& limits);
// Throws SceneError(file, "cables", ...) if the cables' segments (each adds a node) exceed the
// int numbering (1e9, never lifted) or, without allow_large, the memory (~1 KB per segment).
void check_cable_size(const std::vector<CableSpec>& cables, const std::string& file, const WorkLimits& limits);

// The contact candidate pairs of a mesh at positions x (#nodes) for a broad-phase reach
// `reach` = contact.thickness + contact.skin [m], estimated before any list is built: for up to 64
// nodes spread over the numbering, the triangles whose box grown by `reach` holds the node
// (exact for those nodes, O(64 x #triangles)), times #nodes / samples. memory: ~256 bytes per
// (node, triangle) pair, the point-triangle and the ~4.5x as many edge-edge candidates with the
// broad phase's scratch.
struct ContactEstimate {
  double pairs_per_node = 0;  // triangles within reach of a node, mean over the samples
  double pairs = 0;           // #nodes x pairs_per_node
  double memory = 0;          // [bytes]
};
ContactEstimate estimate_contact(const std::vector<geometry::Vec3>& x, const std::vector<std::array<int, 3>>& triangles,
                                 double reach);
// Throws SceneError(file, key, ...) if the estimate needs more memory than the machine has
// (lifted by --allow-large). key: "contact.skin" or "contact.thickness", whichever the scene set
// larger; the message names both values, the estimate and the flag.
void check_contact_candidates(const ContactEstimate& e, double thickness, double skin, const std::string& file,
                              const std::string& key, const WorkLimits& limits);

// ceil(end / dt) in double (1e-9 of a step absorbs the round-off of end = k dt): the number of
// steps after the first of a run of duration end [s] at step dt [s].
double step_count(double end, double dt);
// Throws SceneError(file, key, ...) if `steps` (counted as step_count) is above the limits.
// `how` says where the step comes from ("dt = 2.7e-05 s, the stable bound of this mesh").
// lower_bound: `steps` is a lower estimate ("at least"); unit: what is counted ("steps", "output rows").
void check_steps(double steps, const std::string& file, const std::string& key, const std::string& how,
                 const WorkLimits& limits, bool lower_bound = false, const std::string& unit = "steps");
// Steps between two samples of `interval` [s] at step dt [s], at least 1 and at most n_steps + 1
// (an interval longer than the run samples its first and last step only), computed in double.
long steps_between(double interval, double dt, long n_steps);

// The output folder DIR of a subcommand: throws SceneError("-o", "", ...) if it is empty, names an
// existing non-folder, or lies where no folder can be created or written (probed by making and
// removing a temporary folder in the nearest existing folder of the path). Leaves nothing behind.
void check_output_dir(const std::string& dir);

// A reused DIR: removes the files an earlier `inflate run` wrote there (series.pvd,
// states/state_NNNN.vtu, .pvtu and the per-rank .vtu, states.dxf, history.csv, summary.json,
// scene.json, positions.csv, checkpoint.bin), so that no stale state sits beside the new series.
// Nothing else is touched.
void remove_previous_run_outputs(const std::string& dir);
// The state files of DIR/states numbered `first` or later (a resumed run: the states written
// after its checkpoint are written again).
void remove_state_files(const std::string& dir, long first);

}  // namespace inflate_app
