#pragma once
// The scene as uploaded to the GPU once (geometry, textures, environment, per-frame buffers),
// and the formats of the scene passes' images: what the renderer and its passes share.
#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <utility>
#include <vector>

#include "asset/scene.h"
#include "gpu/resources.h"

namespace afterglow::render {

inline constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;
inline constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16_SFLOAT;
inline constexpr VkFormat kMaterialFormat = VK_FORMAT_R8G8B8A8_UNORM;
inline constexpr VkFormat kEmissiveFormat = VK_FORMAT_B10G11R11_UFLOAT_PACK32;
// Motion since the previous frame in UV units (shaders/render/gbuffer.hlsl says how it is made).
inline constexpr VkFormat kVelocityFormat = VK_FORMAT_R16G16_SFLOAT;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
inline constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

struct ComputeRasterState;  // render/compute_raster.cpp

// One view's per-frame buffers, rewritten each frame: the frame's uniform block, the instances'
// transforms and the lights, in that view's space.
struct ViewBuffers {
    gpu::Buffer frameUbo, instances, lights;
};

struct SceneGpu {
    gpu::Buffer vertices, indices, materials;
    struct MeshRange {
        uint32_t firstIndex, indexCount;
        int32_t vertexOffset;
    };
    std::vector<MeshRange> meshes;
    std::vector<gpu::Image> textures;
    std::vector<std::pair<TextureSampler, gpu::Sampler>> samplerKinds;  // one per distinct sampler
    std::vector<VkSampler> textureSamplers;                             // per texture
    gpu::Image white, flatNormal, black, blackHdr;
    gpu::Image env;          // the map with its box-filtered mips
    gpu::Image envSpecular;  // render.ibl_specular = ggx: the map prefiltered with GGX per mip (render/specular_ibl.h)
    gpu::Image dfg;          // the DFG table (ggx), or a 1×1 stand-in (box)
    uint32_t envMips = 1;
    // What the specular lookups read (lighting, SSR's misses, fog): the prefiltered map, or the box chain.
    VkImageView specularView() const { return envSpecular.handle() ? envSpecular.view() : env.view(); }
    std::array<glm::vec3, 9> sh{};
    gpu::Image noShadow;  // 1×1 depth 0 (= far, reversed Z): everything lit
    ViewBuffers camera;   // the camera's view
    ViewBuffers mirror;   // render.planar_reflection's mirrored view (render/planar_reflection.h)
    // Per instance, where its triangles lie among all drawn ones and in the geometry buffers
    // (render/visibility_data.hlsli's DrawRecord): the visibility and compute geometry paths.
    gpu::Buffer draws;
    uint64_t drawnTriangles = 0;  // over all instances
    // The compute rasterizer's clusters and persistent buffers, made on its first use
    // (render/compute_raster.h).
    std::shared_ptr<ComputeRasterState> computeRaster;
    bool hasShadow = false;
    int shadowLight = -1;
    glm::vec3 boundsMin{0}, boundsMax{0};
    // Each mesh's object-space box (min, max): the raster passes skip instances outside the view.
    std::vector<std::pair<glm::vec3, glm::vec3>> meshBounds;
};

// Per material, its texture set: materials binding the same six textures (and so the same
// samplers) share one, numbered in order of first use; the visibility resolve runs one dispatch
// per set, reading each pixel's own material parameters. A scene of untextured materials is one set.
std::vector<uint32_t> textureSets(const Scene& scene);

// Uploads `scene` into `g`: geometry, textures, materials, environment, per-frame buffers
// (render/scene_upload.cpp).
void uploadScene(gpu::Context& ctx, const Scene& scene, SceneGpu& g);

// The material textures' anisotropy: the scene's, or 16× on GPUs and off on CPU devices (where
// lavapipe's anisotropic sampling costs ~15×), capped by the device.
float materialAnisotropy(gpu::Context& ctx, const Scene& scene);

// Whether any of the object-space box [lo, hi] can be inside the clip volume of `clipFromObject`
// (reversed Z: 0 ≤ z ≤ w): false when all eight corners lie beyond one of its planes. Boxes that
// cross the camera plane are kept.
bool boxInFrustum(const glm::mat4& clipFromObject, const glm::vec3& lo, const glm::vec3& hi);
// Instance i's box against view v's frustum (its modelViewProj as last uploaded).
bool instanceInView(const ViewBuffers& v, const SceneGpu& g, const Scene& scene, size_t i);

// The shadow-casting light's view-projection: an orthographic box around the scene's bounds.
glm::mat4 shadowViewProj(const SceneGpu& g, const Light& l);

}  // namespace afterglow::render
