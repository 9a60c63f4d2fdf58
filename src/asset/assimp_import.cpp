#include "asset/assimp_import.h"

#include <assimp/postprocess.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/limits.h"
#include "core/memory.h"
#include "core/sanitizer.h"

#if AFTERGLOW_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

namespace afterglow {

namespace {

// What assimp 5.2's validation lets through and its SortByPType step then reads out of bounds on
// (found by fuzzing a PLY): a face without indices. Indices past the vertices are refused too.
std::string malformedFace(const aiScene* s) {
    for (unsigned m = 0; m < s->mNumMeshes; ++m) {
        const aiMesh* mesh = s->mMeshes[m];
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices == 0 || !face.mIndices) return fmt::format("mesh {} face {} has no indices", m, f);
            for (unsigned i = 0; i < face.mNumIndices; ++i)
                if (face.mIndices[i] >= mesh->mNumVertices)
                    return fmt::format("mesh {} face {} indexes vertex {} of {}", m, f, face.mIndices[i], mesh->mNumVertices);
        }
    }
    return {};
}

void writeAll(int fd, const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;
        p += n;
        size -= size_t(n);
    }
}

// The child's data segment may grow by limits().maxImportBytes beyond what it inherited (the
// limit is relative, so it holds under ASan too, whose shadow memory is already mapped), and so
// may what it holds through operator new: the parent's free heap, which the data segment's limit
// does not see (a long-lived parent has plenty), counts too.
void limitChildMemory() {
    limitHeapGrowth(limits().maxImportBytes);
    std::ifstream status("/proc/self/status");
    std::string key;
    size_t kib = 0;
    while (status >> key)
        if (key == "VmData:") {
            status >> kib;
            break;
        }
    if (kib == 0) return;  // no /proc: no relative limit to set
    rlim_t cap = rlim_t(kib) * 1024 + rlim_t(limits().maxImportBytes);
    rlimit r{cap, cap};
    setrlimit(RLIMIT_DATA, &r);
}

// The child: import, validate, post-process, hand back 'S' + assbin dump or 'E' + message.
[[noreturn]] void child(int out, const std::string& file, unsigned postProcess, const std::function<void(Assimp::Importer&)>& configure) {
    // A crash in assimp is the child's alone: default signal actions, not the parent's handlers
    // (a fuzzer's, a sanitizer's), which would report it as the parent's.
    for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
#if AFTERGLOW_ASAN
    __sanitizer_set_death_callback(nullptr);
#endif
    std::string reply;
    try {
        limitChildMemory();
        Assimp::Importer imp;
        configure(imp);
        // Validation first, alone: the post-processing steps trust the structure.
        const aiScene* s = imp.ReadFile(file, aiProcess_ValidateDataStructure);
        std::string problem = s ? malformedFace(s) : imp.GetErrorString();
        if (problem.empty()) s = imp.ApplyPostProcessing(postProcess & ~unsigned(aiProcess_ValidateDataStructure));
        if (problem.empty() && !s) problem = imp.GetErrorString();
        if (problem.empty()) {
            Assimp::Exporter exporter;
            const aiExportDataBlob* blob = exporter.ExportToBlob(s, "assbin");
            if (!blob) {
                problem = fmt::format("cannot hand the imported scene over: {}", exporter.GetErrorString());
            } else {
                writeAll(out, "S", 1);
                writeAll(out, blob->data, blob->size);
                ::_exit(0);
            }
        }
        reply = "E" + problem;
    } catch (const std::bad_alloc&) { reply = "Estd::bad_alloc"; } catch (const std::exception& e) {
        reply = std::string("E") + e.what();
    }
    writeAll(out, reply.data(), reply.size());
    ::_exit(0);  // no atexit handlers, no leak report: the child's memory goes with it
}

}  // namespace

const aiScene* importInChildProcess(Assimp::Importer& into, const std::filesystem::path& path, unsigned postProcess,
                                    const std::function<void(Assimp::Importer&)>& configure) {
    const std::string file = path.string();
    auto fail = [&](const std::string& what) { return Error(file, "cannot import model: " + what); };
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw fail(fmt::format("pipe: {}", std::strerror(errno)));
    pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw fail(fmt::format("fork: {}", std::strerror(errno)));
    }
    if (pid == 0) {
        ::close(fds[0]);
        child(fds[1], file, postProcess, configure);
    }
    ::close(fds[1]);

    // Read the reply until the child closes its end, or until the time limit.
    const double limit = limits().maxImportSeconds;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit);
    std::string reply;
    bool timedOut = false;
    char buf[1 << 16];
    for (;;) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            timedOut = true;
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        int r = ::poll(&p, 1, int(std::min<long long>(left.count(), 1000)));
        if (r < 0 && errno == EINTR) continue;
        if (r == 0) continue;
        ssize_t n = ::read(fds[0], buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        reply.append(buf, size_t(n));
    }
    ::close(fds[0]);
    if (timedOut) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}

    if (timedOut) throw fail(fmt::format("assimp did not finish within the limit of {} s", limit));
    if (WIFSIGNALED(status)) throw fail(fmt::format("assimp crashed on it (signal {}: {})", WTERMSIG(status), strsignal(WTERMSIG(status))));
    if (reply.empty()) throw fail(fmt::format("assimp exited without a result (exit status {})", WEXITSTATUS(status)));
    if (reply[0] == 'E') {
        std::string err = reply.substr(1);
        for (char& c : err)
            if (c == '\n' || c == '\r') c = ' ';
        while (!err.empty() && err.back() == ' ') err.pop_back();
        if (err.find("bad_alloc") != std::string::npos)
            throw fail(fmt::format("assimp ran out of memory (the import may use {} MiB)", limits().maxImportBytes >> 20));
        throw fail(err.empty() ? "assimp gave no reason" : err);
    }
    const aiScene* s = into.ReadFileFromMemory(reply.data() + 1, reply.size() - 1, 0, "assbin");
    if (!s) throw fail(fmt::format("reading back the imported scene: {}", into.GetErrorString()));
    return s;
}

}  // namespace afterglow
