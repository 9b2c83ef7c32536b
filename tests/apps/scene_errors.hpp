#pragma once
// What the apps tests expect of bad input: the SceneError message ("FILE: KEY: problem"), or ""
// when the input is accepted.

#include "apps/model.hpp"
#include "apps/scene.hpp"

#include <string>

namespace scene_errors {

// The what() of the SceneError that fn throws, "" if it throws none.
template <class Fn>
std::string message_of(Fn fn) {
  try {
    fn();
  } catch (const inflate_app::SceneError& e) {
    return e.what();
  }
  return "";
}

// The error of a scene text (read as "s.json") found by parsing and assembling its model.
inline std::string assembly_error(const std::string& text) {
  return message_of([&] { inflate_app::assemble_model(inflate_app::parse_scene(text, "s.json")); });
}

}  // namespace scene_errors
