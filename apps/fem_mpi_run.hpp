#pragma once
// The distributed FE run (issue #6 item 4): a pressure-driven scene with
// fem_reference::DistributedExplicitSolver on the ranks of MPI_COMM_WORLD, the same loop as
// `inflate run --solver fem` (apps/fem_run.cpp: dt rule, pressure ramp, steady rule, output
// intervals). Run by the worker `inflate_fem_mpi` (apps/fem_mpi_main.cpp) under mpirun. Writes
// (rank 0, except the per-rank .vtu pieces): DIR/series.pvd, DIR/states/state_NNNN.pvtu with
// state_NNNN.<rank>.vtu, DIR/history.csv, DIR/summary.json ("solver": "fem_mpi", ranks,
// cells_per_rank, wall times) and DIR/positions.csv (final x_n, node,x,y,z at 17 digits: what
// case fem_mpi compares node by node).

#include "apps/run_driver.hpp"

#include <string>

namespace inflate_app {

// Throws SceneError (exit 2) for what the distributed solver does not have: gas, contact, lids,
// driven hinges, the linear strain measure.
void check_fem_mpi_scene(const PreparedRun& run);

struct FemMpiRunResult {
  bool complete = false;
  std::string status;  // "finished", "steady", "diverged"
  nlohmann::json summary;
};

// Collective. Throws SceneError before DIR exists if dt exceeds the FE stable bound.
FemMpiRunResult run_fem_mpi(const PreparedRun& run, const std::string& dir, const RunOptions& options = {});

}  // namespace inflate_app
