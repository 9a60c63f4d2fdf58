// The study's cross-scene summary: each method's error and cost averaged over the views that ran
// it, per scene too, and the Pareto front (no other method as cheap and as close).
#include <gtest/gtest.h>

#include "analysis/report.h"

using namespace afterglow::analysis;

namespace {

StudyEntry aa(const std::string& scene, const std::string& method, double flip, double ms) {
    StudyEntry e;
    e.scene = scene;
    e.camera = "cam0";
    e.name = method;
    e.group = "aa";
    e.reference = "aa reference (ssaa 4x4)";
    e.flip = flip;
    e.gpuMs = ms;
    return e;
}

}  // namespace

TEST(ReportSummary, MeansPerMethodAndSceneAndTheParetoFront) {
    StudyReport r;
    // none: cheap, worst; fxaa: cheap-ish, better; msaa: dearer, best on thin; ssaa: dearest and
    // no closer than msaa (so off the front); a variant group without a truth is left out.
    for (auto [scene, k] : {std::pair{"scenes/thin.json", 1.0}, {"scenes/contact.json", 0.5}}) {
        r.entries.push_back(aa(scene, "aa none", 0.20 * k, 1.0));
        r.entries.push_back(aa(scene, "fxaa", 0.12 * k, 1.2));
        r.entries.push_back(aa(scene, "msaa 4x", 0.05 * k, 2.0));
        r.entries.push_back(aa(scene, "ssaa 2x2", 0.05 * k, 4.0));
    }
    // SSR on a view without reflective pixels: no error to average (only the other view counts).
    for (auto [scene, pixels] : {std::pair{"scenes/thin.json", 0}, {"scenes/contact.json", 500}}) {
        StudyEntry e = aa(scene, "ssr=dda reflections", pixels ? 0.3 : 0.0, 1.5);
        e.group = "ssr_vs_ray_traced";
        e.settings = {{"reflective_pixels", pixels}};
        r.entries.push_back(e);
    }
    StudyEntry v = aa("scenes/thin.json", "bloom=pyramid", 0.3, 1.0);
    v.group = "variant";
    r.entries.push_back(v);
    std::vector<FamilySummary> s = summarize(r);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s[1].family, "reflections");
    ASSERT_EQ(s[1].methods.size(), 1u);
    EXPECT_NEAR(s[1].methods[0].error, 0.3, 1e-12);
    EXPECT_EQ(s[1].methods[0].byScene.count("thin"), 0u) << "no reflective pixel there";
    EXPECT_EQ(s[0].family, "anti-aliasing");
    ASSERT_EQ(s[0].methods.size(), 4u);
    const MethodSummary &none = s[0].methods[0], &fxaa = s[0].methods[1], &msaa = s[0].methods[2], &ssaa = s[0].methods[3];
    EXPECT_EQ(fxaa.name, "fxaa");
    EXPECT_NEAR(none.error, (0.20 + 0.10) / 2, 1e-12);
    EXPECT_NEAR(msaa.costMs, 2.0, 1e-12);
    EXPECT_NEAR(fxaa.byScene.at("thin"), 0.12, 1e-12);
    EXPECT_NEAR(fxaa.byScene.at("contact"), 0.06, 1e-12);
    EXPECT_TRUE(none.pareto && fxaa.pareto && msaa.pareto);
    EXPECT_FALSE(ssaa.pareto) << "as close as msaa 4x at twice the cost";
    // The page shows it: the chart's front and the per-scene table.
    std::string html = toHtml(r);
    EXPECT_NE(html.find("Across scenes: quality against cost"), std::string::npos);
    EXPECT_NE(html.find("<polyline"), std::string::npos);
    EXPECT_NE(html.find("<th>contact</th><th>thin</th>"), std::string::npos);
    EXPECT_EQ(toJson(r)["summary"][0]["methods"][3]["pareto"], false);
}
