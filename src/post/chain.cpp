#include "post/chain.h"

#include <fmt/format.h>

namespace afterglow::post {

ChainSettings readChainSettings(const Json& post, const std::string& file) {
    ChainSettings s;
    JsonObject o(post, "post", file);
    if (const Json* order = o.find("order")) {
        if (!order->is_array()) o.fail("order", "expected an array of effect names");
        s.order.clear();
        for (const Json& e : *order) {
            if (!e.is_string()) o.fail("order", "expected an array of effect names");
            std::string name = e.get<std::string>();
            if (std::find(kDefaultOrder.begin(), kDefaultOrder.end(), name) == kDefaultOrder.end())
                o.fail("order", fmt::format("unknown effect '{}'", name));
            s.order.push_back(name);
        }
    }
    if (const Json* t = o.find("tonemap")) readSettings(*t, "post.tonemap", file, s.tonemap);
    o.finish();
    return s;
}

Json writeChainSettings(const ChainSettings& s) {
    Json j = Json::object();
    j["order"] = s.order;
    j["tonemap"] = writeSettings(s.tonemap);
    return j;
}

ChainOutputs addPostChain(PostContext& pc, const ChainSettings& s) {
    ChainOutputs out;
    out.hdr = pc.frame.hdr;
    out.ldr = addTonemap(pc, out.hdr, s.tonemap);
    return out;
}

}  // namespace afterglow::post
