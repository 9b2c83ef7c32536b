#include "apps/checkpoint.hpp"

#include "archive/binary.hpp"
#include "geometry/vtu_writer.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace inflate_app {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'I', 'N', 'F', 'L', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304;
// No checkpoint of a scene within the guards comes near this (the DXF layers of 10^9-step runs
// are the largest part); a bigger file is not one of ours.
constexpr std::uintmax_t kMaxFile = std::uintmax_t(1) << 40;

std::string hex(std::uint64_t v) {
  std::ostringstream o;
  o << std::hex << v;
  return o.str();
}

}  // namespace

std::string checkpoint_file(const std::string& dir) { return (fs::path(dir) / "checkpoint.bin").string(); }

std::uint64_t checkpoint_scene_hash(const Scene& scene) {
  const std::uint32_t format = kCheckpointFormat;
  const std::string text = scene.source.dump();
  return archive::fnv1a(text.data(), text.size(), archive::fnv1a(&format, sizeof format));
}

std::uint64_t checkpoint_model_hash(const Model& model) {
  std::uint64_t h = archive::fnv1a(nullptr, 0);
  for (const geometry::Vec3& p : model.mesh.positions) h = archive::fnv1a(p.data(), 3 * sizeof(double), h);
  for (const auto& t : model.mesh.triangles) h = archive::fnv1a(t.data(), sizeof t, h);
  for (const geometry::Vec3& p : model.initial_positions) h = archive::fnv1a(p.data(), 3 * sizeof(double), h);
  return h;
}

std::size_t write_checkpoint(const std::string& dir, const CheckpointHeader& hd, const std::string& payload) {
  archive::Writer w;
  w.bytes().append(kMagic, sizeof kMagic);
  w.put(kCheckpointFormat);
  w.put(kByteOrder);
  w.put(hd.scene_hash);
  w.put(hd.model_hash);
  w.put_string(hd.solver);
  w.put(hd.step);
  w.put(hd.wall_time_s);
  w.put<std::uint64_t>(payload.size());
  w.put(archive::fnv1a(payload.data(), payload.size()));
  w.bytes().append(payload);
  geometry::write_file_atomically(checkpoint_file(dir), w.bytes(), "checkpoint");
  return w.bytes().size();
}

Checkpoint read_checkpoint(const std::string& dir) {
  Checkpoint c;
  c.file = checkpoint_file(dir);
  std::error_code ec;
  if (!fs::is_regular_file(c.file, ec))
    throw SceneError(c.file, "", fs::exists(c.file, ec) ? "not a file" : "no checkpoint here (the run finished, or never wrote one)");
  if (fs::file_size(c.file, ec) > kMaxFile) throw SceneError(c.file, "", "larger than any checkpoint (" + std::to_string(kMaxFile) + " bytes)");
  std::ifstream in(c.file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw SceneError(c.file, "", "cannot be read");
  try {
    if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0)
      throw SceneError(c.file, "magic", "not an inflate checkpoint");
    archive::Reader r(bytes.data() + sizeof kMagic, bytes.size() - sizeof kMagic);
    const auto format = r.key("format_version").get<std::uint32_t>();
    if (format != kCheckpointFormat)
      throw SceneError(c.file, "format_version", "format " + std::to_string(format) + ", this inflate reads format " +
                                                     std::to_string(kCheckpointFormat) + " (rerun the scene)");
    if (r.key("byte_order").get<std::uint32_t>() != kByteOrder)
      throw SceneError(c.file, "byte_order", "written on a machine of another byte order");
    r.key("scene_hash").get(c.header.scene_hash);
    r.key("model_hash").get(c.header.model_hash);
    r.key("solver").get_string(c.header.solver);
    r.key("step").get(c.header.step);
    r.key("wall_time_s").get(c.header.wall_time_s);
    const auto size = r.key("payload_size").get<std::uint64_t>();
    const auto sum = r.key("checksum").get<std::uint64_t>();
    if (size != r.left())
      throw SceneError(c.file, "payload_size", std::to_string(size) + " bytes announced, " + std::to_string(r.left()) +
                                                   " present (truncated or corrupt)");
    c.payload.assign(bytes.end() - static_cast<std::ptrdiff_t>(size), bytes.end());
    if (archive::fnv1a(c.payload.data(), c.payload.size()) != sum)
      throw SceneError(c.file, "checksum", "the payload does not match its checksum (corrupt)");
    if (c.header.step < 0) throw SceneError(c.file, "step", std::to_string(c.header.step) + " is not a step");
  } catch (const archive::Error& e) {
    throw SceneError(c.file, e.key(), e.problem());
  }
  return c;
}

void check_checkpoint(const Checkpoint& c, const Model& model, const std::string& solver, bool solver_resumes) {
  if (c.header.scene_hash != checkpoint_scene_hash(model.scene))
    throw SceneError(c.file, "scene_hash",
                     "written by another scene than " + model.scene.file + " (scene hash " + hex(c.header.scene_hash) +
                         ", this scene's " + hex(checkpoint_scene_hash(model.scene)) + ")");
  if (c.header.model_hash != checkpoint_model_hash(model))
    throw SceneError(c.file, "model_hash", "written for another mesh or start state than " + model.scene.file + " now gives");
  if (c.header.solver != solver)
    throw SceneError(c.file, "solver", "written by --solver " + c.header.solver + ", not " + solver);
  if (!solver_resumes) throw SceneError("--resume", "", "the " + solver + " solver cannot resume a run");
}

}  // namespace inflate_app
