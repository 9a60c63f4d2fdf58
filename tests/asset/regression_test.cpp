// Inputs that crashed the parsers under fuzzing (fuzz/, docs/robustness.md), kept so they never
// do again: each must now give a clean error.
#include <gtest/gtest.h>

#include "asset/cube_lut.h"
#include "asset/scene.h"
#include "core/error.h"
#include "core/file.h"
#include "core/limits.h"
#include "core/sanitizer.h"
#include "support/gpu_fixture.h"  // containedUnderAsan, errorOf

using namespace afterglow;

static std::filesystem::path regression(const char* name) {
    return std::filesystem::path(AFTERGLOW_SOURCE_DIR) / "tests/regression" / name;
}

// Decodes a regression input as the image `name`; returns the error message ("" if accepted).
static std::string imageError(const char* file, const char* name) {
    std::vector<uint8_t> bytes = readBinaryFile(regression(file));
    return test::errorOf([&] { loadImageFromMemory(bytes, name); });
}

TEST(Regression, StbJpegHuffmanOverflowIsRejected) {
    // stb_image 2.27 wrote past its Huffman size list for this file (UBSan: index 257 out of bounds).
    // The second one declares a segment too short for its tables; stb reads them anyway.
    for (const char* f : {"image-stb-huffman-overflow.bin", "image-stb-huffman-overflow-2.bin"}) {
        std::string e = imageError(f, "x.jpg");
        EXPECT_NE(e.find("x.jpg: cannot decode image"), std::string::npos) << f << ": " << (e.empty() ? "accepted" : e);
    }
}

TEST(Regression, StbHdrRunLengthHangIsRejected) {
    // stb_image 2.27 looped forever on a zero run length in an RLE scanline (libFuzzer timeout).
    EXPECT_EQ(imageError("image-stb-hdr-rle-hang.bin", "x.hdr"), "x.hdr: cannot decode image: corrupt Radiance HDR (bad run length)");
    // The header ends at a line that starts with NUL, as in stb: found as a second hang.
    EXPECT_EQ(imageError("image-stb-hdr-nul-header-line-hang.bin", "y.hdr"),
              "y.hdr: cannot decode image: corrupt Radiance HDR (bad run length)");
    // A valid RLE HDR still loads (the guard walks the same scanlines).
    Image ok = loadImage(std::filesystem::path(AFTERGLOW_SOURCE_DIR) / "fuzz/corpus/image/tiny.hdr");
    EXPECT_EQ(ok.width, 8);
}

TEST(Regression, SetWithNonNumericArrayIndexIsAnError) {
    // std::stoul threw std::invalid_argument out of applyOverride (the CLI turned it into a
    // generic message; the fuzzer into a crash).
    Json doc = {{"lights", Json::array({Json::object()})}};
    EXPECT_THROW(applyOverride(doc, "lights.x=1", "post", {"lights"}), Error);
    EXPECT_THROW(applyOverride(doc, "lights.-1=1", "post", {"lights"}), Error);
    EXPECT_THROW(applyOverride(doc, "lights.99999999999999999999=1", "post", {"lights"}), Error);
    EXPECT_NO_THROW(applyOverride(doc, "lights.0.intensity=2", "post", {"lights"}));
}

TEST(Regression, FuzzedSceneOverrideFile) {
    std::string text = readTextFile(regression("scene-set-bad-index.bin"));
    std::string first = text.substr(0, text.find('\n'));
    Json doc = Json::parse(text.substr(text.find('\n') + 1));
    EXPECT_THROW(applyOverride(doc, first, "post", {"lights"}), Error) << first;
}

TEST(Regression, ExrDataWindowOverflowIsRejected) {
    // int overflow computing the pixel origin from a hostile data window (UBSan).
    std::vector<uint8_t> bytes = readBinaryFile(regression("image-exr-data-window-overflow.bin"));
    EXPECT_THROW(loadImageFromMemory(bytes, "x.exr"), Error);
}

TEST(Regression, PnmIsNotDecoded) {
    // stb's PNM header reader overflowed int on a long width (UBSan); PNM is not a format we take,
    // so its decoder is compiled out.
    std::string e = imageError("image-stb-pnm-size-overflow.bin", "x.ppm");
    EXPECT_EQ(e.rfind("x.ppm: cannot decode image: ", 0), 0u) << (e.empty() ? "accepted" : e);
}

TEST(Regression, ExrSeekPastTheEndIsAnError) {
    // A hostile offset table seeked OpenEXR to 2^64 - 1; our stream's bound check wrapped around
    // and it read before the buffer (UBSan pointer overflow; the ASan suite catches a relapse).
    std::vector<uint8_t> bytes = readBinaryFile(regression("image-exr-seek-wraparound.bin"));
    EXPECT_THROW(loadImageFromMemory(bytes, "x.exr"), Error);
}

namespace {
// Imports a fuzzer input (its first byte selected the format, here `ext`); returns the error message ("" if accepted).
std::string importFuzzedModel(const char* name, const char* ext) {
    std::vector<uint8_t> bytes = readBinaryFile(regression(name));
    // A directory of its own: ctest runs these tests side by side, and a shared file name let one
    // test import (or remove) another's input.
    test::TempDir dir;
    std::filesystem::path f = dir.path / (std::string("input") + ext);
    writeFileAtomic(f, std::span<const uint8_t>(bytes.data() + 1, bytes.size() - 1));
    return test::errorOf([&] {
        Scene s;
        importModel(s, f);
    });
}
std::string importFuzzedPly(const char* name) { return importFuzzedModel(name, ".ply"); }
}  // namespace

TEST(Regression, PlyWithoutEndHeaderIsRejected) {
    // assimp never returned on this header (libFuzzer timeout).
    EXPECT_NE(importFuzzedPly("model-ply-no-end-header-hang.bin").find("PLY header without end_header"), std::string::npos);
}

TEST(Regression, PlyEndHeaderFollowedByDataOnItsLineIsRejected) {
    // assimp never returned on "end_header\xff\xff\xff3 0" (libFuzzer timeout).
    EXPECT_NE(importFuzzedPly("model-ply-hang-2.bin").find("PLY end_header is not a line of its own"), std::string::npos);
}

TEST(Regression, PlyFaceWithoutIndicesIsRejectedBeforePostProcessing) {
    // assimp's SortByPType step read out of bounds (SEGV) on a face with no indices.
    EXPECT_NE(importFuzzedPly("model-ply-face-without-indices.bin").find("face 2 has no indices"), std::string::npos);
}

TEST(Regression, DaeThatAllocatesWithoutBoundIsStoppedByTheImportMemoryLimit) {
    // assimp's Collada reader grew its memory until std::bad_alloc, over a minute and the whole
    // machine's memory; the import's child process is held to limits().maxImportBytes.
    Limits l;
    l.maxImportBytes = size_t(256) << 20;
    l.maxImportSeconds = 10;  // see containedUnderAsan
    ScopedLimits scope(l);
    std::string e = importFuzzedModel("model-dae-unbounded-allocation.bin", ".dae");
    if (AFTERGLOW_ASAN && test::containedUnderAsan(e)) return;
    EXPECT_NE(e.find("assimp ran out of memory"), std::string::npos) << e;
}

TEST(Regression, PlyWithCapitalisedMagicIsCheckedToo) {
    // "Ply" without end_header: assimp reads "ply" in any case, and never returned on it.
    EXPECT_NE(importFuzzedPly("model-ply-capitalised-magic-hang.bin").find("PLY header without end_header"), std::string::npos);
}

TEST(Regression, CubeLutKeywordWithAWordTooManyIsAnError) {
    // The parser kept a line's first four words and read a fifth past them to name the word too
    // many after DOMAIN_MIN's three numbers (ASan: stack-buffer-overflow).
    std::filesystem::path f = regression("cube-lut-keyword-extra-word.bin");
    EXPECT_EQ(test::errorOf([&] { loadCubeLut(f); }), f.string() + ": line 2: DOMAIN_MIN needs 3 numbers; found more: '-0.1\\xd4\\xca'");
}
