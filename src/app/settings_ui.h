#pragma once
// Dear ImGui widgets generated from the same `visit` lists the scene file uses: no second list of
// settings to keep in sync. Only the fields that apply to the current variant or mode are shown
// (`when` in core/settings.h), and the widgets are narrowed so the longest label of the struct
// fits beside them, or in a narrow panel the labels go above them.
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/settings.h"

namespace afterglow::view {

// Measures the widest label of a visit list.
struct LabelWidthVisitor {
    float widest = 0.0f;
    bool when(bool active) { return active; }
    template <class T, class... Rest>
    void field(const char* k, T&, Rest...) {
        widest = std::max(widest, ImGui::CalcTextSize(k).x);
    }
    void choice(const char* k, int&, ChoiceNames) { widest = std::max(widest, ImGui::CalcTextSize(k).x); }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }
};

struct UiVisitor {
    bool changed = false;
    bool stacked = false;              // each label on its own line above its widget (narrow panels)
    std::vector<std::string> clipped;  // labels drawn past the window's right edge (tests read this)
    bool when(bool active) { return active; }
    void field(const char* k, float& x, float lo = -1e30f, float hi = 1e30f) {
        float speed = std::max(0.001f, std::abs(x) * 0.01f);
        changed |= ImGui::DragFloat(label(k), &x, speed, lo, hi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
        checkFits(k);
    }
    void field(const char* k, int& x, int lo = -(1 << 30), int hi = 1 << 30) {
        if (hi - lo <= 64) changed |= ImGui::SliderInt(label(k), &x, lo, hi);
        else changed |= ImGui::DragInt(label(k), &x, 1.0f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
        checkFits(k);
    }
    void field(const char* k, bool& x) {
        changed |= ImGui::Checkbox(k, &x);  // a checkbox is narrow: its label stays beside it
        checkFits(k);
    }
    void field(const char* k, glm::vec3& x) {
        changed |= ImGui::DragFloat3(label(k), &x.x, 0.01f);
        checkFits(k);
    }
    // A path applies when Enter is pressed (a half-typed name would be opened at every key).
    void field(const char* k, FilePath& x) {
        std::array<char, 1024> text{};
        x.path.copy(text.data(), text.size() - 1);
        if (ImGui::InputText(label(k), text.data(), text.size(), ImGuiInputTextFlags_EnterReturnsTrue)) {
            changed |= x.path != text.data();
            x.path = text.data();
        }
        checkFits(k);
    }
    void choice(const char* k, int& x, ChoiceNames names) {
        if (ImGui::BeginCombo(label(k), names[size_t(x)])) {
            for (int i = 0; i < int(names.size()); ++i)
                if (ImGui::Selectable(names[size_t(i)], i == x)) {
                    changed |= i != x;
                    x = i;
                }
            ImGui::EndCombo();
        }
        checkFits(k);
    }
    template <Choice E>
    void choice(const char* k, E& x) {
        choiceByIndex(*this, k, x);
    }

private:
    std::string id_;
    // Beside the widget: the label itself. Stacked: the label as text, the widget with a hidden one.
    const char* label(const char* k) {
        if (!stacked) return k;
        ImGui::TextUnformatted(k);
        checkFits(k);
        id_ = std::string("##") + k;
        return id_.c_str();
    }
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
        visitAny(s, widths);
        // Widgets narrowed so the widest label fits beside them; when that would leave a widget
        // narrower than four characters, labels go above their widgets instead.
        const ImGuiStyle& style = ImGui::GetStyle();
        float avail = ImGui::GetContentRegionAvail().x, width = avail - widths.widest - style.ItemInnerSpacing.x - 1.0f;
        v.stacked = width < 4.0f * ImGui::GetFontSize();
        ImGui::PushItemWidth(v.stacked ? -1.0f : width);
        visitAny(s, v);
        ImGui::PopItemWidth();
        ImGui::PopID();
        ImGui::TreePop();
    }
    if (clipped) clipped->insert(clipped->end(), v.clipped.begin(), v.clipped.end());
    return v.changed;
}

}  // namespace afterglow::view
