#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace afterglow {

// A CPU image, 4 channels, either 8-bit (textures) or 32-bit float (HDR maps, readbacks).
struct Image {
    enum class Type { U8, F32 };
    int width = 0, height = 0;
    Type type = Type::U8;
    std::vector<uint8_t> u8;  // width*height*4 when type == U8
    std::vector<float> f32;   // width*height*4 when type == F32

    bool empty() const { return width == 0 || height == 0; }
};

// PNG / JPEG / TGA / BMP (8-bit) and HDR / EXR (float). Throws Error(path, reason).
Image loadImage(const std::filesystem::path& path);
// Decodes an image held in memory (e.g. embedded in a .glb); `name` is for error messages.
Image loadImageFromMemory(std::span<const uint8_t> bytes, const std::string& name);

// PNG of an 8-bit image; EXR (half float RGBA) of a float image. All written through
// writeFileAtomic, so the output rules of docs/robustness.md hold for every image written.
void writePng(const std::filesystem::path& path, const Image& img);
std::vector<uint8_t> encodePng(const Image& img);
void writeExr(const std::filesystem::path& path, const Image& img);
// A display image in the format its extension names: .png, or .jpg / .jpeg (quality 95, alpha
// dropped). Any other extension is refused rather than written as PNG under a wrong name.
void writeImage(const std::filesystem::path& path, const Image& img);
// Throws Error(path, ...) when writeImage would refuse the extension (checked before rendering).
void checkImageExtension(const std::filesystem::path& path);

}  // namespace afterglow
