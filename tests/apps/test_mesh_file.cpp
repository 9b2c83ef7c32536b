// mesh.shape "file": a mesh the solvers cannot use is bad input, named "FILE: mesh.file: ..."
// (findings of fuzz_msh, fuzz/regressions.txt), never an exception without the file or a crash.

#include "apps/mesh_builder.hpp"
#include "scene_errors.hpp"
#include "geometry/msh_io.hpp"

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <limits>

using namespace inflate_app;

namespace {

geometry::Mesh square() {  // two triangles of the unit square
  geometry::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

std::string build_error(const std::string& msh_text) {
  const auto dir = std::filesystem::temp_directory_path() / "inflate_test_mesh_file";
  std::filesystem::create_directories(dir);
  const auto path = dir / "m.msh";
  std::ofstream(path) << msh_text;
  MeshSpec spec;
  spec.shape = "file";
  spec.file = path.string();
  return scene_errors::message_of([&] { build_mesh(spec, "s.json"); });
}

}  // namespace

BOOST_AUTO_TEST_SUITE(mesh_file)

BOOST_AUTO_TEST_CASE(mesh_file_defects) {
  BOOST_TEST(mesh_file_defect(square()).empty());
  geometry::Mesh repeated = square();
  repeated.triangles[1] = {0, 2, 2};  // regression_degenerate_triangle.msh: "15 2 2 2 1 11 10 10"
  BOOST_TEST(mesh_file_defect(repeated) == "triangle 1 (nodes 0, 2, 2) is degenerate: no area");
  geometry::Mesh collinear = square();
  collinear.positions[3] = {2, 2, 0};  // on the diagonal 0-2
  BOOST_TEST(mesh_file_defect(collinear).find("triangle 1 ") == 0);
  geometry::Mesh orphan = square();
  orphan.positions.push_back({5, 5, 5});
  BOOST_TEST(mesh_file_defect(orphan) == "node 4 belongs to no triangle (it would have no mass)");
  geometry::Mesh nan = square();
  nan.positions[2].x() = std::numeric_limits<double>::quiet_NaN();
  BOOST_TEST(mesh_file_defect(nan) == "node 2 has a non-finite coordinate");
  geometry::Mesh huge = square();
  huge.positions[2] = {1e300, 1e300, 0};
  BOOST_TEST(!mesh_file_defect(huge).empty());
  geometry::Mesh none;
  BOOST_TEST(mesh_file_defect(none).find("holds no triangles") == 0);
}

BOOST_AUTO_TEST_CASE(bad_mesh_files_name_the_key) {
  // the fuzzer's first finding: a 2.2 file whose triangle repeats a node
  const std::string degenerate =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 1 1 0\n$EndNodes\n"
      "$Elements\n2\n1 2 2 1 1 1 2 3\n2 2 2 1 1 1 3 3\n$EndElements\n";
  const std::string e = build_error(degenerate);
  BOOST_TEST(e.find("s.json: mesh.file: \"") == 0);
  BOOST_TEST(e.find("triangle 1 (nodes 0, 2, 2) is degenerate") != std::string::npos);
  BOOST_TEST(build_error("not a mesh\n").find("s.json: mesh.file: ") == 0);
}

BOOST_AUTO_TEST_SUITE_END()
