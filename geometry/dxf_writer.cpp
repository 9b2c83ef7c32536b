#include "geometry/dxf_writer.hpp"

#include <dl_attributes.h>
#include <dl_codes.h>
#include <dl_dxf.h>
#include <dl_entities.h>
#include <dl_writer_ascii.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

namespace geometry {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

void check_layers(const std::vector<std::array<int, 3>>& triangles,
                  const std::vector<std::pair<std::string, std::vector<Vec3>>>& layers) {
  if (layers.empty()) throw std::invalid_argument("write_dxf: layers is empty");
  int max_node = -1;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int v : triangles[t]) {
      if (v < 0)
        throw std::invalid_argument("write_dxf: triangles[" + std::to_string(t) +
                                    "] has a negative node index");
      max_node = std::max(max_node, v);
    }
  std::set<std::string> seen{"0"};  // the default layer always exists
  for (const auto& [name, positions] : layers) {
    if (name.empty()) throw std::invalid_argument("write_dxf: layers holds an empty layer name");
    for (unsigned char c : name)
      if (c < 32 || std::string("<>/\\\":;?*|=`").find(static_cast<char>(c)) != std::string::npos)
        throw std::invalid_argument("write_dxf: layers: layer name \"" + name +
                                    "\" contains a character DXF does not allow");
    if (!seen.insert(upper(name)).second)
      throw std::invalid_argument("write_dxf: layers: duplicate layer name \"" + name + "\"");
    if (static_cast<long>(positions.size()) <= max_node)
      throw std::invalid_argument("write_dxf: layers: layer \"" + name + "\" has " +
                                  std::to_string(positions.size()) +
                                  " positions but the triangles use node " + std::to_string(max_node));
    for (const auto& p : positions)
      if (!p.allFinite())
        throw std::invalid_argument("write_dxf: layers: layer \"" + name +
                                    "\" has a non-finite position");
  }
}

}  // namespace

std::string state_layer_name(int index, double time) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "state_%03d_t%.3f", index, time);
  return buffer;
}

void write_dxf(const std::string& path, const std::vector<std::array<int, 3>>& triangles,
               const std::vector<std::pair<std::string, std::vector<Vec3>>>& layers) {
  check_layers(triangles, layers);
  DL_Dxf dxf;
  std::unique_ptr<DL_WriterA> dw(dxf.out(path.c_str(), DL_Codes::AC1015));
  if (!dw) throw std::runtime_error("write_dxf: cannot open \"" + path + "\" for writing");
  DL_WriterA& w = *dw;

  // header (+ drawing units: metres)
  dxf.writeHeader(w);
  w.dxfString(9, "$INSUNITS");
  w.dxfInt(70, 6);
  w.sectionEnd();

  // tables
  w.sectionTables();
  dxf.writeVPort(w);
  w.tableLinetypes(3);
  dxf.writeLinetype(w, DL_LinetypeData("BYBLOCK", "BYBLOCK", 0, 0, 0.0));
  dxf.writeLinetype(w, DL_LinetypeData("BYLAYER", "BYLAYER", 0, 0, 0.0));
  dxf.writeLinetype(w, DL_LinetypeData("CONTINUOUS", "Continuous", 0, 0, 0.0));
  w.tableEnd();
  w.tableLayers(static_cast<int>(layers.size()) + 1);
  dxf.writeLayer(w, DL_LayerData("0", 0),
                 DL_Attributes("", DL_Codes::black, 100, "CONTINUOUS", 1.0));
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const int colour = 1 + static_cast<int>(k % 255);  // ACI 1..255, one per state
    dxf.writeLayer(w, DL_LayerData(layers[k].first, 0),
                   DL_Attributes("", colour, 100, "CONTINUOUS", 1.0));
  }
  w.tableEnd();
  w.tableStyle(1);
  // "Standard", spelled so: dxflib records this style's handle only under that exact name and
  // writes it into the DIMSTYLE table (group 340); under any other name it wrote an uninitialised
  // member there, and two runs of one scene gave different states.dxf files.
  dxf.writeStyle(w, DL_StyleData("Standard", 0, 2.5, 1.0, 0.0, 0, 2.5, "txt", ""));
  w.tableEnd();
  dxf.writeView(w);
  dxf.writeUcs(w);
  w.tableAppid(1);
  dxf.writeAppid(w, "ACAD");
  w.tableEnd();
  dxf.writeDimStyle(w, 1, 1, 1, 1, 1);
  dxf.writeBlockRecord(w);
  w.tableEnd();
  w.sectionEnd();

  // blocks (the model and paper spaces R2000 requires)
  w.sectionBlocks();
  dxf.writeBlock(w, DL_BlockData("*Model_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(w, "*Model_Space");
  dxf.writeBlock(w, DL_BlockData("*Paper_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(w, "*Paper_Space");
  dxf.writeBlock(w, DL_BlockData("*Paper_Space0", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(w, "*Paper_Space0");
  w.sectionEnd();

  // entities: one 3DFACE per triangle and layer
  w.sectionEntities();
  for (const auto& [name, x] : layers) {
    const DL_Attributes attributes(name, 256 /* BYLAYER */, -1, "BYLAYER", 1.0);
    for (const auto& t : triangles) {
      const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
      dxf.write3dFace(w, DL_3dFaceData(a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(),
                                       c.z(), c.x(), c.y(), c.z()),
                      attributes);
    }
  }
  w.sectionEnd();

  dxf.writeObjects(w);
  dxf.writeObjectsEnd(w);
  w.dxfEOF();
  w.close();

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) == 0 || ec)
    throw std::runtime_error("write_dxf: writing \"" + path + "\" failed");
}

}  // namespace geometry
