#pragma once
// VTK XML unstructured grid (.vtu, ASCII, every double written with %.17g so values round-trip
// exactly) and ParaView collection (.pvd). Files are written to "<path>.tmp" and renamed, so a
// reader never sees a half-written file.

#include "geometry/mesh.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace geometry {

struct VtuField {
  std::string name;
  int components = 1;          // 1 scalar, 3 vector, 6 symmetric tensor (xx yy zz xy yz xz), 9 tensor
  std::vector<double> values;  // size = components * (#points or #cells), point/cell-major
};

// Writes triangles (VTK_TRIANGLE = 5) at the given current positions (#nodes x 3 [m]) with point
// and cell fields, all as Float64 DataArrays named after the field. Layout: values are
// point/cell-major, i.e. values[components * i + c]. A 6-component field is a symmetric tensor
// (xx yy zz xy yz xz) and is written EXPANDED to a 9-component full tensor, row-major
// (xx xy xz, xy yy yz, xz yz zz), which every VTK/ParaView version and meshio read as a tensor;
// other component counts are written as given. Connectivity/offsets are Int64, types UInt8.
// Throws std::invalid_argument (naming the field) if a field has the wrong size or components < 1,
// or a triangle refers to a missing node; std::runtime_error naming the path if the file cannot
// be written.
void write_vtu(const std::string& path, const std::vector<Vec3>& positions,
               const std::vector<std::array<int, 3>>& triangles,
               const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields);
// The same with line cells (VTK_LINE = 3, e.g. cable segments) after the triangles: the cell
// fields then have #triangles + #lines entries, triangles first.
void write_vtu(const std::string& path, const std::vector<Vec3>& positions,
               const std::vector<std::array<int, 3>>& triangles, const std::vector<std::array<int, 2>>& lines,
               const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields);

// The parallel record (.pvtu) of pieces written by write_vtu: the field names and component
// counts of the pieces (values unused), the piece files relative to the .pvtu.
void write_pvtu(const std::string& path, const std::vector<std::string>& pieces,
                const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields);

// The cell fields of a membrane state, the same for every solver and writer, element after
// element: strain (3x3, Green-Lagrange or small strain) and stress (3x3, 2nd Piola-Kirchhoff),
// both in reference (global) coordinates, principal_stress (sigma_1 >= sigma_2) from the local
// (S_x, S_y, S_xy) [Pa], wrinkle_state (0 taut, 1 wrinkled, 2 slack).
struct MembraneCellFields {
  VtuField strain{"strain", 9, {}}, stress{"stress", 9, {}}, principal{"principal_stress", 2, {}},
      wrinkle{"wrinkle_state", 1, {}};
  void add(const std::array<double, 9>& strain_global, const std::array<double, 9>& stress_global,
           const std::array<double, 3>& local_stress, int state);
  std::vector<VtuField> fields() const { return {strain, stress, principal, wrinkle}; }
};

// Writes `bytes` to "<path>.tmp" and renames it over path, so that a reader never sees a
// half-written file (and a run killed while writing leaves the old file); throws
// std::runtime_error naming `who` and the path.
void write_file_atomically(const std::string& path, const std::string& bytes, const char* who);

// A .pvd time series: each entry a (time, file relative to the .pvd) pair; write() rewrites the
// whole collection so that a run stopped at any moment leaves a readable series.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& relative_file);  // time [s] (or load parameter)
  // Writes "<path>.tmp" then renames it over the .pvd; throws std::runtime_error naming the path.
  void write() const;
  // The entries so far (a checkpoint keeps them; a resumed run continues the same series).
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void set_entries(std::vector<std::pair<double, std::string>> entries) { entries_ = std::move(entries); }

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace geometry
