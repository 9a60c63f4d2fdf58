#pragma once
// The effect registry: one entry per post effect, declaring its name, its stage, its settings
// type, its variants and how it adds its passes. Everything that lists effects iterates it: the
// chain (order checks, JSON, `--effects`, running), the viewer's panels, the study's groups, the
// bench's variant comparisons, `afterglow effects` and the on/off combination test. Adding an
// effect is its unit (post/<effect>.h/.cpp, exporting `Effect <name>Effect()`), its shaders, its
// test, its line in registry.cpp and its docs entry (docs/effects.md).
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/error.h"
#include "core/settings.h"
#include "post/effect.h"

namespace afterglow::post {

// Where in the frame an effect works. Scene inputs run after the G-buffer and before lighting,
// which reads what they make (ambient occlusion): their `add` gets the previous scene input's
// image (-1 for the first) and returns the image lighting reads in its place. The chain's order
// must keep scene inputs and HDR effects before the tone mapper, display-space effects after it.
enum class Stage { Scene, Hdr, Tonemap, Display };
const char* stageName(Stage s);

// One effect's settings with its type erased: the chain holds one per registered effect.
class EffectSettings {
public:
    virtual ~EffectSettings() = default;
    virtual std::unique_ptr<EffectSettings> clone() const = 0;
    virtual void copyFrom(const EffectSettings& other) = 0;  // the same settings type
    virtual void visit(SettingsVisitor& v) = 0;
    virtual bool enabled() const = 0;
    virtual void setEnabled(bool on) = 0;
    virtual const std::type_info& type() const = 0;

    template <class V>
    void visitWith(V& v) {
        SettingsVisitorOf<V> erased(v);
        visit(erased);
    }
};

// Settings structs have `bool enabled` and a `visit` list (core/settings.h).
template <class S>
class SettingsOf final : public EffectSettings {
public:
    S value;
    explicit SettingsOf(S v = {}) : value(std::move(v)) {}
    std::unique_ptr<EffectSettings> clone() const override { return std::make_unique<SettingsOf>(value); }
    void copyFrom(const EffectSettings& other) override { value = dynamic_cast<const SettingsOf&>(other).value; }
    void visit(SettingsVisitor& v) override { value.visit(v); }
    bool enabled() const override { return value.enabled; }
    void setEnabled(bool on) override { value.enabled = on; }
    const std::type_info& type() const override { return typeid(S); }
};

template <class S>
S& settingsAs(EffectSettings& e) {
    return dynamic_cast<SettingsOf<S>&>(e).value;
}
template <class S>
const S& settingsAs(const EffectSettings& e) {
    return dynamic_cast<const SettingsOf<S>&>(e).value;
}

// How the study and the bench compare an effect's variants (the values of its `variantKey`).
struct VariantComparison {
    // The study measures the first variant against the full chain ("all") and, with `Previous`,
    // each later one against the variant before it (two methods of one effect); with `All`, each
    // against the full chain (a family such as the tone mapping operators).
    enum class Reference { Previous, All } reference = Reference::Previous;
    bool bench = true;  // `afterglow bench` times the variants against each other
    std::string note;   // what the comparison holds fixed, shown in the bench's label
};

// A per-pixel effect (grading, vignette, film grain): a function of each pixel's colour, its
// position and the frame, written as an HLSL function in `include`:
//     float3 <function>(float3 c, Pixel p, uint at)   // its parameters: params[at], params[at + 1] ...
// (Pixel and params: shaders/post/pointwise_common.hlsli). The chain runs consecutive enabled
// pointwise effects of one stage as one fused pass (post/pointwise.h): one read and one write
// of the image for all of them.
struct Pointwise {
    std::string include;   // e.g. "post/vignette.hlsli"
    std::string function;  // e.g. "vignette"
    uint32_t vectors = 0;  // float4 parameters it reads
    // Fills its `vectors` float4s when the pass is recorded, from the live settings and the frame.
    std::function<void(const EffectSettings&, const FrameInputs&, glm::vec4* out)> params;
    // Constant images it reads (a LUT), made when the graph is built; its include declares them at
    // the bindings named by the macros in `bindings` (one per image), which the chain defines.
    std::vector<std::string> bindings;
    std::function<std::vector<graph::ResourceId>(PostContext&, const EffectSettings&)> images;
};

struct Effect {
    std::string name;  // the JSON key under "post", the `--effects` name, the pass-name prefix
    Stage stage = Stage::Hdr;
    std::string summary;     // one line for `afterglow effects`
    std::string variantKey;  // the choice that picks the method ("variant", "operator"), "" if one
    VariantComparison comparison;
    bool runsWhenOff = false;  // the tone mapper: off means the baseline (clamp + encode), still a pass
    // Image-space anti-aliasing (fxaa, taa): the post block's "aa" picks one of these and turns
    // the others off.
    bool antiAliasing = false;
    // Writes its image at the output size from the render size (temporal upscaling,
    // render.resolution_scale < 1); the effects after it work at the output size.
    bool upscales = false;
    std::function<std::unique_ptr<EffectSettings>()> makeSettings;
    // Adds the effect's passes reading `input`; returns the image it writes.
    std::function<graph::ResourceId(PostContext&, graph::ResourceId input, const EffectSettings&)> add;
    // The settings of variant `v` made from the chain's settings of this effect. Default: the
    // choice set to `v`; bloom's gaussian also matches the pyramid's radius.
    std::function<void(EffectSettings&, const std::string& v)> selectVariant;
    // When on, moves the projection by this sub-pixel offset (render pixels, +x right, +y down)
    // in the renderer's frame `index` (TAA's jitter); `scale` is render.resolution_scale.
    std::function<glm::vec2(const EffectSettings&, uint32_t index, float scale)> jitter;
    // Set for per-pixel effects, which the chain fuses with their pointwise neighbours (`add` runs
    // the effect alone).
    std::optional<Pointwise> pointwise;

    std::vector<std::string> variants() const;  // the options of `variantKey`, empty if none
};

// An entry for settings type S and its add-passes function.
template <class S>
Effect makeEffect(std::string name, Stage stage, std::string summary, std::string variantKey,
                  graph::ResourceId (*add)(PostContext&, graph::ResourceId, const S&)) {
    Effect e;
    e.name = std::move(name);
    e.stage = stage;
    e.summary = std::move(summary);
    e.variantKey = std::move(variantKey);
    e.makeSettings = [] { return std::make_unique<SettingsOf<S>>(); };
    e.add = [add](PostContext& pc, graph::ResourceId in, const EffectSettings& s) { return add(pc, in, settingsAs<S>(s)); };
    return e;
}

const Effect* findEffect(const std::string& name);  // nullptr if none

// The fused pass of consecutive pointwise effects (post/pointwise.cpp).
struct PointwiseStep {
    const Effect* effect;
    const EffectSettings* settings;  // read when the pass is recorded: live as long as the graph
};
graph::ResourceId addPointwisePass(PostContext& pc, graph::ResourceId input, const std::vector<PointwiseStep>& steps);

// An entry for a per-pixel effect: its HLSL function, its parameter count and how they are made.
// `images` may be null (no images).
template <class S>
Effect makePointwiseEffect(std::string name, Stage stage, std::string summary, std::string include, std::string function, uint32_t vectors,
                           void (*params)(const S&, const FrameInputs&, glm::vec4*), std::vector<std::string> bindings = {},
                           std::vector<graph::ResourceId> (*images)(PostContext&, const S&) = nullptr) {
    Effect e;
    e.name = std::move(name);
    e.stage = stage;
    e.summary = std::move(summary);
    e.makeSettings = [] { return std::make_unique<SettingsOf<S>>(); };
    Pointwise p{std::move(include),
                std::move(function),
                vectors,
                [params](const EffectSettings& s, const FrameInputs& f, glm::vec4* out) { params(settingsAs<S>(s), f, out); },
                std::move(bindings),
                nullptr};
    if (images) p.images = [images](PostContext& pc, const EffectSettings& s) { return images(pc, settingsAs<S>(s)); };
    e.pointwise = std::move(p);
    std::string self = e.name;
    e.add = [self](PostContext& pc, graph::ResourceId in, const EffectSettings& s) {
        return addPointwisePass(pc, in, {PointwiseStep{findEffect(self), &s}});
    };
    return e;
}

// Every registered effect in its default order: stage by stage, registration order within one.
const std::vector<Effect>& effects();
std::vector<std::string> effectNames();  // effects()' names
// Turns `s`, effect `e`'s settings, into variant `v` (through e.selectVariant if it has one), on.
void selectVariant(const Effect& e, EffectSettings& s, const std::string& v);
// Registers an effect after the built-in ones (tests and extensions); the name must be new.
// Settings made before the call do not hold it.
void registerEffect(Effect e);
void unregisterEffect(const std::string& name);

// Registered for one scope (tests).
class ScopedEffect {
public:
    explicit ScopedEffect(Effect e) : name_(e.name) { registerEffect(std::move(e)); }
    ~ScopedEffect() { unregisterEffect(name_); }
    ScopedEffect(const ScopedEffect&) = delete;
    ScopedEffect& operator=(const ScopedEffect&) = delete;

private:
    std::string name_;
};

}  // namespace afterglow::post
