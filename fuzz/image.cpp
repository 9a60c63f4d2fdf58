// Fuzz target: images from memory (PNG, JPEG, TGA, BMP, HDR through stb; EXR through OpenEXR).
#include "asset/image.h"

#include <cstdint>
#include <span>

#include "core/error.h"
#include "core/limits.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // A tighter image-size limit than a user's keeps each run short: stb decodes a truncated TGA
    // of 27 bytes to its full declared size (zeros past the end), 18 s at 16384² under ASan.
    static const ScopedLimits tight([] {
        Limits l;
        l.maxImageSize = 1024;
        return l;
    }());
    try {
        Image img = loadImageFromMemory(std::span(data, size), "fuzz");
        (void)img;
    } catch (const Error&) {}
    return 0;
}
