#pragma once
// Reference (non-stress) meshes generated through the gmsh API, by target edge length.
//
// gmsh meshes use a uniform target size (Mesh.MeshSizeMin = Mesh.MeshSizeMax = edge_length,
// no curvature refinement) and Frontal-Delaunay (Mesh.Algorithm 6); only 3-node triangles are
// produced; nodes are every gmsh node used by a triangle (deduplicated by tag), renumbered 0..n-1
// by increasing gmsh tag. The mean edge length comes out at about 0.9-1.0 x edge_length; boundary
// and seam nodes lie exactly on the analytic curve/surface (to rounding). Closed surfaces are
// single conforming meshes (every edge shared by exactly two triangles) with no boundary curves.
// Errors: std::invalid_argument naming the argument for non-positive or non-finite sizes or an
// edge_length larger than the body (see each function); std::runtime_error
// ("gmsh could not mesh the ... (...): <gmsh message>") if gmsh fails.

#include "geometry/mesh.hpp"

namespace geometry {

// Flat disc of radius R [m] in the z = 0 plane, centred at the origin, normals +z.
// Groups: element "membrane"; node "rim" (+ boundary curve "rim"); node "centre" (one node at
// the origin, always a mesh node: the centre point is embedded in the surface).
// boundary_curves["rim"] is the closed rim polygon, edges head to tail counter-clockwise (seen
// from +z), starting at the smallest node index. Requires edge_length <= radius.
// Built-in gmsh kernel: four circle arcs and a plane surface.
Mesh make_disc(double radius, double edge_length);

// Closed cylinder of radius R [m] and length L [m], axis along +z from z = 0 to z = L, with
// flat end caps; outward normals. Groups: element "wall", "cap_bottom", "cap_top", "all".
// "wall", "cap_bottom" (z = 0), "cap_top" (z = L) partition the triangles; "all" holds them all.
// Requires edge_length <= radius and edge_length <= length. OpenCASCADE kernel (addCylinder),
// only its boundary surfaces are meshed; the seam and cap rims are shared conforming curves.
// structured_wall: the wall is a transfinite grid (4 patches of n_theta x n_z cells, alternating
// diagonals) instead of Frontal-Delaunay triangles. A membrane on a faceted curved surface feels
// the discrete curvature of each node; an irregular wall mesh gives element-stress scatter of a few
// per cent that does not shrink under refinement, a regular one does not (verification case
// capped_cylinder measures both).
Mesh make_capped_cylinder(double radius, double length, double edge_length, bool structured_wall = false);

// Sphere of radius R [m] centred at the origin; outward normals. Groups: element "surface".
// Requires edge_length <= radius. Built-in kernel: eight octant patches (no degenerate poles).
Mesh make_sphere(double radius, double edge_length);

// Flat rectangle [0,Lx]x[0,Ly] in z = 0 with a structured right-triangle grid of nx x ny cells
// (no gmsh: used by patch tests). Node groups "left", "right", "bottom", "top" (boundary curves
// of the same names); element group "membrane".
// Node (i, j), 0 <= i <= nx, 0 <= j <= ny, is index j*(nx+1)+i at (lx*i/nx, ly*j/ny, 0) (exactly
// lx / ly on the right / top side). Cell (i, j) is split along (i,j)-(i+1,j+1) if i+j is even,
// along (i+1,j)-(i,j+1) otherwise ("union jack": no preferred diagonal); triangles 2*(j*nx+i)
// and 2*(j*nx+i)+1, +z normals. Boundary curve edges run counter-clockwise around the rectangle.
// Throws std::invalid_argument naming the argument if lx, ly <= 0 or nx, ny < 1.
Mesh make_structured_rectangle(double lx, double ly, int nx, int ny);

}  // namespace geometry
