#pragma once
// Dear ImGui widgets generated from the same `visit` lists the scene file uses: no second list of
// settings to keep in sync.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace afterglow::view {

struct UiVisitor {
    bool changed = false;
    void field(const char* k, float& x, float lo = -1e30f, float hi = 1e30f) {
        float speed = std::max(0.001f, std::abs(x) * 0.01f);
        changed |= ImGui::DragFloat(k, &x, speed, lo, hi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
    }
    void field(const char* k, int& x, int lo = -(1 << 30), int hi = 1 << 30) {
        if (hi - lo <= 64) changed |= ImGui::SliderInt(k, &x, lo, hi);
        else changed |= ImGui::DragInt(k, &x, 1.0f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
    }
    void field(const char* k, bool& x) { changed |= ImGui::Checkbox(k, &x); }
    void field(const char* k, glm::vec3& x) { changed |= ImGui::DragFloat3(k, &x.x, 0.01f); }
    void choice(const char* k, std::string& x, const std::vector<std::string>& options) {
        if (ImGui::BeginCombo(k, x.c_str())) {
            for (const std::string& o : options)
                if (ImGui::Selectable(o.c_str(), o == x)) {
                    changed |= o != x;
                    x = o;
                }
            ImGui::EndCombo();
        }
    }
};

template <class S>
bool settingsUi(const char* label, S& s) {
    UiVisitor v;
    if (ImGui::TreeNode(label)) {
        ImGui::PushID(label);
        s.visit(v);
        ImGui::PopID();
        ImGui::TreePop();
    }
    return v.changed;
}

}  // namespace afterglow::view
