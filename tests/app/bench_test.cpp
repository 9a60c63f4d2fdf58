// The benchmark: statistics and floor arithmetic on fake pass lists (no GPU), and a short real
// run whose JSON has every pass and the fields BENCHMARKS.md is generated from. No timing
// assertions.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "app/bench.h"
#include "support/gpu_fixture.h"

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
// Runs `afterglow bench demo ARGS` and reads the report it writes.
void runBench(const std::string& args, Json& report) {
    test::TempDir dir;
    std::string out = (dir.path / "bench.json").string();
    std::string cmd = std::string(AFTERGLOW_EXE) + " bench demo " + args + " -o " + out + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(out);
    report = Json::parse(in);
}
}  // namespace

TEST(Bench, ShortRunReportsEveryPass) {
    Json j;
    ASSERT_NO_FATAL_FAILURE(runBench("--resolutions 64x36,96x54 --frames 2 --warmup 1 --validate", j));
    for (const char* k : {"date", "device", "driver", "timing", "settings", "resolutions", "variants", "scaling", "host_peak_rss_bytes"})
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
        for (const char* pass : {"shadow", "gbuffer", "lighting", "ssr.trace", "bloom.composite", "lens_flare.sprites", "tonemap", "fxaa"})
            EXPECT_NE(std::find(names.begin(), names.end(), pass), names.end()) << pass;
        for (const char* k : {"transient_bytes", "transient_bytes_without_aliasing", "persistent_bytes", "host_peak_rss_bytes"})
            EXPECT_GT(r["memory"][k].get<double>(), 0.0) << k;
        EXPECT_LE(r["memory"]["transient_bytes"].get<double>(), r["memory"]["transient_bytes_without_aliasing"].get<double>());
    }
    std::vector<std::string> comparisons;
    for (const Json& v : j["variants"]) comparisons.push_back(v["comparison"]);
    EXPECT_EQ(comparisons.size(), 4u);
    EXPECT_EQ(j["scaling"].size(), 3u);
}

TEST(Bench, SoakKeepsMemoryFlat) {
    // 500 frames, the heap in use sampled every 10. Its floor (the least of a run of samples) is
    // taken over frames 125-250, 250-375 and 375-500; a leak raises it in both intervals, so the
    // check fails only when both rises reach 32 KiB, as a leak of 256 bytes a frame would. The
    // floor, not single samples: lavapipe holds a 22-26 MiB block across some frames (in about a
    // third of the samples on dev), so any one sample may or may not include it (that made the
    // check of two single samples flaky); and two rises, not one, because the block can also stay
    // for a whole run of samples (it did for 8 frames at a checkpoint of the viewer's resize soak
    // in CI). RSS is recorded but swings ±10 MiB as the allocator keeps and returns pages. Device
    // memory must not grow at all.
    Json j;
    ASSERT_NO_FATAL_FAILURE(runBench("--resolutions 32x18 --frames 500 --warmup 5 --no-variants --no-scaling", j));
    const Json& s = j["resolutions"][0]["soak"];
    ASSERT_EQ(s["heap_sample_every_frames"], 10);
    std::vector<double> heap = s["heap_in_use_samples_bytes"].get<std::vector<double>>();
    ASSERT_EQ(heap.size(), 51u);
    std::vector<double> rises = test::floorRises(heap, {13, 25, 38, 51});
    double first = rises[0], second = rises[1];
    RecordProperty("heap_floor_rises_bytes", std::to_string(first) + " " + std::to_string(second));
    EXPECT_LT(std::min(first, second), 32.0 * 1024.0)
        << "the heap's floor rose by " << first / 1024.0 << " KiB and then by " << second / 1024.0 << " KiB per 125 frames";
    EXPECT_EQ(s["device_bytes_end"], s["device_bytes_start"]) << "device memory grew";
}
