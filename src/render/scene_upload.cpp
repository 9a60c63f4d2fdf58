// The scene's one-time upload: geometry, textures and their samplers, materials, the
// environment and the per-frame buffers, each a step of uploadScene.
#include <algorithm>
#include <glm/gtc/packing.hpp>

#include "common/scene_data.hlsli"
#include "render/ibl.h"
#include "render/scene_gpu.h"
#include "render/visibility_data.hlsli"

namespace afterglow::render {

namespace {

using shader::FrameConstants;
using shader::InstanceData;
using shader::LightData;
using shader::MaterialData;

gpu::Image solidTexture(gpu::Context& ctx, uint8_t r, uint8_t g, uint8_t b, uint8_t a, VkFormat fmt) {
    gpu::ImageDesc d;
    d.format = fmt;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    gpu::Image img(ctx, d);
    uint8_t px[4] = {r, g, b, a};
    gpu::uploadImage(ctx, img, px);
    return img;
}

// A texture's sampler as Vulkan's: glTF's wrap and filter modes map one to one (glTF 2.0 spec,
// "Samplers"); "no mipmaps" samples the base level only (maxLod 0).
VkSamplerCreateInfo samplerCreateInfo(const TextureSampler& s, float anisotropy) {
    auto wrap = [](TextureSampler::Wrap w) {
        return w == TextureSampler::Wrap::MirroredRepeat ? VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT
               : w == TextureSampler::Wrap::Clamp        ? VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE
                                                         : VK_SAMPLER_ADDRESS_MODE_REPEAT;
    };
    VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    ci.magFilter = s.nearestMag ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.minFilter = s.nearestMin ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.mipmapMode = s.mip == TextureSampler::Mip::Nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
    ci.addressModeU = wrap(s.wrapU);
    ci.addressModeV = ci.addressModeW = wrap(s.wrapV);
    ci.maxLod = s.mip == TextureSampler::Mip::None ? 0.0f : VK_LOD_CLAMP_NONE;
    // Anisotropy only where the texture is filtered linearly through its mips, as it was asked.
    if (anisotropy > 1.0f && !s.nearestMin && s.mip == TextureSampler::Mip::Linear) {
        ci.anisotropyEnable = VK_TRUE;
        ci.maxAnisotropy = anisotropy;
    }
    return ci;
}

// The sampler of a texture, shared by every texture with the same description.
VkSampler materialSampler(gpu::Context& ctx, SceneGpu& g, const TextureSampler& s, float anisotropy) {
    for (auto& [desc, sampler] : g.samplerKinds)
        if (desc == s) return sampler.handle();
    g.samplerKinds.emplace_back(s, gpu::Sampler(ctx, samplerCreateInfo(s, anisotropy)));
    return g.samplerKinds.back().second.handle();
}

// One vertex and one index buffer for the whole scene.
void uploadGeometry(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    for (const Mesh& m : scene.meshes) {
        g.meshes.push_back({uint32_t(indices.size()), uint32_t(m.indices.size()), int32_t(vertices.size())});
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const Vertex& v : m.vertices) lo = glm::min(lo, v.position), hi = glm::max(hi, v.position);
        g.meshBounds.emplace_back(lo, hi);
        vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
        indices.insert(indices.end(), m.indices.begin(), m.indices.end());
    }
    if (vertices.empty()) vertices.push_back({});
    if (indices.empty()) indices.push_back(0);
    g.vertices = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(vertices.data()), vertices.size() * sizeof(Vertex)},
                                   VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    // Storage too: the visibility resolve and the compute rasterizer fetch triangles themselves.
    g.indices = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(indices.data()), indices.size() * 4},
                                  VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// Per instance, its first triangle among all drawn ones, its mesh's ranges, material, texture
// set, sidedness, mask and winding.
void uploadDrawRecords(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    std::vector<shader::DrawRecord> draws;
    const std::vector<uint32_t> sets = textureSets(scene);
    uint64_t first = 0;
    for (const Instance& in : scene.instances) {
        const SceneGpu::MeshRange& r = g.meshes[size_t(in.mesh)];
        const size_t material = size_t(scene.meshes[size_t(in.mesh)].material);
        const Material& m = scene.materials[material];
        uint32_t flags = (m.doubleSided ? shader::DRAW_TWO_SIDED : 0) | (m.alphaMask ? shader::DRAW_ALPHA_MASK : 0) |
                         (glm::determinant(glm::mat3(in.transform)) < 0.0f ? shader::DRAW_MIRRORED : 0);
        draws.push_back(
            {uint32_t(first), r.indexCount / 3, r.firstIndex, uint32_t(r.vertexOffset), uint32_t(material), flags, sets[material], 0});
        first += r.indexCount / 3;
    }
    g.drawnTriangles = first;
    if (draws.empty()) draws.push_back({});
    g.draws = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(draws.data()), draws.size() * sizeof(shader::DrawRecord)},
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// Textures with full mip chains, colour space per role, and the 1×1 stand-ins for missing maps.
void uploadTextures(gpu::Context& ctx, const Scene& scene, float anisotropy, SceneGpu& g) {
    for (const Texture& t : scene.textures) {
        gpu::ImageDesc d;
        d.format = t.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
        d.width = uint32_t(t.image.width);
        d.height = uint32_t(t.image.height);
        d.mips = gpu::mipCount(d.width, d.height);
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        g.textures.emplace_back(ctx, d);
        gpu::uploadImage(ctx, g.textures.back(), t.image.u8);
        g.textureSamplers.push_back(materialSampler(ctx, g, t.sampler, anisotropy));
    }
    g.white = solidTexture(ctx, 255, 255, 255, 255, VK_FORMAT_R8G8B8A8_UNORM);
    g.flatNormal = solidTexture(ctx, 128, 128, 255, 255, VK_FORMAT_R8G8B8A8_UNORM);
    g.black = solidTexture(ctx, 0, 0, 0, 255, VK_FORMAT_R8G8B8A8_UNORM);
}

void uploadMaterials(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    std::vector<MaterialData> mats;
    for (const Material& m : scene.materials) {
        uint32_t flags = (m.model == ShadingModel::BlinnPhong ? shader::MAT_BLINN_PHONG : 0) | (m.alphaMask ? shader::MAT_ALPHA_MASK : 0) |
                         (m.doubleSided ? shader::MAT_DOUBLE_SIDED : 0) | (m.normalTex >= 0 ? shader::MAT_NORMAL_MAP : 0);
        mats.push_back({m.baseColor,
                        glm::vec4(m.emissive, 0),
                        {m.roughness, m.metallic, m.specular, m.shininess},
                        {m.reflectivity, m.alphaCutoff, float(flags), 0}});
    }
    g.materials = gpu::uploadBuffer(ctx, {reinterpret_cast<const uint8_t*>(mats.data()), mats.size() * sizeof(MaterialData)},
                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// Equirect RGBA16F with mips (the prefiltered specular lookup picks a mip by roughness), and its
// irradiance as SH; without a map, a black 1×1 and the uniform sky's SH.
void uploadEnvironment(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    const Environment& env = scene.environment;
    if (!env.image.empty()) {
        gpu::ImageDesc d;
        d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
        d.width = uint32_t(env.image.width);
        d.height = uint32_t(env.image.height);
        d.mips = gpu::mipCount(d.width, d.height);
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        std::vector<uint16_t> half(env.image.f32.size());
        for (size_t i = 0; i < half.size(); ++i) half[i] = glm::packHalf1x16(std::min(env.image.f32[i], 65000.0f));
        g.env = gpu::Image(ctx, d);
        gpu::uploadImage(ctx, g.env, {reinterpret_cast<const uint8_t*>(half.data()), half.size() * 2});
        g.envMips = d.mips;
        g.sh = projectSH(env.image, glm::radians(env.rotation));
    } else {
        gpu::ImageDesc d;
        d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        g.env = gpu::Image(ctx, d);
        uint16_t px[4] = {0, 0, 0, 0};
        gpu::uploadImage(ctx, g.env, {reinterpret_cast<const uint8_t*>(px), 8});
        // A uniform sky of radiance c has irradiance π c: L00 = c·√(4π)·0.282095·... = c·2√π·0.282095·√π/... :
        // projecting the constant c gives L00 = c · 4π · 0.282095.
        g.sh[0] = env.color * float(4.0 * 3.14159265358979 * 0.282095);
    }
}

// The stand-in shadow map, the frame's uniform block, the instance and light arrays, and which
// light casts the shadow.
void createFrameBuffers(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    gpu::ImageDesc sd;
    sd.format = kDepthFormat;
    sd.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    g.noShadow = gpu::Image(ctx, sd);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        gpu::imageBarrier(cmd, g.noShadow, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkClearDepthStencilValue zero{0.0f, 0};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
        vkCmdClearDepthStencilImage(cmd, g.noShadow.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
        gpu::imageBarrier(cmd, g.noShadow, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                          VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
    });

    for (ViewBuffers* v : {&g.camera, &g.mirror}) {
        v->frameUbo = gpu::Buffer(ctx, sizeof(FrameConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
        v->instances =
            gpu::Buffer(ctx, std::max<size_t>(1, scene.instances.size()) * sizeof(InstanceData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        v->lights =
            gpu::Buffer(ctx, std::max<size_t>(1, scene.lights.size()) * sizeof(LightData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    }
    for (size_t i = 0; i < scene.lights.size(); ++i)
        if (scene.lights[i].type == Light::Type::Directional && scene.lights[i].shadow) {
            g.hasShadow = !scene.instances.empty();
            g.shadowLight = int(i);
            break;
        }
    g.boundsMin = scene.boundsMin();
    g.boundsMax = scene.boundsMax();
}

}  // namespace

std::vector<uint32_t> textureSets(const Scene& scene) {
    std::vector<std::array<int, 6>> seen;
    std::vector<uint32_t> out;
    for (const Material& m : scene.materials) {
        std::array<int, 6> key{m.baseColorTex, m.normalTex, m.metalRoughTex, m.occlusionTex, m.emissiveTex, m.specularTex};
        auto it = std::find(seen.begin(), seen.end(), key);
        out.push_back(uint32_t(it - seen.begin()));
        if (it == seen.end()) seen.push_back(key);
    }
    return out;
}

// The material anisotropy: the scene's, or 16× on GPUs and off on CPU devices (where lavapipe's
// anisotropic sampling costs ~15×), capped by the device.
float materialAnisotropy(gpu::Context& ctx, const Scene& scene) {
    float a = scene.render.anisotropy > 0 ? float(scene.render.anisotropy) : ctx.info().type == "cpu" ? 1.0f : 16.0f;
    return std::min(a, ctx.maxAnisotropy());
}

void uploadScene(gpu::Context& ctx, const Scene& scene, SceneGpu& g) {
    uploadGeometry(ctx, scene, g);
    uploadDrawRecords(ctx, scene, g);
    uploadTextures(ctx, scene, materialAnisotropy(ctx, scene), g);
    uploadMaterials(ctx, scene, g);
    uploadEnvironment(ctx, scene, g);
    createFrameBuffers(ctx, scene, g);
}

bool boxInFrustum(const glm::mat4& clipFromObject, const glm::vec3& lo, const glm::vec3& hi) {
    // Per plane (-w ≤ x, x ≤ w, -w ≤ y, y ≤ w, 0 ≤ z, z ≤ w), whether every corner is outside it.
    bool allOut[6] = {true, true, true, true, true, true};
    for (int c = 0; c < 8; ++c) {
        glm::vec4 p = clipFromObject * glm::vec4(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0f);
        const float d[6] = {p.x + p.w, p.w - p.x, p.y + p.w, p.w - p.y, p.z, p.w - p.z};
        for (int k = 0; k < 6; ++k) allOut[k] = allOut[k] && d[k] < 0.0f;
    }
    for (bool out : allOut)
        if (out) return false;
    return true;
}

bool instanceInView(const ViewBuffers& v, const SceneGpu& g, const Scene& scene, size_t i) {
    const auto* data = static_cast<const shader::InstanceData*>(v.instances.mapped());
    const auto& [lo, hi] = g.meshBounds[size_t(scene.instances[i].mesh)];
    return !data || boxInFrustum(data[i].modelViewProj, lo, hi);
}

}  // namespace afterglow::render
