// The model assembled once from a scene: parts with their own materials (masses and stable bound
// of both solvers against hand values), load regions with their schedules, and the errors that
// name the key before anything is written.

#include "apps/hinges.hpp"
#include "apps/model.hpp"
#include "apps/run_loop.hpp"
#include "scene_errors.hpp"
#include "fem_reference/membrane_fe.hpp"
#include "springmass/membrane.hpp"

#include <Eigen/Geometry>
#include <boost/test/unit_test.hpp>

#include "geometry/msh_io.hpp"
#include "geometry/shapes.hpp"

#include <cmath>
#include <filesystem>
#include <numeric>
#include <fstream>
#include <string>

namespace ia = inflate_app;

namespace {

// A closed cylinder r = 0.05 m, L = 0.2 m: the wall of film A, the caps of film B (10x stiffer,
// 3x thicker, 2x denser).
const char* two_part = R"({
  "mesh": {"shape": "capped_cylinder", "radius": 0.05, "length": 0.2, "edge_length": 0.02, "structured": true},
  "parts": [
    {"name": "wall", "groups": ["wall"],
     "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4}},
    {"name": "caps", "groups": ["cap_bottom", "cap_top"],
     "material": {"youngs_modulus": 1e9, "poisson_ratio": 0.35, "density": 1800, "thickness": 3e-4}}
  ],
  "pressure": [{"gauge": 1000, "groups": ["wall"], "ramp_time": 0.01},
               {"gauge": 500, "groups": ["cap_bottom", "cap_top"], "start_time": 0.02}],
  "time": {"end": 0.05}
})";

double area(const geometry::Mesh& m, int t) {
  const auto& tri = m.triangles[t];
  return 0.5 * (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]).norm();
}

// The mesh of the listed triangles alone, nodes renumbered compactly.
geometry::Mesh only(const geometry::Mesh& m, const std::vector<int>& tris) {
  geometry::Mesh s;
  std::vector<int> index(m.num_nodes(), -1);
  for (int t : tris) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      int& i = index[m.triangles[t][k]];
      if (i < 0) i = static_cast<int>(s.positions.size()), s.positions.push_back(m.positions[m.triangles[t][k]]);
      tri[k] = i;
    }
    s.triangles.push_back(tri);
  }
  return s;
}

std::string error_of(const std::string& text) { return scene_errors::assembly_error(text); }

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  BOOST_REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(model)

BOOST_AUTO_TEST_CASE(two_part_masses_and_stable_bound_match_hand_values) {
  const ia::Model m = ia::assemble_model(ia::parse_scene(two_part, "two_part.json"));
  BOOST_REQUIRE_EQUAL(m.membrane.num_parts(), 2);
  const mechanics::Material& a = m.membrane.part_material(0);
  const mechanics::Material& b = m.membrane.part_material(1);
  std::vector<int> wall = m.mesh.element_groups.at("wall"), caps = m.mesh.element_groups.at("cap_bottom");
  const auto& top = m.mesh.element_groups.at("cap_top");
  caps.insert(caps.end(), top.begin(), top.end());
  double a_wall = 0, a_caps = 0;
  int misplaced = 0;
  for (int t : wall) a_wall += area(m.mesh, t), misplaced += m.membrane.part_of(t) != 0;
  for (int t : caps) a_caps += area(m.mesh, t), misplaced += m.membrane.part_of(t) != 1;
  BOOST_TEST(misplaced == 0);
  const double mass = a.density * a.thickness * a_wall + b.density * b.thickness * a_caps;  // the hand value

  // Lumped masses of both solvers sum to sum_k rho_k t_k A_k (the angle weights and the row sums
  // of one triangle are a partition of its mass).
  double m_sm = 0, m_fe = 0;
  for (double x : springmass::lumped_masses(m.mesh, m.membrane)) m_sm += x;
  const fem_reference::MembraneFE fe(m.mesh, m.membrane);
  for (double x : fe.lumped_masses()) m_fe += x;
  BOOST_TEST(m_sm == mass, boost::test_tools::tolerance(1e-13));
  BOOST_TEST(m_fe == mass, boost::test_tools::tolerance(1e-13));
  // ... and differ from a one-material mesh of either film by far more than round-off.
  BOOST_TEST(std::abs(mass - a.density * a.thickness * (a_wall + a_caps)) > 0.3 * mass);

  // The element eigenvalue bound is a minimum over elements, each with its own material: the
  // bound of the two-part mesh is the smaller of the bounds of its two parts alone.
  const double bound_sm = springmass::stable_time_step(m.mesh, m.membrane, m.initial_positions);
  const double hand_sm = std::min(springmass::stable_time_step(only(m.mesh, wall), a),
                                  springmass::stable_time_step(only(m.mesh, caps), b));
  BOOST_TEST(bound_sm == hand_sm, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(bound_sm < springmass::stable_time_step(m.mesh, a));  // the stiff caps set it
  // FE: the same rule with the row-sum mass (element shares rho_k t_k A / 3).
  const fem_reference::MembraneFE fe_wall(only(m.mesh, wall), a), fe_caps(only(m.mesh, caps), b);
  BOOST_TEST(fe.stable_time_step() == std::min(fe_wall.stable_time_step(), fe_caps.stable_time_step()),
             boost::test_tools::tolerance(1e-12));
  // Both adapters report it and step at dt_safety x their bound.
  const auto sm = ia::make_adapter(m, "springmass");
  const auto fa = ia::make_adapter(m, "fem");
  BOOST_TEST(sm->stable_bound() == bound_sm);
  BOOST_TEST(sm->dt() == 0.9 * bound_sm);
  BOOST_TEST(fa->dt() == 0.9 * fe.stable_time_step(), boost::test_tools::tolerance(1e-15));
  // The characteristic l_min / c_L takes each element's own wave speed.
  BOOST_TEST(springmass::characteristic_time_step(m.mesh, m.membrane) <
             springmass::characteristic_time_step(m.mesh, a));
}

BOOST_AUTO_TEST_CASE(load_regions_have_their_own_schedules) {
  const ia::Model m = ia::assemble_model(ia::parse_scene(two_part, "two_part.json"));
  BOOST_REQUIRE_EQUAL(m.loads.size(), 2u);
  BOOST_TEST(m.loads[0].name == "pressure_0");
  BOOST_TEST(m.loads[1].name == "pressure_1");
  BOOST_TEST(m.loads[0].surface.triangles.size() == m.mesh.element_groups.at("wall").size());
  BOOST_TEST(m.loads[0].gauge_at(0.0) == 0.0);
  BOOST_TEST(m.loads[0].gauge_at(0.005) == 500.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.loads[0].gauge_at(0.03) == 1000.0);
  BOOST_TEST(m.loads[1].gauge_at(0.0199) == 0.0);  // starts at 0.02 s, at once
  BOOST_TEST(m.loads[1].gauge_at(0.02) == 500.0);
  // A compartment's closed surface as a load region: the tube's two chambers.
  const std::string tube = R"({
    "mesh": {"shape": "tube", "radius": 0.012, "length": 0.2, "edge_length": 0.008, "compartments": 2},
    "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4},
    "pressure": [{"gauge": 100, "compartment": "c0"}, {"gauge": 50, "compartment": "c1"}],
    "time": {"end": 0.01}})";
  const ia::Model t = ia::assemble_model(ia::parse_scene(tube, "tube.json"));
  BOOST_REQUIRE_EQUAL(t.loads.size(), 2u);
  const double v0 = mechanics::enclosed_volume(t.loads[0].surface, t.reference_flat().data());
  const double v1 = mechanics::enclosed_volume(t.loads[1].surface, t.reference_flat().data());
  BOOST_TEST(v0 == geometry::compartment_volume(t.mesh, t.mesh.compartments.at("c0"), t.mesh.positions),
             boost::test_tools::tolerance(1e-14));
  BOOST_TEST(v1 == geometry::compartment_volume(t.mesh, t.mesh.compartments.at("c1"), t.mesh.positions),
             boost::test_tools::tolerance(1e-14));
  BOOST_TEST(v0 == v1, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(v0 + v1 == M_PI * 0.012 * 0.012 * 0.2, boost::test_tools::tolerance(0.1));  // a polygonal section
}

BOOST_AUTO_TEST_CASE(part_and_load_errors_name_the_key) {
  BOOST_TEST(error_of(replaced(two_part, R"("groups": ["wall"],)", R"("groups": ["walls"],)")).rfind("s.json: parts[0].groups: the mesh has no element group \"walls\"", 0) == 0);
  BOOST_TEST(error_of(replaced(two_part, R"("groups": ["cap_bottom", "cap_top"],
     "material")", R"("groups": ["cap_bottom", "wall"],
     "material")")).rfind("s.json: parts[1].groups: element group \"wall\" shares triangle", 0) == 0);
  BOOST_TEST(error_of(replaced(two_part, R"("groups": ["cap_bottom", "cap_top"],
     "material")", R"("groups": ["cap_bottom"],
     "material")")).find("s.json: parts: ") == 0);  // cap_top belongs to no part
  BOOST_TEST(error_of(replaced(two_part, R"("thickness": 3e-4)", R"("thickness": -3e-4)")) ==
             "s.json: parts[1].material.thickness: -0.000300 is out of range (must be > 0)");
  BOOST_TEST(error_of(replaced(two_part, R"("parts": [)", R"("material": {}, "parts": [)")) ==
             "s.json: parts: give either \"material\" (one part) or \"parts\", not both");
  BOOST_TEST(error_of(replaced(two_part, R"("groups": ["wall"], "ramp_time")", R"("groups": ["wal"], "ramp_time")"))
                 .rfind("s.json: pressure[0].groups: the mesh has no element group \"wal\"", 0) == 0);
  BOOST_TEST(error_of(replaced(two_part, R"("start_time": 0.02)", R"("start_time": -1)")) ==
             "s.json: pressure[1].start_time: must be >= 0, got -1.000000");
}

// A free disc under gravity: no strain arises, and central differences are exact for a constant
// acceleration (x_n = x_0 + g (n dt)^2 / 2 from the start v_{-1/2} = -dt g / 2), so both solvers
// must give the free fall to round-off, with the work M g dz booked as external work and the
// energy book balanced.
BOOST_AUTO_TEST_CASE(gravity_gives_the_exact_free_fall_in_both_solvers) {
  const std::string scene = R"({
    "mesh": {"shape": "disc", "radius": 0.1, "edge_length": 0.03},
    "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4},
    "gravity": [0, 0, -9.81],
    "time": {"end": 0.004},
    "output": {"vtu": false}
  })";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_gravity";
  for (const std::string solver : {"springmass", "fem"}) {
    BOOST_TEST_CONTEXT(solver) {
      const ia::Model m = ia::assemble_model(ia::parse_scene(scene, "g.json"));
      BOOST_REQUIRE_EQUAL(m.body_forces.size(), 1u);
      BOOST_TEST(static_cast<int>(m.body_forces[0].nodes.size()) == m.mesh.num_nodes());
      ia::RunOptions quiet;
      quiet.quiet = true;
      const auto adapter = ia::make_adapter(m, solver);
      const ia::RunResult r = ia::run(m, *adapter, (dir / solver).string(), quiet);
      BOOST_REQUIRE(r.complete);
      const double t = r.summary.at("time_reached").get<double>();
      const double drop = 0.5 * 9.81 * t * t;
      double mass = 0, worst = 0;
      for (int i = 0; i < m.mesh.num_nodes(); ++i) {
        mass += adapter->node_masses()[i];
        worst = std::max(worst, std::abs(r.final_positions[3 * i + 2] - (m.mesh.positions[i].z() - drop)));
      }
      BOOST_TEST(worst < 1e-10 * drop);
      BOOST_TEST(r.summary.at("strain_energy").get<double>() < 1e-12 * mass * 9.81 * drop);
      // the trapezoid work of a dead load is F . (x_n - x_0) exactly, and the balance an identity
      BOOST_TEST(r.summary.at("external_work").get<double>() == mass * 9.81 * drop, boost::test_tools::tolerance(1e-10));
      BOOST_TEST(r.summary.at("energy_balance_error_rel").get<double>() < 1e-12);
    }
  }
}

// A mesh of the user's (mesh.shape "file", path relative to the scene) with an element group
// "half" (y > 0) pushed at a = 100 m/s^2 until 1 ms: the momentum is the push's impulse; bad
// groups, files and vectors name the key.
BOOST_AUTO_TEST_CASE(a_push_on_an_element_group_of_a_msh_file) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_push";
  std::filesystem::create_directories(dir);
  geometry::Mesh disc = geometry::make_disc(0.1, 0.03);
  for (int t = 0; t < disc.num_triangles(); ++t) {
    double y = 0;
    for (int k = 0; k < 3; ++k) y += disc.positions[disc.triangles[t][k]].y();
    if (y > 0) disc.element_groups["half"].push_back(t);
  }
  geometry::write_msh(disc, (dir / "disc.msh").string());
  const std::string scene = R"({
    "mesh": {"shape": "file", "file": "disc.msh"},
    "material": {"youngs_modulus": 1e8, "poisson_ratio": 0.3, "density": 900, "thickness": 1e-4},
    "body_forces": [{"groups": ["half"], "acceleration": [0, 0, 100], "end_time": 0.001}],
    "time": {"end": 0.002, "dt": 1e-5},
    "output": {"vtu": false}
  })";
  const std::string file = (dir / "push.json").string();
  std::ofstream(file) << scene;
  const ia::Model m = ia::assemble_model(ia::load_scene(file));
  BOOST_TEST(m.mesh.num_nodes() == disc.num_nodes());
  BOOST_TEST(m.scene.source.at("mesh").at("file").get<std::string>() == (dir / "disc.msh").string());
  std::vector<char> pushed(m.mesh.num_nodes(), 0);
  for (int i : m.body_forces.at(0).nodes) pushed[i] = 1;
  ia::RunOptions quiet;
  quiet.quiet = true;
  std::vector<double> v_end;
  quiet.on_step = [&](const ia::StepContext& c) {
    if (c.final_step) v_end.assign(c.view.v_next_half, c.view.v_next_half + 3 * m.mesh.num_nodes());
    return true;
  };
  const ia::RunResult r = ia::run_solver(m, "springmass", (dir / "run").string(), quiet);
  BOOST_REQUIRE(r.complete);
  BOOST_REQUIRE(!v_end.empty());
  // pushed at t_n = n dt < 1 ms: K = 100 steps. The internal forces sum to zero and central
  // differences start from v_{-1/2} = -dt F/2m, so the momentum is the impulse (K - 1/2) dt M a.
  const long K = std::lround(0.001 / 1e-5);
  double momentum = 0, pushed_mass = 0, unpushed_speed = 0;
  const std::vector<double> masses = springmass::lumped_masses(m.mesh, 900 * 1e-4);
  for (int i = 0; i < m.mesh.num_nodes(); ++i) {
    momentum += masses[i] * v_end[3 * i + 2];
    if (pushed[i]) pushed_mass += masses[i];
    else unpushed_speed = std::max(unpushed_speed, std::abs(v_end[3 * i + 2]));
  }
  BOOST_TEST(pushed_mass > 0.3 * std::accumulate(masses.begin(), masses.end(), 0.0));
  BOOST_TEST(momentum == pushed_mass * 100 * (static_cast<double>(K) - 0.5) * 1e-5, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(unpushed_speed > 0);  // dragged along by the membrane
  // errors name the key: the scene with one change, written and assembled
  auto key_of_error = [&](const std::string& from, const std::string& to) {
    std::ofstream(file) << replaced(scene, from, to);
    try {
      ia::assemble_model(ia::load_scene(file));
    } catch (const ia::SceneError& e) {
      return e.key();
    }
    return std::string("(no error)");
  };
  BOOST_TEST(key_of_error(R"(["half"])", R"(["halves"])") == "body_forces[0].groups");
  BOOST_TEST(key_of_error("disc.msh", "nothing.msh") == "mesh.file");
  BOOST_TEST(key_of_error("[0, 0, 100]", "[0, 100]") == "body_forces[0].acceleration");
}

// Cables (mechanics/cable.hpp) in the model: a clamped disc under pressure tied at its centre to
// an anchor below by a cable of 4 segments. The model adds the 3 interior nodes and the anchor
// (held) after the membrane's nodes, the cable's node group, masses rho A L / 2 per segment end
// in both solvers, and the cable's bound in the stable step; both solvers relax to the same
// steady state (the Green edge springs and the P1 StVK membrane are one discrete model, and the
// cable code is the same), with the cable's energy in the book.
const char* tied_disc = R"({
  "mesh": {"shape": "disc", "radius": 0.1, "edge_length": 0.03},
  "material": {"youngs_modulus": 1.08e8, "poisson_ratio": 0.3, "density": 910, "thickness": 1.04e-4},
  "pressure": {"gauge": 1000.0, "ramp_time": 0.01},
  "boundary": {"fixed": [{"group": "rim", "components": "xyz"}]},
  "cables": [{"name": "tie", "from": {"group": "centre"}, "to": {"anchor": [0, 0, -0.1]}, "segments": 4,
              "diameter": 1e-3, "youngs_modulus": 1e8, "density": 1440}],
  "damping": {"alpha": 300},
  "time": {"end": 0.3, "steady_tolerance": 1e-9},
  "output": {"vtu": false}
})";

BOOST_AUTO_TEST_CASE(a_cable_adds_nodes_masses_and_its_bound) {
  const ia::Model m = ia::assemble_model(ia::parse_scene(tied_disc, "t.json"));
  const int n0 = m.membrane_nodes;
  BOOST_TEST(m.mesh.num_nodes() == n0 + 4);  // 3 interior + the anchor
  BOOST_REQUIRE(m.cable_info.size() == 1u);
  const ia::CableInfo& c = m.cable_info[0];
  BOOST_TEST(c.nodes.size() == 5u);
  BOOST_TEST(c.nodes.front() == m.mesh.node_groups.at("centre").front());
  BOOST_TEST(c.rest_length == 0.1, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.mesh.node_groups.at("tie").size() == 5u);
  const int anchor = c.nodes.back();
  BOOST_TEST(m.fully_held[anchor] == 1);
  BOOST_TEST(m.mesh.positions[c.nodes[2]].z() == -0.05, boost::test_tools::tolerance(1e-12));
  const mechanics::CableMaterial k{1e-3, 1e8, 1440};
  for (const std::string solver : {"springmass", "fem"}) {
    BOOST_TEST_CONTEXT(solver) {
      const auto a = ia::make_adapter(m, solver);
      // an interior node has two half segments, the centre its membrane mass plus one
      BOOST_TEST(a->node_masses()[c.nodes[1]] == k.mass_per_length() * 0.025, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(a->stable_bound() <= 0.025 / k.wave_speed() * (1 + 1e-12));
    }
  }
}

BOOST_AUTO_TEST_CASE(both_solvers_relax_a_cable_tied_disc_to_one_state) {
  const ia::Model m = ia::assemble_model(ia::parse_scene(tied_disc, "t.json"));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_cable_disc";
  ia::RunOptions quiet;
  quiet.quiet = true;
  const ia::RunResult sm = ia::run_solver(m, "springmass", (dir / "springmass").string(), quiet);
  const ia::RunResult fe = ia::run_solver(m, "fem", (dir / "fem").string(), quiet);
  BOOST_REQUIRE(sm.status == "steady");
  BOOST_REQUIRE(fe.status == "steady");
  const int centre = m.cable_info[0].nodes.front();
  const double w_sm = sm.final_positions[3 * centre + 2], w_fe = fe.final_positions[3 * centre + 2];
  BOOST_TEST(w_sm > 1e-3);  // the pressure lifts the centre, the cable holds it back
  BOOST_TEST(std::abs(w_sm - w_fe) < 1e-5 * w_sm);
  double dmax = 0;
  for (std::size_t i = 0; i < sm.final_positions.size(); ++i) dmax = std::max(dmax, std::abs(sm.final_positions[i] - fe.final_positions[i]));
  BOOST_TEST(dmax < 1e-5 * w_sm);
  const double t_sm = sm.summary.at("cable_max_tension").get<double>(), t_fe = fe.summary.at("cable_max_tension").get<double>();
  BOOST_TEST(t_sm > 1.0);
  BOOST_TEST(std::abs(t_sm - t_fe) < 1e-4 * t_sm);
  // the cable's strain energy is booked: the balance closes in both
  for (const ia::RunResult* r : {&sm, &fe}) {
    BOOST_TEST(r->summary.at("energy_balance_error_rel").get<double>() < 1e-3);
    BOOST_TEST(r->summary.at("cable_strain_energy").get<double>() > 0);
  }
}

BOOST_AUTO_TEST_CASE(cable_errors_name_the_key) {
  BOOST_TEST(error_of(replaced(tied_disc, R"({"group": "centre"})", R"({"group": "rim"})"))
                 .rfind("s.json: cables[0].from.group: \"rim\" is not a node group of one node", 0) == 0);
  BOOST_TEST(error_of(replaced(tied_disc, R"({"group": "centre"})", R"({"group": "centre", "node": 0})")) ==
             "s.json: cables[0].from: must give exactly one of node, group, near, point, anchor");
  {  // the mesh node nearest a point: the disc's centre
    const ia::Model near = ia::assemble_model(ia::parse_scene(replaced(tied_disc, R"({"group": "centre"})", R"({"near": [1e-3, 0, 0]})"), "s.json"));
    BOOST_TEST(near.cable_info.at(0).nodes.front() == near.mesh.node_groups.at("centre").front());
  }
  BOOST_TEST(error_of(replaced(tied_disc, R"({"group": "centre"})", R"({"node": 100000})")).rfind("s.json: cables[0].from.node: 100000 is not a mesh node", 0) == 0);
  BOOST_TEST(error_of(replaced(tied_disc, R"("segments": 4)", R"("segments": 0)")).rfind("s.json: cables[0].segments: must be a whole number in [1,", 0) == 0);
  BOOST_TEST(error_of(replaced(tied_disc, R"("segments": 4)", R"("segments": 4, "length": 1, "prestrain": 0.1)")) ==
             "s.json: cables[0].length: give either length or prestrain, not both");
  BOOST_TEST(error_of(replaced(tied_disc, R"("diameter": 1e-3)", R"("diameter": -1e-3)")).rfind("s.json: cables[0].diameter: must be finite and > 0", 0) == 0);
  BOOST_TEST(error_of(replaced(tied_disc, R"("segments": 4)", R"("segments": 4, "sag": 1)")) == "s.json: cables[0].sag: unknown key");
  BOOST_TEST(error_of(replaced(tied_disc, R"("name": "tie")", R"("name": "rim")")) == "s.json: cables[0].name: \"rim\" is already a node group of the mesh");
  BOOST_TEST(error_of(replaced(tied_disc, R"({"anchor": [0, 0, -0.1]})", R"({"group": "centre"})")) == "s.json: cables[0].to: is the same node as from");
  // a scene of cables alone runs with springmass; the FE solver needs a membrane
  const std::string alone = R"({"mesh": {"shape": "none"}, "gravity": [0, 0, -9.81],
    "cables": [{"from": {"anchor": [0, 0, 0]}, "to": {"anchor": [1, 0, 0]}, "segments": 4, "prestrain": -0.1}],
    "time": {"end": 0.01}, "output": {"vtu": false}})";
  const ia::Model m = ia::assemble_model(ia::parse_scene(alone, "c.json"));
  BOOST_TEST(m.mesh.num_nodes() == 5);
  BOOST_TEST(m.cable_info.at(0).rest_length == 1 / 0.9, boost::test_tools::tolerance(1e-12));
  try {
    ia::make_adapter(m, "fem");
    BOOST_ERROR("fem ran a scene without a membrane");
  } catch (const ia::SceneError& e) {
    BOOST_TEST(e.key() == "mesh.shape");
  }
  BOOST_TEST(error_of(replaced(alone, R"("cables": [)", R"("cable": [], "cables": [)")) == "s.json: cable: unknown key");
  // 1001 cables of 10^6 segments: more nodes than the int numbering holds, refused before any work
  nlohmann::json many = nlohmann::json::parse(alone);
  for (int k = 0; k < 1001; ++k)
    many["cables"][k] = {{"from", {{"anchor", {0, 0, k}}}}, {"to", {{"anchor", {1, 0, k}}}}, {"segments", 1000000}};
  const std::string e = error_of(many.dump());
  BOOST_TEST(e.rfind("s.json: cables: 1e+09 cable segments", 0) == 0, e);
}

// Every scene index is the user's (the mesh as generated or read), whatever the solvers' numbering
// (Model::numbering): a cable end's `node`; a `near` end takes the nearest node, of two
// equidistant ones the smaller user index; the nodes a cable adds follow the mesh's and keep
// their index in both numberings, so that every file maps back. A structured 4 x 2 sheet of
// dyadic coordinates, read from a .msh file, gives exact ties.
BOOST_AUTO_TEST_CASE(cable_ends_are_the_users_nodes_in_either_numbering) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "inflate_test_cable_numbering";
  std::filesystem::create_directories(dir);
  geometry::write_msh(geometry::make_structured_rectangle(1.0, 0.5, 4, 2), (dir / "sheet.msh").string());
  nlohmann::json j = {
      {"mesh", {{"shape", "file"}, {"file", (dir / "sheet.msh").string()}}},
      {"material", {{"youngs_modulus", 1e8}, {"poisson_ratio", 0.3}, {"density", 900}, {"thickness", 1e-4}}},
      {"time", {{"end", 1e-3}}},
      {"output", {{"vtu", false}}}};
  auto model = [&](const nlohmann::json& scene, const std::string& order) {
    nlohmann::json s = scene;
    s["solver"] = {{"node_order", order}};
    return ia::assemble_model(ia::parse_scene(s.dump(), (dir / "s.json").string()));
  };
  const ia::Model plain = model(j, "hilbert"), plain_user = model(j, "input");
  BOOST_REQUIRE(plain_user.numbering.identity());
  BOOST_REQUIRE(!plain.numbering.identity());
  // two neighbours on a row whose order the renumbering reverses: their midpoint is a tie
  int a = -1, b = -1;
  const std::vector<geometry::Vec3>& X = plain_user.mesh.positions;
  for (int p = 0; p < plain_user.mesh.num_nodes() && a < 0; ++p)
    for (int q = p + 1; q < plain_user.mesh.num_nodes(); ++q)
      if (X[q] - X[p] == geometry::Vec3(0.25, 0, 0) && plain.numbering.to_solver_node(q) < plain.numbering.to_solver_node(p)) {
        a = p, b = q;
        break;
      }
  BOOST_REQUIRE(a >= 0);
  const geometry::Vec3 mid = 0.5 * (X[a] + X[b]);
  BOOST_REQUIRE((mid - X[a]).squaredNorm() == (mid - X[b]).squaredNorm());
  const int k = 7;  // a node the renumbering moves
  BOOST_REQUIRE(plain.numbering.to_solver_node(k) != k);
  j["cables"] = {{{"name", "by_index"}, {"from", {{"node", k}}}, {"to", {{"anchor", {0.5, 0.25, 0.2}}}}, {"segments", 3}},
                 {{"name", "by_point"}, {"from", {{"near", {mid.x(), mid.y(), mid.z()}}}}, {"to", {{"point", {0.5, 0.25, -0.2}}}}, {"segments", 2}}};
  const ia::Model m = model(j, "hilbert"), u = model(j, "input");
  BOOST_TEST(u.cable_info.at(0).nodes.front() == k);
  BOOST_TEST(u.cable_info.at(1).nodes.front() == a);
  BOOST_TEST(m.numbering.to_user_node(m.cable_info.at(0).nodes.front()) == k);
  BOOST_TEST(m.numbering.to_user_node(m.cable_info.at(1).nodes.front()) == a);
  BOOST_TEST((m.mesh.positions[m.cable_info.at(0).nodes.front()] == X[k]));
  // the added nodes (2 + anchor, 1 + point): the same index and place in both numberings
  BOOST_REQUIRE(m.mesh.num_nodes() == m.membrane_nodes + 5);
  BOOST_TEST(m.numbering.user_node.size() == static_cast<std::size_t>(m.mesh.num_nodes()));
  for (int i = m.membrane_nodes; i < m.mesh.num_nodes(); ++i) {
    BOOST_TEST(m.numbering.to_user_node(i) == i);
    BOOST_TEST((m.mesh.positions[i] == u.mesh.positions[i]));
  }
  BOOST_TEST((geometry::positions_to_user(m.mesh.positions, m.numbering) == u.mesh.positions));
  BOOST_TEST((geometry::positions_to_user(m.initial_positions, m.numbering) == u.initial_positions));
  for (int c = 0; c < 2; ++c) {
    const std::vector<int>& nm = m.cable_info[c].nodes;
    const std::vector<int>& nu = u.cable_info[c].nodes;
    BOOST_REQUIRE(nm.size() == nu.size());
    for (std::size_t i = 0; i < nm.size(); ++i) BOOST_TEST(m.numbering.to_user_node(nm[i]) == nu[i]);
  }
  const int anchor = m.cable_info[0].nodes.back();
  BOOST_TEST(m.fully_held[anchor] == 1);
}

// Hinge rings and links are the tube's own nodes: a cable whose interior node sits beside the
// tube at exactly the level of a ring (radius > r, the same z) must not join that ring.
BOOST_AUTO_TEST_CASE(hinge_rings_leave_out_cable_nodes) {
  const std::string tube = R"({
    "mesh": {"shape": "tube", "radius": 0.012, "length": 0.2, "edge_length": 0.008},
    "material": {"youngs_modulus": 1.08e8, "poisson_ratio": 0.3, "density": 910, "thickness": 1.04e-4},
    "drives": {"hinges": [{"fold_z": 0.1, "drive": false, "link_length": 0.1, "couple": "links"}]},
    "time": {"end": 0.001}, "output": {"vtu": false}
  })";
  const ia::Model plain = ia::assemble_model(ia::parse_scene(tube, "h.json"));
  const std::vector<double> x0 = plain.initial_flat();
  const ia::HingeSet h0 = ia::build_hinges(plain, x0.data(), std::vector<double>(plain.mesh.num_nodes(), 1.0));
  const double z = plain.mesh.positions.at(h0.drives.at(0).rings().near_a.front()).z();
  nlohmann::json j = nlohmann::json::parse(tube);
  j["cables"] = {{{"from", {{"anchor", {0.05, 0, z - 0.01}}}}, {"to", {{"anchor", {0.05, 0, z + 0.01}}}}, {"segments", 2}}};
  const ia::Model m = ia::assemble_model(ia::parse_scene(j.dump(), "h.json"));
  const int side = m.cable_info.at(0).nodes.at(1);
  BOOST_REQUIRE(std::abs(m.mesh.positions[side].z() - z) < 1e-12);
  const std::vector<double> x = m.initial_flat();
  const ia::HingeSet h = ia::build_hinges(m, x.data(), std::vector<double>(m.mesh.num_nodes(), 1.0));
  const mechanics::HingeRings& r = h.drives.at(0).rings();
  for (const auto* ring : {&r.near_a, &r.far_a, &r.near_b, &r.far_b})
    for (int node : *ring) BOOST_TEST(node < m.num_membrane_nodes());
  BOOST_TEST(r.near_a == h0.drives.at(0).rings().near_a);
}

BOOST_AUTO_TEST_SUITE_END()
