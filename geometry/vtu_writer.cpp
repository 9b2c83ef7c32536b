#include "geometry/vtu_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace geometry {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void check_field(const VtuField& f, std::size_t count, const char* kind) {
  if (f.components < 1)
    throw std::invalid_argument("write_vtu: " + std::string(kind) + " field \"" + f.name +
                                "\" has " + std::to_string(f.components) + " components");
  if (f.values.size() != static_cast<std::size_t>(f.components) * count)
    throw std::invalid_argument("write_vtu: " + std::string(kind) + " field \"" + f.name + "\" has " +
                                std::to_string(f.values.size()) + " values, expected " +
                                std::to_string(f.components) + " x " + std::to_string(count));
}

void write_field(std::ostream& out, const VtuField& f, std::size_t count) {
  const bool symmetric = f.components == 6;
  const int written = symmetric ? 9 : f.components;
  out << "        <DataArray type=\"Float64\" Name=\"" << xml_escape(f.name)
      << "\" NumberOfComponents=\"" << written << "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < count; ++i) {
    const double* v = f.values.data() + static_cast<std::size_t>(f.components) * i;
    out << "         ";
    if (symmetric) {  // xx yy zz xy yz xz -> row-major 3x3
      const double full[9] = {v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2]};
      for (double x : full) out << ' ' << fmt(x);
    } else {
      for (int c = 0; c < f.components; ++c) out << ' ' << fmt(v[c]);
    }
    out << '\n';
  }
  out << "        </DataArray>\n";
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text, const char* who) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(std::string(who) + ": cannot open " + tmp + " for writing");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(std::string(who) + ": error while writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(std::string(who) + ": cannot rename " + tmp + " to " + path);
  }
}

void MembraneCellFields::add(const std::array<double, 9>& strain_global, const std::array<double, 9>& stress_global,
                             const std::array<double, 3>& local_stress, int state) {
  strain.values.insert(strain.values.end(), strain_global.begin(), strain_global.end());
  stress.values.insert(stress.values.end(), stress_global.begin(), stress_global.end());
  const double m = 0.5 * (local_stress[0] + local_stress[1]);
  const double r = std::hypot(0.5 * (local_stress[0] - local_stress[1]), local_stress[2]);
  principal.values.push_back(m + r);
  principal.values.push_back(m - r);
  wrinkle.values.push_back(state);
}

void write_pvtu(const std::string& path, const std::vector<std::string>& pieces,
                const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields) {
  std::ostringstream out;
  auto declare = [&](const VtuField& f) {
    out << "      <PDataArray type=\"Float64\" Name=\"" << xml_escape(f.name) << "\" NumberOfComponents=\""
        << (f.components == 6 ? 9 : f.components) << "\"/>\n";
  };
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData>\n";
  for (const auto& f : point_fields) declare(f);
  out << "    </PPointData>\n    <PCellData>\n";
  for (const auto& f : cell_fields) declare(f);
  out << "    </PCellData>\n    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n"
      << "    </PPoints>\n";
  for (const auto& p : pieces) out << "    <Piece Source=\"" << xml_escape(p) << "\"/>\n";
  out << "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path, out.str(), "write_pvtu");
}

void write_vtu(const std::string& path, const std::vector<Vec3>& positions,
               const std::vector<std::array<int, 3>>& triangles,
               const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields) {
  write_vtu(path, positions, triangles, {}, point_fields, cell_fields);
}

void write_vtu(const std::string& path, const std::vector<Vec3>& positions,
               const std::vector<std::array<int, 3>>& triangles, const std::vector<std::array<int, 2>>& lines,
               const std::vector<VtuField>& point_fields, const std::vector<VtuField>& cell_fields) {
  const std::size_t np = positions.size(), nt = triangles.size(), nc = nt + lines.size();
  auto check_node = [&](const char* what, std::size_t k, int v) {
    if (v < 0 || static_cast<std::size_t>(v) >= np)
      throw std::invalid_argument("write_vtu(" + path + "): " + what + " " + std::to_string(k) +
                                  " refers to node " + std::to_string(v) + " of " + std::to_string(np));
  };
  for (std::size_t t = 0; t < nt; ++t)
    for (int v : triangles[t]) check_node("triangle", t, v);
  for (std::size_t k = 0; k < lines.size(); ++k)
    for (int v : lines[k]) check_node("line", k, v);
  for (const auto& f : point_fields) check_field(f, np, "point");
  for (const auto& f : cell_fields) check_field(f, nc, "cell");

  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nc << "\">\n";
  out << "      <PointData>\n";
  for (const auto& f : point_fields) write_field(out, f, np);
  out << "      </PointData>\n      <CellData>\n";
  for (const auto& f : cell_fields) write_field(out, f, nc);
  out << "      </CellData>\n";
  out << "      <Points>\n"
      << "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const auto& x : positions)
    out << "          " << fmt(x.x()) << ' ' << fmt(x.y()) << ' ' << fmt(x.z()) << '\n';
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : triangles) out << "          " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  for (const auto& l : lines) out << "          " << l[0] << ' ' << l[1] << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) out << "          " << 3 * (t + 1) << '\n';
  for (std::size_t k = 0; k < lines.size(); ++k) out << "          " << 3 * nt + 2 * (k + 1) << '\n';
  out << "        </DataArray>\n"
      << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) out << "          5\n";
  for (std::size_t k = 0; k < lines.size(); ++k) out << "          3\n";
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomically(path, out.str(), "write_vtu");
}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
}

void PvdSeries::write() const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const auto& [time, file] : entries_)
    out << "    <DataSet timestep=\"" << fmt(time) << "\" group=\"\" part=\"0\" file=\""
        << xml_escape(file) << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, out.str(), "PvdSeries::write");
}

}  // namespace geometry
