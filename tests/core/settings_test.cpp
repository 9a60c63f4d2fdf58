#include <gtest/gtest.h>

#include "core/settings.h"

using namespace afterglow;

TEST(Settings, OverrideFallsBackToPost) {
    Json doc = {{"render", {{"aa", "none"}}}};
    applyOverride(doc, "render.aa=msaa", "post", {"render", "post"});
    applyOverride(doc, "bloom.intensity=0.1", "post", {"render", "post"});
    EXPECT_EQ(doc["render"]["aa"], "msaa");
    EXPECT_FLOAT_EQ(doc["post"]["bloom"]["intensity"].get<float>(), 0.1f);
}
