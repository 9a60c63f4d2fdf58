// Debug views of HDR resources take an exposure before their display mapping, so bright or dim
// images can be read; changing it needs no graph rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "render/renderer.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

namespace {

class DebugView : public test::GpuTest {};

// Share of pixels with a channel at 250 or more (of 255), and the mean green.
std::pair<double, double> saturation(const Image& img) {
    size_t white = 0;
    double green = 0;
    for (size_t i = 0; i < img.u8.size(); i += 4) {
        white += std::max({img.u8[i], img.u8[i + 1], img.u8[i + 2]}) >= 250;
        green += img.u8[i + 1];
    }
    double n = double(img.width) * img.height;
    return {double(white) / n, green / n};
}

}  // namespace

TEST_F(DebugView, ExposureScalesHdrViewsWithoutRebuildingTheGraph) {
    Scene scene = loadScene("demo", {"render.aa=none"});
    render::Renderer r(test::context(), test::compiler(), scene);
    render::FrameRequest req;
    req.width = 64;
    req.height = 36;
    req.debugView = "lighting.hdr";
    std::map<float, std::pair<double, double>> at;  // EV -> (saturated share, mean green)
    std::string graph;
    for (float ev : {0.0f, 6.0f, -6.0f}) {
        req.debugExposure = ev;
        at[ev] = saturation(r.render(req).ldr);
        if (graph.empty()) graph = r.graphText();
        EXPECT_EQ(r.graphText(), graph) << "the same graph at " << ev << " EV";
    }
    EXPECT_GT(at[6.0f].first, 0.05) << "+6 EV saturates part of the frame: " << at[6.0f].first << " " << at[0.0f].first << " "
                                    << at[-6.0f].first;
    EXPECT_GT(at[6.0f].first, 5.0 * at[0.0f].first);
    EXPECT_LE(at[-6.0f].first, at[0.0f].first);
    EXPECT_LT(at[-6.0f].second, 0.7 * at[0.0f].second) << "-6 EV darkens";
}
