#include "app/viewer_panel.h"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <filesystem>

#include "app/quality_presets.h"
#include "app/settings_ui.h"
#include "post/tonemap.h"

namespace afterglow::view {

PanelLayout panelLayout(glm::vec2 points, float dpi) {
    PanelLayout l;
    l.pos = glm::vec2(8.0f * dpi);
    float w = std::clamp(points.x / 3.0f, 190.0f * dpi, 420.0f * dpi);
    l.size = {std::min(w, points.x - 2.0f * l.pos.x), std::max(points.y - 2.0f * l.pos.y, 60.0f)};
    return l;
}

std::vector<EffectSection> effectSections(post::ChainSettings& s, const std::string& prefix) {
    std::vector<EffectSection> sections;
    for (auto& [name, settings] : s.entries()) sections.push_back({prefix + name, settings.get()});
    return sections;
}

bool effectSettingsUi(post::ChainSettings& s, const char* prefix, std::vector<std::string>* clipped) {
    bool changed = false;
    for (EffectSection& e : effectSections(s, prefix)) changed |= settingsUi(e.label.c_str(), *e.settings, clipped);
    return changed;
}

namespace {

void timingsUi(const FrameStats& stats) {
    double frame = stats.medianFrameMs();
    ImGui::TextWrapped("frame %.2f ms (%.1f FPS)", frame, frame > 0 ? 1000.0 / frame : 0.0);
    std::vector<float> ft(stats.frameMs.begin(), stats.frameMs.end());
    float width = ImGui::GetContentRegionAvail().x;
    if (!ft.empty()) ImGui::PlotLines("##frame ms", ft.data(), int(ft.size()), 0, nullptr, 0.0f, FLT_MAX, {width, 50});
    if (!ImGui::CollapsingHeader("time per pass", ImGuiTreeNodeFlags_DefaultOpen)) return;
    // The same timing as `render` and `bench`: GPU timestamps on GPUs; on CPU devices, whose
    // timestamps don't bracket the work, each pass submitted alone and timed on the host.
    ImGui::TextWrapped("%s", stats.serial ? "serial: each pass submitted alone, host wall time (CPU device)" : "GPU timestamps");
    std::vector<float> ms;
    for (auto& t : stats.passes) ms.push_back(float(t.ms));
    if (!ms.empty()) ImGui::PlotHistogram("##passes", ms.data(), int(ms.size()), 0, nullptr, 0.0f, FLT_MAX, {width, 60});
    passTimesUi(stats);
}

void scenePassesUi(ViewerState& st) {
    Json before = writeSettings(st.scene.render);
    RenderSettings r = st.scene.render;
    if (settingsUi("render", r)) {
        st.scene.render = r;
        st.rebuildIfRenderChanged(before);
    }
    if (ImGui::BeginCombo("quality preset", "apply…")) {
        for (const app::QualityPreset& p : app::qualityPresets())
            if (ImGui::Selectable(p.name.c_str())) {
                st.applySettings(p.overrides, "preset " + p.name);
                st.dynamicResolution.scale = st.scene.render.resolutionScale;
                st.status = "preset " + p.name + ": " + p.summary;
            }
        ImGui::EndCombo();
    }
    float target = st.dynamicResolution.targetMs;
    if (ImGui::DragFloat("target frame ms (0 = off)", &target, 1.0f, 0.0f, 1000.0f, "%.0f")) st.setTargetFrameMs(target);
    if (target > 0.0f) ImGui::Text("dynamic resolution: scale %.2f", double(st.scene.render.resolutionScale));
    if (!st.scene.lights.empty()) ImGui::DragFloat("light 0 intensity", &st.scene.lights[0].intensity, 0.05f, 0.0f, 1e4f);
    if (st.scene.animations.empty()) return;
    ImGui::Checkbox("animate", &st.animating);
    ImGui::SameLine();
    ImGui::SliderFloat("time (s)", &st.sceneTime, 0.0f, std::max(sceneDuration(st.scene), 1e-3f), "%.2f");
}

void debugViewUi(ViewerState& st) {
    if (ImGui::BeginCombo("resource", st.debugView.empty() ? "(final image)" : st.debugView.c_str())) {
        if (ImGui::Selectable("(final image)", st.debugView.empty())) st.debugView.clear();
        for (const std::string& n : st.renderer->viewableResources())
            if (ImGui::Selectable(n.c_str(), n == st.debugView)) st.debugView = n;
        ImGui::EndCombo();
    }
    if (!st.debugView.empty()) ImGui::SliderFloat("exposure (EV)", &st.debugExposure, -16.0f, 16.0f, "%.1f");
    std::vector<uint32_t> hist = st.renderer->luminanceHistogram();
    if (hist.empty()) {
        ImGui::TextWrapped("luminance histogram: set tonemap.exposure_mode = auto");
        return;
    }
    std::vector<float> hf(hist.begin(), hist.end());
    const post::TonemapSettings& t = st.renderer->postSettings().get<post::TonemapSettings>();
    ImGui::Text("luminance histogram, log2 from %.0f to %.0f EV", t.autoExposure.minEv, t.autoExposure.maxEv);
    ImGui::PlotHistogram("##lum", hf.data(), int(hf.size()), 0, nullptr, 0.0f, FLT_MAX, {0, 60});
}

void splitUi(ViewerState& st) {
    bool on = st.split;
    if (ImGui::Checkbox("split view (B on the right)", &on)) st.setSplit(on);
    ImGui::TextWrapped("B starts as a copy of A; the middle mouse button drags the divider");
    ImGui::SliderFloat("divider", &st.divider, 0.0f, 1.0f);
    if (st.split) effectSettingsUi(st.settingsB, "B: ");
}

void cameraPathUi(ViewerState& st) {
    const CameraPath& path = st.recorder.path;
    ImGui::Text("%zu keyframes, %.1f s%s", path.keys.size(), path.duration(), st.playing ? " (playing)" : "");
    if (ImGui::Button("add keyframe (K)")) st.addKeyframe();
    ImGui::SameLine();
    if (ImGui::Button("play (P)")) st.play();
    ImGui::SameLine();
    if (ImGui::Button("save path"))
        st.savePath((std::filesystem::path(st.options.screenshotDir) / ("afterglow-path-" + timestampName() + ".json")).string());
}

// The split's divider: a line over the boundary between A and B.
void dividerLine(const ViewerState& st, glm::vec2 points, glm::uvec2 extent, float dpi) {
    if (!st.split || extent.x == 0) return;
    // The cut is made in pixels (viewer_window.cpp); the UI draws in points.
    float x = std::floor(st.divider * float(extent.x)) * points.x / float(extent.x);
    ImGui::GetBackgroundDrawList()->AddLine({x, 0.0f}, {x, points.y}, IM_COL32(255, 255, 255, 220), std::max(1.0f, 2.0f * dpi));
}

}  // namespace

void passTimesUi(const FrameStats& stats, std::vector<std::string>* clipped) {
    // Two columns: the times, at the width their widest text needs, always in full; the names
    // take what is left (clipped by the table in a narrow panel, never the numbers).
    if (!ImGui::BeginTable("passes", 2, ImGuiTableFlags_SizingFixedFit)) return;
    ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("ms", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("00000.000 ms").x);
    auto row = [&](const std::string& name, double ms) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(name.c_str());
        ImGui::TableSetColumnIndex(1);
        std::string t = fmt::format("{:.3f} ms", ms);
        ImGui::SetCursorPosX(ImGui::GetCursorPosX() + ImGui::GetColumnWidth() - ImGui::CalcTextSize(t.c_str()).x);
        ImGui::TextUnformatted(t.c_str());
        float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
        if (clipped && ImGui::GetItemRectMax().x > right + 0.5f) clipped->push_back(name);
    };
    for (auto& t : stats.passes) row(t.name, t.ms);
    row("total of passes", stats.passTotalMs());
    row("render call", stats.renderMs);
    ImGui::EndTable();
}

void drawPanel(ViewerState& st, glm::vec2 points, float dpi, glm::uvec2 extent, std::vector<std::string>* clipped) {
    dividerLine(st, points, extent, dpi);
    if (!st.showUi) return;
    PanelLayout l = panelLayout(points, dpi);
    ImGui::SetNextWindowPos({l.pos.x, l.pos.y}, ImGuiCond_Always);
    ImGui::SetNextWindowSize({l.size.x, l.size.y}, ImGuiCond_Always);
    ImGui::Begin("afterglow", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
    ImGui::TextWrapped("%s  %ux%u", st.ctx.info().name.c_str(), extent.x, extent.y);
    if (!st.status.empty()) ImGui::TextWrapped("%s", st.status.c_str());
    timingsUi(st.stats);
    if (ImGui::CollapsingHeader("Effects", ImGuiTreeNodeFlags_DefaultOpen)) {
        post::ChainSettings& s = st.renderer->postSettings();
        effectSettingsUi(s, "", clipped);
        if (ImGui::Button("save settings")) {
            std::string path = (std::filesystem::path(st.options.screenshotDir) / ("afterglow-post-" + timestampName() + ".json")).string();
            st.saveText(path, Json{{"post", post::writeChainSettings(s)}}.dump(2) + "\n");
        }
    }
    if (ImGui::CollapsingHeader("Scene passes")) scenePassesUi(st);
    if (ImGui::CollapsingHeader("Debug view")) debugViewUi(st);
    if (ImGui::CollapsingHeader("A/B split")) splitUi(st);
    if (ImGui::CollapsingHeader("Camera path")) cameraPathUi(st);
    Camera c = st.camera.camera();
    ImGui::TextWrapped("camera (%.2f, %.2f, %.2f) speed %.2f %s", c.position.x, c.position.y, c.position.z, st.camera.speed,
                       st.camera.orbit() ? "orbit" : "free");
    ImGui::TextWrapped(
        "RMB: look; WASD/QE move, Shift faster, wheel speed; O orbit, F frame; C print camera; K keyframe, P play path; F12 screenshot; "
        "Tab UI");
    ImGui::End();
}

}  // namespace afterglow::view
