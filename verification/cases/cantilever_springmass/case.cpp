// Case `cantilever_springmass`: a capped pressurised tube clamped at its base and loaded at its tip,
// simulated with the spring-mass membrane (Green CST springs) and the tension-field wrinkling
// model, against the exact moment / slope curve of the wrinkling cantilever (papers/physics.md §4,
// papers/hinge_law.md §4, §8). The protocol and the criteria are verification/support/cantilever.cpp,
// shared with `cantilever_fem`.

#include "verification/support/cantilever.hpp"

namespace verification {

CaseResult cantilever_springmass_case(const CaseContext& ctx) { return run_cantilever(ctx, "springmass", "spring-mass"); }

INFLATE_REGISTER_CASE(cantilever_springmass,
                      "pressurised wrinkling tube cantilever (spring-mass, tension field) vs the exact Y*(T)",
                      cantilever_springmass_case)

}  // namespace verification
