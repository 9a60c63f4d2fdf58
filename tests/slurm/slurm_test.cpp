// The study on a real Slurm cluster: a single node on this machine (munged, slurmctld, slurmd
// from tools/slurm/local-cluster.sh, no cgroups), the job scripts of tools/slurm/ as a user
// submits them. A 4-task array and its merge give exactly the unsharded report; a merge with a
// shard missing refuses, naming it, and resubmitting only that shard completes it.
// Skipped, saying so, where the Slurm or munge binaries are not installed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "support/gpu_fixture.h"  // TempDir
#include "support/study_suite.h"

namespace fs = std::filesystem;
using afterglow::Json;
using Clock = std::chrono::steady_clock;

namespace {

const fs::path kTools = fs::path(AFTERGLOW_SOURCE_DIR) / "tools/slurm";

struct Output {
    int code;
    std::string text;  // stdout and stderr
};

Output sh(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string readAll(const fs::path& p) {
    std::ifstream in(p);
    return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

class Slurm : public ::testing::Test {
protected:
    static inline std::unique_ptr<afterglow::test::TempDir> dir;
    static inline std::string skip, env, scenes;
    static inline const std::string kOptions = " --parts effects,ao --width 40 --height 24";
    static inline double wholeSeconds = 0, arraySeconds = 0;

    static void SetUpTestSuite() {
        if (geteuid() != 0) {
            skip = "needs root: slurmd starts each job as its user, and the test cluster's slurm.conf runs it as root";
            return;
        }
        for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue"})
            if (sh(fmt::format("command -v {}", tool)).code != 0) {
                skip = fmt::format("{} not installed (Debian: slurm-wlm or slurmctld slurmd slurm-client, munge)", tool);
                return;
            }
        dir = std::make_unique<afterglow::test::TempDir>();
        // The watchdog stops the daemons when this process ends, however it ends.
        Output up = sh(fmt::format("{}/local-cluster.sh start {}/cluster {}", kTools.string(), dir->path.string(), getpid()));
        ASSERT_EQ(up.code, 0) << up.text;
        // AFTERGLOW_SBATCH empty: this node has no GPUs to ask for with --gres.
        env = fmt::format("SLURM_CONF={}/cluster/slurm.conf AFTERGLOW={} AFTERGLOW_SBATCH= ", dir->path.string(), AFTERGLOW_EXE);
        scenes = afterglow::test::writeTinySuite(dir->path);
    }

    static void TearDownTestSuite() {
        if (dir) sh(fmt::format("{}/local-cluster.sh stop {}/cluster", kTools.string(), dir->path.string()));
        dir.reset();
    }

    void SetUp() override {
        if (!skip.empty()) GTEST_SKIP() << skip;
    }

    // The job's final state once Slurm no longer lists it as pending or running.
    static std::string waitFor(const std::string& job, int seconds = 240) {
        const auto deadline = Clock::now() + std::chrono::seconds(seconds);
        while (Clock::now() < deadline) {
            Output q = sh(env + "squeue -h -j " + job);
            if (q.code == 0 && q.text.find_first_not_of(" \n") == std::string::npos) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
        }
        Output s = sh(env + "scontrol -o show job " + job);
        size_t at = s.text.find("JobState=");
        return at == std::string::npos ? "unknown: " + s.text : s.text.substr(at + 9, s.text.find(' ', at) - at - 9);
    }

    // "shards: job 12 (…), merge: job 13 -> …": the merge's id.
    static std::string mergeJob(const std::string& submitted) {
        size_t at = submitted.find("merge: job ");
        return at == std::string::npos ? "" : submitted.substr(at + 11, submitted.find(' ', at + 11) - at - 11);
    }

    // The unsharded study in one process, once.
    static const fs::path& whole() {
        static fs::path out;
        if (out.empty()) {
            out = dir->path / "whole";
            auto t0 = Clock::now();
            EXPECT_EQ(sh(fmt::format("{} study {}{} -o {}", AFTERGLOW_EXE, scenes, kOptions, out.string())).code, 0);
            wholeSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
        }
        return out;
    }

    // The study as a 4-task array plus its merge, once: OUT/shards/0..3 and OUT/report.
    static const fs::path& array() {
        static fs::path out;
        if (out.empty()) {
            out = dir->path / "array";
            auto t0 = Clock::now();
            Output sub = sh(fmt::format("{}{}/submit-study.sh -n 4 -o {} -- {}{}", env, kTools.string(), out.string(), scenes, kOptions));
            EXPECT_EQ(sub.code, 0) << sub.text;
            EXPECT_EQ(waitFor(mergeJob(sub.text)), "COMPLETED") << sub.text << readAll(out / "logs/shard-0.out");
            arraySeconds = std::chrono::duration<double>(Clock::now() - t0).count();
        }
        return out;
    }

    static void expectSameReport(const fs::path& a, const fs::path& b) {
        Json x = afterglow::test::measuredEntries(a / "results.json"), y = afterglow::test::measuredEntries(b / "results.json");
        EXPECT_GT(x.size(), 60u);
        ASSERT_EQ(x.size(), y.size());
        for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], y[i]) << i;
        std::vector<std::string> p = afterglow::test::pageImages(a / "index.html"), q = afterglow::test::pageImages(b / "index.html");
        EXPECT_GT(p.size(), 100u);
        ASSERT_EQ(p.size(), q.size());
        for (size_t i = 0; i < p.size(); ++i) EXPECT_TRUE(p[i] == q[i]) << "image " << i << " differs";
    }
};

}  // namespace

// One test (ctest runs each in its own process): the cluster starts and the study runs once.
TEST_F(Slurm, FourTaskArrayMergesToTheUnshardedReportAndAMissingShardIsResubmitted) {
    const fs::path& one = whole();
    const fs::path& four = array();
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(fs::exists(four / "shards" / std::to_string(i) / "shard.json")) << i;
    expectSameReport(one, four / "report");
    std::printf("one process: %.1f s; 4-task array + merge on this node: %.1f s (speed-up %.2fx)\n", wholeSeconds, arraySeconds,
                wholeSeconds / arraySeconds);
    RecordProperty("whole_seconds", fmt::format("{:.1f}", wholeSeconds));
    RecordProperty("array_seconds", fmt::format("{:.1f}", arraySeconds));

    // A shard missing: the merge job fails naming it; resubmitting only that shard completes.
    const fs::path out = dir->path / "lost";
    fs::create_directories(out / "logs");
    fs::copy(four / "shards", out / "shards", fs::copy_options::recursive);
    fs::remove_all(out / "shards/2");  // as a task killed before it renamed its shard into place
    Output m = sh(fmt::format("{}sbatch --parsable --output={}/logs/merge.out {}/study-merge.sbatch {}", env, out.string(), kTools.string(),
                              out.string()));
    ASSERT_EQ(m.code, 0) << m.text;
    EXPECT_EQ(waitFor(m.text.substr(0, m.text.find_first_of(";\n"))), "FAILED");
    EXPECT_NE(readAll(out / "logs/merge.out").find("error: study merge: missing shard(s) 2/4"), std::string::npos)
        << readAll(out / "logs/merge.out");
    EXPECT_FALSE(fs::exists(out / "report"));

    Output again =
        sh(fmt::format("{}{}/submit-study.sh -n 4 -o {} --only 2 -- {}{}", env, kTools.string(), out.string(), scenes, kOptions));
    ASSERT_EQ(again.code, 0) << again.text;
    EXPECT_NE(again.text.find("array 2 of 4"), std::string::npos) << again.text;
    ASSERT_EQ(waitFor(mergeJob(again.text)), "COMPLETED") << readAll(out / "logs/shard-2.out");
    expectSameReport(whole(), out / "report");
}
