#pragma once
// The wrinkling-cantilever protocol shared by cases `cantilever_springmass` and `cantilever_fem`
// (papers/physics.md §4, papers/hinge_law.md §4, §8): a capped pressurised tube, inflated, clamped at
// its base, tip-loaded in stages until it collapses; (slope, base moment) points against the
// exact curve of `mechanics::hinge`. The protocol is a staged `inflate run` scene
// (runs/cantilever/scene.json in the case's folder: `inflate run` reruns it) run through the one
// run loop; the measurement at each stage's end, the criteria and the CSV / PNG are this one piece
// of code; a case names only its solver.

#include "verification/case.hpp"

#include <string>

namespace verification {

// Runs the protocol (papers/hinge_law.md §8) with the solver ("springmass" | "fem"); `solver_label`
// names it in the figure. Writes runs/inflation/ (the inflation alone: the inflated radius and
// length set the tip loads) and runs/cantilever/ (the whole protocol), and into ctx.out_dir
// cantilever_points.csv, cantilever_exact.csv, cantilever_profile.csv (ring rotations and section
// flattening along the tube per stage) and <ctx.id>.png, which also draws the points of the other
// cantilever case when its cantilever_points.csv is in the sibling results folder.
CaseResult run_cantilever(const CaseContext& ctx, const std::string& solver, const std::string& solver_label);

}  // namespace verification
