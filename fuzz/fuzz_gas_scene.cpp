// libFuzzer target: a gas scene (JSON text) -> GasScene -> the work guards -> the gas model and
// its first right-hand side and Jacobian, i.e. what `inflate gas SCENE` does before the output
// folder exists (apps/main.cpp), plus the model's construction and one evaluation at the initial
// state. SceneError is the expected outcome of bad input; anything else is a finding.

#include "apps/gas_driver.hpp"
#include "apps/gas_scene.hpp"
#include "fuzz/fuzz_support.hpp"
#include "gas/network.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = (inflate_fuzz::scratch() / "gas.json").string();
  try {
    const inflate_app::GasScene scene = inflate_app::parse_gas_scene(text, file);
    inflate_app::check_gas_work(scene, inflate_app::WorkLimits{});
    const gas::GasModel model(scene.network);
    const std::vector<double> y = model.initial_state();
    std::vector<double> dydt(y.size()), jac(y.size() * y.size()), dfdt(y.size());
    model.rhs(0.0, y.data(), dydt.data());
    model.jacobian(0.0, y.data(), jac.data(), dfdt.data());
    std::vector<double> g(model.num_events());
    model.events(0.0, y.data(), g.data());
  } catch (const inflate_app::SceneError&) {
  }
  return 0;
}
