// IAE-like antenna assembly (geometry/antenna.hpp): paper counts, groups, cable pairs, torus radius
// derived from the reported diameters, and the stowed positions (same size, apex rings fixed,
// inside the paper's stowage cylinder). The exact intersection / distance checks of the stowed
// state are the verification case fold_no_intersection.
#include "geometry/antenna.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <set>
#include <stdexcept>

BOOST_AUTO_TEST_CASE(antenna_paper_counts_and_groups) {
  const geometry::Antenna a = geometry::make_antenna();
  BOOST_TEST(a.mesh.num_nodes() == 596);
  BOOST_TEST(a.mesh.num_triangles() == 1152);
  const auto& g = a.mesh.element_groups;
  BOOST_TEST(g.at("reflector").size() == 360u);
  BOOST_TEST(g.at("canopy").size() == 360u);
  BOOST_TEST(g.at("torus").size() == 288u);
  for (int k = 0; k < 3; ++k) BOOST_TEST(g.at("strut_" + std::to_string(k)).size() == 48u);
  // the component groups partition the triangles
  std::set<int> all;
  for (const char* name : {"reflector", "canopy", "torus", "strut_0", "strut_1", "strut_2"})
    all.insert(g.at(name).begin(), g.at(name).end());
  BOOST_TEST(all.size() == 1152u);
  // component node counts
  BOOST_TEST(a.components.at("lens").node_end - a.components.at("lens").node_begin == 362);
  BOOST_TEST(a.components.at("torus").node_end - a.components.at("torus").node_begin == 144);
  for (int k = 0; k < 3; ++k) {
    const auto& c = a.components.at("strut_" + std::to_string(k));
    BOOST_TEST(c.node_end - c.node_begin == 30);
  }
  BOOST_TEST(a.mesh.node_groups.at("apex").size() == 18u);
  BOOST_TEST(a.mesh.compartments.count("lens") == 1u);
  BOOST_TEST(a.mesh.compartments.count("torus") == 1u);
  // closed compartments: the lens and torus volumes are positive and close to the exact ones
  const double vl = geometry::compartment_volume(a.mesh, a.mesh.compartments.at("lens"), a.mesh.positions);
  const double vt = geometry::compartment_volume(a.mesh, a.mesh.compartments.at("torus"), a.mesh.positions);
  const double R = a.params.torus_axis_radius, r = a.params.torus_minor_radius;
  BOOST_TEST(vl > 0.0);
  BOOST_TEST(vt / (2 * M_PI * M_PI * R * r * r) > 0.75);  // 24 x 6 polygons: ~17 % deficit
  BOOST_TEST(vt / (2 * M_PI * M_PI * R * r * r) < 1.0);
}

BOOST_AUTO_TEST_CASE(antenna_torus_radius_from_reported_diameters) {
  BOOST_TEST(geometry::torus_axis_radius_from_diameters(7.3252, 7.0855) == 3.602675,
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(geometry::torus_minor_radius_from_diameters(7.3252, 7.0855) == 0.059925,
             boost::test_tools::tolerance(1e-9));
  const geometry::AntennaParams p;
  BOOST_TEST(p.torus_axis_radius == 3.602675, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(p.printed_torus_axis_radius == 1.8);
  // the printed 1.8 m cannot hold the 6 m aperture
  geometry::AntennaParams bad;
  bad.torus_axis_radius = bad.printed_torus_axis_radius;
  BOOST_CHECK_THROW(geometry::make_antenna(bad), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(antenna_cables_and_struts) {
  const geometry::Antenna a = geometry::make_antenna();
  BOOST_TEST(a.cable_pairs.size() == 24u);
  std::set<int> rim(a.mesh.node_groups.at("reflector_rim").begin(), a.mesh.node_groups.at("reflector_rim").end());
  std::set<int> tor;
  for (const auto& c : a.cable_pairs) {
    BOOST_TEST(rim.count(c[0]) == 1u);
    tor.insert(c[1]);
    const auto& x = a.mesh.positions;
    // horizontal, radial cable from the rim (rho = 3 m) to the inner torus node (rho = R - r)
    BOOST_TEST(std::abs(x[c[0]].z() - x[c[1]].z()) < 1e-12);
    BOOST_TEST((x[c[1]] - x[c[0]]).norm() ==
                   a.params.torus_axis_radius - a.params.torus_minor_radius - 0.5 * a.params.aperture_diameter,
               boost::test_tools::tolerance(1e-9));
  }
  BOOST_TEST(tor.size() == 24u);
  for (int k = 0; k < 3; ++k) {
    BOOST_TEST((a.strut_end[k] - a.strut_start[k]).norm() == a.params.strut_length, boost::test_tools::tolerance(1e-12));
    // the strut axis points at the torus axis circle
    const geometry::Vec3 e = a.strut_end[k];
    const double d = std::hypot(std::hypot(e.x(), e.y()) - a.params.torus_axis_radius, e.z() - a.rim_height);
    BOOST_TEST(d == a.params.torus_minor_radius + a.params.strut_torus_gap, boost::test_tools::tolerance(1e-9));
  }
}

BOOST_AUTO_TEST_CASE(antenna_closed_struts_option) {
  geometry::AntennaParams p;
  p.closed_struts = true;
  const geometry::Antenna a = geometry::make_antenna(p);
  BOOST_TEST(a.mesh.num_nodes() == 596 + 6);
  BOOST_TEST(a.mesh.num_triangles() == 1152 + 36);
  for (int k = 0; k < 3; ++k) {
    const auto& c = a.mesh.compartments.at("strut_" + std::to_string(k));
    BOOST_TEST(geometry::compartment_volume(a.mesh, c, a.mesh.positions) > 0.0);
  }
}

BOOST_AUTO_TEST_CASE(antenna_stowed_positions) {
  const geometry::Antenna a = geometry::make_antenna();
  const geometry::StowedAntenna s = geometry::stow_antenna(a);
  BOOST_TEST(s.positions.size() == a.mesh.positions.size());
  for (const auto& x : s.positions) BOOST_TEST(x.allFinite());
  for (int v : a.mesh.node_groups.at("apex")) BOOST_TEST((s.positions[v] - a.mesh.positions[v]).norm() < 1e-12);
  BOOST_TEST(s.envelope_radius <= 2.0);
  BOOST_TEST(s.height() <= 2.6);
  BOOST_TEST_MESSAGE("stowed envelope: radius " << s.envelope_radius << " m, height " << s.height() << " m");
}
