#include "app/dynamic_resolution.h"

#include <algorithm>
#include <cmath>

namespace afterglow::view {

bool DynamicResolution::update(float frameMs) {
    if (targetMs <= 0.0f) return false;
    if (settling_) {
        settling_ = false;
        return false;
    }
    window_.push_back(frameMs);
    if (int(window_.size()) < kFramesPerDecision) return false;
    std::nth_element(window_.begin(), window_.begin() + long(window_.size() / 2), window_.end());
    const float median = window_[window_.size() / 2];
    window_.clear();
    // Within 10% over or 15% under the target: hold (a change costs a graph build and the
    // history's settling, and noise should not make the scale hunt).
    if (median <= targetMs * 1.1f && (median >= targetMs * 0.85f || scale >= 1.0f)) return false;
    float wanted = scale * std::sqrt(targetMs / std::max(median, 1e-3f));
    float next = std::clamp(std::round(wanted * 20.0f) / 20.0f, 0.5f, 1.0f);
    if (next == scale) return false;
    scale = next;
    settling_ = true;
    return true;
}

}  // namespace afterglow::view
