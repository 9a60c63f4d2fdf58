#include "core/file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/limits.h"
#include "core/log.h"

namespace afterglow {

namespace fs = std::filesystem;

namespace {

// The inputs of this run, by device and inode: an output may not replace any of them, whatever
// path (link, "..", hard link) names it. With each, the path it was read through and its status
// change time then, because an inode number alone outlives its file: a deleted input's number is
// soon reused by a new file, which a long-lived process (the viewer, a script, a test runner)
// may then write.
struct InputSeen {
    fs::path path;
    timespec ctime;
};
std::map<std::pair<dev_t, ino_t>, std::vector<InputSeen>>& inputs() {
    static std::map<std::pair<dev_t, ino_t>, std::vector<InputSeen>> s;
    return s;
}

// Whether the file `st` describes is still one of the inputs: the same inode, and either unchanged
// since it was read or still reachable through the path it was read by.
bool isInput(const struct stat& st) {
    auto it = inputs().find({st.st_dev, st.st_ino});
    if (it == inputs().end()) return false;
    for (const InputSeen& seen : it->second) {
        struct stat now;
        bool samePath = ::stat(seen.path.c_str(), &now) == 0 && now.st_dev == st.st_dev && now.st_ino == st.st_ino;
        bool unchanged = seen.ctime.tv_sec == st.st_ctim.tv_sec && seen.ctime.tv_nsec == st.st_ctim.tv_nsec;
        if (samePath || unchanged) return true;
    }
    inputs().erase(it);  // a new file under a reused number
    return false;
}

// Read again through the same path (a shader at each hot reload), an input keeps one entry.
void remember(const fs::path& path, const struct stat& st) {
    std::error_code ec;
    fs::path abs = fs::absolute(path, ec);
    std::vector<InputSeen>& seen = inputs()[{st.st_dev, st.st_ino}];
    for (InputSeen& s : seen)
        if (s.path == abs) {
            s.ctime = st.st_ctim;
            return;
        }
    seen.push_back({abs, st.st_ctim});
}

// What is wrong with a path that does not name an existing file: a symlink loop, a dangling
// link, or nothing there at all.
std::string whyMissing(const fs::path& path, const std::error_code& ec) {
    if (ec.value() == ELOOP) return "symlink loop (too many levels of symbolic links)";
    std::error_code lec;
    if (fs::is_symlink(fs::symlink_status(path, lec)))
        return fmt::format("symlink to a missing file ({})", fs::read_symlink(path, lec).string());
    return "file not found";
}

// openForRead's checks; `input`: remember the file as an input of the run.
std::ifstream openChecked(const fs::path& path, bool input) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path.string(), whyMissing(path, ec));
    if (fs::is_directory(path, ec)) throw Error(path.string(), "is a directory, not a file");
    // Devices and pipes (/dev/zero, a FIFO) would never end: only regular files are read.
    if (!fs::is_regular_file(path, ec)) throw Error(path.string(), "not a regular file");
    uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > limits().maxFileBytes)
        throw Error(path.string(), fmt::format("file is {} MiB, more than the limit of {} MiB", size >> 20, limits().maxFileBytes >> 20));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "cannot open for reading");
    struct stat st;
    if (input && ::stat(path.c_str(), &st) == 0) remember(path, st);
    return in;
}

std::string readAll(std::ifstream in) {
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

std::ifstream openForRead(const fs::path& path) { return openChecked(path, true); }

std::string lowerExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string readTextFile(const fs::path& path) { return readAll(openForRead(path)); }

std::string readCacheText(const fs::path& path) { return readAll(openChecked(path, false)); }

std::vector<uint8_t> readBinaryFile(const fs::path& path) {
    std::string s = readTextFile(path);
    return {s.begin(), s.end()};
}

// The end of a chain of symlinks (relative links resolve against their own folder).
static fs::path followLinks(const fs::path& path) {
    fs::path p = path;
    for (int hops = 0; hops < 40; ++hops) {  // Linux's own limit (MAXSYMLINKS)
        std::error_code ec;
        if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
        fs::path to = fs::read_symlink(p, ec);
        if (ec) throw Error(path.string(), fmt::format("cannot read symlink: {}", ec.message()));
        p = to.is_absolute() ? to : p.parent_path() / to;
    }
    throw Error(path.string(), "symlink loop (more than 40 links): not writing through it");
}

fs::path checkOutputPath(const fs::path& path) {
    fs::path target = followLinks(path);
    struct stat st;
    if (::stat(target.c_str(), &st) != 0) return target;  // nothing there yet
    if (!S_ISREG(st.st_mode))
        throw Error(path.string(), S_ISDIR(st.st_mode) ? "is a folder: not replacing it with an output file"
                                                       : "exists and is not a regular file (a device or pipe): not replacing it");
    if (isInput(st)) throw Error(path.string(), "is an input of this run: not writing an output over it");
    return target;
}

fs::path checkOutputWritable(const fs::path& path) {
    fs::path target = checkOutputPath(path);
    std::error_code ec;
    fs::path dir = fs::absolute(target, ec).parent_path();
    while (!fs::exists(dir, ec) && dir != dir.parent_path()) dir = dir.parent_path();
    if (!fs::is_directory(dir, ec)) throw Error(path.string(), fmt::format("{} is not a folder: cannot write in it", dir.string()));
    fs::path probe = dir / fmt::format(".afterglow-probe-{}", ::getpid());
    int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) throw Error(path.string(), fmt::format("cannot write in {}: {}", dir.string(), std::strerror(errno)));
    ::close(fd);
    ::unlink(probe.c_str());
    return target;
}

// Creates the folder an output goes into, saying so: a typo in -o should not pass unnoticed.
static void createOutputFolder(const fs::path& target) {
    fs::path dir = target.parent_path();
    std::error_code ec;
    if (dir.empty() || fs::exists(dir, ec)) return;
    fs::create_directories(dir, ec);
    if (ec) throw Error(target.string(), fmt::format("cannot create folder {}: {}", dir.string(), ec.message()));
    log::warn("created folder {} for {}", dir.string(), target.filename().string());
}

static bool writeAll(int fd, std::span<const uint8_t> bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += size_t(n);
    }
    return true;
}

void writeFileAtomic(const fs::path& path, std::span<const uint8_t> bytes) {
    fs::path target = checkOutputPath(path);
    createOutputFolder(target);
    fs::path tmp = target;
    tmp += ".tmp-" + std::to_string(::getpid());
    // O_EXCL: never write through whatever might already sit at the temporary name.
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) throw Error(path.string(), fmt::format("cannot open for writing: {}", std::strerror(errno)));
    bool ok = writeAll(fd, bytes);
    ok = ::close(fd) == 0 && ok;
    std::error_code ec;
    if (!ok) {
        fs::remove(tmp, ec);
        throw Error(path.string(), "write failed");
    }
    fs::rename(tmp, target, ec);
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

std::filesystem::path resolvePath(const std::filesystem::path& base, const std::string& written) {
    std::string s = written;
    for (char& c : s)
        if (c == '\\') c = '/';
    std::filesystem::path path(s);
    return path.is_absolute() || base.empty() ? path : base / path;
}

fs::path userCacheDir(const std::string& sub) {
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    if (xdg && *xdg && fs::path(xdg).is_absolute()) return fs::path(xdg) / "afterglow" / sub;
    if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache/afterglow" / sub;
    return {};
}

void writeCacheFile(const fs::path& path, std::span<const uint8_t> bytes) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);  // a failure shows as the write's own error
    writeFileAtomic(path, bytes);
}

}  // namespace afterglow
