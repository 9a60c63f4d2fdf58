// Fuzz target: the other text inputs: camera paths and viewer scripts (first byte picks which).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "app/viewer_script.h"
#include "asset/camera_path.h"
#include "core/error.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    std::filesystem::path file = std::filesystem::temp_directory_path() / ("afterglow-fuzz-text-" + std::to_string(::getpid()) + ".json");
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
    try {
        if (data[0] & 1) (void)view::loadScript(file.string());
        else (void)loadCameraPath(file);
    } catch (const Error&) {}
    std::filesystem::remove(file);
    return 0;
}
