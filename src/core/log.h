#pragma once
// Logging goes through spdlog; this header only fixes the project's conventions.
#include <spdlog/spdlog.h>

#include <string>

namespace afterglow::log {
using spdlog::debug;
using spdlog::error;
using spdlog::info;
using spdlog::warn;
void setVerbose(bool verbose);

// A problem with an input that still leaves a useful result (a texture that cannot be found
// renders with a neutral default): a warning "<where>: <what>", or, after setStrict(true)
// (--strict), an Error(where, what).
void setStrict(bool strict);
bool strict();
void problem(const std::string& where, const std::string& what);
}  // namespace afterglow::log
