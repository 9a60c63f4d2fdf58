#include "asset/model_animation.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/error.h"

namespace afterglow {

namespace {

// assimp's default when a file gives no rate (aiAnimation::mTicksPerSecond 0).
constexpr double kDefaultTicksPerSecond = 25.0;

template <class AiKey, class T, class Convert>
std::vector<Track::Key<T>> keys(const AiKey* in, unsigned count, double ticksPerSecond, Convert convert) {
    std::vector<Track::Key<T>> out;
    for (unsigned i = 0; i < count; ++i) out.push_back({float(in[i].mTime / ticksPerSecond), convert(in[i].mValue)});
    std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
    return out;
}

Track track(const aiNodeAnim* ch, double tps) {
    auto vec = [](const aiVector3D& v) { return glm::vec3(v.x, v.y, v.z); };
    auto quat = [](const aiQuaternion& q) { return glm::quat(q.w, q.x, q.y, q.z); };
    Track t;
    t.position = keys<aiVectorKey, glm::vec3>(ch->mPositionKeys, ch->mNumPositionKeys, tps, vec);
    t.rotation = keys<aiQuatKey, glm::quat>(ch->mRotationKeys, ch->mNumRotationKeys, tps, quat);
    t.scale = keys<aiVectorKey, glm::vec3>(ch->mScalingKeys, ch->mNumScalingKeys, tps, vec);
    return t;
}

}  // namespace

std::vector<std::shared_ptr<const Clip>> importClips(const aiScene* ai, const NodeTree& tree, const std::filesystem::path& file) {
    std::map<std::string, int> byName;
    for (size_t i = 0; i < tree.nodes.size(); ++i) byName.emplace(tree.nodes[i].name, int(i));  // the first of a repeated name
    std::vector<std::shared_ptr<const Clip>> clips;
    for (unsigned a = 0; a < ai->mNumAnimations; ++a) {
        const aiAnimation* an = ai->mAnimations[a];
        if (an->mNumChannels == 0) continue;  // morph or mesh animation only
        auto clip = std::make_shared<Clip>();
        clip->name = an->mName.length ? an->mName.C_Str() : fmt::format("animation {}", a);
        double tps = an->mTicksPerSecond > 0.0 ? an->mTicksPerSecond : kDefaultTicksPerSecond;
        for (unsigned c = 0; c < an->mNumChannels; ++c) {
            const aiNodeAnim* ch = an->mChannels[c];
            auto node = byName.find(ch->mNodeName.C_Str());
            if (node == byName.end())
                throw Error(file.string(), fmt::format("animation '{}' moves a node named '{}', which the file does not have", clip->name,
                                                       ch->mNodeName.C_Str()));
            Track t = track(ch, tps);
            clip->duration = std::max(clip->duration, t.duration());
            clip->tracks.emplace_back(node->second, std::move(t));
        }
        clip->duration = std::max(clip->duration, float(an->mDuration / tps));
        clips.push_back(std::move(clip));
    }
    return clips;
}

}  // namespace afterglow
