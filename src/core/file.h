#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace afterglow {

// Opens a file for reading after the checks every input gets: it exists, is a regular file (not
// a device or pipe that would never end) and is within limits().maxFileBytes. Throws Error(path, ...).
std::ifstream openForRead(const std::filesystem::path& path);
std::string readTextFile(const std::filesystem::path& path);
std::vector<uint8_t> readBinaryFile(const std::filesystem::path& path);

// Writes to a temporary name beside `path` and renames it into place when complete, so a failed
// run never leaves a half-written output.
void writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

// 64-bit FNV-1a: cache keys, not security.
uint64_t hash64(std::string_view data, uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace afterglow
