// SMAA (post/smaa.h): facts about its pixels and its tables. On a set of edges at several angles
// it comes much closer to the frame supersampled 4×4 than no anti-aliasing, as close as FXAA;
// on a shallow staircase it comes closer to the exact coverage than FXAA, by nearly half; it
// keeps most of one-pixel strokes (text); both edge detections
// change edge pixels and leave flat areas alone, and colour detection sees an edge of equal
// luma that luma detection cannot; the generated area and search textures hold the values the
// geometry of their patterns gives.
#include "post/smaa.h"

#include <gtest/gtest.h>

#include <cmath>

#include "post/fxaa.h"
#include "post/smaa_textures.h"
#include "render/renderer.h"
#include "support/gpu_fixture.h"
#include "support/post_harness.h"

using namespace afterglow;
namespace smaa = afterglow::post::smaa;

namespace {

class Smaa : public test::GpuTest {};

constexpr uint32_t kSmaaW = 64, kSmaaH = 48;

// Emissive shapes on a dark sky: a nearly horizontal slab (4°), slabs at 27°, 45° and 70°, and a
// sphere (every angle), so that long and short steps, diagonals and curves all occur.
Json edgeScene(const Json& render = Json::object()) {
    auto emissive = [](double r, double g, double b) { return Json{{"emissive", {r, g, b}}, {"base_color", {0, 0, 0}}}; };
    auto slab = [&](double angle, Json scale, Json position, Json material) {
        return Json{{"shape", "box"}, {"rotation", {0, 0, angle}}, {"scale", scale}, {"position", position}, {"material", material}};
    };
    Json doc = {{"models",
                 {slab(4, {1.5, 0.25, 0.1}, {-0.25, 0.62, 0}, emissive(1, 1, 1)),
                  slab(27, {0.55, 0.3, 0.1}, {-0.8, -0.35, 0}, emissive(1, 0.6, 0.2)),
                  slab(45, {0.3, 0.3, 0.1}, {0.05, -0.5, 0}, emissive(0.3, 0.8, 1)),
                  slab(70, {0.6, 0.18, 0.1}, {0.95, -0.2, 0}, emissive(0.9, 0.9, 0.3)),
                  {{"shape", "sphere"}, {"scale", 0.28}, {"position", {0.45, 0.15, -0.2}}, {"material", emissive(0.2, 0.9, 0.4)}}}},
                {"environment", {{"color", {0.02, 0.03, 0.05}}, {"ibl", false}}},
                {"camera", {{"position", {0, 0, -3}}, {"target", {0, 0, 0}}, {"fov", 40.0}}},
                {"render", {{"ambient", 0.0}}}};
    for (auto& [k, v] : render.items()) doc["render"][k] = v;
    return doc;
}

// One frame with exactly `effects` on (the tone mapper off: clamp and encode).
Image renderWith(const Json& doc, const std::string& effects, const std::function<void(post::ChainSettings&)>& tweak = {}) {
    Scene scene = parseScene(doc, "");
    return test::renderEffects(scene, kSmaaW, kSmaaH, effects, 1, tweak);
}

double meanError(const Image& a, const Image& b, const std::vector<bool>& mask = {}) { return test::meanRgbError(a, b, mask); }

}  // namespace

// With the effect off (addSmaa returning its input) SMAA's error is the unfiltered one and every
// expectation fails. Against FXAA (Lottes's, searching across the edge) it is level here: 2.11
// against 2.10 of 255 on the whole image; the shallow staircase below is where SMAA is ahead.
TEST_F(Smaa, LowersEdgeErrorAgainstSupersamplingAsMuchAsFxaa) {
    Image ref = renderWith(edgeScene({{"aa", "ssaa"}, {"ssaa_factor", 4}}), "none");
    Image none = renderWith(edgeScene(), "none"), fxaa = renderWith(edgeScene(), "fxaa"), luma = renderWith(edgeScene(), "smaa");
    Image color =
        renderWith(edgeScene(), "smaa", [](post::ChainSettings& s) { s.get<post::SmaaSettings>().variant = post::SmaaEdges::color; });
    std::vector<bool> edge(size_t(kSmaaW) * kSmaaH);  // where the unfiltered frame is off by more than 8 of 255
    for (size_t px = 0; px < edge.size(); ++px)
        for (size_t c = 0; c < 3; ++c) edge[px] = edge[px] || std::abs(int(none.u8[px * 4 + c]) - int(ref.u8[px * 4 + c])) > 8;
    double eNone = meanError(none, ref), eFxaa = meanError(fxaa, ref), eLuma = meanError(luma, ref), eColor = meanError(color, ref);
    RecordProperty("error_none", std::to_string(eNone));
    RecordProperty("error_fxaa", std::to_string(eFxaa));
    RecordProperty("error_smaa_luma", std::to_string(eLuma));
    RecordProperty("error_smaa_color", std::to_string(eColor));
    double edgeNone = meanError(none, ref, edge), edgeFxaa = meanError(fxaa, ref, edge), edgeLuma = meanError(luma, ref, edge);
    RecordProperty("edge_error_none", std::to_string(edgeNone));
    RecordProperty("edge_error_fxaa", std::to_string(edgeFxaa));
    RecordProperty("edge_error_smaa_luma", std::to_string(edgeLuma));
    EXPECT_LT(eLuma, 1.05 * eFxaa) << "smaa " << eLuma << " fxaa " << eFxaa << " none " << eNone;
    EXPECT_LT(eColor, 1.05 * eFxaa) << "smaa color " << eColor << " fxaa " << eFxaa;
    EXPECT_LT(eLuma, 0.8 * eNone) << "smaa " << eLuma << " none " << eNone;
    EXPECT_LT(edgeLuma, 0.6 * edgeNone) << "on the aliased pixels: smaa " << edgeLuma << " fxaa " << edgeFxaa << " none " << edgeNone;
}

namespace {

// 5 × 7 glyphs with one-pixel strokes, straight and diagonal: H E L T X N A Z.
const char* const kGlyphs[8][7] = {
    {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}, {"#####", "#....", "#....", "####.", "#....", "#....", "#####"},
    {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}, {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."},
    {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}, {"#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#", "#...#"},
    {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}, {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}};

constexpr int kTextBottom = 22;  // rows [0, 22) hold text, the rows below a staircase

struct TextImage {
    std::vector<float> rgba;          // the input, 0..1
    std::vector<float> staircaseRef;  // the staircase's exact coverage (rows >= kTextBottom)
};

// Two lines of text: white on black, and light grey on dark grey. Below them an aliased edge of
// slope 1/4 (a staircase with 4-pixel steps), white under the line.
TextImage textImage() {
    TextImage t;
    t.rgba.assign(size_t(kSmaaW) * kSmaaH * 4, 1.0f);
    t.staircaseRef.assign(size_t(kSmaaW) * kSmaaH, 0.0f);
    auto set = [&](int x, int y, float v) {
        for (int c = 0; c < 3; ++c) t.rgba[(size_t(y) * kSmaaW + size_t(x)) * 4 + size_t(c)] = v;
    };
    for (int y = 0; y < int(kSmaaH); ++y)
        for (int x = 0; x < int(kSmaaW); ++x) set(x, y, y < kTextBottom / 2 ? 0.0f : y < kTextBottom ? 0.15f : 0.0f);
    for (int line = 0; line < 2; ++line)
        for (int g = 0; g < 8; ++g)
            for (int row = 0; row < 7; ++row)
                for (int col = 0; col < 5; ++col)
                    if (kGlyphs[g][row][col] == '#') set(4 + 7 * g + col, 2 + 11 * line + row, line == 0 ? 1.0f : 0.75f);
    for (int y = kTextBottom; y < int(kSmaaH); ++y)
        for (int x = 0; x < int(kSmaaW); ++x) {
            auto below = [](double px, double py) { return py > 28.0 + 0.25 * px; };
            set(x, y, below(x + 0.5, y + 0.5) ? 1.0f : 0.0f);
            int inside = 0;  // 32 × 32 samples of the pixel: its coverage
            for (int i = 0; i < 32; ++i)
                for (int j = 0; j < 32; ++j) inside += below(x + (i + 0.5) / 32.0, y + (j + 0.5) / 32.0);
            t.staircaseRef[size_t(y) * kSmaaW + size_t(x)] = float(inside) / 1024.0f;
        }
    return t;
}

// Mean |a − b| of the red channel (0..255) over rows [y0, y1).
double rowsError(const std::vector<float>& a, const std::vector<float>& b, int y0, int y1, bool bIsCoverage = false) {
    double sum = 0.0;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < int(kSmaaW); ++x) {
            size_t px = size_t(y) * kSmaaW + size_t(x);
            sum += std::abs(a[px * 4] - (bIsCoverage ? b[px] : b[px * 4]));
        }
    return 255.0 * sum / double((y1 - y0) * int(kSmaaW));
}

// The mean value of the strokes of the first (white on black) line: 255 when untouched.
double strokeLevel(const std::vector<float>& out, const std::vector<float>& in) {
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < kTextBottom / 2; ++y)
        for (int x = 0; x < int(kSmaaW); ++x)
            if (in[(size_t(y) * kSmaaW + size_t(x)) * 4] > 0.5f) {
                sum += out[(size_t(y) * kSmaaW + size_t(x)) * 4];
                ++n;
            }
    return 255.0 * sum / n;
}

std::vector<float> runSmaa(const std::vector<float>& in, const post::SmaaSettings& s = {}) {
    return test::runEffect(in, kSmaaW, kSmaaH, [&](post::PostContext& pc, graph::ResourceId r) { return post::addSmaa(pc, r, s); });
}

}  // namespace

// Pixel-aligned one-pixel strokes are already exact: any change is error. SMAA keeps most of
// them: it only blends along edge lines it recognises, and what it takes is the reference's
// rounding of free stroke ends (u-shapes; the Python transliteration of iryoku/smaa's
// SMAA.hlsl used to check this implementation gives the same 195 of 255). FXAA keeps more of
// these strokes (216) but smooths the staircase less (0.61 against SMAA's 0.33). So the test
// holds SMAA to a stroke level and to smoothing the staircase better than FXAA, and records the
// rest. With the effect off the strokes are untouched but the staircase is not smoothed, and the
// staircase expectations fail.
TEST_F(Smaa, KeepsMostOfOnePixelStrokesAndSmoothsAStaircaseBetterThanFxaa) {
    TextImage t = textImage();
    std::vector<float> smaaOut = runSmaa(t.rgba);
    std::vector<float> fxaaOut = test::runEffect(
        t.rgba, kSmaaW, kSmaaH, [](post::PostContext& pc, graph::ResourceId r) { return post::addFxaa(pc, r, post::FxaaSettings{}); });
    double textSmaa = rowsError(smaaOut, t.rgba, 0, kTextBottom), textFxaa = rowsError(fxaaOut, t.rgba, 0, kTextBottom);
    double levelSmaa = strokeLevel(smaaOut, t.rgba), levelFxaa = strokeLevel(fxaaOut, t.rgba);
    double stairNone = rowsError(t.rgba, t.staircaseRef, kTextBottom, kSmaaH, true);
    double stairSmaa = rowsError(smaaOut, t.staircaseRef, kTextBottom, kSmaaH, true);
    double stairFxaa = rowsError(fxaaOut, t.staircaseRef, kTextBottom, kSmaaH, true);
    RecordProperty("text_change_smaa", std::to_string(textSmaa));
    RecordProperty("text_change_fxaa", std::to_string(textFxaa));
    RecordProperty("stroke_level_smaa", std::to_string(levelSmaa));
    RecordProperty("stroke_level_fxaa", std::to_string(levelFxaa));
    RecordProperty("staircase_error_none", std::to_string(stairNone));
    RecordProperty("staircase_error_smaa", std::to_string(stairSmaa));
    RecordProperty("staircase_error_fxaa", std::to_string(stairFxaa));
    EXPECT_GT(levelSmaa, 0.7 * 255.0) << "stroke level: smaa " << levelSmaa << " fxaa " << levelFxaa << " (of 255)";
    EXPECT_LT(textSmaa, 16.0) << "text: mean |change| of 255, smaa " << textSmaa << " fxaa " << textFxaa;
    EXPECT_LT(stairSmaa, 0.5 * stairNone) << "staircase: smaa " << stairSmaa << " none " << stairNone;
    EXPECT_LT(stairSmaa, 0.6 * stairFxaa) << "staircase: smaa " << stairSmaa << " fxaa " << stairFxaa;
}

// With the effect off nothing changes and the `changed` expectations fail.
TEST_F(Smaa, BothEdgeDetectionsChangeEdgePixelsAndNotFlatAreas) {
    Image none = renderWith(edgeScene(), "none");
    auto flat = [&](int x, int y) {  // the pixel and its 8 neighbours are the same colour
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int u = std::clamp(x + dx, 0, int(kSmaaW) - 1), v = std::clamp(y + dy, 0, int(kSmaaH) - 1);
                for (int c = 0; c < 3; ++c)
                    if (none.u8[(size_t(v) * kSmaaW + size_t(u)) * 4 + size_t(c)] !=
                        none.u8[(size_t(y) * kSmaaW + size_t(x)) * 4 + size_t(c)])
                        return false;
            }
        return true;
    };
    for (post::SmaaEdges variant : {post::SmaaEdges::luma, post::SmaaEdges::color}) {
        Image out = renderWith(edgeScene(), "smaa", [&](post::ChainSettings& s) { s.get<post::SmaaSettings>().variant = variant; });
        int changed = 0, flatChanged = 0, flatCount = 0;
        for (int y = 0; y < int(kSmaaH); ++y)
            for (int x = 0; x < int(kSmaaW); ++x) {
                size_t i = (size_t(y) * kSmaaW + size_t(x)) * 4;
                bool differs = out.u8[i] != none.u8[i] || out.u8[i + 1] != none.u8[i + 1] || out.u8[i + 2] != none.u8[i + 2];
                changed += differs;
                if (flat(x, y)) {
                    ++flatCount;
                    flatChanged += differs;
                }
            }
        const char* name = nameOf(variant);
        RecordProperty(std::string("changed_pixels_") + name, changed);
        EXPECT_GT(flatCount, int(kSmaaW * kSmaaH) / 2) << name;
        EXPECT_EQ(flatChanged, 0) << name << ": flat pixels changed";
        EXPECT_GT(changed, 60) << name << ": edge pixels changed";
    }
}

// A tilted edge between two colours of equal luma: only colour detection sees it. With the
// effect off neither changes anything and the colour expectation fails.
TEST_F(Smaa, ColorDetectionSeesAnEdgeOfEqualLuma) {
    std::vector<float> img(size_t(kSmaaW) * kSmaaH * 4, 1.0f);
    const float kRed[3] = {0.8f, 0.2f, 0.2f};
    const float lumaRed = 0.2126f * 0.8f + 0.7152f * 0.2f + 0.0722f * 0.2f;
    const float kGreen[3] = {0.2f, (lumaRed - 0.2126f * 0.2f - 0.0722f * 0.2f) / 0.7152f, 0.2f};  // the same luma
    for (int y = 0; y < int(kSmaaH); ++y)
        for (int x = 0; x < int(kSmaaW); ++x)
            for (int c = 0; c < 3; ++c)
                img[(size_t(y) * kSmaaW + size_t(x)) * 4 + size_t(c)] = (y + 0.5 > 10.0 + 0.4 * (x + 0.5) ? kRed : kGreen)[c];
    auto changedPixels = [&](post::SmaaEdges variant) {
        post::SmaaSettings s;
        s.variant = variant;
        std::vector<float> out = runSmaa(img, s);
        int n = 0;
        for (size_t px = 0; px < size_t(kSmaaW) * kSmaaH; ++px) n += std::abs(out[px * 4] - img[px * 4]) > 1.5f / 255.0f;
        return n;
    };
    int luma = changedPixels(post::SmaaEdges::luma), color = changedPixels(post::SmaaEdges::color);
    EXPECT_EQ(luma, 0) << "luma detection cannot see an edge of equal luma";
    EXPECT_GT(color, 20) << "colour detection smooths it";
}

// ---- The generated textures -------------------------------------------------------------------

TEST(SmaaTextures, OrthogonalAreasMatchTheirGeometry) {
    // An L (crossing edge below the left end): the line runs from half a pixel below the edge at
    // the left end to the edge at the middle, so column i covers 1/2 − (i + 1/2)/d below it.
    for (int left = 0; left < 8; ++left)
        for (int right = left + 1; right < 16; ++right) {
            double d = left + right + 1;
            if (left + 1 > d / 2) continue;  // the column reaches past the middle
            glm::dvec2 a = smaa::orthoArea(smaa::kDown, smaa::kNone, left, right, 0.0);
            EXPECT_NEAR(a.x, 0.5 - (left + 0.5) / d, 1e-12) << left << " " << right;
            EXPECT_EQ(a.y, 0.0);
        }
    // Beyond the middle an L is not filtered (it meets the straight line there).
    EXPECT_EQ(smaa::orthoArea(smaa::kDown, smaa::kNone, 9, 2, 0.0), glm::dvec2(0.0));
    // A Z (up at the left end, down at the right) runs from +1/2 to −1/2 over the whole line.
    glm::dvec2 z = smaa::orthoArea(smaa::kUp, smaa::kDown, 1, 8, 0.0);
    EXPECT_NEAR(z.y, 0.5 - 1.5 / 10.0, 1e-12);
    EXPECT_EQ(z.x, 0.0);
    // A one-pixel L: a triangle of legs 1/2 and 1/2.
    EXPECT_NEAR(smaa::orthoArea(smaa::kDown, smaa::kNone, 0, 0, 0.0).x, 0.125, 1e-12);
    // No crossing edges, or crossings both ways at both ends: nothing to revectorise.
    for (auto e : {smaa::kNone, smaa::kBoth})
        for (int l = 0; l < 20; l += 3) EXPECT_EQ(smaa::orthoArea(e, e, l, 20 - l, 0.0), glm::dvec2(0.0));
}

TEST(SmaaTextures, OrthogonalAreasAreSymmetric) {
    for (double offset : smaa::kOrthoOffsets)
        for (int l = 0; l < 30; ++l)
            for (int r = 0; r < 30; ++r)
                for (auto le : {smaa::kNone, smaa::kUp, smaa::kDown, smaa::kBoth})
                    for (auto re : {smaa::kNone, smaa::kUp, smaa::kDown, smaa::kBoth}) {
                        // Mirrored left to right: the same pixel seen from the other end.
                        glm::dvec2 a = smaa::orthoArea(le, re, l, r, offset), m = smaa::orthoArea(re, le, r, l, offset);
                        EXPECT_NEAR(a.x, m.x, 1e-9) << le << re << " " << l << " " << r << " " << offset;
                        EXPECT_NEAR(a.y, m.y, 1e-9);
                        if (offset != 0.0) continue;
                        // Flipped up and down: the two sides swap.
                        auto flip = [](smaa::OrthoEnd e) { return e == smaa::kUp ? smaa::kDown : e == smaa::kDown ? smaa::kUp : e; };
                        glm::dvec2 f = smaa::orthoArea(flip(le), flip(re), l, r, 0.0);
                        EXPECT_NEAR(a.x, f.y, 1e-9);
                        EXPECT_NEAR(a.y, f.x, 1e-9);
                    }
}

TEST(SmaaTextures, DiagonalAreasMatchTheirGeometry) {
    for (int l = 0; l < smaa::kDiagCell; ++l)
        for (int r = 0; r < smaa::kDiagCell; ++r) {
            // Crossing codes that fix both ends on the line y = x − 1, through the pixel's corners:
            // it halves the pixel and misses the one across the edge.
            glm::dvec2 a = smaa::diagArea(1, 2, l, r, {0, 0});
            EXPECT_NEAR(a.x, 0.5, 1e-12) << l << " " << r;
            EXPECT_NEAR(a.y, 0.0, 1e-12);
            // No crossing edges: y = x (which halves the pixel across the edge) and y = x − 1,
            // averaged.
            glm::dvec2 n = smaa::diagArea(0, 0, l, r, {0, 0});
            EXPECT_NEAR(n.x, 0.25, 1e-12);
            EXPECT_NEAR(n.y, 0.25, 1e-12);
        }
}

TEST(SmaaTextures, AreaTextureLayout) {
    const std::vector<uint8_t>& tex = smaa::areaTexture();
    ASSERT_EQ(tex.size(), size_t(smaa::kAreaWidth) * smaa::kAreaHeight * 2);
    auto at = [&](int x, int y) {
        return glm::ivec2(tex[(size_t(y) * smaa::kAreaWidth + size_t(x)) * 2], tex[(size_t(y) * smaa::kAreaWidth + size_t(x)) * 2 + 1]);
    };
    // Orthogonal cell (down, none), texel (1, 2): distances 1 and 4, an L of 6 pixels: 1/2 − 1.5/6.
    EXPECT_EQ(at(16 * smaa::kDown + 1, 16 * smaa::kNone + 2), glm::ivec2(64, 0));
    // The same in the rows of subsample offset 0.25 (row block 2): the line sits a quarter higher.
    glm::dvec2 shifted = smaa::orthoArea(smaa::kDown, smaa::kNone, 1, 4, 0.25);
    EXPECT_EQ(at(16 * smaa::kDown + 1, 2 * 80 + 2).x, int(std::lround(255.0 * shifted.x)));
    // Diagonal cell (1, 2) at any distances: 0.5 on one side.
    EXPECT_EQ(at(80 + 20 * 1 + 7, 20 * 2 + 3), glm::ivec2(128, 0));
    // The grid's unused rows and columns (code 2 of the orthogonal cells) stay zero.
    for (int i = 0; i < 16; ++i) EXPECT_EQ(at(32 + i, 5 + i), glm::ivec2(0)) << i;
}

TEST(SmaaTextures, SearchTextureHoldsTheLastStepsLength) {
    const std::vector<uint8_t>& tex = smaa::searchTexture();
    ASSERT_EQ(tex.size(), size_t(smaa::kSearchWidth) * smaa::kSearchHeight);
    auto at = [&](int x, int y) { return int(tex[size_t(y) * smaa::kSearchWidth + size_t(x)]); };
    // Row 0 is a fetch with all four edges along the line (32/32), column 0 none crossing: both
    // pixels of the last step belong to the line, leftward and rightward (column 33).
    EXPECT_EQ(at(0, 0), 254);
    EXPECT_EQ(at(33, 0), 254);
    // Only the near pixel of the line's row (21/32: row 11): one pixel.
    EXPECT_EQ(at(0, 11), 127);
    // A crossing edge at the near column of the line's row (21/32): leftward the near pixel still
    // counts, rightward the line ends before it.
    EXPECT_EQ(at(21, 0), 127);
    EXPECT_EQ(at(33 + 21, 0), 0);
    // A crossing edge at the far column only (7/32) stops a rightward search after one pixel, and
    // does not stop a leftward one.
    EXPECT_EQ(at(33 + 7, 0), 127);
    EXPECT_EQ(at(7, 0), 254);
    for (uint8_t v : tex) EXPECT_TRUE(v == 0 || v == 127 || v == 254) << int(v);
    EXPECT_EQ(smaa::searchAdvance(0, 0xf, false), 2);
    EXPECT_EQ(smaa::searchAdvance(0, 0x4, true), 0) << "no edge at the near pixel: the step did not count";
}
