// Visibility resolve (compute): the G-buffer from the visibility buffer's ids, one dispatch per
// material (each binds that material's textures; pixels of other materials return at once).
// Per pixel: the id's instance by binary search over the draw records, the triangle's three
// vertices from the scene's buffers, perspective-correct barycentrics at the pixel centre and one
// pixel to the right and below (exact, from clip coordinates: no clipping needed, a vertex
// behind the camera included), the attributes interpolated with them, and the material as the
// raster G-buffer pass evaluates it (render/surface.hlsli). The texture derivatives are the
// barycentrics' one-pixel differences, as a pixel quad's would be.
// Writes what render/gbuffer.hlsl writes, through storage images: albedo as display-encoded
// (sRGB) values in a UNORM image, since sRGB formats cannot be storage images; lighting decodes
// it (ALBEDO_ENCODED). The dispatch with writeEmpty also clears the pixels nothing covers.
#include "render/surface.hlsli"
#include "render/visibility_data.hlsli"

BIND(15) StructuredBuffer<DrawRecord> draws;
BIND(16) ByteAddressBuffer vertices;  // render's Vertex, 48 bytes
BIND(17) StructuredBuffer<uint> indices;
BIND(18) Texture2D<uint> visibilityId;
BIND(19) RWTexture2D<float4> outAlbedo;
BIND(20) RWTexture2D<float4> outNormal;
BIND(21) RWTexture2D<float4> outMaterial;
BIND(22) RWTexture2D<float4> outEmissive;
BIND(23) RWTexture2D<float4> outVelocity;
[[vk::push_constant]] ConstantBuffer<VisibilityResolvePush> pc;

// The last draw whose first triangle is at or before `drawn`: its instance.
uint findInstance(uint drawn) {
    uint lo = 0, hi = pc.instanceCount;
    while (hi - lo > 1) {
        uint mid = (lo + hi) / 2;
        if (draws[mid].firstTriangle <= drawn) lo = mid;
        else hi = mid;
    }
    return lo;
}

struct Vertex {
    float3 position, normal;
    float4 tangent;
    float2 uv;
};

Vertex loadVertex(uint index) {
    uint a = index * 48;
    Vertex v;
    v.position = asfloat(vertices.Load3(a));
    v.normal = asfloat(vertices.Load3(a + 12));
    v.tangent = asfloat(vertices.Load4(a + 24));
    v.uv = asfloat(vertices.Load2(a + 40));
    return v;
}

// Perspective-correct barycentrics of NDC point p in the triangle with clip positions c0..c2:
// the weights l with sum(l·c).xy = p·sum(l·c).w and sum(l) = 1 (a point on the triangle that
// projects to p), which is the cross product of the two constraints' coefficient vectors.
float3 barycentrics(float4 c0, float4 c1, float4 c2, float2 p) {
    float3 w = float3(c0.w, c1.w, c2.w);
    float3 l = cross(float3(c0.x, c1.x, c2.x) - p.x * w, float3(c0.y, c1.y, c2.y) - p.y * w);
    return l / (l.x + l.y + l.z);
}

float4 interpolate(float3 l, float4 a, float4 b, float4 c) { return l.x * a + l.y * b + l.z * c; }

void clearPixel(int2 p) {
    outAlbedo[p] = 0.0;
    outNormal[p] = 0.0;
    outMaterial[p] = 0.0;
    outEmissive[p] = 0.0;
    outVelocity[p] = 0.0;
}

[numthreads(8, 8, 1)] void main(uint3 id : SV_DispatchThreadID) {
    int2 p = int2(id.xy);
    if (any(id.xy >= uint2(frame.viewport.xy))) return;
    uint vis = visibilityId.Load(int3(p, 0));
    if (vis == 0u) {
        if (pc.writeEmpty != 0u) clearPixel(p);
        return;
    }
    uint drawn = vis - 1u, instance = findInstance(drawn);
    DrawRecord d = draws[instance];
    if (d.material != pc.material) return;
    uint first = d.firstIndex + 3u * (drawn - d.firstTriangle);
    Vertex v0 = loadVertex(indices[first] + d.vertexOffset), v1 = loadVertex(indices[first + 1] + d.vertexOffset),
           v2 = loadVertex(indices[first + 2] + d.vertexOffset);
    InstanceData inst = instances[instance];
    float4 c0 = mul(inst.modelViewProj, float4(v0.position, 1.0)), c1 = mul(inst.modelViewProj, float4(v1.position, 1.0)),
           c2 = mul(inst.modelViewProj, float4(v2.position, 1.0));
    float2 ndc = (float2(p) + 0.5) * frame.viewport.zw * 2.0 - 1.0, step = 2.0 * frame.viewport.zw;
    float3 l = barycentrics(c0, c1, c2, ndc);
    float3 lx = barycentrics(c0, c1, c2, ndc + float2(step.x, 0.0)), ly = barycentrics(c0, c1, c2, ndc + float2(0.0, step.y));

    SurfaceInput si;
    si.normal = mul((float3x3)inst.normalView, interpolate(l, float4(v0.normal, 0), float4(v1.normal, 0), float4(v2.normal, 0)).xyz);
    float4 t = interpolate(l, v0.tangent, v1.tangent, v2.tangent);
    si.tangent = float4(mul((float3x3)inst.modelView, t.xyz), t.w * inst.normalView[3][3]);
    si.uv = l.x * v0.uv + l.y * v1.uv + l.z * v2.uv;
    si.uvDx = (lx.x * v0.uv + lx.y * v1.uv + lx.z * v2.uv) - si.uv;
    si.uvDy = (ly.x * v0.uv + ly.y * v1.uv + ly.z * v2.uv) - si.uv;
    si.clipNow = interpolate(l, mul(inst.modelViewProjUnjittered, float4(v0.position, 1.0)),
                             mul(inst.modelViewProjUnjittered, float4(v1.position, 1.0)),
                             mul(inst.modelViewProjUnjittered, float4(v2.position, 1.0)));
    si.clipPrev = interpolate(l, mul(inst.prevModelViewProjUnjittered, float4(v0.position, 1.0)),
                              mul(inst.prevModelViewProjUnjittered, float4(v1.position, 1.0)),
                              mul(inst.prevModelViewProjUnjittered, float4(v2.position, 1.0)));
    // Which side the viewer sees, as the rasterizer's front face decides it: the triangle's
    // winding in view space, flipped for a mirroring instance.
    float3 p0 = mul(inst.modelView, float4(v0.position, 1.0)).xyz, p1 = mul(inst.modelView, float4(v1.position, 1.0)).xyz,
           p2 = mul(inst.modelView, float4(v2.position, 1.0)).xyz;
    float facing = dot(cross(p1 - p0, p2 - p0), -p0);
    si.front = ((d.flags & DRAW_MIRRORED) != 0) ? facing < 0.0 : facing > 0.0;

    GBufferTexel o = evaluateSurface(materials[pc.material], si);
    outAlbedo[p] = float4(srgbEncode(o.albedo.rgb), o.albedo.a);
    outNormal[p] = float4(o.normal, 0, 0);
    outMaterial[p] = o.material;
    outEmissive[p] = o.emissive;
    outVelocity[p] = float4(o.velocity, 0, 0);
}
