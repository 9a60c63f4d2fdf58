// Colour grading: the defaults and an identity .cube LUT change nothing; a LUT that swaps red
// and blue swaps them; the GPU's LUT lookups match the CPU reference (asset/cube_lut.h) in both
// interpolations; white balance is the identity at its reference and warms or cools the way its
// setting says; the Planckian locus matches CIE illuminant A; saturation and contrast do what
// their definitions say.
#include "post/grading.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "asset/cube_lut.h"
#include "support/post_harness.h"

using namespace afterglow;
using namespace afterglow::test;

namespace {

std::vector<float> randomColours(int n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> img;
    for (int i = 0; i < n; ++i) img.insert(img.end(), {u(rng), u(rng), u(rng), 1.0f});
    return img;
}

std::vector<float> grade(const std::vector<float>& img, const post::GradingSettings& s) {
    post::SettingsOf<post::GradingSettings> settings(s);
    settings.value.enabled = true;
    return runPointwise(img, uint32_t(img.size() / 4), 1, {{"grading", &settings}});
}

// A .cube file of `f` on an n³ lattice, written to a temporary folder that is removed when the
// test program exits.
std::string writeCube(const std::string& name, int n, const std::function<glm::vec3(glm::vec3)>& f) {
    static const TempDir dir;
    std::filesystem::path p = dir.path / fmt::format("{}.cube", name);
    std::ofstream o(p);
    o << "TITLE \"" << name << "\"\n# made by grading_test\nLUT_3D_SIZE " << n << "\n";
    for (int b = 0; b < n; ++b)
        for (int g = 0; g < n; ++g)
            for (int r = 0; r < n; ++r) {
                glm::vec3 c = f(glm::vec3(r, g, b) / float(n - 1));
                o << fmt::format("{:.7f} {:.7f} {:.7f}\n", c.r, c.g, c.b);
            }
    return p.string();
}

void expectNear(const std::vector<float>& got, const std::vector<glm::vec3>& want, float tolerance, const std::string& what) {
    for (size_t i = 0; i < want.size(); ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(got[i * 4 + size_t(c)], want[i][c], tolerance) << what << " pixel " << i << " channel " << c;
}

std::vector<glm::vec3> rgbs(const std::vector<float>& img) {
    std::vector<glm::vec3> v;
    for (size_t i = 0; i < img.size(); i += 4) v.push_back({img[i], img[i + 1], img[i + 2]});
    return v;
}

}  // namespace

class Grading : public GpuTest {};

TEST_F(Grading, DefaultsChangeNothing) {
    std::vector<float> in = randomColours(256, 1);
    expectNear(grade(in, {}), rgbs(in), 1.0f / 255.0f, "defaults");
}

TEST_F(Grading, IdentityLutChangesNothingAtAnySizeAndInterpolation) {
    std::vector<float> in = randomColours(256, 2);
    for (int n : {2, 17, 33}) {
        for (auto interp : {post::LutInterpolation::trilinear, post::LutInterpolation::tetrahedral}) {
            post::GradingSettings s;
            s.lut.path = writeCube("identity", n, [](glm::vec3 c) { return c; });
            s.interpolation = interp;
            expectNear(grade(in, s), rgbs(in), 1.0f / 255.0f, fmt::format("identity {}³", n));
        }
    }
}

TEST_F(Grading, SwappingLutSwapsRedAndBlue) {
    std::vector<float> in = randomColours(128, 3);
    post::GradingSettings s;
    s.lut.path = writeCube("swap", 9, [](glm::vec3 c) { return glm::vec3(c.b, c.g, c.r); });
    std::vector<glm::vec3> want = rgbs(in);
    for (glm::vec3& c : want) std::swap(c.r, c.b);
    expectNear(grade(in, s), want, 1.0f / 255.0f, "swap");
}

TEST_F(Grading, LutLookupsMatchTheCpuReference) {
    // A non-linear look on a coarse lattice, where the two interpolations differ visibly.
    auto look = [](glm::vec3 c) { return glm::vec3(c.r * c.r, std::sqrt(c.g), 0.5f * (c.b + c.r * c.g)); };
    std::vector<float> in = randomColours(512, 4);
    for (bool tetra : {false, true}) {
        post::GradingSettings s;
        s.lut.path = writeCube("look", 5, look);
        s.interpolation = tetra ? post::LutInterpolation::tetrahedral : post::LutInterpolation::trilinear;
        CubeLut lut = loadCubeLut(s.lut.path);
        std::vector<glm::vec3> want;
        for (glm::vec3 c : rgbs(in)) want.push_back(sampleCubeLut(lut, c, tetra));
        // Output in half floats: 2^-11 relative.
        expectNear(grade(in, s), want, 1.0f / 1024.0f, tetra ? "tetrahedral" : "trilinear");
    }
}

TEST_F(Grading, TwoAndThirtyThreePointLutsOfOneFunctionAgreeWithinTheInterpolationBound) {
    // f(c) = c² per channel. Trilinear on a lattice of spacing h misses a function of second
    // derivative 2 by at most h²/8·2 per channel: 0.25 for 2 points (h = 1), 2.4e-4 for 33.
    auto square = [](glm::vec3 c) { return c * c; };
    std::vector<float> in = randomColours(256, 5);
    post::GradingSettings two, many;
    two.interpolation = many.interpolation = post::LutInterpolation::trilinear;
    two.lut.path = writeCube("square2", 2, square);
    many.lut.path = writeCube("square33", 33, square);
    std::vector<float> a = grade(in, two), b = grade(in, many);
    double worst = 0;
    for (size_t i = 0; i < in.size(); i += 4)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::abs(a[i + size_t(c)] - b[i + size_t(c)])));
    EXPECT_LE(worst, 0.25 + 2.5e-4 + 2.0 / 1024.0);
    EXPECT_GT(worst, 0.1) << "the coarse LUT is the linear ramp: it must differ from c² by about 0.25 at c = 1/2";
}

TEST_F(Grading, WhiteBalanceIsTheIdentityAtItsReferenceAndWarmsAboveIt) {
    glm::mat3 id = post::whiteBalance(6500.0f, 0.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(id[c][r], c == r ? 1.0f : 0.0f, 1e-5f);
    std::vector<float> grey = uniformImage(4, 1, glm::vec3(0.5f));
    auto ratio = [&](float kelvin, float tint) {
        post::GradingSettings s;
        s.temperature = kelvin;
        s.tint = tint;
        glm::vec3 c = rgbs(grade(grey, s))[0];
        return c;
    };
    glm::vec3 warm = ratio(9000.0f, 0.0f), cool = ratio(4000.0f, 0.0f), magenta = ratio(6500.0f, 0.5f);
    EXPECT_GT(warm.r / warm.b, 1.05f) << "a higher temperature setting warms";
    EXPECT_LT(cool.r / cool.b, 0.95f) << "a lower one cools";
    EXPECT_LT(magenta.g, 0.5f * (magenta.r + magenta.b) - 0.01f) << "a positive tint takes green away";
}

TEST_F(Grading, PlanckianLocusMatchesIlluminantA) {
    // CIE illuminant A is a black body at 2856 K: x = 0.44757, y = 0.40745 (CIE 15:2004, table T.3).
    glm::vec2 a = post::planckianXy(2856.0f);
    EXPECT_NEAR(a.x, 0.44757f, 1e-3f);
    EXPECT_NEAR(a.y, 0.40745f, 1e-3f);
}

TEST_F(Grading, SaturationZeroIsGreyAndContrastKeepsMidGrey) {
    std::vector<float> in = randomColours(64, 6);
    post::GradingSettings s;
    s.saturation = 0.0f;
    for (glm::vec3 c : rgbs(grade(in, s))) {
        EXPECT_NEAR(c.r, c.g, 1.0f / 255.0f);
        EXPECT_NEAR(c.g, c.b, 1.0f / 255.0f);
    }
    // 0.18 linear is 0.4614 encoded; contrast pivots on it and pushes the rest away from it.
    std::vector<float> ramp = {0.4614f, 0.4614f, 0.4614f, 1.0f, 0.25f, 0.25f, 0.25f, 1.0f, 0.75f, 0.75f, 0.75f, 1.0f};
    s = {};
    s.contrast = 2.0f;
    std::vector<glm::vec3> out = rgbs(grade(ramp, s));
    EXPECT_NEAR(out[0].r, 0.4614f, 2.0f / 255.0f);
    EXPECT_LT(out[1].r, 0.25f - 0.05f);
    EXPECT_GT(out[2].r, 0.75f + 0.05f);
}

TEST_F(Grading, BadLutsAreOneLineErrorsNamingTheFile) {
    post::GradingSettings s;
    s.lut.path = "/nonexistent/look.cube";
    std::string e = errorOf([&] { grade(uniformImage(2, 1, glm::vec3(0.5f)), s); });
    EXPECT_NE(e.find("/nonexistent/look.cube"), std::string::npos) << e;
    s.lut.path = writeCube("big", 129, [](glm::vec3 c) { return c; });
    e = errorOf([&] { grade(uniformImage(2, 1, glm::vec3(0.5f)), s); });
    EXPECT_NE(e.find("129"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}
