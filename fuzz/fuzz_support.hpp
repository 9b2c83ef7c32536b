#pragma once
// Shared by the libFuzzer targets (fuzz/README.md): a private scratch folder that plays the
// scene's folder (with a small valid mesh.msh beside it for `mesh.shape: "file"`), and the
// harness's size policy.

#include "apps/guards.hpp"
#include "apps/mesh_builder.hpp"
#include "apps/scene.hpp"
#include "geometry/msh_io.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace inflate_fuzz {

// The folder of the fuzzed scene, made once per process: <tmp>/inflate_fuzz_<pid>/, holding
// mesh.msh (a disc of ~50 triangles with the groups rim and centre, written by geometry::write_msh).
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("inflate_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    inflate_app::MeshSpec disc;
    disc.shape = "disc";
    disc.radius = 0.1;
    disc.edge_length = 0.04;
    geometry::write_msh(inflate_app::build_mesh(disc), (d / "mesh.msh").string());
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("inflate_fuzz_" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

// The harness's policy (not the program's): a scene whose estimated mesh is above this many
// triangles is not assembled, so that each input takes milliseconds. The program's own guards are
// tested by tests/cli/test_guards.sh and tests/apps; the fuzzer looks for what they miss.
constexpr double max_triangles = 1500;

inline bool small_enough(const inflate_app::MeshSpec& spec) {
  const inflate_app::MeshEstimate e = inflate_app::estimate_mesh(spec);
  return e.triangles <= max_triangles && e.nodes <= max_triangles;
}

}  // namespace inflate_fuzz
