// Case `cantilever_fem`: the wrinkling tube cantilever of `cantilever_springmass` (same mesh,
// protocol and criteria: verification/support/cantilever.cpp) with the FE reference's explicit
// solver (--solver fem: MembraneFE with the tension field, follower pressure), against the exact
// moment / slope curve (papers/physics.md §4, papers/hinge_law.md §4, §8).

#include "verification/support/cantilever.hpp"

namespace verification {

CaseResult cantilever_fem_case(const CaseContext& ctx) { return run_cantilever(ctx, "fem", "FE reference"); }

INFLATE_REGISTER_CASE(cantilever_fem,
                      "the same wrinkling tube cantilever with the FE reference (explicit, tension field) vs the exact Y*(T)",
                      cantilever_fem_case)

}  // namespace verification
