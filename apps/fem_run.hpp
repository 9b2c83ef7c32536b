#pragma once
// `inflate run SCENE --solver fem`: a pressure-driven scene with the FE reference's explicit
// solver (fem_reference::ExplicitSolver: springmass's central-difference scheme with the FE
// row-sum mass and the FE element eigenvalue bound). Writes what `inflate run` writes:
// DIR/series.pvd + DIR/states/*.vtu, DIR/history.csv, DIR/summary.json ("solver": "fem").
// Scenes with a gas or contact section are refused (bad input): the FE reference takes a
// prescribed pressure (optionally ramped), fixed node groups and the scene's wrinkling model.

#include "apps/run_driver.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace inflate_app {

// Throws SceneError (exit 2) if the scene needs what the FE solver does not have, or if the time
// step exceeds the FE stable bound; call before anything is written.
void check_fem_scene(const PreparedRun& run);
// The FE step: the scene's time.dt, or dt_safety x bound (the FE element eigenvalue bound [s]);
// throws SceneError (time.dt) if it exceeds the bound without time.allow_unstable_dt.
double fem_time_step(const PreparedRun& run, double bound);

struct FemRunResult {
  bool complete = false;
  std::string status;  // "finished", "steady", "diverged"
  nlohmann::json summary;
  std::vector<double> final_positions;  // #nodes*3 [m]
};

FemRunResult run_fem(const PreparedRun& run, const std::string& dir, const RunOptions& options = {});

}  // namespace inflate_app
