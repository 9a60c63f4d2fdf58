#pragma once
// Dear ImGui widgets generated from the same `visit` lists the scene file uses: no second list of
// settings to keep in sync. Only the fields that apply to the current variant or mode are shown
// (`when` in core/settings.h), and the widgets are narrowed so the longest label of the struct
// fits beside them, whatever the panel's width.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace afterglow::view {

// Measures the widest label of a visit list.
struct LabelWidthVisitor {
    float widest = 0.0f;
    bool when(bool active) { return active; }
    template <class T, class... Rest>
    void field(const char* k, T&, Rest...) { widest = std::max(widest, ImGui::CalcTextSize(k).x); }
    void choice(const char* k, std::string&, const std::vector<std::string>&) { widest = std::max(widest, ImGui::CalcTextSize(k).x); }
};

struct UiVisitor {
    bool changed = false;
    std::vector<std::string> clipped;  // labels drawn past the window's right edge (tests read this)
    bool when(bool active) { return active; }
    void field(const char* k, float& x, float lo = -1e30f, float hi = 1e30f) {
        float speed = std::max(0.001f, std::abs(x) * 0.01f);
        changed |= ImGui::DragFloat(k, &x, speed, lo, hi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
        checkFits(k);
    }
    void field(const char* k, int& x, int lo = -(1 << 30), int hi = 1 << 30) {
        if (hi - lo <= 64) changed |= ImGui::SliderInt(k, &x, lo, hi);
        else changed |= ImGui::DragInt(k, &x, 1.0f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
        checkFits(k);
    }
    void field(const char* k, bool& x) {
        changed |= ImGui::Checkbox(k, &x);
        checkFits(k);
    }
    void field(const char* k, glm::vec3& x) {
        changed |= ImGui::DragFloat3(k, &x.x, 0.01f);
        checkFits(k);
    }
    void choice(const char* k, std::string& x, const std::vector<std::string>& options) {
        if (ImGui::BeginCombo(k, x.c_str())) {
            for (const std::string& o : options)
                if (ImGui::Selectable(o.c_str(), o == x)) {
                    changed |= o != x;
                    x = o;
                }
            ImGui::EndCombo();
        }
        checkFits(k);
    }

private:
    void checkFits(const char* k) {
        float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
        if (ImGui::GetItemRectMax().x > right + 0.5f) clipped.push_back(k);
    }
};

// A tree node with `s`'s settings; true when one changed. `clipped`, if given, collects labels
// that did not fit.
template <class S>
bool settingsUi(const char* label, S& s, std::vector<std::string>* clipped = nullptr) {
    UiVisitor v;
    if (ImGui::TreeNode(label)) {
        ImGui::PushID(label);
        LabelWidthVisitor widths;
        s.visit(widths);
        const ImGuiStyle& style = ImGui::GetStyle();
        float width = ImGui::GetContentRegionAvail().x - widths.widest - style.ItemInnerSpacing.x - 1.0f;
        ImGui::PushItemWidth(std::max(width, 4.0f * ImGui::GetFontSize()));
        s.visit(v);
        ImGui::PopItemWidth();
        ImGui::PopID();
        ImGui::TreePop();
    }
    if (clipped) clipped->insert(clipped->end(), v.clipped.begin(), v.clipped.end());
    return v.changed;
}

}  // namespace afterglow::view
