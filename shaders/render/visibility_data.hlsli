// The visibility buffer's encoding, shared by the raster and compute geometry paths, the material
// resolve and C++ (render/visibility.h; see common/interop.hlsli).
//   id     R32_UINT   0 where nothing was drawn, else 1 + the drawn triangle's index: the
//                     instance's firstTriangle plus SV_PrimitiveID within its mesh
//   depth  reversed Z, as the G-buffer path's
// One 32-bit id for all instances' triangles together: a scene whose drawn triangles (instances
// × their meshes' triangles) reach 2^32 - 1 is refused before anything is drawn.
#ifndef AFTERGLOW_RENDER_VISIBILITY_DATA_HLSLI
#define AFTERGLOW_RENDER_VISIBILITY_DATA_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
// Per instance, in scene order: where its triangles start among all drawn ones (ascending, so
// the resolve finds an id's instance by binary search) and where its mesh lies in the scene's
// index and vertex buffers.
struct DrawRecord {
    uint firstTriangle;
    uint triangleCount;
    uint firstIndex;
    uint vertexOffset;
    uint material;
    uint flags;  // DRAW_* below
    // The material's texture set (render::textureSets): materials that bind the same textures
    // and samplers are resolved by one dispatch.
    uint textureSet;
    uint pad;
};
// DRAW_TWO_SIDED: the material is double-sided (no back-face culling, the normal faces the
// viewer); DRAW_MIRRORED: the transform mirrors (negative determinant), so its winding flips;
// DRAW_ALPHA_MASK: the material cuts out by its base colour's alpha.
static const uint DRAW_TWO_SIDED = 1, DRAW_MIRRORED = 2, DRAW_ALPHA_MASK = 4;

// Push constants of render/visibility.hlsl (the raster path).
struct VisibilityPush {
    uint instance;
    uint material;
    uint firstTriangle;
    uint pad;
};

// Push constants of render/visibility_resolve.glsl: one dispatch per texture set.
struct VisibilityResolvePush {
    uint textureSet;
    uint instanceCount;
    uint writeEmpty;  // this dispatch also clears the pixels nothing covers
    uint pad;
};
SHADER_INTERFACE_END

#endif
