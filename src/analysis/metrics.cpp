#include "analysis/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace afterglow::analysis {

namespace {

void checkSameSize(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.empty())
        throw Error("metrics", fmt::format("images differ in size ({}x{} vs {}x{})", a.width, a.height, b.width, b.height));
    if (a.type != Image::Type::U8 || b.type != Image::Type::U8) throw Error("metrics", "metrics take 8-bit display images");
}

glm::vec3 px(const Image& img, int x, int y) {
    x = std::clamp(x, 0, img.width - 1);
    y = std::clamp(y, 0, img.height - 1);
    const uint8_t* p = &img.u8[(size_t(y) * img.width + x) * 4];
    return glm::vec3(p[0], p[1], p[2]) / 255.0f;
}

// Separable convolution of a single-channel image with `k` (odd length), borders replicated.
// Double precision: SSIM's variances are differences of nearly equal sums.
std::vector<double> convolve(const std::vector<double>& in, int w, int h, const std::vector<double>& kx, const std::vector<double>& ky) {
    std::vector<double> tmp(in.size()), out(in.size());
    int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = -rx; i <= rx; ++i) s += kx[size_t(i + rx)] * in[size_t(y) * w + size_t(std::clamp(x + i, 0, w - 1))];
            tmp[size_t(y) * w + x] = s;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = -ry; i <= ry; ++i) s += ky[size_t(i + ry)] * tmp[size_t(std::clamp(y + i, 0, h - 1)) * w + x];
            out[size_t(y) * w + x] = s;
        }
    return out;
}

// Full 2D convolution (the FLIP kernels are not all separable), borders replicated.
std::vector<float> convolve2d(const std::vector<float>& in, int w, int h, const std::vector<float>& k, int r) {
    std::vector<float> out(in.size());
    int n = 2 * r + 1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float s = 0;
            for (int j = -r; j <= r; ++j) {
                int yy = std::clamp(y + j, 0, h - 1);
                for (int i = -r; i <= r; ++i)
                    s += k[size_t((j + r) * n + (i + r))] * in[size_t(yy) * w + size_t(std::clamp(x + i, 0, w - 1))];
            }
            out[size_t(y) * w + x] = s;
        }
    return out;
}

// --- FLIP colour spaces (constants as published with FLIP) ---
float srgbToLinear(float c) { return c > 0.04045f ? std::pow((c + 0.055f) / 1.055f, 2.4f) : c / 12.92f; }

glm::vec3 linearToXyz(glm::vec3 c) {
    return {(10135552.0f / 24577794.0f) * c.r + (8788810.0f / 24577794.0f) * c.g + (4435075.0f / 24577794.0f) * c.b,
            (2613072.0f / 12288897.0f) * c.r + (8788810.0f / 12288897.0f) * c.g + (887015.0f / 12288897.0f) * c.b,
            (1425312.0f / 73733382.0f) * c.r + (8788810.0f / 73733382.0f) * c.g + (70074185.0f / 73733382.0f) * c.b};
}

glm::vec3 xyzToLinear(glm::vec3 c) {
    return {3.241003275f * c.x - 1.537398934f * c.y - 0.498615861f * c.z, -0.969224334f * c.x + 1.875930071f * c.y + 0.041554224f * c.z,
            0.055639423f * c.x - 0.204011202f * c.y + 1.057148933f * c.z};
}

const glm::vec3 kD65(0.950428545f, 1.0f, 1.088900371f);

glm::vec3 xyzToYcxcz(glm::vec3 c) {
    c /= kD65;
    return {116.0f * c.y - 16.0f, 500.0f * (c.x - c.y), 200.0f * (c.y - c.z)};
}

glm::vec3 ycxczToXyz(glm::vec3 c) {
    float y = (c.x + 16.0f) / 116.0f;
    return glm::vec3(y + c.y / 500.0f, y, y - c.z / 200.0f) * kD65;
}

glm::vec3 xyzToLab(glm::vec3 c) {
    c /= kD65;
    const float d = 6.0f / 29.0f;
    auto f = [&](float t) { return t > d * d * d ? std::cbrt(t) : t / (3.0f * d * d) + 4.0f / 29.0f; };
    glm::vec3 g(f(c.x), f(c.y), f(c.z));
    return {116.0f * g.y - 16.0f, 500.0f * (g.x - g.y), 200.0f * (g.y - g.z)};
}

glm::vec3 huntAdjust(glm::vec3 lab) { return {lab.x, 0.01f * lab.x * lab.y, 0.01f * lab.x * lab.z}; }

float hyab(glm::vec3 a, glm::vec3 b) { return std::abs(a.x - b.x) + std::hypot(a.y - b.y, a.z - b.z); }

// Contrast sensitivity filters (the published a1, b1, a2, b2 per channel), normalised to sum 1.
std::vector<float> csfKernel(double ppd, int channel, int& radius) {
    const double a1[3] = {1, 1, 34.1}, b1[3] = {0.0047, 0.0053, 0.04}, a2[3] = {0, 0, 13.5}, b2[3] = {1e-5, 1e-5, 0.025};
    const double maxB = 0.04;
    radius = int(std::ceil(3.0 * std::sqrt(maxB / (2.0 * M_PI * M_PI)) * ppd));
    int n = 2 * radius + 1;
    std::vector<float> k(size_t(n * n));
    double sum = 0, dx = 1.0 / ppd;
    for (int y = -radius; y <= radius; ++y)
        for (int x = -radius; x <= radius; ++x) {
            double z = (x * dx) * (x * dx) + (y * dx) * (y * dx);
            double s = a1[channel] * std::sqrt(M_PI / b1[channel]) * std::exp(-M_PI * M_PI * z / b1[channel]) +
                       a2[channel] * std::sqrt(M_PI / b2[channel]) * std::exp(-M_PI * M_PI * z / b2[channel]);
            k[size_t((y + radius) * n + (x + radius))] = float(s);
            sum += s;
        }
    for (float& v : k) v = float(v / sum);
    return k;
}

// Edge (first derivative) or point (second derivative) detector of Gaussian width 0.082° peak to
// trough; positive and negative weights normalised to sum to +1 and -1.
std::vector<float> featureKernel(double ppd, bool edge, int& radius) {
    const double w = 0.082, sd = 0.5 * w * ppd;
    radius = int(std::ceil(3.0 * sd));
    int n = 2 * radius + 1;
    std::vector<float> k(size_t(n * n));
    double pos = 0, neg = 0;
    for (int y = -radius; y <= radius; ++y)
        for (int x = -radius; x <= radius; ++x) {
            double g = std::exp(-(x * x + y * y) / (2.0 * sd * sd));
            double v = edge ? -x * g : (x * x / (sd * sd) - 1.0) * g;
            k[size_t((y + radius) * n + (x + radius))] = float(v);
            (v > 0 ? pos : neg) += v;
        }
    for (float& v : k) v = v > 0 ? float(v / pos) : float(v / -neg);
    return k;
}

std::vector<float> transpose(const std::vector<float>& k, int r) {
    int n = 2 * r + 1;
    std::vector<float> t(k.size());
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) t[size_t(x * n + y)] = k[size_t(y * n + x)];
    return t;
}

}  // namespace

double psnr(const Image& a, const Image& b) {
    checkSameSize(a, b);
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.u8.size(); ++i) {
        if (i % 4 == 3) continue;
        double d = (double(a.u8[i]) - double(b.u8[i])) / 255.0;
        se += d * d;
        ++n;
    }
    double mse = se / double(n);
    return mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
}

double ssim(const Image& a, const Image& b) {
    checkSameSize(a, b);
    int w = a.width, h = a.height;
    std::vector<double> x(size_t(w) * h), y(x.size());
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            glm::dvec3 pa(px(a, i, j)), pb(px(b, i, j));
            x[size_t(j) * w + i] = glm::dot(pa, glm::dvec3(0.2126, 0.7152, 0.0722));
            y[size_t(j) * w + i] = glm::dot(pb, glm::dvec3(0.2126, 0.7152, 0.0722));
        }
    std::vector<double> g(11);
    double gs = 0;
    for (int i = 0; i < 11; ++i) gs += g[size_t(i)] = std::exp(-double((i - 5) * (i - 5)) / (2.0 * 1.5 * 1.5));
    for (double& v : g) v /= gs;
    std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
        xx[i] = x[i] * x[i];
        yy[i] = y[i] * y[i];
        xy[i] = x[i] * y[i];
    }
    auto mx = convolve(x, w, h, g, g), my = convolve(y, w, h, g, g);
    auto sxx = convolve(xx, w, h, g, g), syy = convolve(yy, w, h, g, g), sxy = convolve(xy, w, h, g, g);
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    // The mean over the windows that lie wholly inside the image: Wang et al.'s ssim_index.m
    // ('valid' filtering) and scikit-image's structural_similarity (which crops (win - 1) / 2 = 5
    // pixels each side) both drop that border band. An image under 11 pixels a side has no such
    // window: there the whole map (borders replicated) is averaged.
    const int band = (w >= 11 && h >= 11) ? 5 : 0;
    double sum = 0;
    for (int j = band; j < h - band; ++j)
        for (int k = band; k < w - band; ++k) {
            size_t i = size_t(j) * w + k;
            double ux = mx[i], uy = my[i];
            double vx = std::max(0.0, sxx[i] - ux * ux), vy = std::max(0.0, syy[i] - uy * uy), cxy = sxy[i] - ux * uy;
            sum += ((2 * ux * uy + c1) * (2 * cxy + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
        }
    return sum / (double(w - 2 * band) * double(h - 2 * band));
}

FlipResult flip(const Image& reference, const Image& test, double ppd) {
    checkSameSize(reference, test);
    const int w = reference.width, h = reference.height;
    const size_t n = size_t(w) * h;
    const float qc = 0.7f, qf = 0.5f, pc = 0.4f, pt = 0.95f;

    auto prepare = [&](const Image& img, std::vector<float> ch[3]) {
        for (int c = 0; c < 3; ++c) ch[c].resize(n);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                glm::vec3 s = px(img, x, y);
                glm::vec3 o = xyzToYcxcz(linearToXyz({srgbToLinear(s.r), srgbToLinear(s.g), srgbToLinear(s.b)}));
                for (int c = 0; c < 3; ++c) ch[c][size_t(y) * w + x] = o[c];
            }
    };
    std::vector<float> ref[3], tst[3];
    prepare(reference, ref);
    prepare(test, tst);

    // Colour pipeline: CSF filtering in YCxCz, clamp in linear RGB, Hunt-adjusted L*a*b*, HyAB.
    int r[3];
    std::vector<float> csf[3] = {csfKernel(ppd, 0, r[0]), csfKernel(ppd, 1, r[1]), csfKernel(ppd, 2, r[2])};
    auto filtered = [&](std::vector<float> ch[3]) {
        std::vector<glm::vec3> out(n);
        std::vector<float> f[3];
        for (int c = 0; c < 3; ++c) f[c] = convolve2d(ch[c], w, h, csf[c], r[c]);
        for (size_t i = 0; i < n; ++i) {
            glm::vec3 lin = glm::clamp(xyzToLinear(ycxczToXyz({f[0][i], f[1][i], f[2][i]})), 0.0f, 1.0f);
            out[i] = huntAdjust(xyzToLab(linearToXyz(lin)));
        }
        return out;
    };
    std::vector<glm::vec3> labRef = filtered(ref), labTst = filtered(tst);
    const float cmax = std::pow(hyab(huntAdjust(xyzToLab(linearToXyz({0, 1, 0}))), huntAdjust(xyzToLab(linearToXyz({0, 0, 1})))), qc);
    const float pccmax = pc * cmax;

    // Feature pipeline: edges and points in normalised achromatic Y.
    int re, rp;
    std::vector<float> ke = featureKernel(ppd, true, re), kp = featureKernel(ppd, false, rp);
    std::vector<float> keT = transpose(ke, re), kpT = transpose(kp, rp);
    auto features = [&](std::vector<float> ch[3], std::vector<float>& edges, std::vector<float>& points) {
        std::vector<float> y(n);
        for (size_t i = 0; i < n; ++i) y[i] = (ch[0][i] + 16.0f) / 116.0f;
        auto ex = convolve2d(y, w, h, ke, re), ey = convolve2d(y, w, h, keT, re);
        auto px_ = convolve2d(y, w, h, kp, rp), py = convolve2d(y, w, h, kpT, rp);
        edges.resize(n);
        points.resize(n);
        for (size_t i = 0; i < n; ++i) {
            edges[i] = std::hypot(ex[i], ey[i]);
            points[i] = std::hypot(px_[i], py[i]);
        }
    };
    std::vector<float> eRef, pRef, eTst, pTst;
    features(ref, eRef, pRef);
    features(tst, eTst, pTst);

    FlipResult out;
    out.map.resize(n);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        float e = std::pow(hyab(labRef[i], labTst[i]), qc);
        float dc = e < pccmax ? (pt / pccmax) * e : pt + ((e - pccmax) / (cmax - pccmax)) * (1.0f - pt);
        float df = std::pow(std::max(std::abs(eRef[i] - eTst[i]), std::abs(pRef[i] - pTst[i])) / std::sqrt(2.0f), qf);
        float v = std::pow(dc, 1.0f - df);
        out.map[i] = v;
        sum += v;
    }
    out.mean = sum / double(n);
    return out;
}

double psnrMasked(const Image& a, const Image& b, const std::vector<float>& mask) {
    checkSameSize(a, b);
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (mask[i] <= 0) continue;
        for (int c = 0; c < 3; ++c) {
            double d = (double(a.u8[i * 4 + size_t(c)]) - double(b.u8[i * 4 + size_t(c)])) / 255.0;
            se += d * d;
            ++n;
        }
    }
    if (n == 0 || se == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(1.0 / (se / double(n)));
}

double maskedMean(const std::vector<float>& values, const std::vector<float>& mask) {
    double s = 0;
    size_t n = 0;
    for (size_t i = 0; i < values.size() && i < mask.size(); ++i)
        if (mask[i] > 0) {
            s += values[i];
            ++n;
        }
    return n ? s / double(n) : 0.0;
}

Image displayEncode(const Image& hdr) {
    // Stephen Hill's ACES fit (BakingLab), as in shaders/post/tonemap_operators.hlsli.
    const float in[3][3] = {{0.59719f, 0.35458f, 0.04823f}, {0.07600f, 0.90834f, 0.01566f}, {0.02840f, 0.13383f, 0.83777f}};
    const float out[3][3] = {{1.60475f, -0.53108f, -0.07367f}, {-0.10208f, 1.10813f, -0.00605f}, {-0.00327f, -0.07276f, 1.07602f}};
    auto mul = [](const float m[3][3], glm::vec3 v) {
        return glm::vec3(m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                         m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z);
    };
    Image o;
    o.width = hdr.width;
    o.height = hdr.height;
    o.u8.resize(size_t(hdr.width) * hdr.height * 4);
    for (size_t i = 0; i < size_t(hdr.width) * hdr.height; ++i) {
        glm::vec3 c = glm::max(glm::vec3(hdr.f32[i * 4], hdr.f32[i * 4 + 1], hdr.f32[i * 4 + 2]), 0.0f);
        glm::vec3 v = mul(in, c);
        glm::vec3 t =
            glm::clamp(mul(out, (v * (v + 0.0245786f) - 0.000090537f) / (v * (0.983729f * v + 0.4329510f) + 0.238081f)), 0.0f, 1.0f);
        for (int k = 0; k < 3; ++k) {
            float e = t[k] <= 0.0031308f ? 12.92f * t[k] : 1.055f * std::pow(t[k], 1.0f / 2.4f) - 0.055f;
            o.u8[i * 4 + size_t(k)] = uint8_t(std::lround(std::clamp(e, 0.0f, 1.0f) * 255.0f));
        }
        o.u8[i * 4 + 3] = 255;
    }
    return o;
}

glm::vec3 magma(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    const glm::vec3 c[7] = {{-0.002136485f, -0.000749655f, -0.005386128f},  {0.251660541f, 0.677523244f, 2.494026599f},
                            {8.353717279f, -3.577719515f, 0.314467903f},    {-27.668733086f, 14.264730781f, -13.649213188f},
                            {52.176139812f, -27.943606072f, 12.944169442f}, {-50.768525365f, 29.046582821f, 4.234152994f},
                            {18.655705066f, -11.489773520f, -5.601961509f}};
    glm::vec3 v = c[6];
    for (int i = 5; i >= 0; --i) v = c[i] + t * v;
    return glm::clamp(v, 0.0f, 1.0f);
}

Image colourMap(const std::vector<float>& values, int width, int height, float maxValue) {
    Image img;
    img.width = width;
    img.height = height;
    img.u8.resize(size_t(width) * height * 4);
    for (size_t i = 0; i < values.size() && i < size_t(width) * height; ++i) {
        glm::vec3 c = magma(values[i] / maxValue);
        for (int k = 0; k < 3; ++k) img.u8[i * 4 + size_t(k)] = uint8_t(std::lround(c[k] * 255.0f));
        img.u8[i * 4 + 3] = 255;
    }
    return img;
}

Image differenceHeatmap(const Image& a, const Image& b, float scale) {
    checkSameSize(a, b);
    std::vector<float> d(size_t(a.width) * a.height);
    for (size_t i = 0; i < d.size(); ++i) {
        int m = 0;
        for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(int(a.u8[i * 4 + size_t(k)]) - int(b.u8[i * 4 + size_t(k)])));
        d[i] = float(m) / 255.0f;
    }
    return colourMap(d, a.width, a.height, scale);
}

}  // namespace afterglow::analysis
