#pragma once
// scene_table.hpp — a scene read from a TOML table: a scene file's root, or a demo part's
// inline [part.scene] (timeline.cpp). Mesh and palette paths are resolved against the folder
// of `name`; `end_line` is where a missing [[object]] is reported. Internal to src/load.
#include <toml++/toml.h>

#include <string>

#include "mode13/scene_file.hpp"

namespace mode13 {

SceneFile scene_from_table(const toml::table& root, const std::string& name, int end_line);

}  // namespace mode13
