#pragma once
// A scene: one JSON file describing one run (README "Scene files" documents every key).
// Parsing is strict: unknown keys, wrong types, missing required keys and out-of-range values
// raise SceneError naming the file and the key.

#include "springmass/membrane.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace inflate_app {

class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, const std::string& key, const std::string& problem)
      : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + problem) {}
};

struct MeshSpec {
  std::string shape;       // "disc" | "capped_cylinder" | "sphere"
  double radius = 0;       // [m]
  double length = 0;       // [m], capped_cylinder only
  double edge_length = 0;  // target edge length [m]
  bool structured = false; // capped_cylinder: transfinite (regular) wall mesh
};

struct FixedSpec {
  std::string group;                           // node group
  std::array<bool, 3> components{true, true, true};
};

struct PressureSpec {
  double gauge = 0;                 // p - p_a [Pa]
  double ramp_time = 0;             // linear ramp from 0 over this time [s]; 0 = step load
  std::vector<std::string> groups;  // element groups loaded; empty = all triangles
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
};

struct Scene {
  std::string file;  // path it was read from (for messages)
  std::string name;
  MeshSpec mesh;
  springmass::MembraneModel membrane;
  PressureSpec pressure;
  std::vector<FixedSpec> fixed;
  double damping_alpha = 0;       // mass-proportional damping c = alpha m [1/s]
  double energy_error_limit = 0.1;  // relative energy-balance error that counts as divergence
  TimeSpec time;
  OutputSpec output;
};

Scene load_scene(const std::string& path);               // throws SceneError
Scene parse_scene(const std::string& json_text, const std::string& file_label);

}  // namespace inflate_app
