// Guards before work (apps/guards.hpp) and the strict JSON reader (apps/json_section.hpp): the
// estimates are close to what gmsh makes, the counts are done in double, and bad JSON is named
// by its key path.

#include "apps/guards.hpp"
#include "scene_errors.hpp"
#include "apps/json_section.hpp"
#include "apps/mesh_builder.hpp"
#include "geometry/proximity.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>

using namespace inflate_app;

namespace {

std::string json_error(const std::string& text) {
  return scene_errors::message_of([&] { parse_scene_json(text, "s.json"); });
}

}  // namespace

BOOST_AUTO_TEST_SUITE(guards)

BOOST_AUTO_TEST_CASE(strict_json_names_the_key_path) {
  BOOST_TEST(json_error(R"({"a": {"b": [1, {"c": 1, "c": 2}]}})") ==
             "s.json: a.b[1].c: is given twice in the same object (JSON would silently keep the last)");
  BOOST_TEST(json_error("{\"a\": 1,\n \"b\": [0, 1e400]}") ==
             "s.json: b[1]: 1e400 (line 2) is beyond the range of a double (about 1.8e308)");
  BOOST_TEST(json_error("{\"a\": ").find("s.json: a: not valid JSON") == 0);
  // the same key in different objects is fine; the document is the one nlohmann would build
  const json j = parse_scene_json(R"({"a": {"x": 1}, "b": {"x": [true, null, "s", 2.5, -3]}})", "s.json");
  BOOST_TEST(j == json::parse(R"({"a": {"x": 1}, "b": {"x": [true, null, "s", 2.5, -3]}})"));
}

BOOST_AUTO_TEST_CASE(integers_are_checked_before_conversion) {
  const json j = json::parse(R"({"big": 1e10, "huge": 18446744073709551615, "half": 2.5, "neg": -5, "ok": 7, "zero": 0})");
  auto err = [&](const std::string& key, long lo, long hi) {
    Section s(j, "x", "s.json");
    try {
      s.integer(key, 1, lo, hi);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BOOST_TEST(err("big", 1, 1000000) == "s.json: x.big: must be a whole number in [1, 1000000], got 1e+10");
  BOOST_TEST(err("huge", 1, 1000000).find("got 18446744073709551615") != std::string::npos);
  BOOST_TEST(err("half", 1, 10) == "s.json: x.half: must be a whole number, got 2.5");
  BOOST_TEST(err("neg", 1, 10).find("got -5") != std::string::npos);
  BOOST_TEST(err("zero", 1, 10).find("got 0") != std::string::npos);
  BOOST_TEST(err("ok", 1, 10).empty());
  Section s(j, "x", "s.json");
  BOOST_TEST(s.integer("ok", 1, 1, 10) == 7);
  BOOST_TEST(s.integer("absent", 3, 1, 10) == 3);
}

BOOST_AUTO_TEST_CASE(mesh_estimate_is_close_to_gmsh) {
  for (const char* shape : {"disc", "sphere"}) {
    MeshSpec spec;
    spec.shape = shape;
    spec.radius = 0.1;
    spec.edge_length = 0.01;
    const MeshEstimate e = estimate_mesh(spec);
    const geometry::Mesh mesh = build_mesh(spec);
    BOOST_TEST_CONTEXT(shape) {
      BOOST_TEST(std::abs(e.triangles / mesh.num_triangles() - 1) < 0.25, e.triangles << " vs " << mesh.num_triangles());
      BOOST_TEST(std::abs(e.nodes / mesh.num_nodes() - 1) < 0.25, e.nodes << " vs " << mesh.num_nodes());
    }
  }
  MeshSpec tube;
  tube.shape = "tube";
  tube.radius = 0.01;
  tube.length = 2e307;
  tube.edge_length = 0.004;
  BOOST_TEST(!std::isfinite(estimate_mesh(tube).triangles));
  WorkLimits lifted;
  lifted.allow_large = true;
  BOOST_CHECK_THROW(check_mesh_size(tube, "t.json", lifted), SceneError);  // the hard limit stays
}

BOOST_AUTO_TEST_CASE(steps_are_counted_in_double) {
  BOOST_TEST(step_count(1.0, 0.1) == 10.0);  // 1e-9 of a step absorbs the round-off of end = k dt
  BOOST_TEST(step_count(1e20, 1e-5) == 1e25, boost::test_tools::tolerance(1e-12));
  WorkLimits limits;
  BOOST_CHECK_NO_THROW(check_steps(1e6, "s.json", "time.end", "", limits));
  BOOST_CHECK_THROW(check_steps(1e10, "s.json", "time.end", "", limits), SceneError);
  limits.allow_large = true;
  BOOST_CHECK_NO_THROW(check_steps(1e10, "s.json", "time.end", "", limits));
  BOOST_CHECK_THROW(check_steps(1e20, "s.json", "time.end", "", limits), SceneError);
  BOOST_TEST(steps_between(1e300, 1e-5, 100) == 101);  // first and last step only
  BOOST_TEST(steps_between(0.001, 1e-4, 100) == 10);
  BOOST_TEST(steps_between(1e-9, 1e-4, 100) == 1);
}

BOOST_AUTO_TEST_CASE(output_folder_is_checked_before_work) {
  BOOST_CHECK_THROW(check_output_dir(""), SceneError);
  BOOST_CHECK_THROW(check_output_dir("/proc/inflate_unit_test/out"), SceneError);
  BOOST_CHECK_NO_THROW(check_output_dir("inflate_unit_test_not_created/x"));
  BOOST_TEST(!std::filesystem::exists("inflate_unit_test_not_created"));
}

// A skin or thickness of the mesh's size makes every (node, triangle) pair a candidate: the
// estimate counts them from the geometry, and above the machine's memory the scene is refused
// naming the key, the estimate and --allow-large (issue #16, helper leftovers).
BOOST_AUTO_TEST_CASE(contact_candidates_are_estimated_before_any_list) {
  MeshSpec disc;
  disc.shape = "disc";
  disc.radius = 0.1;
  disc.edge_length = 0.01;
  const geometry::Mesh mesh = build_mesh(disc);
  const double n = mesh.num_nodes(), t = mesh.num_triangles();
  const ContactEstimate near = estimate_contact(mesh.positions, mesh.triangles, 1e-4);
  BOOST_TEST(near.pairs_per_node >= 1);   // the node's own triangles
  BOOST_TEST(near.pairs_per_node <= 12);  // and few more
  const ContactEstimate all = estimate_contact(mesh.positions, mesh.triangles, 1.0);
  BOOST_TEST(all.pairs_per_node == t);
  BOOST_TEST(all.pairs == n * t);
  BOOST_TEST(all.memory == 256 * n * t);
  ContactEstimate huge = all;
  huge.memory = 1e30;
  std::string msg;
  try {
    check_contact_candidates(huge, 0.002, 50, "s.json", "contact.skin", WorkLimits{});
  } catch (const SceneError& e) {
    msg = e.what();
  }
  BOOST_TEST(msg.find("s.json: contact.skin: contact.thickness 0.002 m + contact.skin 50 m makes ~") == 0);
  BOOST_TEST(msg.find("candidate pairs") != std::string::npos);
  BOOST_TEST(msg.find("--allow-large") != std::string::npos);
  WorkLimits lifted;
  lifted.allow_large = true;
  BOOST_CHECK_NO_THROW(check_contact_candidates(huge, 0.002, 50, "s.json", "contact.skin", lifted));
  BOOST_CHECK_NO_THROW(check_contact_candidates(near, 0.002, 0, "s.json", "contact.thickness", WorkLimits{}));
}

// inflate mesh's report searches the closest non-adjacent pair outward from two mean edge
// lengths (a 73k-triangle disc took ~1 min with the 5 %-of-diagonal search at once): the same
// distance as the widest search, on a flat disc (the closest pair a few edges apart) and on the
// folded one-fold tube (the layers 0.5 mm apart), with a radius no wider than the cap.
BOOST_AUTO_TEST_CASE(mesh_report_finds_the_closest_pair_of_the_widest_search) {
  const char* scenes[] = {
      R"({"mesh": {"shape": "disc", "radius": 0.1, "edge_length": 0.004}})",
      R"({"mesh": {"shape": "tube", "radius": 0.012, "length": 0.2, "edge_length": 0.004, "compartments": 2},
          "fold": {"pattern": "zfold", "links": 2, "fold_angles_deg": [40], "layer_gap": 0.0005}})"};
  for (const char* text : scenes) {
    const MeshScene sc = parse_mesh_scene(text, "s.json");
    const geometry::Mesh mesh = build_mesh(sc.mesh, sc.file);
    const std::vector<geometry::Vec3> folded = build_folded(mesh, sc.mesh, sc.fold, sc.file);
    const nlohmann::json j = mesh_report(mesh, folded);
    std::vector<double> x;
    geometry::Vec3 lo = folded.front(), hi = folded.front();
    for (const auto& p : folded) x.insert(x.end(), {p.x(), p.y(), p.z()}), lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double cap = 0.05 * (hi - lo).norm() + 1e-12;
    const double widest = geometry::closest_nonadjacent_pair(mesh, x.data(), cap).distance;
    BOOST_TEST_CONTEXT(text) {
      BOOST_TEST(std::isfinite(widest));
      BOOST_TEST(j.at("min_nonadjacent_distance").get<double>() == widest);
      BOOST_TEST(j.at("min_nonadjacent_search_radius").get<double>() <= cap);
      BOOST_TEST(j.at("min_nonadjacent_search_radius").get<double>() >= widest);
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
