#pragma once
// Logging goes through spdlog; this header only fixes the project's conventions.
#include <spdlog/spdlog.h>

namespace afterglow::log {
using spdlog::debug;
using spdlog::error;
using spdlog::info;
using spdlog::warn;
void setVerbose(bool verbose);
}  // namespace afterglow::log
