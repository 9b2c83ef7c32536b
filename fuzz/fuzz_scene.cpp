// libFuzzer target: a run scene (JSON text) -> Scene -> Model -> the spring-mass solver's adapter,
// i.e. everything `inflate run SCENE` does before the output folder exists (apps/main.cpp), then
// what the run loop sets up before its first step (RunLoop::set_up_forces: the gas coupling, the
// hinges, the contact parameters and model) and the first contact force evaluation; and,
// for a scene that is not a run scene, what `inflate mesh` does before it writes (mesh scene,
// reference mesh, folded state). SceneError is the expected outcome of bad input (exit 2); any
// other exception, a crash, a sanitizer report or a hang is a finding (fuzz/README.md).

#include "apps/gas_coupling.hpp"
#include "apps/hinges.hpp"
#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "contact/contact_model.hpp"
#include "fuzz/fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = (inflate_fuzz::scratch() / "scene.json").string();
  try {
    const inflate_app::Scene scene = inflate_app::parse_scene(text, file);
    if (!inflate_fuzz::small_enough(scene.mesh)) return 0;
    const inflate_app::Model model = inflate_app::assemble_model(scene);
    const auto adapter = inflate_app::make_adapter(model, "springmass");
    // RunLoop::set_up_forces (apps/run_loop.cpp), in its order
    const std::vector<double>& masses = adapter->node_masses();
    const inflate_app::Scene& sc = model.scene;  // the gas volumes filled in from the mesh
    if (sc.has_gas) inflate_app::GasCoupling gas(sc.gas, sc.integrator);
    inflate_app::build_hinges(model, adapter->positions(), masses);
    if (sc.has_contact) {
      contact::ContactModel contact(model.mesh, inflate_app::contact_parameters(model, masses, adapter->dt()));
      contact.set_masses(inflate_app::contact_masses(model, masses));
      std::vector<double> f(3 * static_cast<std::size_t>(model.mesh.num_nodes()), 0.0);
      const std::vector<double> v(f.size(), 0.0);
      contact.add_forces(adapter->positions(), v.data(), f.data());
    }
    return 0;
  } catch (const inflate_app::SceneError&) {
  }
  try {  // the mesh subcommand reads name, mesh and fold only
    const inflate_app::MeshScene scene = inflate_app::parse_mesh_scene(text, file);
    if (!inflate_fuzz::small_enough(scene.mesh)) return 0;
    const geometry::Mesh reference = inflate_app::build_mesh(scene.mesh, scene.file);
    inflate_app::build_folded(reference, scene.mesh, scene.fold, scene.file);
  } catch (const inflate_app::SceneError&) {
  }
  return 0;
}
