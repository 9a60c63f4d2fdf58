// The built-in demo renders with zero validation messages and matches the committed golden image
// within a tolerance (PSNR), never byte for byte.
#include <cmath>

#include "core/file.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
using namespace afterglow::test;

static double psnr(const Image& a, const Image& b) {
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.u8.size(); ++i) {
        if (i % 4 == 3) continue;
        double d = double(a.u8[i]) - double(b.u8[i]);
        se += d * d;
        ++n;
    }
    double mse = se / double(n);
    return mse == 0 ? 1e9 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

class Demo : public GpuTest {};

TEST_F(Demo, MatchesGoldenImage) {
    const std::filesystem::path golden = std::filesystem::path(AFTERGLOW_SOURCE_DIR) / "tests/golden/demo_256x144.png";
    Rendered r = renderWithPost(demoSceneDocument(), 256, 144);
    if (std::getenv("AFTERGLOW_UPDATE_GOLDEN")) writePng(golden, r.frame.ldr);
    Image ref = loadImage(golden);
    ASSERT_EQ(ref.width, 256);
    ASSERT_EQ(ref.height, 144);
    double p = psnr(r.frame.ldr, ref);
    RecordProperty("psnr_db", std::to_string(p));
    EXPECT_GT(p, 32.0) << "demo render drifted from tests/golden/demo_256x144.png; if intended, rerun with "
                          "AFTERGLOW_UPDATE_GOLDEN=1 and look at the new image";
}

TEST_F(Demo, EveryAntiAliasingModeRendersCleanly) {
    for (const char* aa : {"none", "ssaa", "msaa"}) {
        Json doc = demoSceneDocument();
        doc["render"]["aa"] = aa;
        Rendered r = renderWithPost(doc, 96, 54);
        double sum = 0;
        for (float v : r.frame.hdr.f32) sum += std::isfinite(v) ? 0.0 : 1.0;
        EXPECT_EQ(sum, 0.0) << aa << ": non-finite HDR values";
    }
}
