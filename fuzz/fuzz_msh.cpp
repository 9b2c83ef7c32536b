// libFuzzer target: the bytes of a .msh file behind `mesh.shape: "file"` -> geometry::read_msh
// (gmsh's reader) -> the model of a small run scene on that mesh -> the spring-mass adapter, as
// `inflate run` does before the output folder exists. SceneError is the expected outcome of a bad
// mesh (exit 2 naming mesh.file); anything else is a finding.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "fuzz/fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

namespace {

// A run scene on mesh "fuzz.msh": every triangle pressurised, the physical curve "rim" (or the
// first node group the file has) is not required: nothing is held, so any mesh with triangles
// is a valid model.
const char* scene_text = R"({
  "mesh": {"shape": "file", "file": "fuzz.msh"},
  "material": {"youngs_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000, "thickness": 1e-3},
  "pressure": {"gauge": 100},
  "time": {"end": 1e-4}
})";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto dir = inflate_fuzz::scratch();
  {
    std::ofstream out(dir / "fuzz.msh", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const inflate_app::Scene scene = inflate_app::parse_scene(scene_text, (dir / "scene.json").string());
    const inflate_app::Model model = inflate_app::assemble_model(scene);
    const auto adapter = inflate_app::make_adapter(model, "springmass");
  } catch (const inflate_app::SceneError&) {
  }
  return 0;
}
