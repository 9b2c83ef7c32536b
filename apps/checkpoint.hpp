#pragma once
// Checkpoint and resume of `inflate run` (README "Checkpoint and resume"): the file
// DIR/checkpoint.bin that the one run loop (apps/run_loop.cpp) writes between two steps — every
// output.checkpoint_interval_s of wall time and when SIGINT or SIGTERM stops the run — and that
// `inflate run --resume DIR` continues from, bit-identically to a run never stopped.
//
// The file: a header (magic "INFLCKPT", format version, byte-order mark, hash of the scene as run
// with the format version, hash of the model's mesh, solver, next step, wall time so far,
// payload size, payload checksum), then the payload: the run loop's state and each stateful
// part's (solver, gas, contact, hinges, kinetic damping, steady rule) through archive::Writer.
// Written to checkpoint.bin.tmp and renamed: a run killed while writing keeps the last one.

#include "apps/model.hpp"

#include <cstdint>
#include <string>

namespace inflate_app {

// The payload's layout. Raise it with every change of what any save_state writes: a checkpoint
// of another format is refused, never misread.
constexpr std::uint32_t kCheckpointFormat = 1;

std::string checkpoint_file(const std::string& dir);  // DIR/checkpoint.bin

struct CheckpointHeader {
  std::uint64_t scene_hash = 0;  // checkpoint_scene_hash
  std::uint64_t model_hash = 0;  // checkpoint_model_hash
  std::string solver;            // springmass | fem
  long step = 0;                 // the loop's next step
  double wall_time_s = 0;        // wall time of the run up to the checkpoint (all its parts) [s]
};

// FNV-1a of the format version and of the scene as run (Scene::source, compact JSON: the same
// for the scene file and for DIR/scene.json written from it).
std::uint64_t checkpoint_scene_hash(const Scene& scene);
// FNV-1a of the mesh (reference positions, triangles) and the start positions: a mesh file
// (mesh.shape "file") changed under the same scene is a different run.
std::uint64_t checkpoint_model_hash(const Model& model);

// Header + payload to DIR/checkpoint.bin, atomically; returns the bytes written.
std::size_t write_checkpoint(const std::string& dir, const CheckpointHeader& header, const std::string& payload);

struct Checkpoint {
  std::string file;
  CheckpointHeader header;
  std::string payload;
};

// Reads DIR/checkpoint.bin and checks what the file alone can tell: that it exists, its magic,
// format version, byte order, sizes and checksum. Throws SceneError(FILE, KEY, problem).
Checkpoint read_checkpoint(const std::string& dir);

// The checkpoint against the run that would continue it: the scene, the mesh and the solver
// must be the ones it was written by, and the solver must be able to resume. Throws SceneError.
void check_checkpoint(const Checkpoint& checkpoint, const Model& model, const std::string& solver, bool solver_resumes);

}  // namespace inflate_app
