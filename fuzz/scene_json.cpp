// Fuzz target: scene files (JSON) and `--set` strings. The first line, if it has '=', is applied
// as an override to the document made of the rest.
#include <cstdint>
#include <string>

#include "asset/scene.h"
#include "core/error.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    std::string override;
    size_t nl = text.find('\n');
    if (nl != std::string::npos && text.substr(0, nl).find('=') != std::string::npos) {
        override = text.substr(0, nl);
        text = text.substr(nl + 1);
    }
    Json doc = Json::parse(text, nullptr, false);
    if (doc.is_discarded()) return 0;
    try {
        if (!override.empty())
            applyOverride(doc, override, "post", {"name", "models", "lights", "environment", "camera", "render", "post"});
        Scene s = parseScene(doc, "fuzz.json");
        (void)s;
    } catch (const Error&) {}
    return 0;
}
