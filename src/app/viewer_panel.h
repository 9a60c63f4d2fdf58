#pragma once
// The viewer's panel (Dear ImGui): timings, every effect's settings, scene passes, debug view,
// A/B split and camera path.
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "app/viewer_state.h"

namespace afterglow::view {

struct PanelLayout {
    glm::vec2 pos{8.0f}, size{0.0f};
};
// The panel's place in a window of `points` (window coordinates) at `dpi` pixels per point: a
// third of the width, within [190, 420] points scaled by dpi, never wider than the window.
PanelLayout panelLayout(glm::vec2 points, float dpi);

// Draws the panel and the split's divider line; `extent` is the swapchain's size in pixels.
// `clipped` (tests) collects setting labels that did not fit the panel.
void drawPanel(ViewerState& st, glm::vec2 windowPoints, float dpi, glm::uvec2 extent, std::vector<std::string>* clipped = nullptr);

// The per-pass times, their total and the render call's wall time; `clipped` (tests) collects
// rows whose time did not fit the panel.
void passTimesUi(const FrameStats& stats, std::vector<std::string>* clipped = nullptr);

// The effect sections of the panel (A, or B with prefix "B: "): one per registered effect, in
// registry order, each with its settings.
struct EffectSection {
    std::string label;
    post::EffectSettings* settings;
};
std::vector<EffectSection> effectSections(post::ChainSettings& s, const std::string& prefix);

// Every effect's settings as tree nodes, the sections above ("B: " prefixes the split's copy).
bool effectSettingsUi(post::ChainSettings& s, const char* prefix, std::vector<std::string>* clipped = nullptr);

}  // namespace afterglow::view
