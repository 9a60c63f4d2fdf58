#include "post/registry.h"

#include <fmt/format.h>

#include <algorithm>

namespace afterglow::post {

// The built-in effects, in their default order. Each unit exports its entry; adding an effect
// adds its function to this list.
Effect aoEffect(), fogEffect(), ssrEffect(), dofEffect(), motionBlurEffect(), taaEffect(), bloomEffect(), lensFlareEffect(),
    chromaticAberrationEffect(), tonemapEffect(), fxaaEffect(), smaaEffect(), gradingEffect(), vignetteEffect(), filmGrainEffect();
static const std::vector<Effect (*)()> kBuiltIn = {aoEffect,      fogEffect,        ssrEffect,
                                                   dofEffect,     motionBlurEffect, taaEffect,
                                                   bloomEffect,   lensFlareEffect,  chromaticAberrationEffect,
                                                   tonemapEffect, fxaaEffect,       smaaEffect,
                                                   gradingEffect, vignetteEffect,   filmGrainEffect};

const char* stageName(Stage s) {
    switch (s) {
        case Stage::Scene:
            return "scene";
        case Stage::Hdr:
            return "hdr";
        case Stage::Tonemap:
            return "tonemap";
        case Stage::Display:
            return "display";
    }
    return "?";
}

std::vector<std::string> Effect::variants() const {
    if (variantKey.empty()) return {};
    std::unique_ptr<EffectSettings> s = makeSettings();
    ChoiceFinder f{variantKey.c_str()};
    s->visitWith(f);
    return {f.names.begin(), f.names.end()};
}

static void checkEntry(const Effect& e, const std::vector<Effect>& have) {
    auto fail = [&](const std::string& why) { throw Error("effect registry", fmt::format("effect '{}': {}", e.name, why)); };
    bool nameOk = !e.name.empty() && std::all_of(e.name.begin(), e.name.end(),
                                                 [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
    if (!nameOk) fail("a name is lower-case letters, digits and '_'");
    if (e.name == "all" || e.name == "none" || e.name == "order" || e.name == "aa")
        fail("the name is a keyword of --effects or the post block");
    if (!e.makeSettings || !e.add) fail("needs its settings and its add-passes function");
    for (const Effect& h : have) {
        if (h.name == e.name) fail("registered twice");
        if (h.stage == Stage::Tonemap && e.stage == Stage::Tonemap) fail(fmt::format("the chain has one tone mapper ('{}')", h.name));
    }
    if (!e.variantKey.empty() && e.variants().empty()) fail(fmt::format("its settings have no choice '{}'", e.variantKey));
}

static void insertByStage(std::vector<Effect>& list, Effect e) {
    checkEntry(e, list);
    auto after = std::find_if(list.begin(), list.end(), [&](const Effect& h) { return int(h.stage) > int(e.stage); });
    list.insert(after, std::move(e));
}

static std::vector<Effect>& registry() {
    static std::vector<Effect> list = [] {
        std::vector<Effect> l;
        for (auto make : kBuiltIn) insertByStage(l, make());
        return l;
    }();
    return list;
}

const std::vector<Effect>& effects() { return registry(); }

const Effect* findEffect(const std::string& name) {
    for (const Effect& e : registry())
        if (e.name == name) return &e;
    return nullptr;
}

std::vector<std::string> effectNames() {
    std::vector<std::string> names;
    for (const Effect& e : registry()) names.push_back(e.name);
    return names;
}

namespace {
// Sets choice `key` to option `value` while the settings are visited. A typed choice reaches the
// visitor as a temporary int that choiceByIndex writes back after the call, so a pointer to it
// kept past the visit (ChoiceFinder::index) writes nothing.
struct ChoiceSetter {
    const char* key;
    int value;
    bool when(bool) { return true; }
    template <class T, class... Rest>
    void field(const char*, T&, Rest...) {}
    void choice(const char* k, int& x, ChoiceNames) {
        if (std::string(k) == key) x = value;
    }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};
}  // namespace

void selectVariant(const Effect& e, EffectSettings& s, const std::string& v) {
    if (e.selectVariant) {
        e.selectVariant(s, v);
    } else {
        ChoiceFinder f{e.variantKey.c_str()};
        s.visitWith(f);
        auto it = std::find(f.names.begin(), f.names.end(), v);
        if (!f.index || it == f.names.end()) throw Error(e.name, fmt::format("no variant '{}'", v));
        ChoiceSetter set{e.variantKey.c_str(), int(it - f.names.begin())};
        s.visitWith(set);
    }
    s.setEnabled(true);
}

void registerEffect(Effect e) { insertByStage(registry(), std::move(e)); }

void unregisterEffect(const std::string& name) {
    std::vector<Effect>& l = registry();
    l.erase(std::remove_if(l.begin(), l.end(), [&](const Effect& e) { return e.name == name; }), l.end());
}

}  // namespace afterglow::post
