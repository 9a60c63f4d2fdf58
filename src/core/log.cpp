#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "core/error.h"

namespace afterglow::log {
void setVerbose(bool verbose) {
    static bool once = [] {
        // Logs go to stderr so stdout stays clean for machine-readable output.
        spdlog::set_default_logger(spdlog::stderr_color_mt("afterglow"));
        spdlog::set_pattern("[%l] %v");
        return true;
    }();
    (void)once;
    spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
}

static bool strictMode = false;

void setStrict(bool s) { strictMode = s; }
bool strict() { return strictMode; }

void problem(const std::string& where, const std::string& what) {
    if (strictMode) throw Error(where, what + " (an error with --strict)");
    spdlog::warn("{}: {}", where, what);
}
}  // namespace afterglow::log
