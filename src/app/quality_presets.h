#pragma once
// Quality presets: named sets of --set overrides over the scene passes and every effect, applied
// before the user's own --set (which may refine them). `--preset` of render, bench, study and
// view, and the viewer's panel, read this one list; docs/quality-presets.md says what each
// costs (bench) and loses (study).
#include <string>
#include <vector>

namespace afterglow::app {

struct QualityPreset {
    std::string name;
    std::string summary;
    std::vector<std::string> overrides;  // "path=value", as --set takes them
};

const std::vector<QualityPreset>& qualityPresets();  // low, medium, high, ultra
// The overrides of preset `name`; throws Error("--preset", …) naming the presets for another.
const std::vector<std::string>& presetOverrides(const std::string& name);

}  // namespace afterglow::app
