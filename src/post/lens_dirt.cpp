#include "post/lens_dirt.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "asset/image.h"

namespace afterglow::post {

namespace {

void addSmudge(std::vector<float>& v, uint32_t w, uint32_t h, glm::vec2 c, float radius, float strength) {
    int x0 = std::max(0, int(c.x - radius)), x1 = std::min(int(w) - 1, int(c.x + radius));
    int y0 = std::max(0, int(c.y - radius)), y1 = std::min(int(h) - 1, int(c.y + radius));
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            float d = glm::length(glm::vec2(x, y) - c) / radius;
            if (d < 1.0f) v[size_t(y) * w + size_t(x)] += strength * (1.0f - d * d) * (1.0f - d * d);
        }
}

std::vector<uint8_t> toRgba8(const std::vector<float>& v) {
    std::vector<uint8_t> px(v.size() * 4);
    for (size_t i = 0; i < v.size(); ++i) {
        float a = std::clamp(v[i], 0.0f, 1.0f);
        uint8_t g = uint8_t(std::lround(a * 255.0f));
        px[i * 4 + 0] = px[i * 4 + 1] = px[i * 4 + 2] = g;
        px[i * 4 + 3] = 255;
    }
    return px;
}

}  // namespace

std::vector<uint8_t> proceduralLensDirt(uint32_t w, uint32_t h) {
    std::vector<float> v(size_t(w) * h, 0.02f);  // a faint film over the whole element
    std::mt19937 rng(1990);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const float scale = float(std::min(w, h));
    for (int i = 0; i < 160; ++i) {  // smudges: many small, few large
        float r = scale * (0.01f + 0.12f * std::pow(u(rng), 3.0f));
        addSmudge(v, w, h, {u(rng) * float(w), u(rng) * float(h)}, r, 0.15f + 0.45f * u(rng));
    }
    for (int i = 0; i < 6; ++i) {  // wiped streaks: a line of small smudges
        glm::vec2 p{u(rng) * float(w), u(rng) * float(h)}, dir = glm::normalize(glm::vec2(u(rng) - 0.5f, u(rng) - 0.5f) + 1e-3f);
        for (int k = 0; k < 40; ++k) addSmudge(v, w, h, p + dir * (scale * 0.01f * float(k)), scale * 0.012f, 0.08f);
    }
    return toRgba8(v);
}

graph::ResourceId importLensDirt(PostContext& pc, const LensDirt& dirt, const std::string& name) {
    gpu::ImageDesc d{VK_FORMAT_R8G8B8A8_UNORM};
    std::string key = "lens_dirt:" + dirt.texture.path;
    gpu::Image* made = pc.state.findImage(key);
    if (!made) {
        std::vector<uint8_t> px;
        if (dirt.texture.empty()) {
            d.width = 512, d.height = 288;
            px = proceduralLensDirt(d.width, d.height);
        } else {
            Image img = loadImage(dirt.texture.path);
            d.width = uint32_t(img.width), d.height = uint32_t(img.height);
            if (img.type == Image::Type::U8) px = img.u8;
            else
                std::transform(img.f32.begin(), img.f32.end(), std::back_inserter(px),
                               [](float f) { return uint8_t(std::lround(std::clamp(f, 0.0f, 1.0f) * 255.0f)); });
        }
        made = &pc.state.image(key, d, px);
    }
    return pc.graph.import(name, *made, VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL);
}

}  // namespace afterglow::post
