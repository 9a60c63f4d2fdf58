#pragma once
// Exposure + tone mapping + display encoding: the last HDR step, producing the 8-bit image.
#include <string>

#include "post/effect.h"

namespace afterglow::post {

struct TonemapSettings {
    std::string op = "aces_fitted";
    float exposure = 0.0f;   // EV: the image is scaled by 2^exposure before the curve
    float k = 0.6f;          // exponential: 1 - exp(-k c), the seed's 0.6
    float white = 4.0f;      // reinhard_extended: the input that maps to 1
    std::string encoding = "srgb";  // srgb | gamma
    float gamma = 2.2f;      // for encoding = gamma (the seed's was 1.8)

    static inline const std::vector<std::string> kOperators = {
        "clamp", "exponential", "reinhard", "reinhard_extended", "aces_fitted", "hable", "agx", "pbr_neutral"};

    template <class V>
    void visit(V& v) {
        v.choice("operator", op, kOperators);
        v.field("exposure", exposure, -20.0f, 20.0f);
        v.field("k", k, 0.001f, 100.0f);
        v.field("white", white, 0.01f, 1e4f);
        v.choice("encoding", encoding, {"srgb", "gamma"});
        v.field("gamma", gamma, 0.1f, 10.0f);
    }
};

// Reads `hdr`, returns an RGBA8 resource holding display-encoded values.
graph::ResourceId addTonemap(PostContext& pc, graph::ResourceId hdr, const TonemapSettings& s);

}  // namespace afterglow::post
