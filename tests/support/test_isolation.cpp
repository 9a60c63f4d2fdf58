// Each test starts as a run of its own, though the sanitizer set (./run's sharded_set) runs many
// tests in one process: state a real run keeps for its whole life is reset before every test.
#include <gtest/gtest.h>

#include "core/file.h"

namespace afterglow::test {
namespace {

class FreshRunPerTest : public testing::EmptyTestEventListener {
    // The inputs read by earlier tests: their temporary files are gone and their inodes reused,
    // so a later test's new output could look like an input of its run.
    void OnTestStart(const testing::TestInfo&) override { forgetInputsOfTheRun(); }
};

// Registered before main(): gtest_main's RUN_ALL_TESTS then calls it for every test.
const bool kRegistered = [] {
    testing::UnitTest::GetInstance()->listeners().Append(new FreshRunPerTest);
    return true;
}();

}  // namespace
}  // namespace afterglow::test
