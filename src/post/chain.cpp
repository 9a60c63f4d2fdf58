#include "post/chain.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"

namespace afterglow::post {

static bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

bool ChainSettings::enabled(const std::string& e) const {
    if (e == "ssr") return ssr.enabled;
    if (e == "bloom") return bloom.enabled;
    if (e == "lens_flare") return lensFlare.enabled;
    if (e == "tonemap") return tonemap.enabled;
    if (e == "fxaa") return fxaa.enabled;
    return false;
}

void ChainSettings::setEnabled(const std::string& e, bool on) {
    if (e == "ssr") ssr.enabled = on;
    else if (e == "bloom") bloom.enabled = on;
    else if (e == "lens_flare") lensFlare.enabled = on;
    else if (e == "tonemap") tonemap.enabled = on;
    else if (e == "fxaa") fxaa.enabled = on;
    else throw Error("--effects", fmt::format("unknown effect '{}' (have: {})", e, fmt::join(kDefaultOrder, ", ")));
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
            if (!contains(kDefaultOrder, name)) o.fail("order", fmt::format("unknown effect '{}'", name));
            if (contains(s.order, name)) o.fail("order", fmt::format("'{}' appears twice", name));
            s.order.push_back(name);
        }
        // HDR effects before tone mapping, display-space effects after it.
        auto pos = [&](const std::string& n) { return std::find(s.order.begin(), s.order.end(), n) - s.order.begin(); };
        if (!contains(s.order, "tonemap")) o.fail("order", "must contain tonemap (disable it with tonemap.enabled = false)");
        for (const std::string& e : s.order) {
            if (contains(kHdrEffects, e) && pos(e) > pos("tonemap")) o.fail("order", fmt::format("'{}' works on HDR: it must come before tonemap", e));
            if (contains(kDisplayEffects, e) && pos(e) < pos("tonemap")) o.fail("order", fmt::format("'{}' works on display values: it must come after tonemap", e));
        }
    }
    if (const Json* j = o.find("ssr")) readSettings(*j, "post.ssr", file, s.ssr);
    if (const Json* j = o.find("bloom")) readSettings(*j, "post.bloom", file, s.bloom);
    if (const Json* j = o.find("lens_flare")) readSettings(*j, "post.lens_flare", file, s.lensFlare);
    if (const Json* j = o.find("tonemap")) readSettings(*j, "post.tonemap", file, s.tonemap);
    if (const Json* j = o.find("fxaa")) readSettings(*j, "post.fxaa", file, s.fxaa);
    o.finish();
    return s;
}

Json writeChainSettings(const ChainSettings& s) {
    Json j = Json::object();
    j["order"] = s.order;
    j["ssr"] = writeSettings(s.ssr);
    j["bloom"] = writeSettings(s.bloom);
    j["lens_flare"] = writeSettings(s.lensFlare);
    j["tonemap"] = writeSettings(s.tonemap);
    j["fxaa"] = writeSettings(s.fxaa);
    return j;
}

void applyEffectList(ChainSettings& s, const std::string& list) {
    if (list == "all") {
        for (const std::string& e : kDefaultOrder) s.setEnabled(e, true);
        return;
    }
    for (const std::string& e : kDefaultOrder) s.setEnabled(e, false);
    if (list == "none" || list.empty()) return;
    size_t start = 0;
    while (start <= list.size()) {
        size_t comma = list.find(',', start);
        std::string name = list.substr(start, comma - start);
        s.setEnabled(name, true);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
}

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s) {
    ChainOutputs out;
    graph::ResourceId cur = pc.frame.hdr;
    for (const std::string& e : s.order) {
        if (e == "tonemap") {
            out.hdr = cur;
            TonemapSettings t = s.tonemap;
            if (!t.enabled) {  // the baseline: a plain clamp and sRGB encode
                t.op = "clamp";
                t.exposure = 0.0f;
                t.exposureMode = "manual";
            }
            cur = addTonemap(pc, cur, t);
            continue;
        }
        if (!s.enabled(e)) continue;
        if (e == "ssr") {
            SsrOutputs r = addSsr(pc, cur, s.ssr);
            cur = r.hdr;
            out.ssrMask = r.mask;
        } else if (e == "bloom") {
            cur = addBloom(pc, cur, s.bloom);
        } else if (e == "lens_flare") {
            cur = addLensFlare(pc, cur, s.lensFlare);
        } else if (e == "fxaa") {
            cur = addFxaa(pc, cur, s.fxaa);
        }
    }
    out.ldr = cur;
    return out;
}

}  // namespace afterglow::post
