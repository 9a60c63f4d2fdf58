// Pipelines: moving one releases what the target held and leaves the source empty; the cache's
// hot reload replaces pipelines in place, again and again, and keeps them when a shader breaks.
#include "gpu/pipeline.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "gpu/shader.h"
#include "support/gpu_fixture.h"

using namespace afterglow;
namespace fs = std::filesystem;

namespace {

class Pipelines : public test::GpuTest {};

const std::vector<VkDescriptorType> kOneBuffer{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

void writeShader(const fs::path& file, float value) {
    std::ofstream(file) << "RWStructuredBuffer<float> b : register(u0);\n"
                        << "[numthreads(1,1,1)] void main() { b[0] = " << value << "; }\n";
}

// Runs `p` once and returns what it wrote.
float runOnce(gpu::Context& ctx, const gpu::Pipeline& p) {
    gpu::Buffer out(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::bindPipeline(cmd, p);
        gpu::Descriptors().buffer(0, out.handle()).push(ctx, cmd, p);
        vkCmdDispatch(cmd, 1, 1, 1);
    });
    return *static_cast<const float*>(out.mapped());
}

}  // namespace

TEST_F(Pipelines, MoveAssignmentReleasesTheTargetAndEmptiesTheSource) {
    test::TempDir dir;
    writeShader(dir.path / "a.hlsl", 1.0f);
    writeShader(dir.path / "b.hlsl", 2.0f);
    gpu::ShaderCompiler sc(dir.path, {});
    gpu::Pipeline a = gpu::Pipeline::compute(test::context(), sc, {"a.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 0);
    gpu::Pipeline b = gpu::Pipeline::compute(test::context(), sc, {"b.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 0);
    for (int i = 0; i < 3; ++i) {  // the old operator= freed bindings_ twice on the first of these
        a = std::move(b);
        EXPECT_EQ(b.handle(), VK_NULL_HANDLE);
        EXPECT_TRUE(b.bindings().empty());
        EXPECT_EQ(a.bindings().size(), 1u);
        b = gpu::Pipeline::compute(test::context(), sc, {"b.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 0);
    }
    EXPECT_EQ(runOnce(test::context(), a), 2.0f);
    gpu::Pipeline moved(std::move(a));
    EXPECT_EQ(a.handle(), VK_NULL_HANDLE);
    EXPECT_EQ(runOnce(test::context(), moved), 2.0f);
}

TEST_F(Pipelines, HotReloadReplacesInPlaceRepeatedlyAndSurvivesABrokenShader) {
    test::TempDir dir;
    writeShader(dir.path / "k.hlsl", 1.0f);
    gpu::ShaderCompiler sc(dir.path, {});
    gpu::PipelineCache cache(test::context(), sc);
    const gpu::Pipeline& p = cache.compute({"k.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 0);
    EXPECT_EQ(runOnce(test::context(), p), 1.0f);
    for (float v : {2.0f, 3.0f, 4.0f}) {  // edit, reload: the same reference runs the new code
        writeShader(dir.path / "k.hlsl", v);
        ASSERT_NO_THROW(cache.reloadAll());
        EXPECT_EQ(runOnce(test::context(), p), v);
    }
    std::ofstream(dir.path / "k.hlsl") << "this is not HLSL;\n";
    EXPECT_NE(test::errorOf([&] { cache.reloadAll(); }).find("k.hlsl"), std::string::npos);
    EXPECT_EQ(runOnce(test::context(), p), 4.0f) << "the last good pipeline keeps running";
    writeShader(dir.path / "k.hlsl", 5.0f);  // edit -> error -> fix
    ASSERT_NO_THROW(cache.reloadAll());
    EXPECT_EQ(runOnce(test::context(), p), 5.0f);
    EXPECT_EQ(cache.size(), 1u);
}

// The layout comes from the shader, and what C++ says of the interface is checked against it
// when the pipeline is made, naming the shader (no binding list to keep in step by hand).
TEST_F(Pipelines, LayoutIsReflectedAndPushSizeMismatchFailsAtCreation) {
    test::TempDir dir;
    std::ofstream(dir.path / "p.hlsl") << "[[vk::binding(0, 0)]] RWStructuredBuffer<float> b;\n"
                                       << "[[vk::binding(2, 0)]] Texture2D<float4> t;\n"
                                       << "struct Push { uint2 size; float scale; };\n"
                                       << "[[vk::push_constant]] ConstantBuffer<Push> pc;\n"
                                       << "[numthreads(1,1,1)] void main() { b[0] = pc.scale * t.Load(int3(0, 0, 0)).x; }\n";
    gpu::ShaderCompiler sc(dir.path, {});
    gpu::Pipeline p = gpu::Pipeline::compute(test::context(), sc, {"p.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 12);
    EXPECT_EQ(p.bindings(),
              (std::vector<VkDescriptorType>{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, gpu::kUnusedBinding, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE}));
    EXPECT_EQ(p.pushBytes(), 12u);
    EXPECT_EQ(test::errorOf([&] {
                  gpu::Pipeline::compute(test::context(), sc, {"p.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 16);
              }),
              "p.hlsl:main: push constants: C++ fills 16 bytes, the shader declares 12");
}

TEST_F(Pipelines, DescriptorsOfTheWrongKindOrMissingNameTheShader) {
    test::TempDir dir;
    writeShader(dir.path / "k.hlsl", 1.0f);
    gpu::ShaderCompiler sc(dir.path, {});
    gpu::Pipeline p = gpu::Pipeline::compute(test::context(), sc, {"k.hlsl", "main", VK_SHADER_STAGE_COMPUTE_BIT, {}}, 0);
    EXPECT_EQ(p.bindings(), kOneBuffer);
    gpu::Buffer buf(test::context(), 16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    std::string wrongKind, missing;
    test::context().submitAndWait([&](VkCommandBuffer cmd) {
        gpu::bindPipeline(cmd, p);
        wrongKind = test::errorOf([&] { gpu::Descriptors().uniform(0, buf.handle()).push(test::context(), cmd, p); });
        missing = test::errorOf([&] { gpu::Descriptors().push(test::context(), cmd, p); });
    });
    EXPECT_EQ(wrongKind, "k.hlsl:main: binding 0: given a uniform buffer, the shader declares a storage buffer");
    EXPECT_EQ(missing, "k.hlsl:main: binding 0 (a storage buffer) was not given");
}
