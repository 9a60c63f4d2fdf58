#include "analysis/raytrace.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <thread>

#include "core/error.h"
#include "core/ggx.h"
#include "core/math.h"
#include "render/ibl.h"

namespace afterglow::analysis {

namespace {

struct Prim {
    int instance;
};

glm::vec3 srgbDecode(glm::vec3 c) {
    auto f = [](float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); };
    return {f(c.r), f(c.g), f(c.b)};
}

// A texel index folded into [0, n) by the texture's wrap mode (Vulkan spec, "Wrapping Operation").
int wrapTexel(int i, int n, TextureSampler::Wrap w) {
    if (w == TextureSampler::Wrap::Clamp) return std::clamp(i, 0, n - 1);
    if (w == TextureSampler::Wrap::Repeat) return ((i % n) + n) % n;
    int m = ((i % (2 * n)) + 2 * n) % (2 * n);  // mirrored repeat: period 2n, the second half reversed
    return m < n ? m : 2 * n - 1 - m;
}

// Bilinear (or nearest, as the sampler says), wrapped by the texture's modes: what the GPU's
// sampler does at the finest mip.
glm::vec4 sampleTexture(const Texture& t, glm::vec2 uv) {
    const Image& img = t.image;
    float x = uv.x * img.width - 0.5f, y = uv.y * img.height - 0.5f;
    if (t.sampler.nearestMag) x = std::floor(x + 0.5f), y = std::floor(y + 0.5f);
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - x0, fy = y - y0;
    auto at = [&](int xi, int yi) {
        xi = wrapTexel(xi, img.width, t.sampler.wrapU);
        yi = wrapTexel(yi, img.height, t.sampler.wrapV);
        const uint8_t* p = &img.u8[(size_t(yi) * img.width + xi) * 4];
        glm::vec4 c = glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
        if (t.srgb) c = glm::vec4(srgbDecode(glm::vec3(c)), c.a);
        return c;
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

glm::vec3 sampleEquirect(const Environment& env, glm::vec3 d) {
    if (env.image.empty()) return env.color * env.intensity;
    const Image& img = env.image;
    float phi = std::atan2(d.x, -d.z) + glm::radians(env.rotation);
    float u = phi / glm::two_pi<float>() + 0.5f;
    u -= std::floor(u);
    float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / glm::pi<float>();
    float x = u * img.width - 0.5f, y = std::clamp(v * img.height - 0.5f, 0.0f, float(img.height - 1));
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - x0, fy = y - y0;
    auto at = [&](int xi, int yi) {
        xi = ((xi % img.width) + img.width) % img.width;
        yi = std::clamp(yi, 0, img.height - 1);
        const float* p = &img.f32[(size_t(yi) * img.width + xi) * 4];
        return glm::vec3(p[0], p[1], p[2]);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy) * env.intensity;
}

class Tracer {
public:
    explicit Tracer(const Scene& s) : s_(s) {
        device_ = rtcNewDevice(nullptr);
        if (!device_) throw Error("embree", "cannot create an Embree device");
        scene_ = rtcNewScene(device_);
        for (size_t i = 0; i < s.instances.size(); ++i) {
            const Instance& inst = s.instances[i];
            const Mesh& m = s.meshes[size_t(inst.mesh)];
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
            for (size_t k = 0; k < m.vertices.size(); ++k) {
                glm::vec3 p = glm::vec3(inst.transform * glm::vec4(m.vertices[k].position, 1.0f));
                v[k * 3] = p.x;
                v[k * 3 + 1] = p.y;
                v[k * 3 + 2] = p.z;
            }
            auto* idx = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.indices.size() / 3));
            for (size_t k = 0; k < m.indices.size(); ++k) idx[k] = m.indices[k];
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene_, g, unsigned(i));
            rtcReleaseGeometry(g);
            normals_.push_back(glm::mat3(normalMatrix(inst.transform)));
        }
        rtcCommitScene(scene_);
        if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw Error("embree", "building the scene failed");
        sh_ = render::projectSH(s.environment.image, glm::radians(s.environment.rotation));
        if (s.environment.image.empty()) sh_[0] = s.environment.color * float(4.0 * glm::pi<double>() * 0.282095);
    }
    Tracer(const Tracer&) = delete;  // owns the Embree scene and device: a copy would release them twice
    Tracer& operator=(const Tracer&) = delete;
    ~Tracer() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }

    struct Hit {
        bool hit = false;
        float t = 0;
        int instance = 0;
        glm::vec3 p, n, albedo, emissive;
        const Material* m = nullptr;
        float roughness = 0.5f, metallic = 0.0f, specular = 1.0f, ao = 1.0f;
    };

    Hit intersect(glm::vec3 o, glm::vec3 d) const {
        RTCRayHit rh{};
        rh.ray.org_x = o.x;
        rh.ray.org_y = o.y;
        rh.ray.org_z = o.z;
        rh.ray.dir_x = d.x;
        rh.ray.dir_y = d.y;
        rh.ray.dir_z = d.z;
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = 1e30f;
        rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcIntersect1(scene_, &ctx, &rh);
        Hit h;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
        h.hit = true;
        h.t = rh.ray.tfar;
        h.instance = int(rh.hit.geomID);
        const Mesh& mesh = s_.meshes[size_t(s_.instances[size_t(h.instance)].mesh)];
        const Vertex& a = mesh.vertices[mesh.indices[rh.hit.primID * 3]];
        const Vertex& b = mesh.vertices[mesh.indices[rh.hit.primID * 3 + 1]];
        const Vertex& c = mesh.vertices[mesh.indices[rh.hit.primID * 3 + 2]];
        float u = rh.hit.u, v = rh.hit.v, w = 1.0f - u - v;
        h.p = o + d * h.t;
        h.n = glm::normalize(normals_[size_t(h.instance)] * (a.normal * w + b.normal * u + c.normal * v));
        if (glm::dot(h.n, d) > 0.0f) h.n = -h.n;
        glm::vec2 uv = a.uv * w + b.uv * u + c.uv * v;
        h.m = &s_.materials[size_t(mesh.material)];
        glm::vec4 base = h.m->baseColor;
        if (h.m->baseColorTex >= 0) base *= sampleTexture(s_.textures[size_t(h.m->baseColorTex)], uv);
        h.albedo = glm::vec3(base);
        h.emissive = h.m->emissive;
        if (h.m->emissiveTex >= 0) h.emissive *= glm::vec3(sampleTexture(s_.textures[size_t(h.m->emissiveTex)], uv));
        h.roughness = h.m->roughness;
        h.metallic = h.m->metallic;
        if (h.m->metalRoughTex >= 0) {
            glm::vec4 mr = sampleTexture(s_.textures[size_t(h.m->metalRoughTex)], uv);
            h.roughness *= mr.g;
            h.metallic *= mr.b;
        }
        h.specular = h.m->specular;
        if (h.m->specularTex >= 0) h.specular *= sampleTexture(s_.textures[size_t(h.m->specularTex)], uv).r;
        if (h.m->occlusionTex >= 0) h.ao = sampleTexture(s_.textures[size_t(h.m->occlusionTex)], uv).r;
        return h;
    }

    bool occluded(glm::vec3 o, glm::vec3 d, float tfar) const {
        RTCRay r{};
        r.org_x = o.x;
        r.org_y = o.y;
        r.org_z = o.z;
        r.dir_x = d.x;
        r.dir_y = d.y;
        r.dir_z = d.z;
        r.tnear = 0.0f;
        r.tfar = tfar;
        r.mask = ~0u;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcOccluded1(scene_, &ctx, &r);
        return r.tfar < 0.0f;
    }

    // Radiance leaving hit h toward -d, with the renderer's lighting model (shaders/render/lighting.hlsl).
    glm::vec3 shade(const Hit& h, glm::vec3 d) const {
        glm::vec3 V = -d, N = h.n, P = h.p + N * 1e-3f, c(0.0f);
        bool phong = h.m->model == ShadingModel::BlinnPhong;
        for (const Light& l : s_.lights) {
            glm::vec3 L, radiance = l.color * l.intensity;
            float dist = 1e30f;
            if (l.type == Light::Type::Directional) {
                L = -l.direction;
            } else {
                glm::vec3 toL = l.position - h.p;
                float d2 = std::max(glm::dot(toL, toL), 1e-8f);
                dist = std::sqrt(d2);
                L = toL / dist;
                if (l.inverseSquare) radiance /= d2;
                if (l.range > 0) {
                    float x = d2 / (l.range * l.range), win = std::clamp(1.0f - x * x, 0.0f, 1.0f);
                    radiance *= win * win;
                }
                if (l.type == Light::Type::Spot) {
                    float co = std::cos(glm::radians(l.outerAngle)), ci = std::cos(glm::radians(l.innerAngle));
                    float t = std::clamp((glm::dot(-L, l.direction) - co) / std::max(ci - co, 1e-5f), 0.0f, 1.0f);
                    radiance *= t * t * (3 - 2 * t);
                }
            }
            float NoL = glm::dot(N, L);
            if (NoL <= 0.0f || occluded(P, L, dist * 0.999f)) continue;
            glm::vec3 H = glm::normalize(L + V);
            if (phong) {
                c += (h.albedo * NoL + h.specular * std::pow(std::max(glm::dot(N, H), 0.0f), h.m->shininess)) * radiance;
            } else {
                float a = std::max(h.roughness * h.roughness, 2e-3f);
                float NoV = std::max(glm::dot(N, V), 1e-4f), NoH = std::clamp(glm::dot(N, H), 0.0f, 1.0f),
                      VoH = std::clamp(glm::dot(V, H), 0.0f, 1.0f);
                float D = ggxD(NoH, a), Vis = smithVisibility(NoV, NoL, a);
                glm::vec3 f0 = glm::mix(glm::vec3(0.04f), h.albedo, h.metallic);
                glm::vec3 F = f0 + (1.0f - f0) * std::pow(1.0f - VoH, 5.0f);
                c += ((1.0f - F) * (1.0f - h.metallic) * h.albedo / glm::pi<float>() + D * Vis * F) * radiance * NoL;
            }
        }
        const Environment& env = s_.environment;
        if (!phong && env.ibl) {
            float NoV = std::max(glm::dot(N, V), 1e-4f);
            glm::vec3 f0 = glm::mix(glm::vec3(0.04f), h.albedo, h.metallic);
            // Karis 2014 analytic environment BRDF, as on the GPU.
            glm::vec4 r = h.roughness * glm::vec4(-1, -0.0275f, -0.572f, 0.022f) + glm::vec4(1, 0.0425f, 1.04f, -0.04f);
            float a004 = std::min(r.x * r.x, std::exp2(-9.28f * NoV)) * r.x + r.y;
            glm::vec2 AB = glm::vec2(-1.04f, 1.04f) * a004 + glm::vec2(r.z, r.w);
            glm::vec3 R = glm::reflect(-V, N);
            c += (render::shIrradiance(sh_, N) * env.intensity * h.albedo * (1.0f - h.metallic) / glm::pi<float>() +
                  sampleEquirect(env, R) * (f0 * AB.x + AB.y)) *
                 h.ao;
        } else {
            c += s_.render.ambient * h.albedo * h.ao;
        }
        return c + h.emissive;
    }

    glm::vec3 sky(glm::vec3 d) const { return sampleEquirect(s_.environment, d); }

private:
    const Scene& s_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<glm::mat3> normals_;
    std::array<glm::vec3, 9> sh_{};
};

// The camera ray through the centre of pixel (x, y) (top-left origin), with the rasterizer's own
// view and reversed-Z projection (core/math.h), so a traced pixel is the GPU's pixel.
class CameraRays {
public:
    CameraRays(const Camera& cam, int w, int h)
        : origin_(cam.position),
          w_(w),
          h_(h),
          viewProj_(perspectiveReversedZ(glm::radians(cam.fov), float(w) / float(h), cam.zNear, cam.zFar) *
                    viewMatrix(cam.position, cam.target)),
          inv_(glm::inverse(viewProj_)) {}
    glm::vec3 origin() const { return origin_; }
    // Whether the camera's frustum holds world point p (in front of the camera, on screen).
    bool onScreen(glm::vec3 p) const {
        glm::vec4 c = viewProj_ * glm::vec4(p, 1.0f);
        return c.w > 0.0f && std::abs(c.x) <= c.w && std::abs(c.y) <= c.w;
    }
    glm::vec3 direction(int x, int y) const {
        glm::vec2 ndc((x + 0.5f) / w_ * 2 - 1, (y + 0.5f) / h_ * 2 - 1);
        glm::vec4 farP = inv_ * glm::vec4(ndc, 0.5f, 1.0f);
        return glm::normalize(glm::vec3(farP) / farP.w - origin_);
    }

private:
    glm::vec3 origin_;
    int w_, h_;
    glm::mat4 viewProj_, inv_;
};

// PCG hash (Jarzynski & Olano 2020): decorrelates neighbouring pixels' sample rotations.
uint32_t pcgHash(uint32_t v) {
    uint32_t state = v * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// A cosine-weighted direction about +Z (Malley): the point of the unit disk that Shirley and
// Chiu's concentric map gives for u (area-preserving, so uniform points stay uniform and
// low-discrepancy), lifted onto the hemisphere.
glm::vec3 cosineHemisphere(glm::vec2 u) {
    float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {0, 0, 1};
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
        r = a, phi = glm::quarter_pi<float>() * (b / a);
    } else {
        r = b, phi = glm::half_pi<float>() - glm::quarter_pi<float>() * (a / b);
    }
    glm::vec2 d = r * glm::vec2(std::cos(phi), std::sin(phi));
    return {d, std::sqrt(std::max(0.0f, 1 - glm::dot(d, d)))};
}

// A direction in the frame about unit normal n (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited"): no singularity, unlike cross products with a fixed axis.
glm::vec3 toFrame(glm::vec3 n, glm::vec3 v) {
    float sign = std::copysign(1.0f, n.z), a = -1.0f / (sign + n.z), b = n.x * n.y * a;
    glm::vec3 t(1 + sign * n.x * n.x * a, sign * b, -sign * n.x), s(b, sign + n.y * n.y * a, -n.y);
    return t * v.x + s * v.y + n * v.z;
}

// The fraction of the rotated points whose cosine-weighted rays from the hit escape radius.
float hitVisibility(const Tracer& tracer, const Tracer::Hit& hit, const std::vector<glm::vec2>& pts, glm::vec2 shift, float radius) {
    // Lift the origin off the surface by more than the hit point's rounding error (which grows
    // with the ray length and the coordinates' size), so a flat surface does not occlude itself.
    glm::vec3 p = glm::abs(hit.p);
    glm::vec3 o = hit.p + hit.n * (1e-4f * hit.t + 1e-6f * std::max({1.0f, p.x, p.y, p.z}));
    int open = 0;
    for (glm::vec2 u : pts) {
        u += shift;  // Cranley-Patterson rotation, wrapped into [0,1)
        u -= glm::vec2(glm::greaterThanEqual(u, glm::vec2(1.0f)));
        open += !tracer.occluded(o, toFrame(hit.n, cosineHemisphere(u)), radius);
    }
    return float(open) / float(pts.size());
}

void checkAmbientOcclusionParameters(int w, int h, float radius, int rays) {
    const char* where = "traceAmbientOcclusion";
    if (w < 1) throw Error(where, fmt::format("width must be at least 1, got {}", w));
    if (h < 1) throw Error(where, fmt::format("height must be at least 1, got {}", h));
    if (!(radius > 0) || !std::isfinite(radius)) throw Error(where, fmt::format("radius must be positive and finite, got {}", radius));
    if (rays < 1 || rays > 65536) throw Error(where, fmt::format("raysPerPixel must be in 1..65536, got {}", rays));
}

// Calls row(y) for every y in [0, h) on all hardware threads; rows are taken from a shared
// counter, so the split balances itself and each row is still computed exactly once.
template <class Row>
void forEachRowInParallel(int h, const Row& row) {
    std::atomic<int> next{0};
    auto work = [&] {
        for (int y = next++; y < h; y = next++) row(y);
    };
    std::vector<std::thread> threads(std::clamp(int(std::thread::hardware_concurrency()), 1, h) - 1);
    for (std::thread& t : threads) t = std::thread(work);
    work();
    for (std::thread& t : threads) t.join();
}

}  // namespace

// What the reflected light toward -d is at hit h: the radiance along reflected directions l,
// averaged with weight n·l over l drawn from the GGX lobe of h's roughness about the mirror
// direction (its normals h drawn from D(h)(n·h), l = reflect(d, h)): the split sum's first factor
// (Karis 2013), the quantity SSR's reflection stands for, traced. Roughness under 0.02: the
// mirror ray alone.
// Also, from the same rays, what a perfect screen-space tracer would give (`screenOnly`): a hit
// the camera sees is shaded toward the camera (SSR reads the frame's pixel), one it does not
// (off screen, hidden, a back face) is the environment along the ray, as SSR falls back to.
struct Reflected {
    glm::vec3 full{0.0f}, screenOnly{0.0f};
};
static Reflected glossyReflection(const Tracer& tracer, const CameraRays* camera, const Tracer::Hit& hit, glm::vec3 d,
                                  const std::vector<glm::vec2>& pts, glm::vec2 shift) {
    auto radiance = [&](glm::vec3 l) {
        Tracer::Hit second = tracer.intersect(hit.p + hit.n * 1e-3f, l);
        if (!second.hit) return Reflected{tracer.sky(l), tracer.sky(l)};
        if (!camera) return Reflected{tracer.shade(second, l), glm::vec3(0.0f)};
        glm::vec3 toHit = second.p - camera->origin();
        float dist = glm::length(toHit);
        Tracer::Hit seen = tracer.intersect(camera->origin(), toHit / dist);
        bool visible = camera->onScreen(second.p) && seen.hit && seen.t > dist * (1.0f - 1e-3f) - 1e-3f;
        return Reflected{tracer.shade(second, l), visible ? tracer.shade(second, toHit / dist) : tracer.sky(l)};
    };
    if (hit.roughness < 0.02f) return radiance(glm::normalize(glm::reflect(d, hit.n)));
    const float a = std::max(hit.roughness * hit.roughness, 2e-3f);
    Reflected sum;
    float weight = 0.0f;
    for (glm::vec2 u : pts) {
        u += shift;
        u -= glm::vec2(glm::greaterThanEqual(u, glm::vec2(1.0f)));
        glm::vec3 h = toFrame(hit.n, ggxHalfVector(u, a));
        glm::vec3 l = glm::reflect(d, h);
        float NoL = glm::dot(hit.n, l);
        if (NoL <= 0.0f) continue;
        Reflected r = radiance(glm::normalize(l));
        sum.full += r.full * NoL;
        sum.screenOnly += r.screenOnly * NoL;
        weight += NoL;
    }
    if (weight > 0.0f) {
        sum.full /= weight;
        sum.screenOnly /= weight;
    }
    return sum;
}

// A rotation of the sample set in [0, 1)², from a hash.
static glm::vec2 shift(uint32_t seed) { return glm::vec2(float(seed & 0xffffu), float(seed >> 16)) / 65536.0f; }

// Pixel i of RGBA32F image img set to (c, 1).
static void setPixel(Image& img, size_t i, glm::vec3 c) {
    float* p = &img.f32[i * 4];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = 1.0f;
}

ReflectionReference traceReflections(const Scene& scene, const Camera& cam, int w, int h, bool bounds) {
    Tracer tracer(scene);
    CameraRays rays(cam, w, h);
    ReflectionReference out;
    out.reflection.width = w;
    out.reflection.height = h;
    out.reflection.type = Image::Type::F32;
    out.reflection.f32.assign(size_t(w) * h * 4, 0.0f);
    if (bounds) out.screenSpaceBound = out.secondDraw = out.reflection;
    out.reflectivity.assign(size_t(w) * h, 0.0f);
    const std::vector<glm::vec2> pts = hammersley(kGlossySamples);
    forEachRowInParallel(h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            glm::vec3 d = rays.direction(x, y);
            Tracer::Hit hit = tracer.intersect(rays.origin(), d);
            if (!hit.hit || hit.m->reflectivity <= 0.0f) continue;
            size_t i = size_t(y) * w + x;
            setPixel(out.reflection, i, glossyReflection(tracer, nullptr, hit, d, pts, shift(pcgHash(uint32_t(i)))).full);
            out.reflectivity[i] = hit.m->reflectivity;
            if (!bounds) continue;
            // Rays independent of the reference's: the bound carries the reference's own noise.
            Reflected again = glossyReflection(tracer, &rays, hit, d, pts, shift(pcgHash(uint32_t(i) ^ 0x9e3779b9u)));
            setPixel(out.secondDraw, i, again.full);
            setPixel(out.screenSpaceBound, i, again.screenOnly);
        }
    });
    return out;
}

AmbientOcclusionReference traceAmbientOcclusion(const Scene& scene, const Camera& cam, int w, int h, float radius, int raysPerPixel) {
    checkAmbientOcclusionParameters(w, h, radius, raysPerPixel);
    Tracer tracer(scene);
    CameraRays rays(cam, w, h);
    const std::vector<glm::vec2> pts = hammersley(raysPerPixel);
    AmbientOcclusionReference out{w, h, std::vector<float>(size_t(w) * h, 1.0f), std::vector<float>(size_t(w) * h, 0.0f)};
    forEachRowInParallel(h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            Tracer::Hit hit = tracer.intersect(rays.origin(), rays.direction(x, y));
            if (!hit.hit) continue;
            uint32_t h1 = pcgHash(uint32_t(x) + pcgHash(uint32_t(y))), h2 = pcgHash(h1);
            glm::vec2 shift(float(h1 >> 8u) * 0x1p-24f, float(h2 >> 8u) * 0x1p-24f);
            out.visibility[size_t(y) * w + x] = hitVisibility(tracer, hit, pts, shift, radius);
            out.coverage[size_t(y) * w + x] = 1.0f;
        }
    });
    return out;
}

}  // namespace afterglow::analysis
