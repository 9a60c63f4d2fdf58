// The study's report as a web page in headless Chromium (tools/report-page-check.py): it loads
// without a console error, its A/B sliders wipe their images under the mouse and on input, and
// the cross-scene summary is there. A page with a script error fails the same check, so the
// check can fail. Skipped, saying so, without Debian's chromium and python3-websocket.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "core/settings.h"
#include "support/gpu_fixture.h"  // TempDir
#include "support/study_suite.h"

namespace fs = std::filesystem;

namespace {

struct Output {
    int code;
    std::string text;
};

Output sh(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

const std::string kCheck = std::string(AFTERGLOW_SOURCE_DIR) + "/tools/report-page-check.py ";

}  // namespace

TEST(ReportPage, LoadsCleanlyAndItsSlidersMoveInChromium) {
    if (sh("command -v chromium").code != 0) GTEST_SKIP() << "chromium not installed (Debian: chromium)";
    if (sh("/usr/bin/python3 -c 'import websocket'").code != 0) GTEST_SKIP() << "python3-websocket not installed";
    afterglow::test::TempDir dir;
    const std::string scenes = afterglow::test::writeTinySuite(dir.path), out = (dir.path / "report").string();
    ASSERT_EQ(sh(std::string(AFTERGLOW_EXE) + " study " + scenes + " --parts effects,ao --width 40 --height 24 -o " + out).code, 0);
    Output r = sh(kCheck + out + "/index.html --screenshot " + (dir.path / "shot.png").string());
    ASSERT_EQ(r.code, 0) << r.text;
    afterglow::Json j = afterglow::Json::parse(r.text.substr(r.text.find('{')));
    EXPECT_GT(j["sliders"].get<int>(), 50) << "every configuration with a reference has one";
    EXPECT_TRUE(j["console"].empty()) << r.text;
    EXPECT_GT(fs::file_size(dir.path / "shot.png"), 10000u);
    std::ifstream html(out + "/index.html");
    std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
    for (const char* want : {"Across scenes: quality against cost", "<polyline", "anti-aliasing", "ambient occlusion"})
        EXPECT_NE(page.find(want), std::string::npos) << want;

    // The same check on a page whose script throws, and whose slider moves nothing: it fails.
    std::ofstream(dir.path / "broken.html") << R"(<!doctype html><html><body><div class="ab"><img src="">
      <img class="top" src=""><input type="range" min="0" max="100" value="50"></div>
      <script>undefinedFunction();</script></body></html>)";
    Output bad = sh(kCheck + (dir.path / "broken.html").string());
    EXPECT_EQ(bad.code, 1) << bad.text;
    EXPECT_NE(bad.text.find("exception: Uncaught"), std::string::npos) << bad.text;
    EXPECT_NE(bad.text.find("dragging the first slider"), std::string::npos) << bad.text;
}
