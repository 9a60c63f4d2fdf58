#pragma once
// The post chain: one unit per effect, run in a configured order. The default order is written
// in one place (kDefaultOrder); HDR effects come first, then tone mapping turns HDR into display
// values, then the display-space effects. The scene's "post" block may reorder or disable
// effects and sets each effect's parameters; `--effects` picks which run.
#include <string>
#include <vector>

#include "core/settings.h"
#include "post/bloom.h"
#include "post/effect.h"
#include "post/fxaa.h"
#include "post/lens_flare.h"
#include "post/ssr.h"
#include "post/tonemap.h"

namespace afterglow::post {

inline const std::vector<std::string> kDefaultOrder = {"ssr", "bloom", "lens_flare", "tonemap", "fxaa"};
inline const std::vector<std::string> kHdrEffects = {"ssr", "bloom", "lens_flare"};
inline const std::vector<std::string> kDisplayEffects = {"fxaa"};

struct ChainSettings {
    std::vector<std::string> order = kDefaultOrder;
    SsrSettings ssr;
    BloomSettings bloom;
    LensFlareSettings lensFlare;
    TonemapSettings tonemap;
    FxaaSettings fxaa;

    bool enabled(const std::string& effect) const;
    void setEnabled(const std::string& effect, bool on);
};

// Validates and reads the "post" block (unknown fields are errors naming their path).
ChainSettings readChainSettings(const Json& post, const std::string& file);
Json writeChainSettings(const ChainSettings& s);
// "all", "none" or a comma-separated list of effect names: enables exactly those.
void applyEffectList(ChainSettings& s, const std::string& list);

struct ChainOutputs {
    graph::ResourceId hdr = -1;      // HDR after every HDR effect (for EXR output)
    graph::ResourceId ldr = -1;      // display-encoded 8-bit, after the display-space effects
    graph::ResourceId ssrMask = -1;  // SSR reflection + confidence, if SSR ran
};

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s);

}  // namespace afterglow::post
