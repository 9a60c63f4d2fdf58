// Fuzz target: images from memory (PNG, JPEG, TGA, BMP, HDR through stb; EXR through OpenEXR).
#include <cstdint>
#include <span>

#include "asset/image.h"
#include "core/error.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        Image img = loadImageFromMemory(std::span(data, size), "fuzz");
        (void)img;
    } catch (const Error&) {
    }
    return 0;
}
