#pragma once
// A scene: one JSON file describing one run (README "Scene files" documents every key).
// Parsing is strict: unknown keys, wrong types, missing required keys and out-of-range values
// raise SceneError naming the file and the key.

#include "contact/params.hpp"
#include "gas/integrators.hpp"
#include "gas/network.hpp"
#include "mechanics/cable.hpp"
#include "mechanics/material.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace inflate_app {

// Bad input: what() is "FILE: KEY: problem"; the parts are kept as data.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, const std::string& key, const std::string& problem)
      : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + problem),
        file_(file), key_(key), problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }  // e.g. "parts[1].material.thickness" ("" = the file)
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_, problem_;
};

struct MeshSpec {
  std::string shape;       // disc | capped_cylinder | sphere | tube | torus | reflector | file | none (cables only)
  std::string file;        // shape "file": a triangle .msh (absolute; given relative to the scene)
  std::string preset;      // "" or "paper" (tube 5x6 open, torus 24x6, reflector 8 rings x 24)
  double radius = 0;       // [m] (disc, cylinder, sphere, tube)
  double length = 0;       // [m] (capped_cylinder, tube)
  double edge_length = 0;  // target edge length [m] (not with the paper preset)
  bool structured = false; // capped_cylinder, tube: transfinite (regular) wall mesh
  int compartments = 1;    // tube, torus
  bool lids = false;       // tube: caps and bulkheads as lids (geometry::Lid), not membrane discs
  double major_radius = 0, minor_radius = 0;                              // torus [m]
  double aperture_diameter = 0, focal_length = 0, canopy_focal_length = 0;  // reflector [m]
};

struct FixedSpec {
  std::string group;                           // node group
  std::array<bool, 3> components{true, true, true};
};

// A part of the mesh: element groups with their own material (and thickness). The "material"
// section alone is the one-part shorthand (groups empty: every triangle).
struct PartSpec {
  std::string name;                 // label (summary.json, history); default part_<k>
  std::vector<std::string> groups;  // element groups; empty = every triangle (one-part scenes)
  mechanics::Material material;
};

// The membrane law of every part: strain measure and wrinkling.
struct MembraneSpec {
  mechanics::StrainMeasure strain = mechanics::StrainMeasure::green;
  mechanics::Wrinkling wrinkling = mechanics::Wrinkling::none;
};

// One prescribed pressure load: "pressure": {...} or a list [{...}, ...].
struct PressureSpec {
  double gauge = 0;                 // p - p_a [Pa]
  double ramp_time = 0;             // linear ramp from 0 over this time [s]; 0 = step load
  double start_time = 0;            // the load starts (ramp begins) at this time [s]
  std::vector<std::string> groups;  // element groups (or lids) loaded; empty = all triangles
  std::string compartment;          // instead of groups: a mesh compartment's closed surface
  // Gauge pressure at time t [Pa]: 0 before start_time, then the linear ramp to gauge.
  double at(double t) const;
};

struct TimeSpec {
  double end = 0;                // simulated end time [s]
  double dt = 0;                 // time step [s]; 0 = dt_safety * stable bound
  double dt_safety = 0.9;        // fraction of the stable bound used when dt is automatic
  bool allow_unstable_dt = false;
  double steady_tolerance = 0;   // static problems: stop when max|v| (2/alpha) < tol max|u|, the
                                 // estimated remaining change of the damped solution; 0 = off
};

struct OutputSpec {
  double interval = 0;          // .vtu states every this many seconds [s]; 0 = end/10
  double history_interval = 0;  // history.csv rows every [s]; 0 = interval/10
  bool vtu = true;
  bool dxf = false;             // also DIR/states.dxf, one layer per written state
  // DIR/checkpoint.bin every this many seconds of wall time (0 = only when stopped by a signal);
  // apps/checkpoint.hpp. Wall time decides when, never what: the results are the same bytes.
  double checkpoint_interval_s = 600;
};

// A fold line of a tube watched (fold angle in history.csv) and optionally driven by the hinge
// moment of papers/physics.md §4 (mechanics::HingeDrive): "drives": {"hinges": [...]}.
struct HingeSpec {
  double fold_z = 0;              // reference axial position of the fold line [m]
  double link_length = 0;         // l of the moment law: hinge to zero-curvature point [m]
  std::string downstream;         // gas compartment whose gauge pressure drives it ("" = not driven)
  bool drive = true;              // apply the moment (false: only measure the angle)
  double exponent = 3.12;         // a of Eq 30 [-]
  double near_fraction = 0.3;     // rings at fold_z -+ near_fraction*l (forces) and -+ far_fraction*l
  double far_fraction = 0.9;      //   (link axes), on the nearest node levels
  bool couple_on_links = false;   // "couple": "rings" (default: on the near rings) or "links" (the
                                  //   whole links, mass-weighted: mechanics::HingeDrive::spread_over_links)
};

// A lumped mass added to a node group, split equally over its nodes [kg] (e.g. the tip column).
struct PointMassSpec {
  std::string group;
  double mass = 0;
};

// A body acceleration on a set of nodes, f_i = m_i a (m_i the node's lumped mass with its point
// masses), acting for start_time <= t < end_time: gravity, or a push. "gravity": [gx, gy, gz] is
// one over every node for the whole run.
struct BodyForceSpec {
  std::string name;                 // "gravity" or body_forces[k]
  std::vector<std::string> groups;  // node or element groups (the nodes of their triangles); empty = every node
  std::array<double, 3> acceleration{0, 0, 0};  // [m/s^2]
  double start_time = 0;                          // [s]
  double end_time = std::numeric_limits<double>::infinity();  // [s]
  bool active(double t) const { return t >= start_time && t < end_time; }
};

// A named node set: the nodes of `groups` (node or element groups; empty = every node) inside
// the axis-aligned box [box_min, box_max] of the reference positions (default: everywhere). It
// becomes a node group of the mesh, usable wherever a group is named.
struct SelectionSpec {
  std::string name;
  std::vector<std::string> groups;
  std::array<double, 3> box_min{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  std::array<double, 3> box_max{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::infinity()};
};

// Kinetic damping (dynamic relaxation, mechanics/kinetic_damping.hpp): a restart from rest once
// the kinetic energy of the watched nodes has fallen for falling_steps steps in a row.
struct KineticDampingSpec {
  bool on = false;
  std::vector<std::string> groups;  // watched nodes; empty = every node
  int falling_steps = 3;
};

// A dead load on nodes: the total force [N], split equally over the nodes of `groups`.
struct NodalForceSpec {
  std::vector<std::string> groups;
  std::array<double, 3> force{0, 0, 0};
};

// "until_steady" of a stage: after its ramp the stage holds, checked every `window`, until the
// centroid c of the watched nodes moved less than tolerance x max(|c - c_reference|,
// |c - c_stage_start|) over the last window and the static residual |F| / |F_ext| is at most `residual` (0: not checked); it ends
// unsteady after max_time, or at once when |c - c_reference| exceeds max_displacement (runaway).
struct HoldSpec {
  double max_time = 0;   // [s]
  double window = 0;     // [s]
  std::vector<std::string> groups;  // watched nodes
  double tolerance = 0;  // [-]
  double residual = 0;   // [-]
  double max_displacement = std::numeric_limits<double>::infinity();  // [m]
};

// One stage of a staged run (a quasi-static protocol: inflate, clamp, load in steps). At its
// start the dofs of `fix` are held from their current positions; the nodal forces (if the stage
// sets them; else the previous stage's stay) are ramped linearly from the previous stage's over
// ceil(ramp_time / dt) steps; then it holds for `duration`, or until steady (HoldSpec).
struct StageSpec {
  std::string name;
  std::vector<FixedSpec> fix;
  bool sets_forces = false;
  std::vector<NodalForceSpec> forces;
  double ramp_time = 0;   // [s]
  double duration = 0;    // [s], without until_steady
  bool until_steady = false;
  HoldSpec hold;
  bool stop_if_unsteady = true;  // an unsteady stage ends the run (e.g. a collapse)
  double longest() const { return ramp_time + (until_steady ? hold.max_time : duration); }
};

// One end of a cable ("from", "to"): exactly one of
//   {"node": i}           mesh node i;
//   {"group": "name"}     the one node of a single-node group (the disc's "centre");
//   {"near": [x, y, z]}   the mesh node nearest that reference point (a node of a .msh without
//                         its own group);
//   {"point": [x, y, z]}  a free node the model adds at that reference point (cable ends giving
//                         the same point share it: a junction);
//   {"anchor": [x, y, z]} a fixed node the model adds there (a support in space).
struct CableEndSpec {
  enum class Kind { node, group, near, point, anchor } kind = Kind::node;
  int node = -1;
  std::string group;
  std::array<double, 3> point{0, 0, 0};  // [m], reference = start position
};

// A tension-only cable (mechanics/cable.hpp) between two ends, in `segments` equal segments
// (the model adds segments - 1 interior nodes on the straight line between the ends). Rest
// length: `length` [m], or the reference chord / (1 + prestrain) (prestrain > 0 pre-tensions it
// when straight, < 0 makes it slack).
struct CableSpec {
  std::string name;                 // "cable_<k>" unless given: node group of its nodes
  CableEndSpec from, to;
  int segments = 1;
  mechanics::CableMaterial material;  // Kevlar defaults (an assumption: papers/cables.md)
  double length = 0;                // rest length [m]; 0 = from the chord and the prestrain
  double prestrain = 0;             // (chord - L) / L, in (-0.9, 1)
};

struct Scene {
  std::string file;  // path it was read from (for messages)
  nlohmann::json source;  // the scene as read: written to DIR/scene.json, so every run can be rerun
  std::string name;
  MeshSpec mesh;
  nlohmann::json fold;  // the "fold" section as written (null: none); parsed by build_folded
  std::vector<PartSpec> parts;        // >= 1; "material" alone = one part over every triangle
  MembraneSpec membrane;
  std::vector<PressureSpec> pressure;  // prescribed loads (empty: none, or gas-coupled)
  bool has_gas = false;             // a "gas" section: pressures from the gas model, per compartment
  gas::NetworkSpec gas;             // compartments named like the mesh's compartments
  gas::IntegratorSettings integrator;
  std::vector<FixedSpec> fixed;
  std::vector<SelectionSpec> selections;  // named node sets, made before any group is resolved
  bool has_contact = false;          // a "contact" section: penalty self-contact (papers/physics.md §2)
  contact::ContactParams contact;    // stiffness 0 in the scene = automatic (apps::contact_parameters)
  std::vector<HingeSpec> hinges;
  std::vector<PointMassSpec> point_masses;
  std::vector<BodyForceSpec> body_forces;  // "gravity" first, then "body_forces"
  std::vector<CableSpec> cables;
  double damping_alpha = 0;       // mass-proportional damping c = alpha m [1/s]
  KineticDampingSpec kinetic_damping;  // damping.kinetic
  std::vector<StageSpec> stages;  // a staged run (empty: one run to time.end)
  double energy_error_limit = 0.1;  // relative energy-balance error that counts as divergence
  // The solvers' node order (issue #17): "hilbert" (nodes along a Hilbert curve, triangles sorted;
  // outputs in the user's numbering) or "input" (the mesh's own numbering).
  std::string node_order = "hilbert";
  TimeSpec time;
  OutputSpec output;
};

Scene load_scene(const std::string& path);               // throws SceneError
Scene parse_scene(const std::string& json_text, const std::string& file_label);
// The scene with `patch` merged into its source (RFC 7386 merge patch: objects merge, other
// values replace, null deletes), parsed again: how a study or a case changes a scene, so that
// the scene a run writes is the one it ran.
Scene patched(const Scene& base, const nlohmann::json& patch);
// The "mesh" section alone (shared by `inflate run` and `inflate mesh`).
class Section;
MeshSpec parse_mesh_section(Section& m);
// One section each (apps/scene.cpp), in the order parse_scene reads them.
mechanics::Material parse_material_section(Section& m);
std::vector<PartSpec> parse_parts(Section& top);
MembraneSpec parse_membrane_section(Section& m);
std::vector<PressureSpec> parse_pressure(Section& top);
std::vector<FixedSpec> parse_boundary_section(Section& m);
contact::ContactParams parse_contact_section(Section& m);
std::vector<HingeSpec> parse_drives_section(Section& d, bool has_gas);
std::vector<PointMassSpec> parse_point_masses(Section& top);
std::vector<BodyForceSpec> parse_body_forces(Section& top);
std::vector<SelectionSpec> parse_selections(Section& top);
std::vector<StageSpec> parse_stages(Section& top);
// stages_end > 0 (a staged run): time.end is not given; it is set to the stages' longest total.
std::vector<CableSpec> parse_cables(Section& top);
TimeSpec parse_time_section(Section& m, double damping_alpha, double stages_end = 0);
OutputSpec parse_output_section(Section& m, double end_time);

}  // namespace inflate_app
