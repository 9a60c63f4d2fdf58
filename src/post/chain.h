#pragma once
// The post chain: effects in a configured order, each reading the previous one's HDR output.
// The order is written in one place (kDefaultOrder); the scene's "post" block may reorder or
// disable effects and sets each effect's parameters.
#include <string>
#include <vector>

#include "core/settings.h"
#include "post/effect.h"
#include "post/tonemap.h"

namespace afterglow::post {

// Effects that act on HDR colour, in the order they run by default. (Tone mapping always closes
// the HDR part of the chain; it is not in this list.)
inline const std::vector<std::string> kDefaultOrder = {};

struct ChainSettings {
    std::vector<std::string> order = kDefaultOrder;
    TonemapSettings tonemap;
};

// Validates and reads the "post" block (unknown fields are errors naming their path).
ChainSettings readChainSettings(const Json& post, const std::string& file);
Json writeChainSettings(const ChainSettings& s);

struct ChainOutputs {
    graph::ResourceId hdr = -1;  // HDR after every HDR effect (for EXR output)
    graph::ResourceId ldr = -1;  // display-encoded 8-bit
};

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s);

}  // namespace afterglow::post
