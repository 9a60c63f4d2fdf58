#include "asset/image.h"

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
// Only the decoders for the formats afterglow reads (docs/scene-format.md): fuzzing found stb's
// PNM header parser overflowing int, and GIF, PSD, PIC and PNM are not formats we take.
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_BMP
#define STBI_ONLY_TGA
#define STBI_ONLY_HDR
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "core/error.h"
#include "core/file.h"
#include "core/limits.h"

namespace afterglow {

namespace fs = std::filesystem;

static void checkSize(int w, int h, const std::string& name) {
    if (w <= 0 || h <= 0) throw Error(name, "image has no pixels");
    int m = limits().maxImageSize;
    if (w > m || h > m) throw Error(name, fmt::format("image is {}x{}, larger than the limit of {}x{}", w, h, m, m));
}

// OpenEXR reads through this stream so errors name our file and memory input works the same way.
class MemoryIStream : public Imf::IStream {
public:
    MemoryIStream(std::span<const uint8_t> d, const std::string& name) : Imf::IStream(name.c_str()), d_(d) {}
    bool isMemoryMapped() const override { return false; }
    bool read(char c[], int n) override {
        // Not pos_ + n > size: OpenEXR seeks wherever a hostile offset table says, and pos_ + n
        // wrapped around past 2^64 (found by fuzzing).
        if (n < 0 || pos_ > d_.size() || uint64_t(n) > d_.size() - pos_) throw std::runtime_error("unexpected end of file");
        std::memcpy(c, d_.data() + pos_, size_t(n));
        pos_ += uint64_t(n);
        return pos_ < d_.size();
    }
    uint64_t tellg() override { return pos_; }
    void seekg(uint64_t p) override { pos_ = p; }

private:
    std::span<const uint8_t> d_;
    uint64_t pos_ = 0;
};

static Image loadExr(std::span<const uint8_t> bytes, const std::string& name) {
    try {
        MemoryIStream stream(bytes, name);
        Imf::RgbaInputFile file(stream);
        Imath::Box2i dw = file.dataWindow();
        // In 64 bits: a hostile data window overflows int (found by fuzzing).
        int64_t w64 = int64_t(dw.max.x) - dw.min.x + 1, h64 = int64_t(dw.max.y) - dw.min.y + 1;
        const int64_t kFar = int64_t(1) << 24;
        if (w64 <= 0 || h64 <= 0 || w64 > limits().maxImageSize || h64 > limits().maxImageSize || std::abs(int64_t(dw.min.x)) > kFar ||
            std::abs(int64_t(dw.min.y)) > kFar)
            throw Error(name, fmt::format("EXR data window ({}, {})..({}, {}) is out of range", dw.min.x, dw.min.y, dw.max.x, dw.max.y));
        int w = int(w64), h = int(h64);
        checkSize(w, h, name);
        Imf::Array2D<Imf::Rgba> px(h, w);
        // OpenEXR addresses pixels from the data window's origin.
        std::ptrdiff_t origin = -std::ptrdiff_t(dw.min.x) - std::ptrdiff_t(dw.min.y) * w;
        file.setFrameBuffer(&px[0][0] + origin, 1, size_t(w));
        file.readPixels(dw.min.y, dw.max.y);
        Image img;
        img.width = w;
        img.height = h;
        img.type = Image::Type::F32;
        img.f32.resize(size_t(w) * h * 4);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Imf::Rgba& p = px[y][x];
                float* o = &img.f32[(size_t(y) * w + x) * 4];
                o[0] = p.r;
                o[1] = p.g;
                o[2] = p.b;
                o[3] = p.a;
                for (int c = 0; c < 4; ++c)
                    if (!std::isfinite(o[c])) o[c] = 0.0f;
            }
        return img;
    } catch (const Error&) { throw; } catch (const std::exception& e) {
        throw Error(name, fmt::format("cannot read EXR: {}", e.what()));
    }
}

// Debian's stb_image (2.27) trusts the symbol counts of a JPEG's Huffman tables and writes past
// its 257-entry size list when they sum to more than 256 (found by fuzzing; newer stb rejects
// such files). Check every DHT segment before stb sees the file. 0xFF 0xC4 cannot occur inside
// entropy-coded data (0xFF is stuffed as 0xFF 0x00 there), so a scan for it finds every table.
static bool jpegHuffmanTablesValid(std::span<const uint8_t> b) {
    auto at = [&](size_t i) -> uint32_t { return i < b.size() ? b[i] : 0u; };  // stb reads 0 past the end
    for (size_t i = 0; i + 4 <= b.size(); ++i) {
        if (b[i] != 0xFF || b[i + 1] != 0xC4) continue;
        // Walk the tables the way stb does: while the segment length says more follow.
        long remaining = long(at(i + 2) << 8 | at(i + 3)) - 2;
        size_t p = i + 4;
        while (remaining > 0 && p < b.size()) {
            uint32_t sum = 0;
            for (size_t k = 0; k < 16; ++k) sum += at(p + 1 + k);
            if (sum > 256) return false;
            remaining -= 17 + long(sum);
            p += 17 + sum;
        }
    }
    return true;
}

// stb_image 2.27's Radiance (.hdr) decoder loops forever on a run-length of 0 in an RLE scanline,
// and on a file that ends inside one (it reads zeros past the end). Walk the scanlines the way
// it does and refuse such files first. Returns false only for RLE data stb would hang on.
static bool hdrScanlinesTerminate(std::span<const uint8_t> b) {
    // stb's own reading: get8 gives 0 past the end; a token is a line (up to 1023 bytes), read as
    // a C string, so a line starting with NUL ends the header like an empty one.
    size_t p = 0;
    auto atEnd = [&] { return p >= b.size(); };
    auto get8 = [&]() -> int { return p < b.size() ? b[p++] : 0; };
    auto token = [&] {
        std::string t;
        char c = char(get8());
        while (!atEnd() && c != '\n') {
            t.push_back(c);
            if (t.size() == 1023) {
                while (!atEnd() && get8() != '\n') {}
                break;
            }
            c = char(get8());
        }
        return std::string(t.c_str());
    };
    std::string magic = token();
    if (magic != "#?RADIANCE" && magic != "#?RGBE") return true;
    while (!token().empty()) {}
    std::string res = token();
    if (res.rfind("-Y ", 0) != 0) return true;  // stb rejects it itself
    char* rest = nullptr;
    long h = std::strtol(res.c_str() + 3, &rest, 10);
    while (*rest == ' ') ++rest;
    if (std::strncmp(rest, "+X ", 3) != 0) return true;
    long w = std::strtol(rest + 3, nullptr, 10);
    if (w < 8 || w >= 32768 || h <= 0 || h > (1 << 24)) return true;  // flat data, or stb refuses the size
    auto get = [&]() -> int { return p < b.size() ? b[p++] : -1; };
    for (int y = 0; y < h; ++y) {
        int c1 = get(), c2 = get(), len = get();
        if (c1 < 0 || c2 < 0 || len < 0) return false;
        if (c1 != 2 || c2 != 2 || (len & 0x80)) return true;  // stb switches to flat data: that path ends
        int lo = get();
        if (lo < 0 || ((len << 8) | lo) != w) return true;  // stb reports the error itself
        for (int k = 0; k < 4; ++k)
            for (int i = 0; i < w;) {
                int count = get();
                if (count <= 0) return false;  // 0: no progress; -1: past the end
                if (count > 128) {
                    count -= 128;
                    if (get() < 0) return false;
                } else {
                    for (int z = 0; z < count; ++z)
                        if (get() < 0) return false;
                }
                if (count > w - i) return true;  // stb reports the error itself
                i += count;
            }
    }
    return true;
}

Image loadImageFromMemory(std::span<const uint8_t> bytes, const std::string& name) {
    if (bytes.size() >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 && bytes[3] == 0x01) return loadExr(bytes, name);
    if (bytes.empty()) throw Error(name, "image file is empty");
    // stb takes any run of 0xFF fill bytes before D8 as the JPEG start, so check whatever begins with 0xFF.
    if (bytes.size() >= 2 && bytes[0] == 0xFF && !jpegHuffmanTablesValid(bytes))
        throw Error(name, "cannot decode image: corrupt JPEG (Huffman table larger than 256 symbols)");
    if (!hdrScanlinesTerminate(bytes)) throw Error(name, "cannot decode image: corrupt Radiance HDR (bad run length)");
    if (bytes.size() > size_t(INT32_MAX)) throw Error(name, "image file is too large");
    int w = 0, h = 0, comp = 0;
    auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    int len = int(bytes.size());
    if (!stbi_info_from_memory(data, len, &w, &h, &comp)) throw Error(name, fmt::format("cannot decode image: {}", stbi_failure_reason()));
    checkSize(w, h, name);
    Image img;
    if (stbi_is_hdr_from_memory(data, len)) {
        float* f = stbi_loadf_from_memory(data, len, &w, &h, &comp, 4);
        if (!f) throw Error(name, fmt::format("cannot decode image: {}", stbi_failure_reason()));
        img.type = Image::Type::F32;
        img.f32.assign(f, f + size_t(w) * h * 4);
        stbi_image_free(f);
    } else {
        stbi_uc* p = stbi_load_from_memory(data, len, &w, &h, &comp, 4);
        if (!p) throw Error(name, fmt::format("cannot decode image: {}", stbi_failure_reason()));
        img.type = Image::Type::U8;
        img.u8.assign(p, p + size_t(w) * h * 4);
        stbi_image_free(p);
    }
    img.width = w;
    img.height = h;
    return img;
}

Image loadImage(const fs::path& path) {
    std::vector<uint8_t> bytes = readBinaryFile(path);
    return loadImageFromMemory(bytes, path.string());
}

std::vector<uint8_t> encodePng(const Image& img) {
    if (img.type != Image::Type::U8) throw Error("png", "PNG output needs an 8-bit image");
    int len = 0;
    unsigned char* png = stbi_write_png_to_mem(img.u8.data(), img.width * 4, img.width, img.height, 4, &len);
    if (!png) throw Error("png", "PNG encoding failed");
    std::vector<uint8_t> bytes(png, png + len);
    STBIW_FREE(png);
    return bytes;
}

void writePng(const fs::path& path, const Image& img) {
    if (img.type != Image::Type::U8) throw Error(path.string(), "PNG output needs an 8-bit image");
    writeFileAtomic(path, encodePng(img));
}

// OpenEXR writes through this stream so the bytes go out through writeFileAtomic like every
// other output.
class MemoryOStream : public Imf::OStream {
public:
    explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
    void write(const char c[], int n) override {
        if (pos_ + uint64_t(n) > bytes.size()) bytes.resize(pos_ + uint64_t(n));
        std::memcpy(bytes.data() + pos_, c, size_t(n));
        pos_ += uint64_t(n);
    }
    uint64_t tellp() override { return pos_; }
    void seekp(uint64_t p) override { pos_ = p; }
    std::vector<uint8_t> bytes;

private:
    uint64_t pos_ = 0;
};

void writeExr(const fs::path& path, const Image& img) {
    if (img.type != Image::Type::F32) throw Error(path.string(), "EXR output needs a float image");
    std::vector<Imf::Rgba> px(size_t(img.width) * img.height);
    for (size_t i = 0; i < px.size(); ++i) px[i] = Imf::Rgba(img.f32[i * 4], img.f32[i * 4 + 1], img.f32[i * 4 + 2], img.f32[i * 4 + 3]);
    MemoryOStream stream(path.string());
    try {
        Imf::RgbaOutputFile file(stream, Imf::Header(img.width, img.height), Imf::WRITE_RGBA);
        file.setFrameBuffer(px.data(), 1, size_t(img.width));
        file.writePixels(img.height);
    } catch (const std::exception& e) { throw Error(path.string(), fmt::format("cannot write EXR: {}", e.what())); }
    writeFileAtomic(path, stream.bytes);
}

void checkImageExtension(const fs::path& path) {
    std::string ext = lowerExtension(path);
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
        throw Error(path.string(), fmt::format("cannot write images as '{}': use .png or .jpg", ext.empty() ? "(no extension)" : ext));
}

static void appendBytes(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
}

void writeImage(const fs::path& path, const Image& img) {
    checkImageExtension(path);
    if (lowerExtension(path) == ".png") return writePng(path, img);
    if (img.type != Image::Type::U8) throw Error(path.string(), "JPEG output needs an 8-bit image");
    std::vector<uint8_t> bytes;
    // stb_image_write's baseline JPEG; 4 components in, the alpha channel is ignored.
    if (!stbi_write_jpg_to_func(appendBytes, &bytes, img.width, img.height, 4, img.u8.data(), 95))
        throw Error(path.string(), "JPEG encoding failed");
    writeFileAtomic(path, bytes);
}

}  // namespace afterglow
