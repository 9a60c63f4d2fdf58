#include "app/viewer_script.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/file.h"
#include "core/settings.h"

namespace afterglow::view {

std::vector<ScriptEvent> loadScript(const std::string& path) {
    Json doc = Json::parse(readTextFile(path), nullptr, false);
    if (doc.is_discarded()) throw Error(path, "malformed JSON");
    JsonObject root(doc, "", path);
    const Json* events = root.find("events");
    root.finish();
    if (!events || !events->is_array()) root.fail("events", "expected an array of events");
    std::vector<ScriptEvent> out;
    const std::vector<std::string> actions = {
        "key",        "mouse",          "screenshot",   "window_screenshot", "toggle",         "set",          "resize",    "minimize",
        "restore",    "split",          "print_camera", "print_timings",     "reload_shaders", "add_keyframe", "play_path", "save_path",
        "debug_view", "debug_exposure", "memory",       "frame_scene",       "focus",          "wait_reloads", "quit"};
    for (size_t i = 0; i < events->size(); ++i) {
        JsonObject o((*events)[i], fmt::format("events[{}]", i), path);
        ScriptEvent e;
        o.read("frame", e.frame, 0, 10'000'000);
        std::string found;
        for (const std::string& a : actions)
            if (o.find(a)) {
                if (!found.empty()) o.fail(a, fmt::format("one action per event ('{}' and '{}')", found, a));
                found = a;
            }
        if (found.empty()) o.fail("frame", "event without an action");
        e.action = found;
        const Json& v = (*events)[i][found];
        if (found == "mouse" || found == "resize" || found == "focus") {
            if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) o.fail(found, "expected [x, y]");
            e.xy = {v[0].get<float>(), v[1].get<float>()};
            if (found == "focus" && (!(e.xy.x >= 0 && e.xy.x <= 1) || !(e.xy.y >= 0 && e.xy.y <= 1)))
                o.fail(found, "expected uv in [0, 1]");
            if (found == "resize" && (e.xy.x < 1 || e.xy.y < 1 || e.xy.x > 16384 || e.xy.y > 16384)) o.fail(found, "size out of range");
        } else if (found == "debug_exposure") {
            if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > 64)
                o.fail(found, "expected EV in [-64, 64]");
            e.value = v.get<float>();
        } else if (found == "wait_reloads") {
            if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > 1000) o.fail(found, "expected a count in [1, 1000]");
            e.value = v.get<float>();
        } else if (found == "key" || found == "screenshot" || found == "window_screenshot" || found == "toggle" || found == "set" ||
                   found == "save_path" || found == "debug_view" || found == "memory") {
            if (!v.is_string()) o.fail(found, "expected a string");
            e.text = v.get<std::string>();
            o.read("down", e.down);
        } else if (!v.is_boolean()) {
            o.fail(found, "expected true");
        }
        o.finish();
        out.push_back(e);
    }
    std::stable_sort(out.begin(), out.end(), [](const ScriptEvent& a, const ScriptEvent& b) { return a.frame < b.frame; });
    return out;
}

}  // namespace afterglow::view
