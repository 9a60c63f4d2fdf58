// .cube 3D LUTs: a LUT written as text reads back as its lattice (red fastest); sampling the
// identity returns its input and a LUT that swaps red and blue swaps them; trilinear and
// tetrahedral interpolation are exact on an affine map and within the linear-interpolation bound
// on a curved one; the domain maps onto the lattice and clamps outside it; everything the spec
// does not allow is a one-line error naming the file and the line.
#include "asset/cube_lut.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.h"

using namespace afterglow;

namespace {

// A LUT as .cube text; 9 significant digits give back the same float.
std::string cubeText(const CubeLut& lut, const std::string& header = "") {
    std::string s = header + fmt::format("LUT_3D_SIZE {}\n", lut.size);
    for (glm::vec3 v : lut.table) s += fmt::format("{:.9g} {:.9g} {:.9g}\n", v.r, v.g, v.b);
    return s;
}

// The LUT of f over the unit cube, N points a side.
template <class F>
CubeLut lutOf(uint32_t n, F f) {
    CubeLut lut = identityCubeLut(n);
    for (glm::vec3& v : lut.table) v = f(v);
    return lut;
}

std::vector<glm::vec3> randomColours(float lo = 0.0f, float hi = 1.0f, size_t count = 500) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<glm::vec3> c(count);
    for (glm::vec3& v : c) v = {u(rng), u(rng), u(rng)};
    return c;
}

float maxDiff(glm::vec3 a, glm::vec3 b) {
    glm::vec3 d = glm::abs(a - b);
    return std::max({d.r, d.g, d.b});
}

std::string parseError(const std::string& text) {
    try {
        parseCubeLut(text, "bad.cube");
    } catch (const Error& e) { return e.what(); }
    return "";
}

std::string rows(int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += "0 0 0\n";
    return s;
}

}  // namespace

TEST(CubeLut, WrittenAsTextReadsBackAsItsLattice) {
    for (uint32_t n : {2u, 33u}) {
        CubeLut id = identityCubeLut(n);
        CubeLut lut = parseCubeLut(cubeText(id), "identity.cube");
        EXPECT_EQ(lut.size, n);
        ASSERT_EQ(lut.table.size(), size_t(n) * n * n);
        EXPECT_TRUE(lut.table == id.table) << "size " << n;
        float step = 1.0f / float(n - 1);
        EXPECT_EQ(lut.table[1], glm::vec3(step, 0, 0)) << "red changes fastest";
        EXPECT_EQ(lut.table[n], glm::vec3(0, step, 0)) << "then green";
        EXPECT_EQ(lut.table[n * n], glm::vec3(0, 0, step)) << "then blue";
        EXPECT_EQ(lut.domainMin, glm::vec3(0.0f));
        EXPECT_EQ(lut.domainMax, glm::vec3(1.0f));
    }
}

TEST(CubeLut, ReadsTitleCommentsCrlfAndAByteOrderMark) {
    std::string text =
        "\xEF\xBB\xBF# written by hand\r\nTITLE \"Warm look\"\r\n\r\n  # indented comment\r\nLUT_3D_SIZE 2\r\nDOMAIN_MIN 0 0 0\r\n"
        "DOMAIN_MAX 1 1 1\r\n0 0 0\r\n1 0 0\r\n# between rows\r\n0 1 0\r\n1 1 0\r\n\t0  0\t1\r\n1 0 1\r\n\r\n0 1 1\r\n1 1 1";
    CubeLut lut = parseCubeLut(text, "warm.cube");
    EXPECT_EQ(lut.title, "Warm look");
    EXPECT_TRUE(lut.table == identityCubeLut(2).table);
    CubeLut range = parseCubeLut("LUT_3D_INPUT_RANGE -0.5 4\n" + cubeText(identityCubeLut(2)), "range.cube");
    EXPECT_EQ(range.domainMin, glm::vec3(-0.5f));
    EXPECT_EQ(range.domainMax, glm::vec3(4.0f));
    EXPECT_EQ(parseCubeLut("LUT_3D_SIZE 2\n" + rows(7) + "1e-400 -1e-50 3e-39\n", "tiny.cube").table[7], glm::vec3(0.0f, -0.0f, 3e-39f))
        << "an underflow reads as (nearly) 0";
    EXPECT_EQ(parseCubeLut("TITLE Warm look\n" + cubeText(identityCubeLut(2)), "bare.cube").title, "Warm look")
        << "some writers leave the title unquoted";
}

TEST(CubeLut, TheIdentityReturnsItsInput) {
    for (uint32_t n : {2u, 17u, 33u}) {
        CubeLut id = identityCubeLut(n);
        for (bool tetrahedral : {false, true})
            for (glm::vec3 c : randomColours())
                EXPECT_LE(maxDiff(sampleCubeLut(id, c, tetrahedral), c), 1e-6f)
                    << "size " << n << (tetrahedral ? " tetrahedral" : " trilinear");
    }
}

TEST(CubeLut, ALutThatSwapsRedAndBlueSwapsThem) {
    CubeLut swap = parseCubeLut(cubeText(lutOf(9, [](glm::vec3 v) { return glm::vec3(v.b, v.g, v.r); })), "swap.cube");
    for (bool tetrahedral : {false, true})
        for (glm::vec3 c : randomColours()) EXPECT_LE(maxDiff(sampleCubeLut(swap, c, tetrahedral), glm::vec3(c.b, c.g, c.r)), 1e-6f);
}

// Both interpolations are weighted means of the cell's corners whose weights reproduce the
// position itself, so any affine map (cross-channel mixing included) comes back exactly.
TEST(CubeLut, BothInterpolationsAreExactOnAnAffineMap) {
    glm::mat3 m(0.8f, 0.1f, -0.3f, 0.25f, 0.6f, 0.2f, -0.1f, 0.35f, 0.9f);
    auto f = [&](glm::vec3 v) { return m * v + glm::vec3(0.05f, -0.02f, 0.1f); };
    for (uint32_t n : {2u, 5u}) {
        CubeLut lut = lutOf(n, f);
        for (bool tetrahedral : {false, true})
            for (glm::vec3 c : randomColours()) EXPECT_LE(maxDiff(sampleCubeLut(lut, c, tetrahedral), f(c)), 1e-5f);
    }
}

// The affine and per-channel tests cannot tell the tetrahedra apart (any affine weighting passes
// them). One lit corner of a 2-point LUT can: trilinear weights are products of the fractions;
// tetrahedral picks the tetrahedron by the order of r, g, b, so white's weight is min(r, g, b),
// red's is max(0, r - max(g, b)), and a grey input sees only the black and white corners.
TEST(CubeLut, TetrahedralSplitsTheCubeAlongItsGreyDiagonal) {
    auto lit = [](uint32_t corner) {
        CubeLut lut = identityCubeLut(2);
        for (glm::vec3& v : lut.table) v = glm::vec3(0.0f);
        lut.table[corner] = glm::vec3(1.0f);
        return lut;
    };
    CubeLut white = lit(7), red = lit(1), yellow = lit(3);
    for (glm::vec3 c : randomColours()) {
        EXPECT_NEAR(sampleCubeLut(white, c, true).r, std::min({c.r, c.g, c.b}), 1e-6f);
        EXPECT_NEAR(sampleCubeLut(red, c, true).r, std::max(0.0f, c.r - std::max(c.g, c.b)), 1e-6f);
        EXPECT_NEAR(sampleCubeLut(yellow, c, true).r, std::max(0.0f, std::min(c.r, c.g) - c.b), 1e-6f);
        EXPECT_NEAR(sampleCubeLut(white, c, false).r, c.r * c.g * c.b, 1e-6f);
        EXPECT_NEAR(sampleCubeLut(red, c, false).r, c.r * (1.0f - c.g) * (1.0f - c.b), 1e-6f);
    }
    EXPECT_EQ(sampleCubeLut(yellow, glm::vec3(0.4f), true), glm::vec3(0.0f)) << "grey sees black and white only";
}

// f(c) = c*c per channel. A channel's output at the corners depends on that channel's coordinate
// only, and both interpolations' weights on the far side of an axis sum to the fraction along it,
// so both reduce to linear interpolation in that channel: the error is (x - x0)(x1 - x) * f''/2,
// at most h^2/8 * max|f''| = h^2/4 for spacing h. N = 2 (h = 1): 1/4, reached at 0.5; N = 33
// (h = 1/32): 1/4096. The two LUTs then agree within 1/4 + 1/4096.
TEST(CubeLut, ACurveStaysWithinTheLinearInterpolationBound) {
    auto square = [](glm::vec3 v) { return v * v; };
    CubeLut coarse = lutOf(2, square), fine = lutOf(33, square);
    const float slack = 1e-6f;
    for (bool tetrahedral : {false, true}) {
        float fineWorst = 0.0f;
        for (glm::vec3 c : randomColours()) {
            glm::vec3 a = sampleCubeLut(coarse, c, tetrahedral), b = sampleCubeLut(fine, c, tetrahedral);
            EXPECT_LE(maxDiff(a, square(c)), 0.25f + slack);
            EXPECT_LE(maxDiff(b, square(c)), 1.0f / 4096.0f + slack);
            EXPECT_LE(maxDiff(a, b), 0.25f + 1.0f / 4096.0f + slack);
            fineWorst = std::max(fineWorst, maxDiff(b, square(c)));
        }
        EXPECT_GT(fineWorst, 0.5f / 4096.0f) << "the bound is near what random colours reach";
        EXPECT_NEAR(sampleCubeLut(coarse, glm::vec3(0.5f), tetrahedral).r, 0.5f, 1e-6f) << "the 2-point bound is reached at 0.5";
    }
}

TEST(CubeLut, TheDomainMapsOntoTheLatticeAndClamps) {
    // The identity table over the domain -1..2: a colour c comes out as (c + 1) / 3.
    std::string table = cubeText(identityCubeLut(4));
    for (const char* domain : {"DOMAIN_MIN -1 -1 -1\nDOMAIN_MAX 2 2 2\n", "LUT_3D_INPUT_RANGE -1 2\n"}) {
        CubeLut lut = parseCubeLut(domain + table, "domain.cube");
        EXPECT_EQ(lut.domainMin, glm::vec3(-1.0f));
        EXPECT_EQ(lut.domainMax, glm::vec3(2.0f));
        for (bool tetrahedral : {false, true}) {
            for (glm::vec3 c : randomColours(-1.0f, 2.0f)) EXPECT_LE(maxDiff(sampleCubeLut(lut, c, tetrahedral), (c + 1.0f) / 3.0f), 1e-6f);
            EXPECT_LE(maxDiff(sampleCubeLut(lut, glm::vec3(-5.0f, 0.5f, 7.0f), tetrahedral), glm::vec3(0.0f, 0.5f, 1.0f)), 1e-6f)
                << "clamped outside the domain";
            EXPECT_EQ(sampleCubeLut(lut, glm::vec3(NAN), tetrahedral), glm::vec3(0.0f)) << "NaN goes to the domain's minimum";
        }
    }
}

TEST(CubeLut, MalformedFilesAreOneLineErrorsNamingTheLine) {
    struct Case {
        std::string text;
        int line;  // 0: a problem of the whole file
        std::string says;
    };
    const std::string size2 = "LUT_3D_SIZE 2\n";
    const std::vector<Case> cases = {
        {"LUT_3D_SIZE 1\n" + rows(1), 1, "LUT_3D_SIZE '1' is outside 2 to 256"},
        {"# big\nLUT_3D_SIZE 257\n", 2, "outside 2 to 256"},
        {"LUT_3D_SIZE 17.0\n", 1, "LUT_3D_SIZE needs a whole number, not '17.0'"},
        {"LUT_3D_SIZE\n", 1, "LUT_3D_SIZE needs 1 number, found 0"},
        {"TITLE \"no size\"\n", 0, "no LUT_3D_SIZE"},
        {rows(8), 1, "table data before LUT_3D_SIZE"},
        {"LUT_3D_SIZE 17\n" + rows(12), 0, "LUT_3D_SIZE 17 needs 4913 entries, found 12"},
        {size2 + rows(7), 0, "LUT_3D_SIZE 2 needs 8 entries, found 7"},
        {size2 + rows(8) + "\n# extra\n0 0 0\n", 12, "more than the 8 entries LUT_3D_SIZE 2 needs"},
        {size2 + "0 zero 0\n", 2, "'zero' is not a number"},
        {size2 + "0 0 0.5x\n", 2, "'0.5x' is not a number"},
        {size2 + "0 0 0 1\n", 2, "a table row needs 3 numbers; found more: '1'"},
        {size2 + "0 0 0 # inline comments are not in the spec\n", 2, "found more: '#'"},
        {size2 + "0 0\n", 2, "a table row needs 3 numbers, found 2"},
        {size2 + "0 nan 0\n", 2, "'nan' is not a finite number"},
        {size2 + "-inf 0 0\n", 2, "'-inf' is not a finite number"},
        {size2 + "1e39 0 0\n", 2, "'1e39' is out of a float's range"},
        {size2 + "1e999 0 0\n", 2, "'1e999' is out of a float's range"},
        {size2 + "0x1p3 0 0\n", 2, "'0x1p3' is not a number"},
        {size2 + "+1 0 0\n", 2, "'+1' is not a number"},
        {"DOMAIN_MIN 0 0.5 0\nDOMAIN_MAX 1 0.5 1\n" + size2 + rows(8), 2,
         "domain's minimum must be below its maximum (green: 0.5 is not below 0.5)"},
        {"DOMAIN_MIN 2 0 0\n" + size2, 1, "(red: 2 is not below 1)"},
        {"LUT_3D_INPUT_RANGE 1 -1\n" + size2 + rows(8), 1, "(red: 1 is not below -1)"},
        {"DOMAIN_MIN 0 0\n", 1, "DOMAIN_MIN needs 3 numbers, found 2"},
        {"DOMAIN_MIN 0 0 0 1\n", 1, "DOMAIN_MIN needs 3 numbers; found more: '1'"},  // found by fuzz_cube_lut
        {"LUT_3D_INPUT_RANGE 0 1 2 3 4\n", 1, "LUT_3D_INPUT_RANGE needs 2 numbers; found more: '2'"},
        {"LUT_1D_SIZE 1024\n", 1, "1D LUTs are not supported (LUT_1D_SIZE)"},
        {"TITLE \"a\"\nTITLE \"b\"\n", 2, "TITLE appears twice"},
        {size2 + "LUT_3D_SIZE 2\n", 2, "LUT_3D_SIZE appears twice"},
        {size2 + rows(1) + "DOMAIN_MAX 2 2 2\n" + rows(7), 3, "DOMAIN_MAX after the table data"},
        {"LUT_IN_VIDEO_RANGE\n" + size2, 1, "unknown keyword 'LUT_IN_VIDEO_RANGE'"},
        {size2 + "abc 0 0\n", 2, "unknown keyword 'abc'"},
        {"TITLE \"a\" b\n", 1, "TITLE needs a string in double quotes"},
        {"DOMAIN_MIN 0 0 0\nLUT_3D_INPUT_RANGE 0 1\n", 2, "both set the domain"},
        {size2 + "0 0 \x01\x7f\n", 2, "'\\x01\\x7f' is not a number"},
    };
    for (const Case& c : cases) {
        std::string e = parseError(c.text);
        std::string prefix = c.line ? fmt::format("bad.cube: line {}: ", c.line) : "bad.cube: ";
        EXPECT_EQ(e.rfind(prefix, 0), 0u) << e << "\n  expected to start with " << prefix;
        EXPECT_NE(e.find(c.says), std::string::npos) << e << "\n  expected to say " << c.says;
        EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
    }
}

TEST(CubeLut, LoadingNamesThePath) {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("afterglow-cube-lut-test-{}", ::getpid());
    std::filesystem::create_directories(dir);
    std::filesystem::path missing = dir / "missing.cube", bad = dir / "bad.cube", good = dir / "good.cube";
    try {
        loadCubeLut(missing);
        FAIL() << "a missing file loads";
    } catch (const Error& e) { EXPECT_EQ(std::string(e.what()), missing.string() + ": file not found"); }
    std::ofstream(bad) << "LUT_3D_SIZE 2\n0 0 junk\n";
    try {
        loadCubeLut(bad);
        FAIL() << "a broken file loads";
    } catch (const Error& e) { EXPECT_EQ(std::string(e.what()), bad.string() + ": line 2: 'junk' is not a number"); }
    std::ofstream(good) << cubeText(identityCubeLut(3), "TITLE \"three\"\n");
    EXPECT_EQ(loadCubeLut(good).title, "three");
    std::filesystem::remove_all(dir);
}

TEST(CubeLut, IdentityRefusesASizeOutsideTheSpecAndAnEmptyLutLeavesColours) {
    EXPECT_THROW(identityCubeLut(1), Error);
    EXPECT_THROW(identityCubeLut(257), Error);
    EXPECT_EQ(identityCubeLut(2).table.size(), 8u);
    EXPECT_EQ(sampleCubeLut(CubeLut{}, glm::vec3(0.3f, 0.6f, 0.9f), true), glm::vec3(0.3f, 0.6f, 0.9f));
}
