// Every shader compiles; errors name file and line; the cache answers the second time; storage
// images come out format-free (see gpu/shader.h).
#include "gpu/shader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "core/error.h"
#include "core/file.h"
#include "gpu/pipeline.h"
#include "support/gpu_fixture.h"  // TempDir

using namespace afterglow;
namespace fs = std::filesystem;

TEST(Shaders, EveryShaderCompiles) {
    fs::path root = gpu::ShaderCompiler::defaultRoot();
    gpu::ShaderCompiler sc(root, {});
    int compiled = 0;
    for (auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() != ".hlsl") continue;
        std::string text = readTextFile(e.path()), rel = fs::relative(e.path(), root).string();
        std::vector<gpu::ShaderSource> sources;
        std::regex cs(R"(\[numthreads\([^\)]*\)\]\s*void\s+(\w+))");
        for (auto it = std::sregex_iterator(text.begin(), text.end(), cs); it != std::sregex_iterator(); ++it)
            sources.push_back({rel, (*it)[1], VK_SHADER_STAGE_COMPUTE_BIT, {}});
        if (text.find("vsMain") != std::string::npos) sources.push_back({rel, "vsMain", VK_SHADER_STAGE_VERTEX_BIT, {}});
        if (text.find("psMain") != std::string::npos) sources.push_back({rel, "psMain", VK_SHADER_STAGE_FRAGMENT_BIT, {}});
        ASSERT_FALSE(sources.empty()) << rel << ": no entry point found";
        for (const auto& s : sources) {
            std::vector<uint32_t> spv;
            ASSERT_NO_THROW(spv = sc.compile(s)) << rel << ":" << s.entry;
            EXPECT_EQ(spv.at(0), 0x07230203u);
            // No storage image keeps glslang's Rgba32f.
            for (size_t i = 5; i < spv.size();) {
                uint32_t op = spv[i] & 0xffff, n = spv[i] >> 16;
                if (op == 25 && n >= 9 && spv[i + 7] == 2) { EXPECT_EQ(spv[i + 8], 0u) << rel << ":" << s.entry; }
                i += n;
            }
            ++compiled;
        }
    }
    EXPECT_GE(compiled, 20);
}

TEST(Shaders, ErrorsNameFileAndLineAndIncludesResolve) {
    test::TempDir dir;
    fs::create_directories(dir.path / "common");
    std::ofstream(dir.path / "common/x.hlsli") << "float twice(float v) { return 2.0 * v; }\n";
    std::ofstream(dir.path / "good.hlsl") << "#include \"common/x.hlsli\"\nRWStructuredBuffer<float> b;\n"
                                             "[numthreads(1,1,1)] void main() { b[0] = twice(1.0); }\n";
    std::ofstream(dir.path / "bad.hlsl") << "[numthreads(1,1,1)]\nvoid main() {\n  float x = undefined_thing;\n}\n";
    gpu::ShaderCompiler sc(dir.path, dir.path / "cache");
    EXPECT_NO_THROW(sc.compile({"good.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}));
    EXPECT_EQ(sc.cacheMisses, 1);
    sc.compile({"good.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}});
    EXPECT_EQ(sc.cacheHits, 1) << "same source, same key: from the disk cache";
    // An edit to an included file changes the key.
    std::ofstream(dir.path / "common/x.hlsli") << "float twice(float v) { return v + v; }\n";
    sc.compile({"good.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}});
    EXPECT_EQ(sc.cacheMisses, 2);
    try {
        sc.compile({"bad.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}});
        FAIL();
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("bad.hlsl:3:"), std::string::npos) << m;
        EXPECT_NE(m.find("undefined_thing"), std::string::npos) << m;
    }
}

TEST(Shaders, WatcherNoticesAnEdit) {
    test::TempDir dir;
    fs::create_directories(dir.path / "post");
    std::ofstream(dir.path / "post/x.hlsl") << "a";
    gpu::ShaderWatcher w(dir.path);
    EXPECT_FALSE(w.changed());
    fs::last_write_time(dir.path / "post/x.hlsl", fs::last_write_time(dir.path / "post/x.hlsl") + std::chrono::seconds(2));
    EXPECT_TRUE(w.changed());
    EXPECT_FALSE(w.changed()) << "reported once";
}
