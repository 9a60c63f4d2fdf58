#pragma once
// A model file's animations as assimp imports them, converted to clips of the file's node tree
// (asset/animation.h).
#include <assimp/scene.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "asset/animation.h"

namespace afterglow {

// Every animation of `ai` with node channels. Key times go from ticks to seconds (assimp's 25
// ticks per second when the file gives none) and are sorted. Throws Error naming the file when a
// channel names a node the file does not have.
std::vector<std::shared_ptr<const Clip>> importClips(const aiScene* ai, const NodeTree& tree, const std::filesystem::path& file);

}  // namespace afterglow
