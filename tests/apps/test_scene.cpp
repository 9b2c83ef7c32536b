// Scene parsing: documented defaults, and errors that name the file and the key.

#include "apps/scene.hpp"
#include "scene_errors.hpp"

#include <boost/test/unit_test.hpp>

using inflate_app::parse_scene;
using inflate_app::SceneError;

namespace {

const char* minimal = R"({
  "mesh": {"shape": "disc", "radius": 0.1, "edge_length": 0.01},
  "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4},
  "time": {"end": 0.2}
})";

std::string error_of(const std::string& text) {
  return scene_errors::message_of([&] { parse_scene(text, "s.json"); });
}

std::string with(const std::string& from, const std::string& to) {
  std::string s = minimal;
  const auto at = s.find(from);
  BOOST_REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(scene)

BOOST_AUTO_TEST_CASE(defaults_are_the_documented_ones) {
  const auto sc = parse_scene(minimal, "s.json");
  BOOST_TEST(sc.name == "scene");
  BOOST_TEST(mechanics::to_string(sc.membrane.strain) == "green");
  BOOST_TEST(mechanics::to_string(sc.membrane.wrinkling) == "none");
  BOOST_TEST(sc.pressure.empty());
  BOOST_TEST(sc.damping_alpha == 0.0);
  BOOST_TEST(sc.time.dt == 0.0);
  BOOST_TEST(sc.time.dt_safety == 0.9);
  BOOST_TEST(!sc.time.allow_unstable_dt);
  BOOST_TEST(sc.output.interval == 0.02);           // end / 10
  BOOST_TEST(sc.output.history_interval == 0.002);  // interval / 10
  BOOST_TEST(sc.output.vtu);
  BOOST_TEST(sc.energy_error_limit == 0.1);
  BOOST_TEST(sc.fixed.empty());
}

BOOST_AUTO_TEST_CASE(errors_name_file_and_key) {
  BOOST_TEST(error_of(with("\"time\": {\"end\": 0.2}", "\"time\": {\"end\": 0.2, \"ends\": 1}")) ==
             "s.json: time.ends: unknown key");
  BOOST_TEST(error_of(with("\"radius\": 0.1", "\"radius\": \"big\"")) ==
             "s.json: mesh.radius: must be a number, got string");
  BOOST_TEST(error_of(with("\"density\": 900, ", "")) == "s.json: material.density: is required (a number)");
  BOOST_TEST(error_of(with("\"poisson_ratio\": 0.3", "\"poisson_ratio\": 0.7")).find("s.json: material.poisson_ratio") == 0);
  BOOST_TEST(error_of(with("\"edge_length\": 0.01", "\"edge_length\": 0.2")).find("mesh.edge_length: must not exceed") != std::string::npos);
  BOOST_TEST(error_of(with("\"end\": 0.2", "\"end\": 0.2, \"steady_tolerance\": 1e-6")).find("time.steady_tolerance: needs damping.alpha") != std::string::npos);
  BOOST_TEST(error_of("[1, 2]").find("s.json") == 0);
  BOOST_TEST(error_of("{").find("not valid JSON") != std::string::npos);
}

// The deployment keys of issue #5/#7: lids, point masses, hinges.
BOOST_AUTO_TEST_CASE(lids_point_masses_and_hinges) {
  const std::string tube = R"({
  "mesh": {"shape": "tube", "radius": 0.012, "length": 0.2, "edge_length": 0.006, "compartments": 2, "closures": "lids"},
  "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4},
  "point_masses": [{"group": "end_rim", "mass": 0.0757}],
  "drives": {"hinges": [{"fold_z": 0.1, "drive": false}]},
  "time": {"end": 0.2}
})";
  const inflate_app::Scene sc = parse_scene(tube, "t.json");
  BOOST_TEST(sc.mesh.lids);
  BOOST_TEST(sc.point_masses.size() == 1u);
  BOOST_TEST(sc.point_masses[0].mass == 0.0757);
  BOOST_TEST(sc.hinges.size() == 1u);
  BOOST_TEST(!sc.hinges[0].drive);
  BOOST_TEST(sc.hinges[0].near_fraction == 0.3);
  auto tube_with = [&](const std::string& from, const std::string& to) {
    std::string s = tube;
    const auto at = s.find(from);
    BOOST_REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  auto err = [&](const std::string& text) {
    try {
      parse_scene(text, "t.json");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BOOST_TEST(err(tube_with("\"lids\"", "\"caps\"")) == "t.json: mesh.closures: must be \"membrane\" or \"lids\"");
  BOOST_TEST(err(tube_with("\"mass\": 0.0757", "\"mass\": -1")).find("t.json: point_masses[0].mass") == 0);
  // a driven hinge needs a downstream compartment, a link length and the gas pressures
  BOOST_TEST(err(tube_with("\"drive\": false", "\"drive\": true")).find("t.json: drives.hinges[0].link_length") == 0);
  BOOST_TEST(err(tube_with("\"drive\": false", "\"link_length\": 0.1, \"downstream\": \"c1\"")) ==
             "t.json: drives.hinges[0].downstream: a driven hinge needs the gas section's pressures");
  BOOST_TEST(err(tube_with("\"drive\": false", "\"drive\": false, \"near_fraction\": 0.95")).find("far_fraction") != std::string::npos);
}

BOOST_AUTO_TEST_SUITE_END()
