#include "apps/guards.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

namespace {

std::string g3(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

std::string gigabytes(double bytes) { return g3(bytes / 1e9) + " GB"; }

// Surface area of z = c rho^2 over rho <= a (c = 1/4f; c = 0: the flat disc).
double paraboloid_area(double a, double c) {
  if (!(c > 0)) return M_PI * a * a;
  return M_PI / (6 * c * c) * (std::pow(1 + 4 * c * c * a * a, 1.5) - 1);
}

}  // namespace

double WorkLimits::memory_bytes() {
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");  // cgroup v2; "max" = no limit
  std::string limit;
  if (cgroup >> limit && !limit.empty() && std::all_of(limit.begin(), limit.end(), ::isdigit))
    bytes = std::min(bytes, std::stod(limit));
  return bytes > 0 ? bytes : 1e12;
}

MeshEstimate estimate_mesh(const MeshSpec& s) {
  MeshEstimate e;
  if (s.shape == "file") {
    // a .msh of B bytes holds fewer than B / 30 triangles (a triangle's element line and its
    // share of the node lines take more): an upper bound, read without opening the file
    std::error_code ec;
    const double bytes = static_cast<double>(fs::file_size(s.file, ec));
    e.triangles = ec ? 0.0 : bytes / 30;
    e.nodes = 0.5 * e.triangles;
  } else if (s.shape == "none") {  // cables only: no triangles
  } else if (s.preset == "paper") {  // the paper's counts (README, mesh.preset)
    e.triangles = s.shape == "tube" ? 48 : s.shape == "torus" ? 288 : 720;
    e.nodes = s.shape == "tube" ? 30 : s.shape == "torus" ? 144 : 362;
  } else {
    const double r = s.radius, L = s.length, n = s.compartments;
    if (s.shape == "disc") e.area = M_PI * r * r;
    else if (s.shape == "capped_cylinder") e.area = 2 * M_PI * r * L + 2 * M_PI * r * r;
    else if (s.shape == "sphere") e.area = 4 * M_PI * r * r;
    else if (s.shape == "tube") e.area = 2 * M_PI * r * L + (n + 1) * M_PI * r * r;  // caps and bulkheads (lids: fewer)
    else if (s.shape == "torus") e.area = 4 * M_PI * M_PI * s.major_radius * s.minor_radius + n * M_PI * s.minor_radius * s.minor_radius;
    else if (s.shape == "reflector") {
      const double a = 0.5 * s.aperture_diameter;
      const double canopy = std::isfinite(s.canopy_focal_length) ? 1 / (4 * s.canopy_focal_length) : 0;
      e.area = paraboloid_area(a, 1 / (4 * s.focal_length)) + paraboloid_area(a, canopy);
    }
    // gmsh's triangles of target size h are close to equilateral: the disc of the CLI tests at
    // h = r/100 has 1.015 x this count. Overflow (a length of 1e307) gives inf: refused.
    e.triangles = e.area / (std::sqrt(3.0) / 4 * s.edge_length * s.edge_length);
    e.nodes = 0.5 * e.triangles + (s.shape == "disc" ? 2 * M_PI * r / s.edge_length : 0);
  }
  // Measured peak resident memory of `inflate run` (either solver) and `inflate mesh` on discs of
  // 7e4 and 3e5 triangles: ~160 MB of libraries and ~1 KB per triangle; doubled per triangle for
  // contact candidates, gas and output buffers.
  e.memory = 200e6 + 2e3 * e.triangles;
  if (!std::isfinite(e.triangles)) e.memory = e.triangles = e.nodes = HUGE_VAL;
  return e;
}

void check_mesh_size(const MeshSpec& spec, const std::string& file, const WorkLimits& limits) {
  const MeshEstimate e = estimate_mesh(spec);
  const std::string key = spec.shape == "file" ? "mesh.file" : spec.preset == "paper" ? "mesh" : "mesh.edge_length";
  const std::string what = "~" + g3(e.nodes) + " nodes, ~" + g3(e.triangles) + " triangles (area " + g3(e.area) +
                           " m^2 at edge_length " + g3(spec.edge_length) + " m), ~" + gigabytes(e.memory) + " of memory";
  if (!(e.triangles <= WorkLimits::hard_max_triangles))
    throw SceneError(file, key, what + ": above the " + g3(WorkLimits::hard_max_triangles) +
                                    " triangles the mesh numbering holds; use a larger edge_length");
  const double memory = WorkLimits::memory_bytes();
  if (!limits.allow_large && e.memory > memory)
    throw SceneError(file, key, what + ": more than this machine's " + gigabytes(memory) +
                                    "; use a larger edge_length, or pass --allow-large to try anyway");
}

ContactEstimate estimate_contact(const std::vector<geometry::Vec3>& x, const std::vector<std::array<int, 3>>& triangles,
                                 double reach) {
  ContactEstimate e;
  const std::size_t n = x.size();
  if (n == 0 || triangles.empty()) return e;
  const std::size_t samples = std::min<std::size_t>(64, n);
  double count = 0;
  for (std::size_t k = 0; k < samples; ++k) {
    const geometry::Vec3& p = x[k * n / samples];
    for (const auto& t : triangles) {
      bool inside = true;
      for (int d = 0; d < 3 && inside; ++d) {
        const double a = x[t[0]][d], b = x[t[1]][d], c = x[t[2]][d];
        inside = p[d] >= std::min({a, b, c}) - reach && p[d] <= std::max({a, b, c}) + reach;
      }
      count += inside ? 1 : 0;
    }
  }
  e.pairs_per_node = count / static_cast<double>(samples);
  e.pairs = e.pairs_per_node * static_cast<double>(n);
  e.memory = 256.0 * e.pairs;
  return e;
}

void check_contact_candidates(const ContactEstimate& e, double thickness, double skin, const std::string& file,
                              const std::string& key, const WorkLimits& limits) {
  const double memory = WorkLimits::memory_bytes();
  if (limits.allow_large || e.memory <= memory) return;
  throw SceneError(file, key,
                   "contact.thickness " + g3(thickness) + " m + contact.skin " + g3(skin) + " m makes ~" + g3(e.pairs_per_node) +
                       " candidate triangles per node, ~" + g3(e.pairs) + " candidate pairs, ~" + gigabytes(e.memory) +
                       " of memory: more than this machine's " + gigabytes(memory) +
                       "; use a smaller value (the skin's default is max(0.5 thickness, mean edge length / 2)), or pass "
                       "--allow-large to try anyway");
}

void check_cable_size(const std::vector<CableSpec>& cables, const std::string& file, const WorkLimits& limits) {
  double segments = 0;
  for (const CableSpec& c : cables) segments += c.segments;
  // a node and a segment: positions, velocities, forces, masses, the segment, output rows
  const double memory = 200e6 + 1e3 * segments;
  const std::string what = g3(segments) + " cable segments (~" + gigabytes(memory) + " of memory)";
  if (!(segments <= WorkLimits::hard_max_triangles))
    throw SceneError(file, "cables", what + ": above the " + g3(WorkLimits::hard_max_triangles) + " nodes the numbering holds");
  if (!limits.allow_large && memory > WorkLimits::memory_bytes())
    throw SceneError(file, "cables", what + ": more than this machine's " + gigabytes(WorkLimits::memory_bytes()) +
                                         "; use fewer segments, or pass --allow-large to try anyway");
}

double step_count(double end, double dt) { return std::max(0.0, std::ceil(end / dt - 1e-9)); }

void check_steps(double steps, const std::string& file, const std::string& key, const std::string& how,
                 const WorkLimits& limits, bool lower_bound, const std::string& unit) {
  const std::string what = (lower_bound ? "needs at least " : "needs ") + g3(steps + 1) + " " + unit + " (" + how + ")";
  if (!(steps < WorkLimits::hard_max_steps))
    throw SceneError(file, key, what + ": more than the 2^53 that can be counted exactly");
  if (!limits.allow_large && steps + 1 > limits.max_steps)
    throw SceneError(file, key, what + ": above the limit of " + g3(limits.max_steps) + " " + unit +
                                    "; pass --allow-large to run it anyway");
}

long steps_between(double interval, double dt, long n_steps) {
  const double k = std::round(interval / dt);  // in double: 1e300 / dt does not fit a long
  if (!(k >= 1)) return 1;
  if (k > static_cast<double>(n_steps) + 1) return n_steps + 1;
  return static_cast<long>(k);
}

void check_output_dir(const std::string& dir) {
  if (dir.empty())
    throw SceneError("-o", "", "the output folder is empty (\"\"): name a folder (\".\" for the working directory)");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) throw SceneError("-o", "", "\"" + dir + "\": " + ec.message());
  // The nearest part of the path that exists must be a folder this process can write into.
  fs::path existing = p;
  while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw SceneError("-o", "", "\"" + dir + "\": " + existing.string() + " exists and is not a folder");
  // Permissions alone do not tell (root passes access(), /proc refuses mkdir): a folder made and
  // removed again there does.
  std::string probe = (existing / ".inflate_probe_XXXXXX").string();
  if (mkdtemp(probe.data()) == nullptr)
    throw SceneError("-o", "", "\"" + dir + "\": no folder can be created in " + existing.string() + " (" +
                                   std::strerror(errno) + ")");
  rmdir(probe.c_str());
  if (fs::exists(p, ec) && access(p.c_str(), W_OK | X_OK) != 0)
    throw SceneError("-o", "", "\"" + dir + "\": cannot write in it (" + std::strerror(errno) + ")");
}

void remove_previous_run_outputs(const std::string& dir_name) {
  const fs::path dir(dir_name);
  std::error_code ec;
  for (const char* f : {"series.pvd", "states.dxf", "history.csv", "summary.json", "scene.json", "positions.csv",
                        "checkpoint.bin", "checkpoint.bin.tmp"})
    fs::remove(dir / f, ec);
  remove_state_files(dir_name, 0);
}

void remove_state_files(const std::string& dir_name, long first) {
  const fs::path dir(dir_name);
  std::error_code ec;
  // The names write_state and the distributed writer give: state_NNNN.vtu, .pvtu, .R.vtu.
  static const std::regex state(R"(state_([0-9]{4,})(\.[0-9]+)?\.(vtu|pvtu))");
  if (!fs::is_directory(dir / "states", ec)) return;
  std::vector<fs::path> old;
  std::smatch m;
  for (const auto& entry : fs::directory_iterator(dir / "states", ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, state) && std::stod(m[1].str()) >= static_cast<double>(first))
      old.push_back(entry.path());
  }
  for (const fs::path& f : old) fs::remove(f, ec);
}

}  // namespace inflate_app
