#pragma once
// The post chain: the registered effects (post/registry.h) run in a configured order. The default
// order is the registry's: HDR effects, then the tone mapper turning HDR into display values,
// then the display-space effects; scene inputs (ambient occlusion) run before lighting, through
// addSceneInputs. The scene's "post" block may reorder or disable effects and
// sets each effect's parameters; `--effects` picks which run.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/settings.h"
#include "post/registry.h"

namespace afterglow::post {

// Every registered effect's settings (as registered when the chain was made) and the order.
class ChainSettings {
public:
    ChainSettings();
    ChainSettings(const ChainSettings& o);
    ChainSettings& operator=(const ChainSettings& o);  // copies values in place when the effects match
    ChainSettings(ChainSettings&&) noexcept = default;
    // Also in place when the effects match: the renderer's recorded passes read its settings
    // through pointers, so `renderer.postSettings() = read(...)` must keep them valid.
    ChainSettings& operator=(ChainSettings&& o);

    std::vector<std::string> order;

    bool enabled(const std::string& effect) const;        // false for an unknown name
    void setEnabled(const std::string& effect, bool on);  // throws naming the known effects
    EffectSettings* find(const std::string& effect);      // nullptr if none
    const EffectSettings* find(const std::string& effect) const;
    EffectSettings& at(const std::string& effect);  // throws if none
    const EffectSettings& at(const std::string& effect) const;
    // The settings of type S (exactly one effect has it).
    template <class S>
    S& get() {
        for (auto& [name, s] : effects_)
            if (s->type() == typeid(S)) return settingsAs<S>(*s);
        throw Error("post", std::string("no effect has settings ") + typeid(S).name());
    }
    template <class S>
    const S& get() const {
        return const_cast<ChainSettings*>(this)->get<S>();
    }
    // In registry order: (name, settings).
    const std::vector<std::pair<std::string, std::unique_ptr<EffectSettings>>>& entries() const { return effects_; }

private:
    bool sameEffects(const ChainSettings& o) const;  // the same effects in the same order
    std::vector<std::pair<std::string, std::unique_ptr<EffectSettings>>> effects_;
};

// Validates and reads the "post" block (unknown fields are errors naming their path).
ChainSettings readChainSettings(const Json& post, const std::string& file);
Json writeChainSettings(const ChainSettings& s);
// What of the settings shapes the render graph: the order, each effect on or off, its choices
// (variants) and whole numbers (level and iteration counts). Real-valued settings are read when
// passes are recorded and never change it, so moving a slider never rebuilds the graph.
std::string chainShapeKey(const ChainSettings& s);
// "all", "none" or a comma-separated list of effect names: enables exactly those.
void applyEffectList(ChainSettings& s, const std::string& list);
// The post block's "aa": turns image-space anti-aliasing effect `method` on and the others
// (Effect::antiAliasing) off; "none" turns them all off.
void selectAntiAliasing(ChainSettings& s, const std::string& method);
// The first enabled effect in the order that upscales (Effect::upscales), nullptr if none.
const Effect* upscalingEffect(const ChainSettings& s);
// This frame's projection offset: the first enabled effect's with a jitter, else none.
glm::vec2 chainJitter(const ChainSettings& s, uint32_t frame, float scale);

// Whether an enabled effect accumulates jittered frames (TAA): a scene input may then vary its
// noise per frame and accumulate too.
bool chainAccumulates(const ChainSettings& s);

// The enabled scene-input effects (Stage::Scene) in order, on a frame whose inputs are the
// G-buffer's (pc.frame.hdr is -1, its surface images may be multisampled: frame.samples). Returns
// the ambient visibility lighting reads (RG16F at frame.width×height: R for diffuse ambient and
// image-based light, G what the IBL specular's occlusion derives from), or -1 when none runs.
graph::ResourceId addSceneInputs(PostContext& pc, const ChainSettings& s);

struct ChainOutputs {
    graph::ResourceId hdr = -1;  // HDR after every HDR effect (for EXR output)
    graph::ResourceId ldr = -1;  // display-encoded 8-bit, after the display-space effects
};

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s);

}  // namespace afterglow::post
