#pragma once
// assimp's import, run where a malformed file cannot hurt the renderer: in a child process, under
// a time and a memory limit. Fuzzing found assimp 5.2 hanging, crashing and allocating without
// bound on small malformed files (docs/robustness.md); in a child each of these becomes one error.
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <functional>

namespace afterglow {

// Imports `path` in a forked child process: `configure` sets the child's importer properties,
// the structure is validated, then `postProcess` steps run. The child hands the result back as
// assimp's binary dump, which `into` reads; the returned scene is owned by `into`. Throws Error
// naming the file when the import fails, crashes, outlasts limits().maxImportSeconds or needs
// more than limits().maxImportBytes.
const aiScene* importInChildProcess(Assimp::Importer& into, const std::filesystem::path& path, unsigned postProcess,
                                    const std::function<void(Assimp::Importer&)>& configure);

}  // namespace afterglow
