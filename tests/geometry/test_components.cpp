// Antenna components (geometry/components.hpp): multi-chamber tubes, torus, lenticular reflector.
// Topology and groups, closed and outward compartments, exact counts of the paper's structured
// meshes, and second-order convergence of the compartment volumes with the edge length.
#include "geometry/components.hpp"
#include "geometry_test_utils.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using geometry::Compartment;
using geometry::Mesh;
using geometry::Vec3;

namespace {

bool names(const std::exception& e, const std::string& word) {
  return std::string(e.what()).find(word) != std::string::npos;
}

// The signed triangles of a compartment form a closed, consistently oriented surface.
bool compartment_closed(const Mesh& mesh, const Compartment& c, std::string* why) {
  Mesh surface;
  surface.positions = mesh.positions;
  surface.triangles = geometry::oriented_triangles(mesh, c);
  return geometry_test::is_closed_and_consistent(surface, why);
}

// Every compartment closed, outward (volume > 0), signs +-1, triangles sorted unique.
void check_compartments(const Mesh& mesh, std::size_t expected) {
  BOOST_TEST(mesh.compartments.size() == expected);
  for (std::size_t k = 0; k < expected; ++k) {
    const std::string name = "c" + std::to_string(k);
    BOOST_TEST_CONTEXT(name) {
      BOOST_REQUIRE(mesh.compartments.count(name) == 1);
      const Compartment& c = mesh.compartments.at(name);
      BOOST_TEST(c.triangles.size() == c.sign.size());
      BOOST_TEST(geometry_test::is_sorted_unique(c.triangles));
      std::string why;
      BOOST_TEST(compartment_closed(mesh, c, &why), why);
      BOOST_TEST(geometry::compartment_volume(mesh, c, mesh.positions) > 0.0);
      // the surface is closed: its volume does not depend on the origin
      std::vector<Vec3> shifted = mesh.positions;
      for (auto& p : shifted) p += Vec3(0.3, -1.7, 2.9);
      const double v = geometry::compartment_volume(mesh, c, mesh.positions);
      BOOST_TEST(std::abs(geometry::compartment_volume(mesh, c, shifted) - v) < 1e-10 * v);
    }
  }
}

// Volume of the triangles of the given groups with their mesh orientation [m^3].
double group_volume(const Mesh& mesh, const std::vector<std::string>& groups) {
  Compartment c;
  for (const auto& g : groups)
    for (int t : mesh.element_groups.at(g)) {
      c.triangles.push_back(t);
      c.sign.push_back(1);
    }
  return geometry::compartment_volume(mesh, c, mesh.positions);
}

// Relative errors at successive refinements; ratios e_i / e_{i+1} must lie in [lo, hi].
void check_second_order(const std::string& what, const std::vector<double>& values, double exact,
                        double lo = 3.0, double hi = 5.5) {
  std::vector<double> err;
  for (double v : values) err.push_back(std::abs(v - exact) / exact);
  for (std::size_t i = 0; i < err.size(); ++i) BOOST_TEST_MESSAGE(what << ": relative error " << err[i]);
  for (std::size_t i = 0; i + 1 < err.size(); ++i) {
    const double ratio = err[i] / err[i + 1];
    BOOST_TEST_MESSAGE(what << ": error ratio " << i << " -> " << i + 1 << " : " << ratio);
    BOOST_TEST(ratio > lo, what << " ratio " << ratio);
    BOOST_TEST(ratio < hi, what << " ratio " << ratio);
  }
}

Vec3 tri_normal(const Mesh& m, int t) { return geometry_test::normal(m, t); }

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_components)

// ------------------------------------------------------------------------------------ tube
BOOST_AUTO_TEST_CASE(tube_structure_and_compartments) {
  const double r = 0.06, L = 0.8, h = 0.02;
  for (bool structured : {true, false})
    for (int n : {1, 4}) {
      BOOST_TEST_CONTEXT("structured=" << structured << " compartments=" << n) {
        const Mesh m = geometry::make_tube(r, L, h, n, structured);
        BOOST_TEST_MESSAGE("tube n=" << n << " structured=" << structured << ": " << m.num_nodes()
                                     << " nodes, " << m.num_triangles() << " triangles");
        BOOST_TEST(geometry_test::all_nodes_used(m));
        check_compartments(m, n);
        // groups partition the triangles
        std::vector<std::string> parts{"cap_start", "cap_end"};
        for (int k = 0; k < n; ++k) parts.push_back("wall_" + std::to_string(k));
        for (int k = 0; k + 1 < n; ++k) parts.push_back("bulkhead_" + std::to_string(k));
        std::vector<int> seen(m.num_triangles(), 0);
        std::size_t wall_count = 0;
        for (const auto& g : parts) {
          BOOST_REQUIRE(m.element_groups.count(g) == 1);
          BOOST_TEST(!m.element_groups.at(g).empty(), g);
          BOOST_TEST(geometry_test::is_sorted_unique(m.element_groups.at(g)));
          for (int t : m.element_groups.at(g)) ++seen[t];
          if (g.rfind("wall_", 0) == 0) wall_count += m.element_groups.at(g).size();
        }
        BOOST_TEST(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
        BOOST_TEST(m.element_groups.at("wall").size() == wall_count);
        BOOST_TEST(m.element_groups.size() == parts.size() + 1);

        // orientation of the mesh triangles: walls radial outward, caps -z / +z, bulkheads +z
        for (int t : m.element_groups.at("wall")) {
          const Vec3 c = geometry_test::centroid(m, t);
          BOOST_TEST(tri_normal(m, t).dot(Vec3(c.x(), c.y(), 0.0)) > 0.0);
        }
        for (int t : m.element_groups.at("cap_start")) BOOST_TEST(tri_normal(m, t).z() < 0.0);
        for (int t : m.element_groups.at("cap_end")) BOOST_TEST(tri_normal(m, t).z() > 0.0);
        for (int k = 0; k + 1 < n; ++k) {
          const auto& b = m.element_groups.at("bulkhead_" + std::to_string(k));
          const double zk = L * (k + 1) / n;
          for (int t : b) {
            BOOST_TEST(tri_normal(m, t).z() > 0.0);
            for (int v : m.triangles[t]) BOOST_TEST(std::abs(m.positions[v].z() - zk) < 1e-12);
          }
          // bulkhead triangles: +1 in c_k, -1 in c_{k+1}
          const auto& ck = m.compartments.at("c" + std::to_string(k));
          const auto& cn = m.compartments.at("c" + std::to_string(k + 1));
          std::map<int, int> sk, sn;
          for (std::size_t i = 0; i < ck.triangles.size(); ++i) sk[ck.triangles[i]] = ck.sign[i];
          for (std::size_t i = 0; i < cn.triangles.size(); ++i) sn[cn.triangles[i]] = cn.sign[i];
          for (int t : b) {
            BOOST_TEST(sk.at(t) == 1);
            BOOST_TEST(sn.at(t) == -1);
          }
        }
        // walls and caps: in one compartment, sign +1; bulkheads: in two
        std::map<int, int> uses;
        std::set<int> bulkhead_triangles;
        for (int k = 0; k + 1 < n; ++k)
          for (int t : m.element_groups.at("bulkhead_" + std::to_string(k))) bulkhead_triangles.insert(t);
        for (const auto& [name, c] : m.compartments)
          for (std::size_t i = 0; i < c.triangles.size(); ++i) {
            ++uses[c.triangles[i]];
            if (!bulkhead_triangles.count(c.triangles[i])) BOOST_TEST(c.sign[i] == 1);
          }
        for (int t = 0; t < m.num_triangles(); ++t)
          BOOST_TEST(uses[t] == (bulkhead_triangles.count(t) ? 2 : 1));
        int non_manifold_edges = 0;
        {
          std::map<std::pair<int, int>, int> count;
          for (const auto& tri : m.triangles)
            for (int k = 0; k < 3; ++k) {
              int a = tri[k], b = tri[(k + 1) % 3];
              if (a > b) std::swap(a, b);
              ++count[{a, b}];
            }
          for (const auto& [e, c] : count) {
            BOOST_TEST((c == 2 || c == 3));
            non_manifold_edges += (c == 3);
          }
        }
        // rims: exactly the nodes on the two end circles; the end centre
        for (const char* g : {"start_rim", "end_rim"}) {
          const auto& rim = geometry::node_group(m, g);
          BOOST_TEST(geometry_test::is_sorted_unique(rim));
          const double z = std::string(g) == "start_rim" ? 0.0 : L;
          int on_circle = 0;
          for (int v = 0; v < m.num_nodes(); ++v) {
            const Vec3& p = m.positions[v];
            on_circle += std::abs(p.z() - z) < 1e-12 && std::abs(std::hypot(p.x(), p.y()) - r) < 1e-12 * r;
          }
          BOOST_TEST(static_cast<int>(rim.size()) == on_circle);
          for (int v : rim) {
            BOOST_TEST(std::abs(m.positions[v].z() - z) < 1e-12);
            BOOST_TEST(std::abs(std::hypot(m.positions[v].x(), m.positions[v].y()) - r) < 1e-12 * r);
          }
          if (n > 1) {
            BOOST_TEST(non_manifold_edges == static_cast<int>(rim.size()) * (n - 1));
          }
        }
        const auto& c = geometry::node_group(m, "end_centre");
        BOOST_REQUIRE(c.size() == 1u);
        BOOST_TEST((m.positions[c[0]] - Vec3(0, 0, L)).norm() < 1e-15);

        // compartment volumes sum to the volume of the outer surface
        std::vector<std::string> outer{"wall", "cap_start", "cap_end"};
        const double v_outer = group_volume(m, outer);
        double sum = 0.0;
        for (const auto& [name, comp] : m.compartments)
          sum += geometry::compartment_volume(m, comp, m.positions);
        BOOST_TEST(std::abs(sum - v_outer) <= 1e-12 * v_outer);
        BOOST_TEST(std::abs(v_outer - M_PI * r * r * L) < 0.02 * M_PI * r * r * L);
        // the const double* overload agrees
        const auto& c0 = m.compartments.at("c0");
        BOOST_TEST(geometry::compartment_volume(m, c0, m.positions[0].data()) ==
                   geometry::compartment_volume(m, c0, m.positions));
      }
    }
}

BOOST_AUTO_TEST_CASE(tube_compartment_volume_converges_second_order) {
  const double r = 0.06, L = 0.6;
  const int n = 3;
  for (bool structured : {true, false}) {
    std::vector<std::vector<double>> v(n);
    for (double h : {0.02, 0.01, 0.005}) {
      const Mesh m = geometry::make_tube(r, L, h, n, structured);
      for (int k = 0; k < n; ++k)
        v[k].push_back(geometry::compartment_volume(m, m.compartments.at("c" + std::to_string(k)),
                                                    m.positions));
    }
    for (int k = 0; k < n; ++k)
      check_second_order(std::string("tube c") + std::to_string(k) +
                             (structured ? " structured" : " unstructured"),
                         v[k], M_PI * r * r * L / n);
  }
}

BOOST_AUTO_TEST_CASE(tube_rejects_bad_arguments) {
  auto throws = [](std::function<void()> f, const std::string& word) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      BOOST_TEST(names(e, word), e.what());
      return;
    }
    BOOST_ERROR("no std::invalid_argument mentioning " << word);
  };
  throws([] { geometry::make_tube(0.06, 1.0, 0.01, 0); }, "compartments");
  throws([] { geometry::make_tube(0.06, 1.0, 0.01, 51); }, "more compartments than the mesh can hold");
  throws([] { geometry::make_tube(-0.06, 1.0, 0.01, 1); }, "radius");
  throws([] { geometry::make_tube(0.06, 1.0, 0.1, 1); }, "edge_length");
  throws([] { geometry::make_open_tube_structured(0.06, 1.0, 1, 6); }, "rings");
  throws([] { geometry::make_open_tube_structured(0.06, 1.0, 5, 2); }, "sectors");
  throws([] { geometry::make_torus(1.0, 1.0, 0.1); }, "minor_radius");
  throws([] { geometry::make_torus(1.0, 0.3, 0.1, -1); }, "compartments");
  throws([] { geometry::make_torus_structured(1.0, 0.3, 2, 6); }, "n_major");
  throws([] { geometry::make_reflector(6.0, -7.5, 7.5, 0.5); }, "focal_length");
  throws([] { geometry::make_reflector(6.0, 7.5, 0.0, 0.5); }, "canopy_focal_length");
  throws([] { geometry::make_reflector_structured(6.0, 7.5, 7.5, 0, 24); }, "rings");
  // the paper's edge case: exactly two edge lengths per compartment is accepted
  BOOST_CHECK_NO_THROW(geometry::make_tube(0.06, 0.32, 0.04, 4));
}

BOOST_AUTO_TEST_CASE(open_tube_structured_paper_counts) {
  const double r = 0.06, L = 8.0498;
  const Mesh m = geometry::make_open_tube_structured(r, L, 5, 6);
  BOOST_TEST(m.num_nodes() == 30);
  BOOST_TEST(m.num_triangles() == 48);
  BOOST_TEST(geometry_test::euler_characteristic(m) == 0);  // open cylinder
  BOOST_TEST(m.element_groups.at("wall").size() == 48u);
  BOOST_TEST(geometry::node_group(m, "start_rim") == std::vector<int>({0, 1, 2, 3, 4, 5}));
  BOOST_TEST(geometry::node_group(m, "end_rim") == std::vector<int>({24, 25, 26, 27, 28, 29}));
  BOOST_TEST(m.boundary_curves.at("start_rim").size() == 6u);
  BOOST_TEST(m.boundary_curves.at("end_rim").size() == 6u);
  BOOST_TEST(geometry::boundary_edges(m).size() == 12u);
  for (int v : geometry::node_group(m, "end_rim")) BOOST_TEST(m.positions[v].z() == L);
  for (int t = 0; t < m.num_triangles(); ++t) {
    const Vec3 c = geometry_test::centroid(m, t);
    BOOST_TEST(tri_normal(m, t).dot(Vec3(c.x(), c.y(), 0.0)) > 0.0);
  }
  // lateral area of the hexagonal prism
  const double side = 2.0 * r * std::sin(M_PI / 6);
  BOOST_TEST(std::abs(geometry::total_area(m) - 6 * side * L) < 1e-12 * 6 * side * L);
  // odd sectors still give a consistent grid
  const Mesh odd = geometry::make_open_tube_structured(r, 1.0, 3, 7);
  BOOST_TEST(odd.num_triangles() == 2 * 2 * 7);
  BOOST_TEST(geometry::chain_edges(geometry::boundary_edges(odd)).size() == 14u);
}

// ------------------------------------------------------------------------------------ torus
BOOST_AUTO_TEST_CASE(torus_structured_paper_counts_and_convergence) {
  const double R = 1.8, r = 0.3;
  const Mesh m = geometry::make_torus_structured(R, r, geometry::paper_torus_n_major,
                                                 geometry::paper_torus_n_minor);
  BOOST_TEST(m.num_nodes() == 144);
  BOOST_TEST(m.num_triangles() == 288);
  BOOST_TEST(geometry_test::euler_characteristic(m) == 0);
  std::string why;
  BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
  check_compartments(m, 1);
  for (int s : m.compartments.at("c0").sign) BOOST_TEST(s == 1);
  BOOST_TEST(geometry::enclosed_volume(m) > 0.0);
  for (const auto& p : m.positions)
    BOOST_TEST(std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r) < 1e-14);
  const double exact = 2 * M_PI * M_PI * R * r * r;
  std::vector<double> v;
  for (int f : {1, 2, 4, 8}) v.push_back(geometry::enclosed_volume(geometry::make_torus_structured(R, r, 24 * f, 6 * f)));
  check_second_order("structured torus volume", v, exact, 3.5, 4.5);
}

BOOST_AUTO_TEST_CASE(torus_gmsh_compartments_and_convergence) {
  const double R = 1.8, r = 0.3;
  const double exact = 2 * M_PI * M_PI * R * r * r;
  for (int n : {0, 1, 2, 3, 5}) {
    BOOST_TEST_CONTEXT("compartments=" << n) {
      const Mesh m = geometry::make_torus(R, r, 0.1, n);
      BOOST_TEST_MESSAGE("torus n=" << n << ": " << m.num_nodes() << " nodes, " << m.num_triangles()
                                    << " triangles");
      const int nc = std::max(1, n);
      check_compartments(m, nc);
      BOOST_TEST(geometry_test::all_nodes_used(m));
      double sum = 0.0;
      for (const auto& [name, c] : m.compartments) sum += geometry::compartment_volume(m, c, m.positions);
      const double outer = group_volume(m, {"wall"});
      BOOST_TEST(std::abs(sum - outer) <= 1e-12 * outer);
      BOOST_TEST(std::abs(outer - exact) < 0.02 * exact);
      for (int t : m.element_groups.at("wall")) {  // wall nodes on the torus, normals outward
        const Vec3 c = geometry_test::centroid(m, t);
        const double rho = std::hypot(c.x(), c.y());
        const Vec3 axis(R * c.x() / rho, R * c.y() / rho, 0.0);
        BOOST_TEST(tri_normal(m, t).dot(c - axis) > 0.0);
        for (int v : m.triangles[t]) {
          const Vec3& p = m.positions[v];
          BOOST_TEST(std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r) < 1e-12);
        }
      }
      if (nc == 1) {
        std::string why;
        BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
        BOOST_TEST(m.element_groups.size() == 1u);
        BOOST_TEST(geometry_test::euler_characteristic(m) == 0);
      } else {
        BOOST_TEST(m.element_groups.size() == 1u + 2u * nc);
        for (int k = 0; k < nc; ++k) {
          // bulkhead_k in the plane phi_{k+1}, normal along +e_phi; volume of c_k ~ exact / n
          const double phi = 2 * M_PI * (k + 1) / nc;
          const Vec3 e_phi(-std::sin(phi), std::cos(phi), 0.0);
          for (int t : m.element_groups.at("bulkhead_" + std::to_string(k))) {
            BOOST_TEST(tri_normal(m, t).normalized().dot(e_phi) > 1.0 - 1e-9);
            for (int v : m.triangles[t]) BOOST_TEST(std::abs(m.positions[v].dot(e_phi)) < 1e-12);
          }
          const double vk = geometry::compartment_volume(m, m.compartments.at("c" + std::to_string(k)), m.positions);
          BOOST_TEST(std::abs(vk - exact / nc) < 0.02 * exact / nc);
        }
      }
    }
  }
  std::vector<double> v, v3;
  for (double h : {0.1, 0.05, 0.025}) {
    v.push_back(geometry::enclosed_volume(geometry::make_torus(R, r, h, 1)));
    const Mesh m3 = geometry::make_torus(R, r, h, 3);
    v3.push_back(geometry::compartment_volume(m3, m3.compartments.at("c1"), m3.positions));
  }
  check_second_order("gmsh torus volume", v, exact);
  check_second_order("gmsh torus c1 of 3", v3, exact / 3);
}

// -------------------------------------------------------------------------------- reflector
BOOST_AUTO_TEST_CASE(reflector_structured_paper_counts_and_convergence) {
  const double D = 6.0, f = 7.5, fc = 7.5;
  const double h = D * D / (16 * f), hc = D * D / (16 * fc), a = D / 2;
  const Mesh m = geometry::make_reflector_structured(D, f, fc, geometry::paper_reflector_rings,
                                                     geometry::paper_reflector_sectors);
  BOOST_TEST(m.num_nodes() == 362);
  BOOST_TEST(m.num_triangles() == 720);
  BOOST_TEST(geometry_test::euler_characteristic(m) == 2);
  std::string why;
  BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
  check_compartments(m, 1);
  for (int s : m.compartments.at("c0").sign) BOOST_TEST(s == 1);
  BOOST_TEST(m.element_groups.at("reflector").size() == 360u);
  BOOST_TEST(m.element_groups.at("canopy").size() == 360u);
  BOOST_TEST(geometry::node_group(m, "rim").size() == 24u);
  for (int v : geometry::node_group(m, "rim")) {
    BOOST_TEST(m.positions[v].z() == h);
    BOOST_TEST(std::abs(std::hypot(m.positions[v].x(), m.positions[v].y()) - a) < 1e-14);
  }
  BOOST_TEST(m.positions[geometry::node_group(m, "reflector_centre")[0]].norm() == 0.0);
  BOOST_TEST(m.positions[geometry::node_group(m, "canopy_centre")[0]].z() == h + hc);
  for (int t : m.element_groups.at("reflector")) {
    BOOST_TEST(tri_normal(m, t).z() < 0.0);
    for (int v : m.triangles[t]) {
      const Vec3& p = m.positions[v];
      BOOST_TEST(std::abs(p.z() - (p.x() * p.x() + p.y() * p.y()) / (4 * f)) < 1e-14);
    }
  }
  for (int t : m.element_groups.at("canopy")) BOOST_TEST(tri_normal(m, t).z() > 0.0);
  const double exact = geometry::reflector_lens_volume(D, f, fc);
  BOOST_TEST(std::abs(exact - M_PI * a * a * (h + hc) / 2) < 1e-15 * exact);
  std::vector<double> v;
  for (int s : {1, 2, 4, 8}) v.push_back(geometry::enclosed_volume(geometry::make_reflector_structured(D, f, fc, 8 * s, 24 * s)));
  check_second_order("structured reflector volume", v, exact, 3.5, 4.5);
  // flat canopy
  const Mesh flat = geometry::make_reflector_structured(D, f, INFINITY, 8, 24);
  for (int t : flat.element_groups.at("canopy"))
    for (int v : flat.triangles[t]) BOOST_TEST(flat.positions[v].z() == h);
  BOOST_TEST(std::abs(geometry::reflector_lens_volume(D, f, INFINITY) - M_PI * a * a * h / 2) < 1e-14);
}

BOOST_AUTO_TEST_CASE(reflector_gmsh_closed_and_converges) {
  const double D = 6.0, f = 7.5, fc = 10.0;
  const double h = D * D / (16 * f), hc = D * D / (16 * fc), a = D / 2;
  const double exact = geometry::reflector_lens_volume(D, f, fc);
  std::vector<double> v;
  for (double e : {0.4, 0.2, 0.1}) {
    const Mesh m = geometry::make_reflector(D, f, fc, e);
    BOOST_TEST_MESSAGE("reflector h=" << e << ": " << m.num_nodes() << " nodes, " << m.num_triangles()
                                      << " triangles");
    std::string why;
    BOOST_TEST(geometry_test::is_closed_and_consistent(m, &why), why);
    BOOST_TEST(geometry_test::euler_characteristic(m) == 2);
    check_compartments(m, 1);
    for (int s : m.compartments.at("c0").sign) BOOST_TEST(s == 1);
    BOOST_TEST(m.element_groups.at("reflector").size() == m.element_groups.at("canopy").size());
    for (int t : m.element_groups.at("reflector")) BOOST_TEST(tri_normal(m, t).z() < 0.0);
    for (int t : m.element_groups.at("canopy")) {
      BOOST_TEST(tri_normal(m, t).z() > 0.0);
      for (int n : m.triangles[t]) {
        const Vec3& p = m.positions[n];
        const double rho2 = p.x() * p.x() + p.y() * p.y();
        BOOST_TEST(std::abs(p.z() - (h + hc * (1 - rho2 / (a * a)))) < 1e-12);
      }
    }
    for (int n : geometry::node_group(m, "rim")) {
      BOOST_TEST(m.positions[n].z() == h);
      BOOST_TEST(std::abs(std::hypot(m.positions[n].x(), m.positions[n].y()) - a) < 1e-14);
    }
    BOOST_TEST(m.positions[geometry::node_group(m, "canopy_centre")[0]].z() == h + hc);
    v.push_back(geometry::enclosed_volume(m));
  }
  check_second_order("gmsh reflector volume", v, exact);
}

// ---------------------------------------------------------------------------- whole antenna
BOOST_AUTO_TEST_CASE(paper_antenna_counts) {
  const Mesh torus = geometry::make_torus_structured(1.8, 0.3, geometry::paper_torus_n_major,
                                                     geometry::paper_torus_n_minor);
  const Mesh reflector = geometry::make_reflector_structured(6.0, 7.5, 7.5, geometry::paper_reflector_rings,
                                                             geometry::paper_reflector_sectors);
  const Mesh tube = geometry::make_open_tube_structured(0.06, 8.0498, 5, 6);
  BOOST_TEST(torus.num_nodes() == 144);
  BOOST_TEST(torus.num_triangles() == 288);
  BOOST_TEST(reflector.num_nodes() == 362);
  BOOST_TEST(reflector.num_triangles() == 720);
  BOOST_TEST(tube.num_nodes() == 30);
  BOOST_TEST(tube.num_triangles() == 48);
  // the paper's whole model: torus + reflector + three tubes
  BOOST_TEST(torus.num_nodes() + reflector.num_nodes() + 3 * tube.num_nodes() == 596);
  BOOST_TEST(torus.num_triangles() + reflector.num_triangles() + 3 * tube.num_triangles() == 1152);
}

// ---------------------------------------------------------------------------- lidded tube
// Counts, lids on the compartment boundaries, every compartment closed: its volume is the prism
// over the rings' regular polygon, and the sum is the whole tube's.
BOOST_AUTO_TEST_CASE(lidded_tube_compartments_are_closed_by_lids) {
  const double r = 0.012, L = 0.3, h = 0.005;
  const int n = 3;
  const Mesh m = geometry::make_lidded_tube(r, L, h, n);
  const int sectors = static_cast<int>(m.node_groups.at("start_rim").size());
  BOOST_TEST(sectors % 4 == 0);
  BOOST_TEST(sectors >= 2 * M_PI * r / h);
  const int rings = m.num_nodes() / sectors;
  BOOST_TEST(m.num_nodes() == rings * sectors);
  BOOST_TEST(m.num_triangles() == 2 * (rings - 1) * sectors);
  BOOST_TEST((rings - 1) % n == 0);
  BOOST_TEST(m.lids.size() == std::size_t(n + 1));
  BOOST_TEST(m.compartments.size() == std::size_t(n));
  const double polygon = 0.5 * sectors * r * r * std::sin(2 * M_PI / sectors);
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const auto& c = m.compartments.at("c" + std::to_string(k));
    const double v = geometry::compartment_volume(m, c, m.positions);
    BOOST_TEST(v == polygon * L / n, boost::test_tools::tolerance(1e-12));
    // translation invariance = closed surface
    std::vector<geometry::Vec3> shifted = m.positions;
    for (auto& p : shifted) p += geometry::Vec3(0.3, -0.2, 0.7);
    BOOST_TEST(std::abs(geometry::compartment_volume(m, c, shifted) - v) < 1e-10 * v);
    sum += v;
  }
  BOOST_TEST(sum == polygon * L, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(m.lids[geometry::lid_index(m, "bulkhead_0")].ring.front() == (rings - 1) / n * sectors);
  BOOST_CHECK_THROW(geometry::lid_index(m, "nope"), std::invalid_argument);
}

BOOST_AUTO_TEST_SUITE_END()
