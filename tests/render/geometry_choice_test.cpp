// render.geometry = auto (render/geometry_choice.h): the fastest measured path wins; the device's
// paths are measured and the choice cached per MSAA state, and read back instead of measured again.
#include "render/geometry_choice.h"

#include <gtest/gtest.h>

#include "core/file.h"
#include "support/gpu_fixture.h"

using namespace afterglow;

TEST(GeometryChoice, TheFastestMeasuredPathWins) {
    EXPECT_EQ(render::fastestGeometry({6.1, 4.9, 2.9}), Geometry::compute);
    EXPECT_EQ(render::fastestGeometry({6.1, 4.9, -1}), Geometry::visibility) << "compute not measured (the device lacks it)";
    EXPECT_EQ(render::fastestGeometry({1.0, 4.9, 2.9}), Geometry::gbuffer);
    EXPECT_EQ(render::fastestGeometry({2.0, 2.0, 2.0}), Geometry::gbuffer) << "a tie keeps the reference";
    EXPECT_EQ(render::fastestGeometry({-1, -1, -1}), Geometry::gbuffer);
}

class GeometryChoiceGpu : public test::GpuTest {};

TEST_F(GeometryChoiceGpu, MeasuresThePathsOnceAndReadsTheCacheAfter) {
    test::TempDir dir;
    const std::filesystem::path file = dir.path / "geometry" / "device.json";
    const render::GeometryMeasure tiny{32, 18, 0, 1};
    Geometry first = render::cachedGeometry(test::context(), test::compiler(), false, file, tiny);
    ASSERT_TRUE(std::filesystem::is_regular_file(file));
    Json j = Json::parse(readCacheText(file));
    EXPECT_EQ(j["single_sample"]["choice"], nameOf(first));
    for (const char* path : {"gbuffer", "visibility", "compute"})
        EXPECT_GT(j["single_sample"]["ms"][path].get<double>(), 0.0) << path << ": lavapipe runs all three";
    EXPECT_EQ(j["device"], test::context().info().name);
    // A recorded measurement is read, not made again: this one says visibility is fastest.
    j["single_sample"]["ms"] = {{"gbuffer", 3.0}, {"visibility", 1.0}, {"compute", 2.0}};
    writeFileAtomic(file, j.dump());
    EXPECT_EQ(render::cachedGeometry(test::context(), test::compiler(), false, file, tiny), Geometry::visibility);
    // The MSAA state has its own entry: read as it says, without touching the first.
    j["msaa"] = {{"ms", {{"gbuffer", 3.0}, {"visibility", 2.5}, {"compute", 1.5}}}};
    writeFileAtomic(file, j.dump());
    EXPECT_EQ(render::cachedGeometry(test::context(), test::compiler(), true, file, tiny), Geometry::compute);
    EXPECT_EQ(render::cachedGeometry(test::context(), test::compiler(), false, file, tiny), Geometry::visibility);
    // An unreadable entry is measured again.
    writeFileAtomic(file, std::string("{ not json"));
    EXPECT_NO_THROW(render::cachedGeometry(test::context(), test::compiler(), false, file, tiny));
    EXPECT_TRUE(Json::parse(readCacheText(file)).contains("single_sample"));
}

// On a CPU device auto keeps the G-buffer raster without measuring: the default frame on
// lavapipe is no slower than before.
TEST_F(GeometryChoiceGpu, ACpuDeviceKeepsTheGBufferPathWithoutMeasuring) {
    if (test::context().info().type != "cpu") GTEST_SKIP() << "a CPU device's rule";
    EXPECT_EQ(render::automaticGeometry(test::context(), test::compiler(), false), Geometry::gbuffer);
    EXPECT_EQ(render::automaticGeometry(test::context(), test::compiler(), true), Geometry::gbuffer);
}
