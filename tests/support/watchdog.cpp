// A hung test says where it hangs. With AFTERGLOW_TEST_TIMEOUT_S=n in the environment, a test
// still running after n seconds prints its name and the main thread's stack to stderr and the
// process aborts (exit by SIGABRT), instead of waiting until an outer timeout kills it without a
// word. Meant for the GPU machine, where a shader that never ends or a fence that is never
// signalled blocks a test forever (a datacenter GPU has no display watchdog) and there is no
// debugger: the frames name afterglow's functions (the test binary exports its symbols), and
// `addr2line -e afterglow_tests +offset` resolves the rest on the machine that built it.
#include <execinfo.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace {

char gCurrent[512] = "(no test started)";

void writeStr(const char* s) {
    ssize_t n = ::write(STDERR_FILENO, s, std::strlen(s));
    (void)n;
}

void onAlarm(int) {
    // Only async-signal-safe calls: write, backtrace (its first call is made at start-up, so it
    // does not load libgcc here), backtrace_symbols_fd, abort.
    writeStr("\n*** watchdog: test ");
    writeStr(gCurrent);
    writeStr(" still running after AFTERGLOW_TEST_TIMEOUT_S; its stack:\n");
    void* frames[64];
    int n = backtrace(frames, 64);
    backtrace_symbols_fd(frames, n, STDERR_FILENO);
    std::abort();
}

class Watchdog : public testing::EmptyTestEventListener {
public:
    explicit Watchdog(unsigned seconds) : seconds_(seconds) {}
    void OnTestStart(const testing::TestInfo& t) override {
        std::snprintf(gCurrent, sizeof gCurrent, "%s.%s", t.test_suite_name(), t.name());
        alarm(seconds_);
    }
    void OnTestEnd(const testing::TestInfo&) override { alarm(0); }

private:
    unsigned seconds_;
};

struct Install {
    Install() {
        const char* v = std::getenv("AFTERGLOW_TEST_TIMEOUT_S");
        if (!v || std::atoi(v) <= 0) return;
        void* warm[1];
        backtrace(warm, 1);
        struct sigaction sa {};
        sa.sa_handler = onAlarm;
        sigaction(SIGALRM, &sa, nullptr);
        testing::UnitTest::GetInstance()->listeners().Append(new Watchdog(unsigned(std::atoi(v))));
    }
} gInstall;

}  // namespace
