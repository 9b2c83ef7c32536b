#pragma once
// `inflate gas`: the gas model alone. Writes DIR/gas.csv (per compartment P, T, m, V, dV/dt; per
// connection flow and open area; supply and vent flows), DIR/summary.json (events such as the
// opening times, final pressures and temperatures, evaluation counters) and DIR/pressures.png.

#include "apps/gas_scene.hpp"
#include "apps/guards.hpp"

#include <nlohmann/json.hpp>

namespace inflate_app {

struct GasRunResult {
  bool complete = false;
  nlohmann::json summary;
  gas::Trajectory trajectory;
};

// Checks the work first (check_gas_work), then creates dir and runs.
GasRunResult run_gas(const GasScene& scene, const std::string& dir, bool quiet, const WorkLimits& limits = {});

// Throws SceneError before any work: output rows (time.end / output.interval) whose trajectory
// would not fit in memory or exceed limits.max_steps, and a fixed step (integrator.fixed_step)
// that needs more than limits.max_steps steps.
void check_gas_work(const GasScene& scene, const WorkLimits& limits);

}  // namespace inflate_app
