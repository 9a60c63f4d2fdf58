// Fuzz target: model import through the asset layer (assimp). The first byte picks the format by
// file extension; the rest is the file.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "asset/scene.h"
#include "core/error.h"
#include "core/limits.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    static const char* ext[] = {".obj", ".gltf", ".glb", ".dae", ".ply", ".stl", ".off", ".fbx"};
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("afterglow-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::filesystem::path file = dir / (std::string("model") + ext[data[0] % 8]);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
    // assimp runs in a child process (asset/assimp_import.h); tighter limits than a user's keep
    // each run short: a malformed DAE makes assimp allocate without bound until the limit stops it.
    static const ScopedLimits tight([] {
        Limits l;
        l.maxImportSeconds = 2;
        l.maxImportBytes = size_t(256) << 20;
        return l;
    }());
    try {
        Scene s;
        importModel(s, file);
    } catch (const Error&) {}
    std::filesystem::remove_all(dir);
    return 0;
}
