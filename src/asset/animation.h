#pragma once
// Rigid animation, evaluated at a time: the node animations of model files (what assimp imports
// from glTF, COLLADA, FBX, .x, …) and keyframes a scene file gives a model's transform. Both move
// whole meshes; skinned meshes stay in their bind pose and morph targets are not applied.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <memory>
#include <string>
#include <vector>

namespace afterglow {

// One transform's motion: keys of each component, times in seconds and increasing. A component
// without keys keeps its rest value; between keys positions and scales are interpolated linearly
// and rotations spherically; before the first key and after the last the end key holds.
struct Track {
    template <class T>
    struct Key {
        float time;
        T value;
    };
    std::vector<Key<glm::vec3>> position, scale;
    std::vector<Key<glm::quat>> rotation;
    // rest: the transform the components without keys keep.
    glm::mat4 at(float t, const glm::mat4& rest) const;
    float duration() const;  // the last key's time
    bool empty() const { return position.empty() && rotation.empty() && scale.empty(); }
};

// A model file's node hierarchy, as far as its meshes need it: parents come before children.
struct NodeTree {
    struct Node {
        std::string name;
        int parent = -1;
        glm::mat4 local{1.0f};  // the rest transform relative to the parent
    };
    std::vector<Node> nodes;
};

// One animation of a model file: tracks of some of its nodes.
struct Clip {
    std::string name;
    float duration = 0.0f;                      // seconds
    std::vector<std::pair<int, Track>> tracks;  // node index, its motion
};

// One scene entry's animation: the file's clip moving the parts' nodes and/or keyframes moving
// the entry's own transform (its position, rotation, scale).
struct Animation {
    std::shared_ptr<const NodeTree> tree;       // null for a shape
    std::shared_ptr<const Clip> clip;           // null: the file's nodes stay at rest
    std::vector<std::pair<size_t, int>> parts;  // Scene::instances index, its node (-1: none)
    glm::mat4 placement{1.0f};                  // the entry's transform when it has no keyframes
    Track keyframes;                            // the entry's transform over time (placement's rest)
    glm::mat4 pivot{1.0f};                      // between the entry's transform and the file (origin)
    bool loop = true;                           // repeat after the last key; else hold it
    float duration() const;
};

struct Scene;
// Sets the animated instances' transforms to their values at `seconds`.
void animateScene(Scene& scene, float seconds);
// The longest animation's duration (0 for a still scene).
float sceneDuration(const Scene& scene);

}  // namespace afterglow
