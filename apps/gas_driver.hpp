#pragma once
// `inflate gas`: the gas model alone. Writes DIR/gas.csv (per compartment P, T, m, V, dV/dt; per
// connection flow and open area; supply and vent flows), DIR/summary.json (events such as the
// opening times, final pressures and temperatures, evaluation counters) and DIR/pressures.png.

#include "apps/gas_scene.hpp"

#include <nlohmann/json.hpp>

namespace inflate_app {

struct GasRunResult {
  bool complete = false;
  nlohmann::json summary;
  gas::Trajectory trajectory;
};

GasRunResult run_gas(const GasScene& scene, const std::string& dir, bool quiet);

}  // namespace inflate_app
