#include "core/settings.h"

#include <gtest/gtest.h>

using namespace afterglow;

TEST(Settings, OverrideFallsBackToPost) {
    Json doc = {{"render", {{"aa", "none"}}}};
    applyOverride(doc, "render.aa=msaa", "post", {"render", "post"});
    applyOverride(doc, "bloom.intensity=0.1", "post", {"render", "post"});
    EXPECT_EQ(doc["render"]["aa"], "msaa");
    EXPECT_FLOAT_EQ(doc["post"]["bloom"]["intensity"].get<float>(), 0.1f);
}

namespace {
enum class Shape { round, square, star };
AFTERGLOW_CHOICE(Shape, "round", "square", "star")

struct ShapeSettings {
    Shape shape = Shape::square;
    template <class V>
    void visit(V& v) {
        v.choice("shape", shape);
    }
};
}  // namespace

// A choice is an enum in the code and its name in JSON, both ways, with the old error form.
TEST(Settings, TypedChoicesReadAndWriteTheirNames) {
    EXPECT_STREQ(nameOf(Shape::star), "star");
    Shape s = Shape::round;
    EXPECT_TRUE(parseChoice("star", s));
    EXPECT_EQ(s, Shape::star);
    EXPECT_FALSE(parseChoice("hexagon", s));

    ShapeSettings settings;
    EXPECT_EQ(writeSettings(settings), (Json{{"shape", "square"}}));
    readSettings(Json{{"shape", "round"}}, "vignette", "scene.json", settings);
    EXPECT_EQ(settings.shape, Shape::round);
    try {
        readSettings(Json{{"shape", "oval"}}, "vignette", "scene.json", settings);
        ADD_FAILURE() << "accepted 'oval'";
    } catch (const Error& e) { EXPECT_STREQ(e.what(), "scene.json: vignette.shape: 'oval' is not one of: round, square, star"); }
    EXPECT_EQ(settings.shape, Shape::round) << "a rejected name leaves the value";
}

namespace {
struct ToleranceSettings {
    float tolerance = 0.1f;
    template <class V>
    void visit(V& v) {
        v.field("tolerance", tolerance, 0.001f, 10.0f);
    }
};
}  // namespace

// A bound is accepted as written: 0.001 (a double just below the float 0.001f) and 10 are in
// [0.001, 10]; just outside either is refused, naming the value and the range.
TEST(Settings, FloatBoundsAcceptTheValuesTheyName) {
    ToleranceSettings t;
    readSettings(Json{{"tolerance", 0.001}}, "taa", "s.json", t);
    EXPECT_FLOAT_EQ(t.tolerance, 0.001f);
    readSettings(Json{{"tolerance", 10}}, "taa", "s.json", t);
    EXPECT_FLOAT_EQ(t.tolerance, 10.0f);
    for (double bad : {0.0009, 10.001, 1e300}) try {
            readSettings(Json{{"tolerance", bad}}, "taa", "s.json", t);
            ADD_FAILURE() << "accepted " << bad;
        } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("s.json: taa.tolerance: "), std::string::npos) << e.what(); }
}
