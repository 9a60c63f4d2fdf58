#include "core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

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
}  // namespace afterglow::log
