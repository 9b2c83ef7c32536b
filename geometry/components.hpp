#pragma once
// Reference (non-stress) meshes of the antenna components (paper section 5, 6.3): multi-chamber
// tubes, the torus and the lenticular reflector bag; gmsh-meshed by target edge length, and
// structured ("paper") variants built without gmsh with exactly the paper's node / triangle counts.
//
// Conventions (as in shapes.hpp): SI units [m]; 3-node triangles only; closed surfaces are
// conforming, their triangles (x1-x0)x(x2-x0) point out of the body. Multi-chamber bodies are
// non-manifold at the bulkhead rims (each rim edge is shared by two wall triangles and one
// bulkhead triangle); each compartment ("c0".."c{n-1}", Mesh::compartments) is a closed manifold
// surface whose signed triangles point out of that compartment. Walls and caps are oriented
// outward in Mesh::triangles (sign +1 in their compartment); the normal of "bulkhead_<k>" points
// from compartment k into compartment k+1 (mod n for the torus), so it has sign +1 in c_k and -1
// in c_{k+1}.
// gmsh meshes: uniform target size (Mesh.MeshSizeMin = Max = edge_length), Frontal-Delaunay for
// unstructured patches; nodes renumbered 0..n-1 by increasing gmsh tag; nodes on analytic curves
// and surfaces lie on them to rounding.
// Errors: std::invalid_argument naming the argument (non-positive / non-finite sizes, edge_length
// larger than the body, bad counts); std::runtime_error("gmsh could not mesh the ... (...): ...")
// if gmsh fails.

#include "geometry/mesh.hpp"

namespace geometry {

// ------------------------------------------------------------------------------------ tubes

// Closed tube of radius r [m] along +z from z = 0 to z = L [m] with flat end caps and
// compartments-1 flat internal bulkheads at z_k = k L / compartments, all conforming.
// Element groups: "wall_<k>" (k = 0..n-1, the wall of compartment k, z_k <= z <= z_{k+1}),
// "wall" (all wall triangles), "cap_start" (z = 0, normal -z), "cap_end" (z = L, normal +z),
// "bulkhead_<k>" (k = 0..n-2, at z_{k+1}, between compartments k and k+1, normal +z).
// Node groups: "start_rim" / "end_rim" (the nodes on the z = 0 / z = L circle), "end_centre"
// (one node at (0, 0, L): the centre point is embedded in the end cap, e.g. for a tip mass).
// Compartments "c0".."c{n-1}" (c_k = wall_k + the two discs bounding it).
// Built-in gmsh kernel: at each z_k a rim of four quarter arcs, four straight generators per
// segment, four wall patches per segment (surface fillings: the Coons patch of two arcs and two
// generators is the exact cylinder), plane surfaces for caps and bulkheads (Frontal-Delaunay).
// structured_wall: the wall patches are transfinite ("Alternate" diagonals) with
// ceil(pi r / (2 h)) cells per quarter arc (at least 2) and ceil(L_k / h) cells per segment
// length L_k = L / n; otherwise they are Frontal-Delaunay.
// Throws std::invalid_argument if compartments < 1, edge_length > radius, or L / compartments
// < 2 edge_length ("more compartments than the mesh can hold").
Mesh make_tube(double radius, double length, double edge_length, int compartments = 1,
               bool structured_wall = true);

// Open tube (no caps, no compartments) of radius r [m] along +z from z = 0 to z = L, as a
// structured grid of `rings` circles (z_j = L j / (rings-1), exactly L for j = rings-1) of
// `sectors` nodes (angle 2 pi i / sectors): node j*sectors + i; 2*(rings-1)*sectors triangles,
// normals outward. Cell (i, j) between rings j and j+1 is split along (i,j)-(i+1,j+1) if i+j is
// even or sectors is odd, along (i+1,j)-(i,j+1) otherwise. The paper's tube is rings = 5,
// sectors = 6: 30 nodes / 48 triangles. Element group "wall"; node groups "start_rim" (ring 0) and
// "end_rim" (ring rings-1), with boundary curves of the same names (directed as in their
// triangles). No gmsh. Throws std::invalid_argument if rings < 2 or sectors < 3.
Mesh make_open_tube_structured(double radius, double length, int rings, int sectors);

// Tube of radius r [m] along +z from z = 0 to z = L [m] whose end caps and bulkheads are lids
// (Mesh::lids: no membrane, the pressure on them carried by their rims), as a structured wall:
// sectors = the multiple of 4 (>= 8) nearest above 2 pi r / h (a node at azimuth 0, the fold
// hinge), ceil(L / (n h)) cells per compartment along z, node j*sectors + i at angle
// 2 pi i / sectors, every cell split along (i,j)-(i+1,j+1) (uniform diagonals: alternating ones
// give a hoop-stress checkerboard). Element groups "wall", "wall_<k>"; node groups and boundary
// curves "start_rim", "end_rim"; lids "cap_start", "bulkhead_<k>" (k = 0..n-2, at z_{k+1}),
// "cap_end", each ring counter-clockwise about +z; compartments "c<k>" = wall_k + the lid below
// (sign -1) + the lid above (sign +1). For folds that flatten the whole section (curve fold) a
// membrane disc would be stretched ~75 %. No gmsh. Throws std::invalid_argument for a
// non-positive size, compartments < 1 or edge_length > radius.
Mesh make_lidded_tube(double radius, double length, double edge_length, int compartments = 1);

// ------------------------------------------------------------------------------------ torus

// Paper's torus mesh (144 nodes / 288 triangles): 24 x 6 (24 matches the 24 cables to the
// reflector; 6 nodes per section is the coarsest section that still folds into two arcs).
constexpr int paper_torus_n_major = 24;
constexpr int paper_torus_n_minor = 6;

// Closed torus: axis circle of radius R (major_radius) [m] in the z = 0 plane centred at the
// origin, circular section of radius r (minor_radius) [m]; outward normals. Through gmsh (built-in
// kernel): the section circle at azimuth 0 (four quarter arcs, transfinite with
// ceil(pi r / (2 h)) cells each, at least 2) is revolved about the z axis in steps of at most
// pi / 2 with ceil(step R / h) layers each (structured wall, quads split into triangles; all
// nodes exactly on the torus to rounding). compartments = 0 or 1: one compartment "c0", no
// bulkheads. compartments = n >= 2: flat bulkhead discs (plane surfaces, Frontal-Delaunay) in the
// planes of azimuth phi_k = 2 pi k / n, which contain the z axis; compartment k spans
// phi_k <= phi <= phi_{k+1}; "bulkhead_<k>" lies at phi_{k+1} (bulkhead_{n-1} at phi = 0), between
// c_k and c_{(k+1) mod n}, its normal along +e_phi.
// Element groups: "wall" (all wall triangles), "wall_<k>" and "bulkhead_<k>" if n >= 2.
// Compartments "c0".."c{n-1}". Requires 0 < minor_radius < major_radius, edge_length <=
// minor_radius, compartments >= 0.
Mesh make_torus(double major_radius, double minor_radius, double edge_length, int compartments = 1);

// Structured closed torus without gmsh: node i*n_minor + j at azimuth phi_i = 2 pi i / n_major,
// section angle theta_j = 2 pi j / n_minor:
// ((R + r cos theta) cos phi, (R + r cos theta) sin phi, r sin theta);
// n_major*n_minor nodes, 2*n_major*n_minor triangles, outward normals; cell (i, j) split along
// (i,j)-(i+1,j+1) if i+j is even or n_major or n_minor is odd, along the other diagonal
// otherwise. Element group "wall", compartment "c0". Paper: n_major = 24, n_minor = 6 (144 / 288).
// Requires 0 < r < R, n_major >= 3, n_minor >= 3.
Mesh make_torus_structured(double major_radius, double minor_radius, int n_major, int n_minor);

// -------------------------------------------------------------------------------- reflector

// Paper's reflector mesh (362 nodes / 720 triangles): rings = 8, sectors = 24 (staggered rings).
// Of the polar grids with 2 + sectors (2 rings - 1) = 362 nodes, i.e. (rings, sectors) in
// {(2,120), (3,72), (5,40), (8,24), (23,8)}, it is the closest to equilateral for D = 6 m,
// f = 7.5 m: mean quality 4 sqrt(3) A / sum(l^2) = 0.85 (0.61 for 5 x 40), smallest angle 14.7
// degrees (at the centre fan); 24 sectors also match the 24 cables.
constexpr int paper_reflector_rings = 8;
constexpr int paper_reflector_sectors = 24;

// Closed lenticular bag ("air bag of reflector and canopy", paper 5.3), axis +z:
//   reflector  z_r(rho) = rho^2 / (4 f)                          (vertex at the origin)
//   canopy     z_c(rho) = h + h_c (1 - (2 rho / D)^2),  h = D^2 / (16 f),  h_c = D^2 / (16 f_c)
// for rho <= D/2; both meet at the rim circle rho = D/2, z = h (shared rim nodes).
// ASSUMPTION (the paper does not give the canopy shape): the canopy is a paraboloid of focal
// length f_c opening towards -z, with its rim on the reflector rim; f_c = +infinity gives a flat
// canopy at z = h. Enclosed volume (exact) = pi (D/2)^2 (h + h_c) / 2.
// Element groups "reflector" (normals towards -z) and "canopy" (towards +z); node groups "rim",
// "reflector_centre" (the vertex, (0,0,0)), "canopy_centre" ((0,0,h+h_c)); compartment "c0".
// gmsh version: a flat disc of radius D/2 is meshed once (make_disc: Frontal-Delaunay, embedded
// centre), its nodes are lifted to z_r (reflector) and to z_c (canopy, interior nodes
// duplicated; the rim nodes are shared and snapped to rho = D/2, z = h exactly): node positions
// are exact, the canopy has the mirrored triangulation of the reflector.
// Requires D, f > 0, f_c > 0 (may be +infinity), edge_length <= D/2.
Mesh make_reflector(double aperture_diameter, double focal_length, double canopy_focal_length,
                    double edge_length);

// Structured version without gmsh: per surface a centre node and `rings` rings at
// rho_j = (D/2) j / rings, j = 1..rings (ring `rings` = the shared rim), each of `sectors` nodes
// at angle 2 pi (i + (j odd ? 1/2 : 0)) / sectors (odd rings staggered by half a sector).
// Nodes: 0 = reflector centre; 1 + (j-1) sectors + i = reflector ring j (j = 1..rings, ring
// `rings` is the rim); 1 + (rings + j - 1) sectors + i = canopy ring j (j = 1..rings-1); last =
// canopy centre. #nodes = 2 + sectors (2 rings - 1), #triangles = 2 #nodes - 4; reflector
// triangles first (centre fan, then ring strips outwards), then the canopy's.
// Paper: rings = 8, sectors = 24 (362 / 720). Requires rings >= 1, sectors >= 3.
Mesh make_reflector_structured(double aperture_diameter, double focal_length,
                               double canopy_focal_length, int rings, int sectors);

// Exact volume of the lens above [m^3]: pi (D/2)^2 (D^2/(16 f) + D^2/(16 f_c)) / 2.
double reflector_lens_volume(double aperture_diameter, double focal_length,
                             double canopy_focal_length);

}  // namespace geometry
