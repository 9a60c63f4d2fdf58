// The study over several scenes and cameras, split into shards: the shards merged give exactly
// the unsharded report (every metric, every image), and every way shards can fail to belong
// together is one clear error naming them.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>

#include "core/settings.h"
#include "support/gpu_fixture.h"  // TempDir
#include "support/study_suite.h"

namespace fs = std::filesystem;
using afterglow::Json;

namespace {

struct Result {
    int code;
    std::string err;
};

Result study(const std::string& args) {
    std::string cmd = std::string(AFTERGLOW_EXE) + " study " + args + " 2>&1 1>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Only the last line: the progress bar writes before it.
std::string lastLine(const std::string& s) {
    std::string t = s.substr(0, s.find_last_not_of('\n') + 1);
    size_t nl = t.find_last_of("\r\n");
    return nl == std::string::npos ? t : t.substr(nl + 1);
}

struct Suite {
    afterglow::test::TempDir dir;
    std::string scenes, options = " --parts effects,ao --width 40 --height 24";
    Suite() { scenes = afterglow::test::writeTinySuite(dir.path); }
    std::string shard(int i, int n, const std::string& extra = "") {
        return scenes + options + extra + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " -o " +
               (dir.path / ("shards" + std::to_string(n)) / std::to_string(i)).string();
    }
    std::string shardDir(int i, int n) const { return (dir.path / ("shards" + std::to_string(n)) / std::to_string(i)).string(); }
};

}  // namespace

TEST(StudyShard, ThreeShardsMergedEqualTheUnshardedRun) {
    Suite s;
    ASSERT_EQ(study(s.scenes + s.options + " -o " + (s.dir.path / "whole").string()).code, 0);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(study(s.shard(i, 3)).code, 0) << i;
    Result m =
        study("merge " + s.shardDir(2, 3) + " " + s.shardDir(0, 3) + " " + s.shardDir(1, 3) + " -o " + (s.dir.path / "merged").string());
    ASSERT_EQ(m.code, 0) << m.err;
    Json whole = afterglow::test::measuredEntries(s.dir.path / "whole/results.json"),
         merged = afterglow::test::measuredEntries(s.dir.path / "merged/results.json");
    // 2 views of boxes + 1 of corner, each its effects and ao parts.
    std::set<std::string> views;
    for (const Json& e : whole) views.insert(e["scene"].get<std::string>() + "|" + e["camera"].get<std::string>());
    EXPECT_EQ(views.size(), 3u);
    EXPECT_GT(whole.size(), 60u);
    ASSERT_EQ(whole.size(), merged.size());
    for (size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(whole[i], merged[i]) << i;
    std::vector<std::string> a = afterglow::test::pageImages(s.dir.path / "whole/index.html"),
                             b = afterglow::test::pageImages(s.dir.path / "merged/index.html");
    EXPECT_GT(a.size(), 100u);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i]) << "image " << i << " differs";
    // Both say which source they were built from: a git commit (+dirty with local changes).
    auto commitOf = [&](const char* dir) {
        std::ifstream in(s.dir.path / dir / "results.json");
        return Json::parse(in)["commit"].get<std::string>();
    };
    EXPECT_TRUE(std::regex_match(commitOf("whole"), std::regex("[0-9a-f]{40}(\\+dirty)?|unknown"))) << commitOf("whole");
    EXPECT_EQ(commitOf("whole"), commitOf("merged"));
    // --no-html: the same numbers, no page (and no image read).
    const std::string dirs = s.shardDir(0, 3) + " " + s.shardDir(1, 3) + " " + s.shardDir(2, 3);
    ASSERT_EQ(study("merge --no-html " + dirs + " -o " + (s.dir.path / "numbers").string()).code, 0);
    EXPECT_EQ(afterglow::test::measuredEntries(s.dir.path / "numbers/results.json"), merged);
    EXPECT_FALSE(fs::exists(s.dir.path / "numbers/index.html"));
}

TEST(StudyShard, BadShardsAreOneLineErrorsNamingThem) {
    Suite s;
    s.options = " --parts ao --width 32 --height 18";  // the cheapest part: 3 items
    for (const char* bad : {"5/4", "0/0", "x/y", "1", "-1/2"}) {
        Result r = study(s.scenes + s.options + " --shard " + bad + " -o " + (s.dir.path / "x").string());
        EXPECT_NE(r.code, 0);
        EXPECT_EQ(r.err.rfind(std::string("error: --shard: '") + bad + "'", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(s.dir.path / "x"));
    }
    ASSERT_EQ(study(s.shard(0, 2)).code, 0);
    const std::string out = " -o " + (s.dir.path / "merged").string();
    auto expectMerge = [&](const std::string& dirs, const std::string& want) {
        Result r = study("merge " + dirs + out);
        EXPECT_NE(r.code, 0);
        EXPECT_EQ(lastLine(r.err).rfind("error: " + want, 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(s.dir.path / "merged"));
    };
    expectMerge(s.shardDir(0, 2), "study merge: missing shard(s) 1/2");
    expectMerge(s.shardDir(0, 2) + " " + s.shardDir(0, 2), s.shardDir(0, 2) + ": shard 0/2 is given twice");
    expectMerge(s.shardDir(0, 2) + " " + s.shardDir(1, 2), s.shardDir(1, 2) + ": no such shard folder");
    fs::create_directories(s.dir.path / "empty");
    expectMerge(s.shardDir(0, 2) + " " + (s.dir.path / "empty").string(),
                (s.dir.path / "empty").string() + ": not a study shard (no shard.json)");
    // Shard 1 with other settings, then of another scene file, then from another commit.
    ASSERT_EQ(study(s.shard(1, 2, " --lens-samples 3")).code, 0);
    expectMerge(s.shardDir(0, 2) + " " + s.shardDir(1, 2), s.shardDir(1, 2) + ": a shard of another study: its settings differ from");
    std::ofstream(s.dir.path / "corner.json", std::ios::app) << "\n";
    ASSERT_EQ(study(s.shard(1, 2)).code, 0);
    expectMerge(s.shardDir(0, 2) + " " + s.shardDir(1, 2), s.shardDir(1, 2) + ": a shard of another study: read another scene file than " +
                                                               s.shardDir(0, 2) + " did: " + (s.dir.path / "corner.json").string());
    const fs::path meta = fs::path(s.shardDir(0, 2)) / "shard.json";
    std::ifstream in(meta);
    Json j = Json::parse(in);
    in.close();
    j["commit"] = "0123abc";
    std::ofstream(meta) << j.dump();
    expectMerge(s.shardDir(1, 2) + " " + s.shardDir(0, 2), s.shardDir(0, 2) + ": a shard of another study: built from commit 0123abc");
}

// A task killed at any moment leaves either no shard or a whole one (never a half-written one):
// killed ever later until it finishes, merge names a shard that is not there as missing, and
// running that one shard again completes the merge.
TEST(StudyShard, AKilledShardLeavesNothingAndRerunningItCompletes) {
    Suite s;
    s.options = " --parts ao --width 32 --height 18";
    ASSERT_EQ(study(s.shard(0, 2)).code, 0);
    const std::string merge = "merge " + s.shardDir(0, 2) + " " + s.shardDir(1, 2) + " -o " + (s.dir.path / "merged").string();
    bool finished = false;
    for (int tenths = 2; !finished && tenths < 200; tenths += 3) {
        fs::remove_all(s.shardDir(1, 2));
        std::string cmd = fmt::format("timeout -s KILL {:.1f} {} study {} >/dev/null 2>&1", tenths / 10.0, AFTERGLOW_EXE, s.shard(1, 2));
        finished = std::system(cmd.c_str()) == 0;
        if (!fs::exists(s.shardDir(1, 2))) {
            EXPECT_FALSE(finished);
            Result r = study("merge " + s.shardDir(0, 2) + " -o " + (s.dir.path / "merged").string());  // what shards/* finds
            EXPECT_EQ(lastLine(r.err), "error: study merge: missing shard(s) 1/2: rerun them with --shard and merge again");
        } else {
            EXPECT_EQ(study(merge).code, 0) << "killed after " << tenths / 10.0 << " s: a shard that is there is whole";
        }
    }
    ASSERT_TRUE(finished) << "the shard never finished";
    std::ifstream in(s.dir.path / "merged/results.json");
    Json j = Json::parse(in);
    std::set<std::string> cameras;
    for (const Json& e : j["entries"]) cameras.insert(e["camera"].get<std::string>());
    EXPECT_EQ(cameras, (std::set<std::string>{"front", "side", "cam0"}));
}

// A scene that fails to load stops the study before any rendering, naming the file; with
// --keep-going it is skipped and the report says so.
TEST(StudyShard, ASceneThatFailsToLoadStopsOrIsSkipped) {
    Suite s;
    std::ofstream(s.dir.path / "broken.json") << R"({"models": [{"shape": "cone"}]})";
    const std::string broken = (s.dir.path / "broken.json").string();
    const std::string args = (s.dir.path / "corner.json").string() + " " + broken + " --parts ao --width 32 --height 18 -o ";
    Result r = study(args + (s.dir.path / "stopped").string());
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(r.err.rfind("error: " + broken + ": models[0].shape:", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(s.dir.path / "stopped"));
    ASSERT_EQ(study(args + (s.dir.path / "kept").string() + " --keep-going").code, 0);
    std::ifstream in(s.dir.path / "kept/results.json");
    Json j = Json::parse(in);
    ASSERT_EQ(j["skipped_scenes"].size(), 1u);
    EXPECT_EQ(j["skipped_scenes"][0]["file"], broken);
    EXPECT_NE(j["skipped_scenes"][0]["error"].get<std::string>().find("models[0].shape"), std::string::npos);
    for (const Json& e : j["entries"]) EXPECT_EQ(e["scene"], (s.dir.path / "corner.json").string());
    EXPECT_FALSE(j["entries"].empty());
}
