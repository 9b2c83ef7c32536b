#pragma once
// DXF output of simulation states (paper section 5.1: "the simulation result is outputted to dxf
// file and each deploy state is saved into a different layer"), through dxflib.

#include "geometry/mesh.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace geometry {

// Writes an ASCII DXF (AutoCAD 2000 / AC1015, as produced by dxflib 3.26's DL_Dxf / DL_WriterA)
// with one layer per state: layers[k] = (layer name, #nodes positions [m]); every triangle is a
// 3DFACE on each layer (corners x0, x1, x2, x2: the fourth corner repeats the third), so a layer
// holds triangles.size() entities. Layers are written in the given order after the default layer
// "0" (which holds no entity); $INSUNITS = 6 (metres). Coordinates are written with dxflib's
// precision (about 16 significant digits).
// Throws std::invalid_argument naming the argument for an empty layer list, an empty, duplicate
// (case-insensitive: DXF layer names are) or invalid layer name (one of <>/\":;?*|=` or a
// control character), a layer whose positions do not hold every node a triangle refers to, or a
// negative node index; std::runtime_error naming the path if the file cannot be written.
void write_dxf(const std::string& path, const std::vector<std::array<int, 3>>& triangles,
               const std::vector<std::pair<std::string, std::vector<Vec3>>>& layers);

// Conventional layer name of state `index` at time t [s]: "state_<index, 3 digits>_t<t, 3
// decimals>", e.g. state_layer_name(0, 0.0) = "state_000_t0.000".
std::string state_layer_name(int index, double time);

}  // namespace geometry
