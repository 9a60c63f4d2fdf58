// The scene passes' buffers as the CPU fills them (render/renderer.cpp) and the shaders read
// them: the frame's uniform block and the instance, material and light arrays. Shared with C++
// (see common/interop.hlsli).
#ifndef AFTERGLOW_SCENE_DATA_HLSLI
#define AFTERGLOW_SCENE_DATA_HLSLI
#include "common/interop.hlsli"

SHADER_INTERFACE_BEGIN
struct FrameConstants {
    float4x4 view;
    float4x4 proj;
    float4x4 viewProj;
    float4x4 invView;
    float4x4 invProj;
    float4x4 shadowFromView;   // view space -> shadow map clip space
    // Motion vectors: this frame's and the previous frame's world -> clip without the jitter
    // (the previous one is this frame's on the first frame and after a resize).
    float4x4 viewProjUnjittered;
    float4x4 prevViewProjUnjittered;
    float4 viewport;           // width, height, 1/width, 1/height (of the pass's output)
    float4 cameraPosWorld;
    float4 ambient;            // rgb: constant ambient (the thesis's 0.2); a: the frame's index while frames accumulate, else 0
    float4 envParams;          // x intensity, y rotation (radians), z mip count, w flags
    float4 envColor;           // uniform sky radiance when there is no map
    float4 shadowParams;       // x bias, y PCF radius (texels), z 1/size, w shadowed light index or -1
    uint4 counts;              // x lights, y MSAA samples, z SSAA factor
    float4 sh[9];              // irradiance as 9 spherical-harmonic coefficients (rgb)
    // The G-buffer keeps the vertices with dot(clipPlane, (view position, 1)) >= 0: (0, 0, 0, 1)
    // for the camera, the reflecting plane's far side clipped for its mirrored view
    // (render/planar_reflection.h).
    float4 clipPlane;
    // render.planar_reflection's plane in this view's space, (n, -n·p): the surface whose
    // reflection the planar resolve fills in (w unused by other passes).
    float4 reflectionPlane;
};

// ENV_DFG_LUT: the specular lookup reads the GGX-prefiltered map and the DFG table (render.ibl_specular = ggx).
// ENV_COVERAGE: lighting writes alpha 1 where a surface was drawn and 0 elsewhere (the mirrored
// view's image, whose sky the planar resolve takes from the prefiltered map instead).
static const uint ENV_BACKGROUND = 1, ENV_IBL = 2, ENV_HAS_MAP = 4, ENV_DFG_LUT = 8, ENV_COVERAGE = 16;

struct InstanceData {
    float4x4 modelView;
    float4x4 normalView;       // inverse transpose of modelView's 3x3 (in a 4x4)
    float4x4 modelViewProj;
    // Object -> clip without the jitter, this frame and the previous one (the previous model and
    // camera): the G-buffer's velocity is the difference of the two positions.
    float4x4 modelViewProjUnjittered;
    float4x4 prevModelViewProjUnjittered;
};

// MAT_NORMAL_MAP: the material has a normal map. Without one the interpolated normal is used as
// it is: an 8-bit "flat" texel (128, 128, 255) decodes to a normal tilted by 0.32°, which moved
// every mirror reflection by pixels.
static const uint MAT_BLINN_PHONG = 1, MAT_ALPHA_MASK = 2, MAT_DOUBLE_SIDED = 4, MAT_NORMAL_MAP = 8;

struct MaterialData {
    float4 baseColor;
    float4 emissive;           // rgb radiance
    float4 params;             // roughness, metallic, specular (Ks), shininess (Ns)
    float4 params2;            // reflectivity, alpha cutoff, flags (as float), unused
};

struct LightData {
    float4 positionView;       // xyz position (view space), w type: 0 directional, 1 point, 2 spot
    float4 directionView;      // xyz direction the light shines (view space), w range (0 = none)
    float4 color;              // rgb colour * intensity, w 1 = inverse-square falloff
    float4 cone;               // x cos(outer), y cos(inner)
};
SHADER_INTERFACE_END

#endif
