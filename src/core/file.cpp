#include "core/file.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"
#include "core/limits.h"

namespace afterglow {

namespace fs = std::filesystem;

std::ifstream openForRead(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path.string(), "file not found");
    if (fs::is_directory(path, ec)) throw Error(path.string(), "is a directory, not a file");
    // Devices and pipes (/dev/zero, a FIFO) would never end: only regular files are read.
    if (!fs::is_regular_file(path, ec)) throw Error(path.string(), "not a regular file");
    uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > limits().maxFileBytes)
        throw Error(path.string(), fmt::format("file is {} MiB, more than the limit of {} MiB", size >> 20, limits().maxFileBytes >> 20));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "cannot open for reading");
    return in;
}

std::string readTextFile(const fs::path& path) {
    std::ifstream in = openForRead(path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<uint8_t> readBinaryFile(const fs::path& path) {
    std::string s = readTextFile(path);
    return {s.begin(), s.end()};
}

void writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes) {
    std::error_code ec;
    if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
    fs::path tmp = path;
    tmp += ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path.string(), "cannot open for writing");
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        out.flush();
        if (!out) {
            out.close();
            fs::remove(tmp, ec);
            throw Error(path.string(), "write failed");
        }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error(path.string(), "cannot rename temporary file into place");
    }
}

void writeFileAtomic(const fs::path& path, const std::string& text) {
    writeFileAtomic(path, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

uint64_t hash64(std::string_view data, uint64_t h) {
    for (unsigned char c : data) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

}  // namespace afterglow
