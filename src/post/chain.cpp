#include "post/chain.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"

namespace afterglow::post {

static bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

ChainSettings::ChainSettings() : order(effectNames()) {
    for (const Effect& e : effects()) effects_.emplace_back(e.name, e.makeSettings());
}

ChainSettings::ChainSettings(const ChainSettings& o) : order(o.order) {
    for (auto& [name, s] : o.effects_) effects_.emplace_back(name, s->clone());
}

bool ChainSettings::sameEffects(const ChainSettings& o) const {
    bool same = effects_.size() == o.effects_.size();
    for (size_t i = 0; same && i < effects_.size(); ++i) same = effects_[i].first == o.effects_[i].first;
    return same;
}

ChainSettings& ChainSettings::operator=(const ChainSettings& o) {
    if (this == &o) return *this;
    order = o.order;
    if (sameEffects(o)) {  // in place: what holds a reference to one effect's settings stays valid
        for (size_t i = 0; i < effects_.size(); ++i) effects_[i].second->copyFrom(*o.effects_[i].second);
        return *this;
    }
    effects_.clear();
    for (auto& [name, s] : o.effects_) effects_.emplace_back(name, s->clone());
    return *this;
}

ChainSettings& ChainSettings::operator=(ChainSettings&& o) {
    if (sameEffects(o)) return *this = static_cast<const ChainSettings&>(o);
    order = std::move(o.order);
    effects_ = std::move(o.effects_);
    return *this;
}

const EffectSettings* ChainSettings::find(const std::string& e) const {
    for (auto& [name, s] : effects_)
        if (name == e) return s.get();
    return nullptr;
}

EffectSettings* ChainSettings::find(const std::string& e) { return const_cast<EffectSettings*>(std::as_const(*this).find(e)); }

const EffectSettings& ChainSettings::at(const std::string& e) const {
    if (const EffectSettings* s = find(e)) return *s;
    throw Error("--effects", fmt::format("unknown effect '{}' (have: {})", e, fmt::join(effectNames(), ", ")));
}

EffectSettings& ChainSettings::at(const std::string& e) { return const_cast<EffectSettings&>(std::as_const(*this).at(e)); }

bool ChainSettings::enabled(const std::string& e) const {
    const EffectSettings* s = find(e);
    return s && s->enabled();
}

void ChainSettings::setEnabled(const std::string& e, bool on) { at(e).setEnabled(on); }

// Scene inputs and HDR effects before the tone mapper, display-space effects after it.
static void checkOrder(JsonObject& o, const std::vector<std::string>& order) {
    auto pos = [&](const std::string& n) { return std::find(order.begin(), order.end(), n) - order.begin(); };
    std::string tonemapper;
    for (const Effect& e : effects())
        if (e.stage == Stage::Tonemap) tonemapper = e.name;
    if (!contains(order, tonemapper)) o.fail("order", fmt::format("must contain {0} (disable it with {0}.enabled = false)", tonemapper));
    for (const std::string& name : order) {
        Stage st = findEffect(name)->stage;
        if ((st == Stage::Hdr || st == Stage::Scene) && pos(name) > pos(tonemapper))
            o.fail("order", fmt::format("'{}' works on HDR: it must come before {}", name, tonemapper));
        if (st == Stage::Display && pos(name) < pos(tonemapper))
            o.fail("order", fmt::format("'{}' works on display values: it must come after {}", name, tonemapper));
    }
}

ChainSettings readChainSettings(const Json& post, const std::string& file) {
    ChainSettings s;
    JsonObject o(post, "post", file);
    if (const Json* order = o.find("order")) {
        if (!order->is_array()) o.fail("order", "expected an array of effect names");
        s.order.clear();
        for (const Json& e : *order) {
            if (!e.is_string()) o.fail("order", "expected an array of effect names");
            std::string name = e.get<std::string>();
            if (!s.find(name)) o.fail("order", fmt::format("unknown effect '{}'", name));
            if (contains(s.order, name)) o.fail("order", fmt::format("'{}' appears twice", name));
            s.order.push_back(name);
        }
        checkOrder(o, s.order);
    }
    for (auto& [name, settings] : s.entries())
        if (const Json* j = o.find(name)) readSettings(*j, "post." + name, file, *settings);
    if (const Json* aa = o.find("aa")) {
        std::vector<std::string> names{"none"};
        for (const Effect& e : effects())
            if (e.antiAliasing) names.push_back(e.name);
        if (!aa->is_string() || !contains(names, aa->get<std::string>()))
            o.fail("aa", fmt::format("expected one of {}", fmt::join(names, ", ")));
        selectAntiAliasing(s, aa->get<std::string>());
    }
    o.finish();
    return s;
}

void selectAntiAliasing(ChainSettings& s, const std::string& method) {
    for (const Effect& e : effects())
        if (e.antiAliasing) s.setEnabled(e.name, e.name == method);
}

Json writeChainSettings(const ChainSettings& s) {
    Json j = Json::object();
    j["order"] = s.order;
    for (auto& [name, settings] : s.entries()) j[name] = writeSettings(*settings);
    return j;
}

namespace {
struct ShapeKeyVisitor {
    std::string& key;
    bool when(bool) { return true; }
    void field(const char*, float&, float = 0, float = 0) {}
    void field(const char*, glm::vec3&) {}
    void field(const char* k, FilePath& x) { key += fmt::format("{}={};", k, x.path); }  // a new file is a new image
    void field(const char* k, int& x, int = 0, int = 0) { key += fmt::format("{}={};", k, x); }
    void field(const char* k, bool& x) { key += fmt::format("{}={};", k, x); }
    void choice(const char* k, int& x, ChoiceNames names) { key += fmt::format("{}={};", k, names[size_t(x)]); }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};
}  // namespace

std::string chainShapeKey(const ChainSettings& s) {
    std::string key = fmt::format("{}|", fmt::join(s.order, ","));
    for (auto& [name, settings] : s.entries()) {
        key += name + "{";
        ShapeKeyVisitor v{key};
        const_cast<EffectSettings&>(*settings).visitWith(v);  // reads only
        key += "}";
    }
    return key;
}

void applyEffectList(ChainSettings& s, const std::string& list) {
    for (auto& [name, settings] : s.entries()) settings->setEnabled(list == "all");
    if (list == "all" || list == "none" || list.empty()) return;
    size_t start = 0;
    while (start <= list.size()) {
        size_t comma = list.find(',', start);
        s.setEnabled(list.substr(start, comma - start), true);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
}

// The first enabled effect in the order for which `has` holds, nullptr if none.
static const Effect* firstEnabled(const ChainSettings& s, bool (*has)(const Effect&)) {
    for (const std::string& name : s.order) {
        const Effect* e = findEffect(name);
        if (e && has(*e) && s.enabled(name)) return e;
    }
    return nullptr;
}

const Effect* upscalingEffect(const ChainSettings& s) {
    return firstEnabled(s, [](const Effect& e) { return e.upscales; });
}

glm::vec2 chainJitter(const ChainSettings& s, uint32_t frame, float scale) {
    const Effect* e = firstEnabled(s, [](const Effect& e) { return bool(e.jitter); });
    return e ? e->jitter(s.at(e->name), frame, scale) : glm::vec2(0.0f);
}

bool chainAccumulates(const ChainSettings& s) {
    return firstEnabled(s, [](const Effect& e) { return bool(e.jitter); }) != nullptr;
}

graph::ResourceId addSceneInputs(PostContext& pc, const ChainSettings& s) {
    graph::ResourceId cur = -1;
    for (const std::string& name : s.order) {
        const Effect* e = findEffect(name);
        if (e && e->stage == Stage::Scene && s.enabled(name)) cur = e->add(pc, cur, *s.find(name));
    }
    return cur;
}

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s) {
    ChainOutputs out;
    graph::ResourceId cur = pc.frame.hdr;
    // After an upscaling effect the frame is the output size: the later effects see that.
    const bool scaled = pc.frame.width != pc.frame.outputWidth || pc.frame.height != pc.frame.outputHeight;
    if (scaled && (!pc.atOutput || !upscalingEffect(s)))
        throw Error("post", "the render size differs from the output size but no enabled effect upscales");
    PostContext atOutput{pc.ctx, pc.state, pc.pipelines, pc.samplers, pc.graph, scaled ? *pc.atOutput : pc.frame, pc.atOutput};
    PostContext* at = &pc;
    std::vector<PointwiseStep> fused;  // enabled pointwise effects of one stage, waiting to run as one pass
    auto runFused = [&] {
        if (!fused.empty()) cur = addPointwisePass(*at, cur, fused);
        fused.clear();
    };
    for (const std::string& name : s.order) {
        const Effect* e = findEffect(name);
        const EffectSettings* settings = s.find(name);
        if (!e || !settings) throw Error("post", fmt::format("effect '{}' is not registered", name));
        if (e->stage == Stage::Scene || (!settings->enabled() && !e->runsWhenOff)) continue;
        if (!fused.empty() && (!e->pointwise || fused.back().effect->stage != e->stage)) runFused();
        if (e->stage == Stage::Tonemap) out.hdr = cur;
        if (e->pointwise) {
            fused.push_back({e, settings});
            continue;
        }
        cur = e->add(*at, cur, *settings);
        if (e->upscales) at = &atOutput;
    }
    runFused();
    if (out.hdr < 0) out.hdr = cur;
    out.ldr = cur;
    return out;
}

}  // namespace afterglow::post
