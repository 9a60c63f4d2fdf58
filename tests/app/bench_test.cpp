// The benchmark: statistics and floor arithmetic on fake pass lists (no GPU), and a short real
// run whose JSON has every pass and the fields BENCHMARKS.md is generated from. No timing
// assertions.
#include "app/bench.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/sanitizer.h"
#include "support/gpu_fixture.h"
#include "support/light_demo.h"

using namespace afterglow;

TEST(Bench, StatsAreNearestRankPercentiles) {
    bench::Stats s = bench::stats({5, 1, 4, 2, 3, 10, 7, 6, 9, 8});
    EXPECT_DOUBLE_EQ(s.median, 5.5);
    EXPECT_DOUBLE_EQ(s.p10, 1);
    EXPECT_DOUBLE_EQ(s.p90, 9);
    EXPECT_DOUBLE_EQ(bench::stats({}).median, 0);
    EXPECT_DOUBLE_EQ(bench::stats({3}).p90, 3);
}

TEST(Bench, FloorIsBytesOverMeasuredBandwidth) {
    // 1 GB/s: a pass moving 2 MB has a 2 ms floor; taking 5 ms it runs at 2.5× its floor.
    std::vector<bench::PassSamples> passes = {{"bloom.down0", 2'000'000, {5, 5, 5}}, {"gbuffer", 1'000'000, {1, 2, 3}}};
    std::vector<bench::PassReport> r = bench::reportPasses(passes, 1e9);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_DOUBLE_EQ(r[0].floorMs, 2.0);
    EXPECT_DOUBLE_EQ(r[0].xFloor, 2.5);
    EXPECT_DOUBLE_EQ(r[1].ms.median, 2.0);
    EXPECT_TRUE(bench::isPostPass("bloom.down0"));
    EXPECT_FALSE(bench::isPostPass("gbuffer"));
    EXPECT_FALSE(bench::isPostPass("readback"));
    EXPECT_DOUBLE_EQ(bench::reportPasses(passes, 0)[0].xFloor, 0.0) << "no bandwidth, no floor";
}

namespace {
// Runs `afterglow bench SCENE ARGS` on the light demo (test/support/light_demo.h: the demo's
// render block and post chain on a few shapes, so a frame costs milliseconds on lavapipe, not the
// demo's 60-90 ms) and reads the report it writes.
void runBench(const std::string& args, Json& report) {
    test::TempDir dir;
    std::string out = (dir.path / "bench.json").string();
    std::string cmd =
        std::string(AFTERGLOW_EXE) + " bench " + test::writeLightDemo(dir.path) + " " + args + " -o " + out + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(out);
    report = Json::parse(in);
}
}  // namespace

TEST(Bench, ShortRunReportsEveryPass) {
    Json j;
    ASSERT_NO_FATAL_FAILURE(runBench(std::string("--resolutions 64x36,96x54 --frames 2 --warmup 1") + test::validateFlag(), j));
    for (const char* k :
         {"date", "device", "driver", "timing", "settings", "geometry", "resolutions", "variants", "scaling", "host_peak_rss_bytes"})
        EXPECT_TRUE(j.contains(k)) << k;
    ASSERT_EQ(j["resolutions"].size(), 2u);
    for (const Json& r : j["resolutions"]) {
        EXPECT_GT(r["bandwidth"]["bytes_per_s"].get<double>(), 0.0);
        std::vector<std::string> names;
        for (const Json& p : r["passes"]) {
            names.push_back(p["name"]);
            for (const char* k : {"ms", "bytes", "floor_ms", "x_floor"}) EXPECT_TRUE(p.contains(k)) << k;
            EXPECT_GE(p["ms"]["p90"].get<double>(), p["ms"]["p10"].get<double>());
        }
        auto [shadow, surface] = test::geometryPassNames(j.value("geometry", ""));
        for (const std::string& pass : {shadow, surface, std::string("lighting"), std::string("ssr.trace"), std::string("bloom.composite"),
                                        std::string("lens_flare.sprites"), std::string("tonemap"), std::string("fxaa")})
            EXPECT_NE(std::find(names.begin(), names.end(), pass), names.end()) << pass;
        for (const char* k : {"transient_bytes", "transient_bytes_without_aliasing", "persistent_bytes", "host_peak_rss_bytes"})
            EXPECT_GT(r["memory"][k].get<double>(), 0.0) << k;
        EXPECT_LE(r["memory"]["transient_bytes"].get<double>(), r["memory"]["transient_bytes_without_aliasing"].get<double>());
    }
    std::vector<std::string> comparisons;
    for (const Json& v : j["variants"]) comparisons.push_back(v["comparison"]);
    size_t compared = 2;  // the geometry passes by MSAA and by path, then each effect with methods to compare
    for (const post::Effect& e : post::effects()) compared += e.comparison.bench && e.variants().size() >= 2;
    EXPECT_EQ(comparisons.size(), compared);
    // 1, 8 and 64 teapots by gbuffer, visibility and compute (with the demo's 4× MSAA).
    ASSERT_EQ(j["scaling"].size(), 9u);
    for (const Json& row : j["scaling"]) {
        EXPECT_GT(row["geometry_ms"].get<double>(), 0.0) << row.dump();
        EXPECT_GT(row["triangles_per_second"].get<double>(), 0.0) << row.dump();
    }
}

TEST(Bench, SoakKeepsMemoryFlat) {
    // 500 frames. Judged on what afterglow owns, never the process heap, which lavapipe shares
    // (it holds 22-26 MiB blocks across some frames, and more under load: heap-based versions of
    // this check were flaky): live GPU objects and device memory must not grow at all; the heap
    // afterglow's own code holds (core/memory.h), sampled every 10 frames, has its floor taken over
    // frames 125-250, 250-375 and 375-500, and fails when it rises by 8 KiB in both intervals, as
    // a leak of 64 bytes a frame would make it (one rise alone is a container reaching its size).
    // On dev both rises are 0.
    // Under ASan the heap is not counted (LeakSanitizer judges leaks at exit): 100 frames are
    // enough for the GPU-object and device-memory checks, at a fifth of the time.
    Json j;
    ASSERT_NO_FATAL_FAILURE(
        runBench(fmt::format("--resolutions 32x18 --frames {} --warmup 5 --no-variants --no-scaling", AFTERGLOW_ASAN ? 100 : 500), j));
    const Json& s = j["resolutions"][0]["soak"];
    EXPECT_EQ(s["device_bytes_end"], s["device_bytes_start"]) << "device memory grew";
    EXPECT_EQ(s["gpu_objects_end"], s["gpu_objects_start"]) << "GPU objects leaked";
    EXPECT_GT(s["gpu_objects_start"].get<int>(), 10);
    if (!s["owned_heap_counted"].get<bool>()) return;  // sanitizer builds: LeakSanitizer judges leaks
    ASSERT_EQ(s["heap_sample_every_frames"], 10);
    std::vector<double> owned = s["owned_heap_samples_bytes"].get<std::vector<double>>();
    ASSERT_EQ(owned.size(), 51u);
    std::vector<double> rises = test::floorRises(owned, {13, 25, 38, 51});
    RecordProperty("owned_heap_floor_rises_bytes", std::to_string(rises[0]) + " " + std::to_string(rises[1]));
    EXPECT_LT(std::min(rises[0], rises[1]), 8.0 * 1024.0)
        << "afterglow's heap floor rose by " << rises[0] / 1024.0 << " KiB and then by " << rises[1] / 1024.0 << " KiB per 125 frames";
}
