#include "geometry/msh_io.hpp"

#include "geometry/gmsh_session.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <cstddef>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geometry {

namespace {

void check_mesh_for_writing(const Mesh& mesh, const std::string& path) {
  const std::string where = "write_msh(" + path + "): ";
  if (mesh.triangles.empty()) throw std::invalid_argument(where + "the mesh has no triangles");
  for (int t = 0; t < mesh.num_triangles(); ++t)
    for (int v : mesh.triangles[t])
      if (v < 0 || v >= mesh.num_nodes())
        throw std::invalid_argument(where + "triangle " + std::to_string(t) + " refers to node " +
                                    std::to_string(v) + " of " + std::to_string(mesh.num_nodes()));
  for (const auto& [name, group] : mesh.element_groups)
    for (int t : group)
      if (t < 0 || t >= mesh.num_triangles())
        throw std::invalid_argument(where + "element group \"" + name + "\" refers to triangle " +
                                    std::to_string(t) + " of " +
                                    std::to_string(mesh.num_triangles()));
  for (const auto& [name, edges] : mesh.boundary_curves)
    for (const auto& e : edges)
      for (int v : e)
        if (v < 0 || v >= mesh.num_nodes())
          throw std::invalid_argument(where + "boundary curve \"" + name + "\" refers to node " +
                                      std::to_string(v) + " of " + std::to_string(mesh.num_nodes()));
}

}  // namespace

void write_msh(const Mesh& mesh, const std::string& path) {
  std::vector<std::string> all;
  for (const auto& [name, group] : mesh.element_groups) all.push_back(name);
  write_msh(mesh, path, all);
}

void write_msh(const Mesh& mesh, const std::string& path,
               const std::vector<std::string>& element_groups) {
  check_mesh_for_writing(mesh, path);
  for (const auto& name : element_groups)
    if (!mesh.element_groups.count(name))
      throw std::invalid_argument("write_msh(" + path + "): mesh has no element group \"" + name +
                                  "\"");
  const int nt = mesh.num_triangles();

  // Membership signature of each triangle: the sorted indices (into element_groups) of the
  // groups holding it. Each distinct signature becomes one discrete surface, so every triangle
  // lies on exactly one geometric entity; a group's physical surface is the union of the
  // surfaces whose signature contains it.
  std::vector<std::vector<int>> signature(nt);
  for (int g = 0; g < static_cast<int>(element_groups.size()); ++g)
    for (int t : mesh.element_groups.at(element_groups[g])) {
      auto& s = signature[t];
      if (s.empty() || s.back() != g) s.push_back(g);  // groups are visited in increasing g
    }
  std::map<std::vector<int>, int> surface_of_signature;
  std::vector<int> surface_of_triangle(nt);
  for (int t = 0; t < nt; ++t) {  // surfaces numbered by first appearance in triangle order
    auto it = surface_of_signature.emplace(signature[t],
                                           static_cast<int>(surface_of_signature.size()) + 1);
    surface_of_triangle[t] = it.first->second;
  }
  const int n_surfaces = static_cast<int>(surface_of_signature.size());
  bool some_triangle_ungrouped = surface_of_signature.count(std::vector<int>{}) > 0;

  // Every node is classified on surface 1, so the file holds a single node block in tag order:
  // readers that number vertices by their order in the file (deal.II's GridIn) then keep node i
  // as vertex i, and the FE and spring-mass results can be compared node by node.
  std::vector<int> surface_of_node(mesh.num_nodes(), 1);

  const std::string context = "gmsh could not write the mesh to " + path;
  detail::GmshSession session("write_msh");
  detail::gmsh_call(context, [&] {
    for (int s = 1; s <= n_surfaces; ++s) gmsh::model::addDiscreteEntity(2, s);
    int c = 0;
    for (std::size_t k = 0; k < mesh.boundary_curves.size(); ++k) gmsh::model::addDiscreteEntity(1, ++c);

    std::vector<std::vector<std::size_t>> node_tags(n_surfaces + 1);
    std::vector<std::vector<double>> node_xyz(n_surfaces + 1);
    for (int i = 0; i < mesh.num_nodes(); ++i) {
      const int s = surface_of_node[i];
      node_tags[s].push_back(static_cast<std::size_t>(i) + 1);
      for (int d = 0; d < 3; ++d) node_xyz[s].push_back(mesh.positions[i][d]);
    }
    for (int s = 1; s <= n_surfaces; ++s)
      if (!node_tags[s].empty()) gmsh::model::mesh::addNodes(2, s, node_tags[s], node_xyz[s]);

    // triangle t is element t+1; line elements follow
    std::vector<std::vector<std::size_t>> tri_tags(n_surfaces + 1), tri_nodes(n_surfaces + 1);
    for (int t = 0; t < nt; ++t) {
      const int s = surface_of_triangle[t];
      tri_tags[s].push_back(static_cast<std::size_t>(t) + 1);
      for (int v : mesh.triangles[t]) tri_nodes[s].push_back(static_cast<std::size_t>(v) + 1);
    }
    for (int s = 1; s <= n_surfaces; ++s)
      gmsh::model::mesh::addElementsByType(s, 2, tri_tags[s], tri_nodes[s]);
    std::size_t next_element = static_cast<std::size_t>(nt) + 1;
    c = 0;
    for (const auto& [name, edges] : mesh.boundary_curves) {
      ++c;
      std::vector<std::size_t> tags, nodes;
      for (const auto& e : edges) {
        tags.push_back(next_element++);
        nodes.push_back(static_cast<std::size_t>(e[0]) + 1);
        nodes.push_back(static_cast<std::size_t>(e[1]) + 1);
      }
      if (!tags.empty()) gmsh::model::mesh::addElementsByType(c, 1, tags, nodes);
      const int p = gmsh::model::addPhysicalGroup(1, {c}, c);
      gmsh::model::setPhysicalName(1, p, name);
    }

    for (int g = 0; g < static_cast<int>(element_groups.size()); ++g) {
      std::vector<int> surfaces;
      for (const auto& [sig, s] : surface_of_signature)
        if (std::binary_search(sig.begin(), sig.end(), g)) surfaces.push_back(s);
      std::sort(surfaces.begin(), surfaces.end());
      if (surfaces.empty()) continue;  // an empty element group has no elements to tag
      const int p = gmsh::model::addPhysicalGroup(2, surfaces, g + 1);
      gmsh::model::setPhysicalName(2, p, element_groups[g]);
    }

    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::option::setNumber("Mesh.SaveParametric", 0);
    // with physical groups present gmsh saves only their elements; keep ungrouped triangles
    gmsh::option::setNumber("Mesh.SaveAll", some_triangle_ungrouped ? 1 : 0);
    gmsh::write(path);
  });
  std::ifstream check(path);
  if (!check) throw std::runtime_error(context + ": the file was not created");
}

namespace {

// A .msh read in gmsh's order: ASCII tokens (whitespace-separated, as fscanf reads them) or, in
// a binary 4.1 file's sections, the raw values (counts size_t, ints 4 bytes, doubles 8 bytes).
class Reader {
 public:
  explicit Reader(const std::string& text) : s_(text) {}
  void set_binary(bool b) { binary_ = b; }
  bool binary() const { return binary_; }
  // Moves past the end of the line (binary sections start on the line after their marker).
  bool next_line() {
    const std::size_t nl = s_.find('\n', pos_);
    if (nl == std::string::npos) return false;
    pos_ = nl + 1;
    return true;
  }
  bool token(std::string& t) {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    const std::size_t from = pos_;
    while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    t.assign(s_, from, pos_ - from);
    return !t.empty();
  }
  // A count: size_t in binary; in ASCII the number fscanf("%lu") would read (a leading "-3"
  // wraps to a huge count, as in gmsh).
  bool count(unsigned long long& n) { return binary_ ? raw(n, 8) : ascii_unsigned(n); }
  // An int field (dimension, tag, type, flag): 4 bytes in binary.
  bool field(unsigned long long& n) {
    if (!binary_) return ascii_unsigned(n);
    unsigned long long v = 0;
    if (!raw(v, 4)) return false;
    n = v & 0xffffffffULL;
    return true;
  }
  // Skips `items` numbers (binary: of binary_size bytes each; ASCII: as fscanf reads them).
  bool skip(unsigned long long items, std::size_t binary_size) {
    if (binary_) {
      if (items > (s_.size() - pos_) / binary_size) return false;
      pos_ += static_cast<std::size_t>(items) * binary_size;
      return true;
    }
    for (unsigned long long i = 0; i < items; ++i) {
      if (pos_ >= s_.size()) return false;
      const char* from = s_.c_str() + pos_;
      char* end = nullptr;
      std::strtod(from, &end);
      if (end == from) return false;
      pos_ += static_cast<std::size_t>(end - from);
    }
    return true;
  }

 private:
  bool ascii_unsigned(unsigned long long& n) {
    if (pos_ >= s_.size()) return false;
    const char* from = s_.c_str() + pos_;
    char* end = nullptr;
    errno = 0;
    n = std::strtoull(from, &end, 10);
    if (end == from) return false;
    if (errno == ERANGE) n = ~0ULL;
    pos_ += static_cast<std::size_t>(end - from);
    return true;
  }
  bool raw(unsigned long long& n, std::size_t size) {
    if (s_.size() - pos_ < size) return false;
    n = 0;
    std::memcpy(&n, s_.data() + pos_, size);  // little-endian (x86-64, gmsh's files)
    pos_ += size;
    return true;
  }
  const std::string& s_;
  std::size_t pos_ = 0;
  bool binary_ = false;
};

// Nodes of a gmsh element type (the types a surface mesh file holds); 0 = unknown.
int nodes_of_type(unsigned long long type) {
  switch (type) {
    case 1: return 2;   // line
    case 2: return 3;   // triangle
    case 3: return 4;   // quadrangle
    case 4: return 4;   // tetrahedron
    case 5: return 8;   // hexahedron
    case 6: return 6;   // prism
    case 7: return 5;   // pyramid
    case 8: return 3;   // 3-node line
    case 9: return 6;   // 6-node triangle
    case 15: return 1;  // point
    default: return 0;
  }
}

}  // namespace

void check_msh_sizes(const std::string& text) {
  const unsigned long long bytes = text.size();
  Reader in(text);
  auto fits = [&](unsigned long long n, const char* what) {
    if (n > bytes)
      throw std::runtime_error("declares " + std::to_string(n) + " " + what + " in a file of " + std::to_string(bytes) + " bytes");
  };
  constexpr std::size_t count_size = 8, int_size = 4, double_size = 8;
  double version = 0;
  bool binary_file = false, binary_file_22 = false;
  // The node tags read in $Nodes (sorted once $Elements starts): gmsh looks an element's nodes up
  // by tag unchecked, so an element naming a tag no node has crashes it (SIGSEGV).
  std::vector<unsigned long long> node_tags;
  bool nodes_complete = false;
  auto check_element_node = [&](unsigned long long element, unsigned long long node) {
    if (nodes_complete && !std::binary_search(node_tags.begin(), node_tags.end(), node))
      throw std::runtime_error("element " + std::to_string(element) + " refers to node tag " + std::to_string(node) +
                               ", which no node has");
  };
  // One section after its marker. A return leaves it (where this walk and gmsh's reading might
  // differ); the scan goes on at the next marker, so every section's own counts are checked.
  auto walk = [&](const std::string& t) {
    if (t == "$PhysicalNames") {  // ASCII in every format
      unsigned long long n;
      if (in.count(n)) fits(n, "physical names");
    } else if (t == "$Entities" && version >= 4) {
      if (binary_file && !in.next_line()) return;
      in.set_binary(binary_file);
      unsigned long long counts[4];
      for (auto& n : counts) {
        if (!in.count(n)) return;
        fits(n, "entities");
      }
      // points: tag x y z numPhysicalTags tags...; curves, surfaces, volumes: tag 6 box values
      // numPhysicalTags tags... numBounding tags...
      for (int dim = 0; dim < 4; ++dim)
        for (unsigned long long e = 0; e < counts[dim]; ++e) {
          unsigned long long tag, tags;
          if (!in.field(tag) || !in.skip(dim == 0 ? 3 : 6, double_size) || !in.count(tags)) return;
          fits(tags, "physical tags of an entity");
          if (!in.skip(tags, int_size)) return;
          if (dim > 0) {
            unsigned long long bounding;
            if (!in.count(bounding)) return;
            fits(bounding, "bounding entities of an entity");
            if (!in.skip(bounding, int_size)) return;
          }
        }
    } else if (t == "$Nodes" || t == "$Elements") {
      const bool nodes = t == "$Nodes";
      const char* what = nodes ? "nodes" : "elements";
      if (version < 4) {  // 2.2: the count is an ASCII line, then the data (binary 2.2: gmsh alone)
        unsigned long long n;
        if (!in.count(n)) return;
        fits(n, what);
        if (binary_file_22) return;
        if (nodes) {  // tag x y z
          for (unsigned long long k = 0; k < n; ++k) {
            unsigned long long tag;
            if (!in.count(tag)) return;
            node_tags.push_back(tag);
            if (!in.skip(3, double_size)) return;
          }
          std::sort(node_tags.begin(), node_tags.end());
          nodes_complete = true;
        } else {  // tag type ntags tags... nodes...
          for (unsigned long long k = 0; k < n; ++k) {
            unsigned long long element, type, tags, node;
            if (!in.count(element) || !in.count(type) || !in.count(tags) || tags > bytes || !in.skip(tags, int_size)) return;
            const int per = nodes_of_type(type);
            if (per == 0) return;
            for (int v = 0; v < per; ++v) {
              if (!in.count(node)) return;
              check_element_node(element, node);
            }
          }
        }
        return;
      }
      if (binary_file && !in.next_line()) return;
      in.set_binary(binary_file);
      unsigned long long blocks, n, min_tag, max_tag;
      if (!in.count(blocks) || !in.count(n) || !in.count(min_tag) || !in.count(max_tag)) return;
      fits(blocks, nodes ? "node blocks" : "element blocks");
      fits(n, what);
      for (unsigned long long b = 0; b < blocks; ++b) {
        unsigned long long dim, tag, kind, in_block;
        if (!in.field(dim) || !in.field(tag) || !in.field(kind) || !in.count(in_block)) return;
        fits(in_block, what);
        if (nodes) {  // tags, then x y z (and u, v for parametric nodes on curves and surfaces)
          if (dim > 3 || kind > 1) return;
          for (unsigned long long k = 0; k < in_block; ++k) {
            unsigned long long node;
            if (!in.count(node)) return;
            if (node < 1 || node > max_tag)
              throw std::runtime_error("declares node tag " + std::to_string(node) + " outside its nodes' tags [1, " +
                                       std::to_string(max_tag) + "]");
            node_tags.push_back(node);
          }
          if (b + 1 == blocks) {
            std::sort(node_tags.begin(), node_tags.end());
            nodes_complete = true;
          }
          const unsigned long long coords = 3 + (kind == 1 && dim < 3 ? dim : 0);
          if (!in.skip(in_block * coords, double_size)) return;
        } else {  // tag and nodes of each element: gmsh looks the nodes up by tag unchecked
          const int per = nodes_of_type(kind);
          if (per == 0) return;
          for (unsigned long long k = 0; k < in_block; ++k) {
            unsigned long long element, node;
            if (!in.count(element)) return;
            for (int v = 0; v < per; ++v) {
              if (!in.count(node)) return;
              check_element_node(element, node);
            }
          }
        }
      }
    }
  };
  std::string t;
  while (true) {
    in.set_binary(false);
    if (!in.token(t)) return;
    if (t.empty() || t[0] != '$') continue;  // inside a section this scan does not walk
    if (t == "$MeshFormat") {
      std::string v, type, size;
      if (!in.token(v) || !in.token(type) || !in.token(size)) return;
      version = std::atof(v.c_str());
      binary_file = type == "1";
      if (version >= 4 && version < 4.1) return;            // 4.0 lays out entities otherwise: gmsh alone
      binary_file_22 = binary_file && version < 4;
      if (binary_file_22) binary_file = false;  // 2.2 binary: its counts are ASCII lines
      if (binary_file && size != "8") return;
      in.set_binary(binary_file);
      if (binary_file && !(in.next_line() && in.skip(1, int_size))) return;  // the endianness probe
    } else {
      walk(t);
    }
  }
}

Mesh read_msh(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw std::runtime_error("read_msh: cannot open " + path);
    std::ostringstream text;
    text << probe.rdbuf();
    try {
      check_msh_sizes(text.str());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("read_msh: " + path + " " + e.what());
    }
  }
  const std::string context = "gmsh could not read " + path;
  detail::GmshSession session("read_msh");
  Mesh mesh;
  detail::gmsh_call(context, [&] {
    gmsh::open(path);

    std::vector<std::size_t> tags;
    std::vector<double> xyz, uv;
    gmsh::model::mesh::getNodes(tags, xyz, uv, -1, -1, true, false);
    std::map<std::size_t, Vec3> node_of_tag;
    for (std::size_t i = 0; i < tags.size(); ++i)
      node_of_tag.emplace(tags[i], Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
    std::map<std::size_t, int> index_of_tag;  // node order by tag
    for (const auto& [tag, x] : node_of_tag) {
      index_of_tag.emplace(tag, mesh.num_nodes());
      mesh.positions.push_back(x);
    }
    auto index = [&](std::size_t tag) {
      auto it = index_of_tag.find(tag);
      if (it == index_of_tag.end()) throw std::string("element refers to unknown node tag " +
                                                      std::to_string(tag));
      return it->second;
    };

    // triangles ordered by element tag; remember which surface each came from
    struct Tri {
      std::array<int, 3> nodes;
      int surface;
    };
    std::map<std::size_t, Tri> triangle_of_tag;
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    for (const auto& [dim, s] : surfaces) {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, enodes;
      gmsh::model::mesh::getElements(types, etags, enodes, dim, s);
      for (std::size_t k = 0; k < types.size(); ++k) {
        if (types[k] != 2)
          throw std::string("surface " + std::to_string(s) + " holds elements of type " +
                            std::to_string(types[k]) + " (only 3-node triangles are supported)");
        for (std::size_t e = 0; e < etags[k].size(); ++e)
          triangle_of_tag[etags[k][e]] = Tri{{index(enodes[k][3 * e]), index(enodes[k][3 * e + 1]),
                                              index(enodes[k][3 * e + 2])},
                                             s};
      }
    }
    std::map<int, std::vector<int>> triangles_of_surface;
    for (const auto& [tag, tri] : triangle_of_tag) {
      triangles_of_surface[tri.surface].push_back(mesh.num_triangles());
      mesh.triangles.push_back(tri.nodes);
    }

    auto physical_name = [](int dim, int tag) {
      std::string name;
      gmsh::model::getPhysicalName(dim, tag, name);
      return name.empty() ? "physical_" + std::to_string(dim) + "_" + std::to_string(tag) : name;
    };

    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups, 2);
    for (const auto& [dim, p] : groups) {
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(dim, p, entities);
      auto& group = mesh.element_groups[physical_name(dim, p)];
      for (int s : entities) {
        const auto& list = triangles_of_surface[s];
        group.insert(group.end(), list.begin(), list.end());
      }
      std::sort(group.begin(), group.end());
      group.erase(std::unique(group.begin(), group.end()), group.end());
    }

    groups.clear();
    gmsh::model::getPhysicalGroups(groups, 1);
    for (const auto& [dim, p] : groups) {
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(dim, p, entities);
      std::map<std::size_t, std::array<int, 2>> edge_of_tag;
      for (int c : entities) {
        std::vector<std::size_t> etags, enodes;
        gmsh::model::mesh::getElementsByType(1, etags, enodes, c);
        for (std::size_t e = 0; e < etags.size(); ++e)
          edge_of_tag[etags[e]] = {index(enodes[2 * e]), index(enodes[2 * e + 1])};
      }
      const std::string name = physical_name(dim, p);
      auto& curve = mesh.boundary_curves[name];
      for (const auto& [tag, edge] : edge_of_tag) curve.push_back(edge);
      mesh.node_groups[name] = edge_nodes(curve);
    }
  });
  return mesh;
}

}  // namespace geometry
