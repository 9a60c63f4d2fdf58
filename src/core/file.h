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
// Every file opened here is remembered as an input of the run, which no output may replace.
std::ifstream openForRead(const std::filesystem::path& path);
std::string readTextFile(const std::filesystem::path& path);
// A cache entry of afterglow's own (userCacheDir), read with the same checks but not remembered as
// an input: a cache is rewritten in place when it is extended or found stale.
std::string readCacheText(const std::filesystem::path& path);
std::vector<uint8_t> readBinaryFile(const std::filesystem::path& path);

// A path's extension in lower case, with its dot (".png"; "" without one): what names an
// output's or input's kind.
std::string lowerExtension(const std::filesystem::path& path);

// A path as a scene file writes it: backslashes (Windows exporters) read as '/', a relative one
// taken relative to `base` (a folder; empty: as written).
std::filesystem::path resolvePath(const std::filesystem::path& base, const std::string& written);

// The file an output named `path` is written to, after the rules every output follows
// (docs/robustness.md, "Writing outputs"): a symlink is followed and its target written (the link
// stays); an existing target that is not a regular file (a device, folder, pipe) is refused, and
// so is any input of this run (the same file by device and inode, whatever the path says, while
// that inode is still the file that was read: unchanged, or still under the path it was read by).
// Throws Error(path, ...); creates nothing.
std::filesystem::path checkOutputPath(const std::filesystem::path& path);
// checkOutputPath, and that a file can be created there: a probe file is made and removed in the
// nearest folder of the target that exists, so permissions, read-only and pseudo file systems
// (/proc) answer as the real write would. For checking a run's outputs before its work; returns
// the target.
std::filesystem::path checkOutputWritable(const std::filesystem::path& path);

// Writes to a temporary name beside checkOutputPath(path) and renames it into place when
// complete, so a failed run never leaves a half-written output. A missing folder is created,
// with a warning saying so.
void writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

// The folder of afterglow's cache `sub` ("shaders", "ibl"): $XDG_CACHE_HOME/afterglow/SUB, or
// $HOME/.cache/afterglow/SUB where that variable is unset, empty or relative (the XDG Base
// Directory specification ignores both); empty without HOME.
std::filesystem::path userCacheDir(const std::string& sub);
// writeFileAtomic for a cache entry: a missing folder is made without a word, since a cache is
// not an output anyone named.
void writeCacheFile(const std::filesystem::path& path, std::span<const uint8_t> bytes);

// 64-bit FNV-1a: cache keys, not security.
uint64_t hash64(std::string_view data, uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace afterglow
