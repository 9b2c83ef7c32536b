// Staged runs (Scene::stages, the run loop's stage machinery): a membrane strip pulled in uniaxial
// stress by a consistent edge load in stages, relaxed by kinetic damping until steady, against
// the exact StVK answer; a hold, a doubled load and a release; an unsteady stage that ends the
// run; the scene errors. Both serial solvers.

#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "scene_errors.hpp"

#include <boost/test/unit_test.hpp>

#include "geometry/msh_io.hpp"
#include "geometry/shapes.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace ia = inflate_app;
using nlohmann::json;

namespace {

// The strip [0, L] x [0, W] (40 x 4 cells), E = 1e8 Pa, nu = 0.3, t = 1e-4 m.
constexpr double L = 0.2, W = 0.02, E = 1e8, thickness = 1e-4;
constexpr int nx = 40, ny = 4;

// The right edge pulled along +x by F [N] in uniaxial stress (the left edge held in x, one corner
// in y, every node in z): with the StVK law S = D E and S22 = 0 the stretch lambda of the whole
// strip solves F / (W t) = P11 = lambda S11 = lambda E (lambda^2 - 1) / 2 exactly, and constant
// strain is exact in the CST and in its edge springs (patch test): delta = (lambda - 1) L.
double exact_elongation(double F) {
  double lam = 1 + F / (E * W * thickness);
  for (int k = 0; k < 50; ++k) {  // Newton on g = lam (lam^2 - 1) E / 2 - F / (W t)
    const double g = 0.5 * E * lam * (lam * lam - 1) - F / (W * thickness);
    lam -= g / (0.5 * E * (3 * lam * lam - 1));
  }
  return (lam - 1) * L;
}

// The consistent load of a uniform traction on the right edge: F / ny on each interior node and
// half that on the two corners, written as F (ny + 1) / 2 ny over the whole edge plus
// F (ny - 1) / 2 ny over its interior nodes.
json edge_load(double F) {
  return json::array({{{"groups", {"right"}}, {"force", {F * (ny + 1) / (2.0 * ny), 0, 0}}},
                      {{"groups", {"right_interior"}}, {"force", {F * (ny - 1) / (2.0 * ny), 0, 0}}}});
}

json hold(double max_time) {
  return {{"max_time", max_time}, {"window", 2e-4}, {"groups", {"right"}}, {"tolerance", 1e-7}, {"residual", 1e-7}};
}

json strip_scene(const std::filesystem::path& dir, double F) {
  std::filesystem::create_directories(dir);
  geometry::write_msh(geometry::make_structured_rectangle(L, W, nx, ny), (dir / "strip.msh").string());
  json j;
  j["mesh"] = {{"shape", "file"}, {"file", (dir / "strip.msh").string()}};
  j["material"] = {{"youngs_modulus", E}, {"poisson_ratio", 0.3}, {"density", 900}, {"thickness", thickness}};
  j["selections"] = json::array({{{"name", "corner"}, {"groups", {"left"}}, {"box", {{"min", {-1, -1, -1}}, {"max", {1, 0, 1}}}}},
                                 {{"name", "right_interior"}, {"groups", {"right"}},
                                  {"box", {{"min", {-1, 1e-9, -1}}, {"max", {1, W - 1e-9, 1}}}}}});
  j["boundary"] = {{"fixed", json::array({{{"group", "left"}, {"components", "x"}},
                                          {{"group", "corner"}, {"components", "y"}},
                                          {{"group", "membrane"}, {"components", "z"}}})}};
  // 4 steps of falling energy: at 3 the FE strip restarts on the ripple of its width modes and
  // crawls (residual 4e-4 after 0.2 s), at 5 or 6 one solver or the other misses the peaks.
  j["damping"] = {{"kinetic", {{"falling_steps", 4}}}};
  j["stages"] = json::array({{{"name", "pull"}, {"nodal_forces", edge_load(F)}, {"ramp_time", 1e-3}, {"until_steady", hold(0.2)}},
                             {{"name", "hold"}, {"duration", 2e-3}},
                             {{"name", "pull_twice"}, {"nodal_forces", edge_load(2 * F)}, {"ramp_time", 1e-3}, {"until_steady", hold(0.2)}},
                             {{"name", "release"}, {"nodal_forces", json::array()}, {"ramp_time", 1e-3}, {"until_steady", hold(0.2)}}});
  j["output"] = {{"vtu", false}};
  return j;
}

std::string error_of(const json& scene) { return scene_errors::assembly_error(scene.dump()); }

}  // namespace

BOOST_AUTO_TEST_SUITE(stages)

// Each stage's end state against the exact elongation: at strain 1e-4 and 2e-4 the relaxation
// stops at a residual of 1e-7 and a window change of 1e-7 of the displacement, so the measured
// elongation may differ from the exact one by ~1e-6 of it (and nothing else: the load is
// consistent and the strain constant, so the discretisation is exact).
BOOST_AUTO_TEST_CASE(strip_pulled_in_stages_matches_the_exact_stretch) {
  const double F = 1e-4 * E * W * thickness;  // strain ~ 1e-4 [N]
  for (const std::string solver : {"springmass", "fem"}) {
    BOOST_TEST_CONTEXT(solver) {
      const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("inflate_test_stages_" + solver);
      const ia::Model m = ia::assemble_model(ia::parse_scene(strip_scene(dir, F).dump(), (dir / "s.json").string()));
      BOOST_REQUIRE(m.stages.size() == 4);
      BOOST_TEST(m.mesh.node_groups.at("corner").size() == 1u);
      BOOST_TEST(m.mesh.node_groups.at("right_interior").size() == static_cast<std::size_t>(ny - 1));
      double total = 0;
      for (const auto& [node, f] : m.stages[0].forces) total += f.x();
      BOOST_TEST(total == F, boost::test_tools::tolerance(1e-14));
      BOOST_TEST(m.stages[1].forces.size() == m.stages[0].forces.size());  // a stage that sets none keeps them
      BOOST_TEST(m.stages[3].forces.empty());
      std::vector<double> elongation, ends;
      ia::RunOptions opt;
      opt.quiet = true;
      opt.on_stage_end = [&](const ia::StageEnd& e) {
        double u = 0;
        const std::vector<int>& right = m.mesh.node_groups.at("right");
        for (int i : right) u += e.view.x[3 * i] - m.mesh.positions[i].x();
        elongation.push_back(u / static_cast<double>(right.size()));
        ends.push_back(e.view.time);
      };
      const ia::RunResult r = ia::run_solver(m, solver, (dir / "run").string(), opt);
      BOOST_REQUIRE(r.complete);
      BOOST_TEST(r.status == "finished");
      BOOST_REQUIRE(elongation.size() == 4u);
      const double d1 = exact_elongation(F), d2 = exact_elongation(2 * F);
      BOOST_TEST(std::abs(d2 / d1 - 2) > 1e-5);  // the geometric nonlinearity is seen at this tolerance
      BOOST_TEST(elongation[0] == d1, boost::test_tools::tolerance(3e-6));
      BOOST_TEST(elongation[1] == d1, boost::test_tools::tolerance(3e-6));  // the hold moves nothing
      BOOST_TEST(elongation[2] == d2, boost::test_tools::tolerance(3e-6));
      BOOST_TEST(std::abs(elongation[3]) < 3e-6 * d1);  // released: back to the reference
      const json& st = r.summary.at("stages");
      BOOST_REQUIRE(st.size() == 4u);
      for (int k : {0, 2, 3}) {
        BOOST_TEST(st[k].at("steady").get<bool>());
        BOOST_TEST(st[k].at("relative_residual").get<double>() <= 1e-7);
      }
      BOOST_TEST(st[1].at("end_time").get<double>() - st[1].at("start_time").get<double>() ==
                 2e-3, boost::test_tools::tolerance(0.02));
      BOOST_TEST(r.summary.at("stages_completed").get<int>() == 4);
      BOOST_TEST(r.summary.at("kinetic_damping_restarts").get<long>() > 3);
      // The dead loads' work is booked: the balance closes though kinetic damping removed energy
      // at every restart (a restart from rest books the kinetic energy it removes as dissipated).
      BOOST_TEST(std::abs(r.summary.at("energy_balance_error_rel").get<double>()) < 1e-6);
      BOOST_TEST(ends[3] == r.summary.at("time_reached").get<double>());
    }
  }
}

// A stage that does not settle within max_time ends the run there (stop_if_unsteady, default),
// with the reason; with stop_if_unsteady false the next stage follows.
BOOST_AUTO_TEST_CASE(an_unsteady_stage_ends_the_run) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_stages_unsteady";
  json scene = strip_scene(dir, 1e-4 * E * W * thickness);
  scene["stages"][0]["until_steady"]["max_time"] = 4e-4;  // two windows: far too short
  const ia::Model m = ia::assemble_model(ia::parse_scene(scene.dump(), "s.json"));
  ia::RunOptions opt;
  opt.quiet = true;
  const ia::RunResult r = ia::run_solver(m, "springmass", (dir / "run").string(), opt);
  BOOST_TEST(r.complete);
  BOOST_TEST(r.summary.at("stages_completed").get<int>() == 1);
  BOOST_TEST(!r.summary.at("stages")[0].at("steady").get<bool>());
  BOOST_TEST(r.summary.at("message").get<std::string>().find("stage \"pull\" did not settle") != std::string::npos);
  BOOST_TEST(r.summary.at("time_reached").get<double>() < 2e-3);

  scene["stages"][0]["stop_if_unsteady"] = false;
  const ia::Model m2 = ia::assemble_model(ia::parse_scene(scene.dump(), "s.json"));
  const ia::RunResult r2 = ia::run_solver(m2, "springmass", (dir / "run2").string(), opt);
  BOOST_TEST(r2.summary.at("stages_completed").get<int>() == 4);
}

BOOST_AUTO_TEST_CASE(stage_errors_name_the_key) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_stages_errors";
  const json base = strip_scene(dir, 1.0);
  auto with = [&](const std::function<void(json&)>& change) {
    json j = base;
    change(j);
    return error_of(j);
  };
  BOOST_TEST(error_of(base) == "");
  BOOST_TEST(with([](json& j) { j["stages"][1]["until_steady"] = hold(1); }) ==
             "s.json: stages[1].duration: a stage holds either for a duration or until_steady, not both");
  BOOST_TEST(with([](json& j) { j["stages"][0]["until_steady"].erase("groups"); }) ==
             "s.json: stages[0].until_steady.groups: is required (the watched node or element groups)");
  BOOST_TEST(with([](json& j) { j["stages"][0]["until_steady"]["window"] = 1.0; }) ==
             "s.json: stages[0].until_steady.window: must not exceed max_time");
  BOOST_TEST(with([](json& j) { j["stages"][0]["nodal_forces"][0]["groups"] = {"rigth"}; })
                 .rfind("s.json: stages[0].nodal_forces[0].groups: the mesh has no node or element group \"rigth\"", 0) == 0);
  BOOST_TEST(with([](json& j) { j["stages"][0]["fix"] = json::array({{{"group", "left"}, {"components", "w"}}}); }) ==
             "s.json: stages[0].fix[0].components: \"w\" may only contain x, y, z");
  BOOST_TEST(with([](json& j) { j["stages"][2]["name"] = "pull"; }) == "s.json: stages[2].name: \"pull\" names two stages");
  BOOST_TEST(with([](json& j) { j["stages"][0]["ramp"] = 1; }) == "s.json: stages[0].ramp: unknown key");
  BOOST_TEST(with([](json& j) { j["stages"] = json::array(); }) == "s.json: stages: must list at least one stage");
  BOOST_TEST(with([](json& j) { j["time"] = {{"steady_tolerance", 1e-3}}; j["damping"]["alpha"] = 10; }) ==
             "s.json: time.steady_tolerance: a staged run ends its stages by their own until_steady rules");
  BOOST_TEST(with([](json& j) { j["selections"][0]["box"]["max"] = {1, -2, 1}; }) ==
             "s.json: selections[0].box.max: must be >= min in every component");
  BOOST_TEST(with([](json& j) { j["selections"][0]["box"]["min"] = {-1, 5, -1}; j["selections"][0]["box"]["max"] = {1, 6, 1}; }) ==
             "s.json: selections[0]: selects no node");
  BOOST_TEST(with([](json& j) { j["selections"][0]["name"] = "left"; }) ==
             "s.json: selections[0].name: \"left\" is already a group of the mesh");
  BOOST_TEST(with([](json& j) { j["damping"]["kinetic"]["falling_steps"] = 0; })
                 .rfind("s.json: damping.kinetic.falling_steps: must be a whole number in [1, ", 0) == 0);
  // Without stages time.end stays required.
  BOOST_TEST(with([](json& j) { j.erase("stages"); }) == "s.json: time: is required (an object)");
}

BOOST_AUTO_TEST_SUITE_END()
