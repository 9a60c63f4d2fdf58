#include "asset/animation.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "asset/scene.h"

namespace afterglow {

namespace {

// The value of `keys` at t: the end key outside their span, interpolated between two keys.
template <class T, class Mix>
T sample(const std::vector<Track::Key<T>>& keys, float t, Mix mix) {
    if (t <= keys.front().time) return keys.front().value;
    if (t >= keys.back().time) return keys.back().value;
    auto next = std::upper_bound(keys.begin(), keys.end(), t, [](float v, const Track::Key<T>& k) { return v < k.time; });
    auto prev = next - 1;
    float u = (t - prev->time) / std::max(next->time - prev->time, 1e-9f);
    return mix(prev->value, next->value, u);
}

// Translation, rotation and scale of an affine transform without shear; a mirror's negative
// scale goes to x.
struct Components {
    glm::vec3 translation, scale;
    glm::quat rotation;
};
Components decompose(const glm::mat4& m) {
    Components c;
    c.translation = glm::vec3(m[3]);
    glm::mat3 r(m);
    c.scale = {glm::length(r[0]), glm::length(r[1]), glm::length(r[2])};
    if (glm::determinant(r) < 0.0f) c.scale.x = -c.scale.x;
    for (int k = 0; k < 3; ++k) r[k] /= c.scale[k] != 0.0f ? c.scale[k] : 1.0f;
    c.rotation = glm::quat_cast(r);
    return c;
}

float wrapTime(float t, float duration, bool loop) {
    if (!loop || duration <= 0.0f) return t;
    float w = std::fmod(t, duration);
    return w < 0.0f ? w + duration : w;
}

}  // namespace

glm::mat4 Track::at(float t, const glm::mat4& rest) const {
    Components c = decompose(rest);
    auto lerp = [](const glm::vec3& a, const glm::vec3& b, float u) { return a + (b - a) * u; };
    if (!position.empty()) c.translation = sample(position, t, lerp);
    if (!scale.empty()) c.scale = sample(scale, t, lerp);
    if (!rotation.empty())
        c.rotation = sample(rotation, t, [](const glm::quat& a, const glm::quat& b, float u) { return glm::slerp(a, b, u); });
    return glm::translate(glm::mat4(1.0f), c.translation) * glm::mat4_cast(glm::normalize(c.rotation)) *
           glm::scale(glm::mat4(1.0f), c.scale);
}

float Track::duration() const {
    float d = 0.0f;
    if (!position.empty()) d = std::max(d, position.back().time);
    if (!rotation.empty()) d = std::max(d, rotation.back().time);
    if (!scale.empty()) d = std::max(d, scale.back().time);
    return d;
}

float Animation::duration() const { return std::max(clip ? clip->duration : 0.0f, keyframes.duration()); }

void animateScene(Scene& scene, float seconds) {
    for (const Animation& a : scene.animations) {
        float t = wrapTime(seconds, a.duration(), a.loop);
        glm::mat4 world = (a.keyframes.empty() ? a.placement : a.keyframes.at(t, a.placement)) * a.pivot;
        std::vector<glm::mat4> global;
        if (a.tree) {
            std::vector<const Track*> tracks(a.tree->nodes.size(), nullptr);
            if (a.clip)
                for (const auto& [node, track] : a.clip->tracks) tracks[size_t(node)] = &track;
            global.resize(a.tree->nodes.size());
            for (size_t i = 0; i < a.tree->nodes.size(); ++i) {
                const NodeTree::Node& n = a.tree->nodes[i];
                glm::mat4 local = tracks[i] ? tracks[i]->at(t, n.local) : n.local;
                global[i] = n.parent >= 0 ? global[size_t(n.parent)] * local : local;
            }
        }
        for (auto [instance, node] : a.parts) scene.instances[instance].transform = node >= 0 ? world * global[size_t(node)] : world;
    }
}

float sceneDuration(const Scene& scene) {
    float d = 0.0f;
    for (const Animation& a : scene.animations) d = std::max(d, a.duration());
    return d;
}

}  // namespace afterglow
