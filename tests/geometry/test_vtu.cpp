// .vtu / .pvd output: structure, exact values, tensor layout, and (when Debian's meshio is
// installed) an independent reader.
#include "geometry/shapes.hpp"
#include "geometry/vtu_writer.hpp"
#include "geometry_test_utils.hpp"
#include "process/run.hpp"

#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

using geometry::Mesh;
using geometry::Vec3;
using geometry::VtuField;

namespace {

// Whitespace-separated content of the DataArray named `name`, and its attributes.
std::vector<std::string> data_array(const std::string& xml, const std::string& name,
                                    std::string* open_tag = nullptr) {
  const std::string key = "Name=\"" + name + "\"";
  const auto at = xml.find(key);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "DataArray " << name);
  const auto start = xml.rfind('<', at), end_open = xml.find('>', at);
  if (open_tag) *open_tag = xml.substr(start, end_open - start + 1);
  const auto close = xml.find("</DataArray>", end_open);
  std::istringstream in(xml.substr(end_open + 1, close - end_open - 1));
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::vector<double> as_doubles(const std::vector<std::string>& words) {
  std::vector<double> v;
  for (const auto& w : words) v.push_back(std::stod(w));
  return v;
}

bool have_python_module(const std::string& module) {
  process::Options quiet;
  quiet.stdout_path = quiet.stderr_path = "/dev/null";
  return process::run({INFLATE_PYTHON, "-c", "import " + module}, quiet) == 0;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_vtu)

BOOST_AUTO_TEST_CASE(vtu_structure_and_values) {
  geometry_test::TempDir dir("vtu");
  Mesh m = geometry::make_structured_rectangle(0.3, 0.1, 2, 1);  // 6 nodes, 4 triangles
  m.positions[4].z() = 1.0 / 3.0;                                // needs all 17 digits
  VtuField pressure{"pressure", 1, {}};
  VtuField displacement{"displacement", 3, {}};
  for (int i = 0; i < m.num_nodes(); ++i) {
    pressure.values.push_back(1e5 + 0.1 * i + 1e-9);
    for (int d = 0; d < 3; ++d) displacement.values.push_back(std::sqrt(2.0) * (i + d));
  }
  VtuField stress{"stress", 6, {}};  // xx yy zz xy yz xz
  VtuField id{"triangle id", 1, {}};
  for (int t = 0; t < m.num_triangles(); ++t) {
    for (int c = 0; c < 6; ++c) stress.values.push_back(10.0 * t + c + 1);
    id.values.push_back(t);
  }
  const std::string path = dir.file("out.vtu");
  geometry::write_vtu(path, m.positions, m.triangles, {pressure, displacement}, {stress, id});

  const std::string xml = geometry_test::read_text(path);
  BOOST_TEST(xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0) == 0u);
  BOOST_TEST(xml.find("<Piece NumberOfPoints=\"6\" NumberOfCells=\"4\">") != std::string::npos);
  BOOST_TEST(xml.find("</VTKFile>") != std::string::npos);
  BOOST_TEST(!std::filesystem::exists(path + ".tmp"));

  const auto points = as_doubles(data_array(xml, "Points"));
  BOOST_REQUIRE(points.size() == 18u);
  for (int i = 0; i < m.num_nodes(); ++i)
    for (int d = 0; d < 3; ++d) BOOST_TEST(points[3 * i + d] == m.positions[i][d]);  // exact
  BOOST_TEST((as_doubles(data_array(xml, "pressure")) == pressure.values));
  BOOST_TEST((as_doubles(data_array(xml, "displacement")) == displacement.values));

  std::string tag;
  const auto s = as_doubles(data_array(xml, "stress", &tag));
  BOOST_TEST(tag.find("NumberOfComponents=\"9\"") != std::string::npos);
  BOOST_REQUIRE(s.size() == 36u);
  for (int t = 0; t < 4; ++t) {  // row-major full tensor from xx yy zz xy yz xz
    const double* v = &stress.values[6 * t];
    const std::vector<double> expected{v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2]};
    BOOST_TEST((std::vector<double>(s.begin() + 9 * t, s.begin() + 9 * t + 9) == expected));
  }
  BOOST_TEST((as_doubles(data_array(xml, "triangle id")) == id.values));

  const auto conn = data_array(xml, "connectivity");
  BOOST_REQUIRE(conn.size() == 12u);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) BOOST_TEST(std::stoi(conn[3 * t + k]) == m.triangles[t][k]);
  BOOST_TEST((data_array(xml, "offsets") == std::vector<std::string>{"3", "6", "9", "12"}));
  BOOST_TEST((data_array(xml, "types") == std::vector<std::string>(4, "5")));  // VTK_TRIANGLE

  // independent reader: Debian's meshio in the system interpreter
  if (have_python_module("meshio")) {
    const std::string script = dir.file("check.py");
    std::ofstream(script) << "import sys, meshio, numpy as np\n"
                             "m = meshio.read(sys.argv[1])\n"
                             "assert m.points.shape == (6, 3), m.points.shape\n"
                             "assert abs(m.points[4, 2] - 1.0/3.0) == 0.0\n"
                             "c = m.cells_dict['triangle']\n"
                             "assert c.shape == (4, 3)\n"
                             "assert list(c[1]) == [0, 4, 3], list(c[1])\n"
                             "p = np.asarray(m.point_data['pressure']).reshape(-1)\n"
                             "assert p.shape == (6,) and p[2] == 1e5 + 0.2 + 1e-9, p\n"
                             "assert m.point_data['displacement'].shape == (6, 3)\n"
                             "s = m.cell_data['stress'][0]\n"
                             "assert s.shape == (4, 9), s.shape\n"
                             "assert s[0, 1] == 4.0 and s[0, 4] == 2.0 and s[0, 8] == 3.0\n"
                             "print('meshio ok')\n";
    BOOST_TEST(process::run({INFLATE_PYTHON, script, path}) == 0, "meshio could not read " << path);
  } else {
    BOOST_TEST_MESSAGE("meshio not available in " << INFLATE_PYTHON << ": independent check skipped");
  }
}

// Line cells (cable segments) after the triangles: VTK_LINE = 3, offsets continuing the
// triangles', cell fields over both; a line to a missing node or a field sized for the triangles
// alone is refused.
BOOST_AUTO_TEST_CASE(vtu_line_cells) {
  geometry_test::TempDir dir("vtu_lines");
  Mesh m = geometry::make_structured_rectangle(0.3, 0.1, 2, 1);  // 6 nodes, 4 triangles
  m.positions.push_back({0.15, 0.05, -0.2});                     // node 6: on no triangle
  const std::vector<std::array<int, 2>> lines = {{4, 6}, {6, 0}};
  const VtuField tension{"cable_tension", 1, {0, 0, 0, 0, 2.5, 3.5}};
  const std::string path = dir.file("lines.vtu");
  geometry::write_vtu(path, m.positions, m.triangles, lines, {}, {tension});
  const std::string xml = geometry_test::read_text(path);
  BOOST_TEST(xml.find("<Piece NumberOfPoints=\"7\" NumberOfCells=\"6\">") != std::string::npos);
  BOOST_TEST((data_array(xml, "offsets") == std::vector<std::string>{"3", "6", "9", "12", "14", "16"}));
  BOOST_TEST((data_array(xml, "types") == std::vector<std::string>{"5", "5", "5", "5", "3", "3"}));
  const auto conn = data_array(xml, "connectivity");
  BOOST_REQUIRE(conn.size() == 16u);
  BOOST_TEST((std::vector<std::string>(conn.begin() + 12, conn.end()) == std::vector<std::string>{"4", "6", "6", "0"}));
  BOOST_TEST((as_doubles(data_array(xml, "cable_tension")) == tension.values));
  BOOST_CHECK_THROW(geometry::write_vtu(dir.file("b.vtu"), m.positions, m.triangles, {{0, 7}}, {}, {}), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::write_vtu(dir.file("c.vtu"), m.positions, m.triangles, lines, {}, {{"short", 1, {0, 0, 0, 0}}}),
                    std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(vtu_errors) {
  geometry_test::TempDir dir("vtu_errors");
  const Mesh m = geometry::make_structured_rectangle(1.0, 1.0, 1, 1);
  BOOST_CHECK_EXCEPTION(
      geometry::write_vtu(dir.file("a.vtu"), m.positions, m.triangles, {{"short", 1, {1.0}}}, {}),
      std::invalid_argument,
      [](const std::invalid_argument& e) { return std::string(e.what()).find("short") != std::string::npos; });
  BOOST_CHECK_THROW(geometry::write_vtu(dir.file("a.vtu"), m.positions, {{0, 1, 7}}, {}, {}),
                    std::invalid_argument);
  BOOST_CHECK_EXCEPTION(
      geometry::write_vtu(dir.file("no/dir/a.vtu"), m.positions, m.triangles, {}, {}),
      std::runtime_error,
      [](const std::runtime_error& e) { return std::string(e.what()).find("no/dir") != std::string::npos; });
}

BOOST_AUTO_TEST_CASE(pvd_series) {
  geometry_test::TempDir dir("pvd");
  geometry::PvdSeries series(dir.file("run.pvd"));
  series.add(0.0, "step_0000.vtu");
  series.write();  // readable after every step
  series.add(0.1, "step_0001.vtu");
  series.add(1.0 / 3.0, "a&b.vtu");
  series.write();
  const std::string xml = geometry_test::read_text(dir.file("run.pvd"));
  BOOST_TEST(xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0) == 0u);
  const std::regex dataset("<DataSet timestep=\"([^\"]*)\"[^>]*file=\"([^\"]*)\"/>");
  std::vector<std::pair<double, std::string>> found;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), dataset); it != std::sregex_iterator(); ++it)
    found.emplace_back(std::stod((*it)[1]), (*it)[2]);
  BOOST_REQUIRE(found.size() == 3u);
  BOOST_TEST(found[1].first == 0.1);
  BOOST_TEST(found[2].first == 1.0 / 3.0);
  BOOST_TEST(found[2].second == "a&amp;b.vtu");
  // well-formed XML for an independent parser
  if (have_python_module("xml.etree.ElementTree")) {
    BOOST_TEST(process::run({INFLATE_PYTHON, "-c",
                             "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot();"
                             " d = r.find(\"Collection\").findall(\"DataSet\");"
                             " assert len(d) == 3 and d[2].get(\"file\") == \"a&b.vtu\"",
                             dir.file("run.pvd")}) == 0);
  }
}

BOOST_AUTO_TEST_SUITE_END()
