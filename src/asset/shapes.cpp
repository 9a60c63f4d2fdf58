// Procedural meshes: unit sphere (radius 0.5), unit box, unit plane. UVs in [0,1].
#include <glm/gtc/constants.hpp>

#include "asset/scene.h"

namespace afterglow {

Mesh makeSphere(int segments, int rings) {
    Mesh m;
    for (int r = 0; r <= rings; ++r) {
        float v = float(r) / float(rings);
        float theta = v * glm::pi<float>();
        for (int s = 0; s <= segments; ++s) {
            float u = float(s) / float(segments);
            float phi = u * glm::two_pi<float>();
            glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            glm::vec3 t(-std::sin(phi), 0.0f, std::cos(phi));
            m.vertices.push_back({n * 0.5f, n, glm::vec4(t, 1.0f), {u, v}});
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = uint32_t(r * (segments + 1) + s), b = a + uint32_t(segments + 1);
            // counter-clockwise seen from outside
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    return m;
}

Mesh makeBox() {
    Mesh m;
    const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3& n : normals) {
        glm::vec3 up = std::abs(n.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
        glm::vec3 right = glm::cross(up, n);  // so that (right, up, n) is right-handed
        uint32_t base = uint32_t(m.vertices.size());
        const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const glm::vec2& c : corners) {
            glm::vec3 p = 0.5f * (n + c.x * right + c.y * up);
            m.vertices.push_back({p, n, glm::vec4(right, 1.0f), {c.x * 0.5f + 0.5f, 0.5f - c.y * 0.5f}});
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

Mesh makePlane() {
    Mesh m;
    const glm::vec2 corners[4] = {{-0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, -0.5f}, {-0.5f, -0.5f}};
    for (const glm::vec2& c : corners) m.vertices.push_back({{c.x, 0.0f, c.y}, {0, 1, 0}, {1, 0, 0, 1}, {c.x + 0.5f, c.y + 0.5f}});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

void computeTangents(Mesh& mesh) {
    std::vector<glm::vec3> tan(mesh.vertices.size(), glm::vec3(0)), bit(mesh.vertices.size(), glm::vec3(0));
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        uint32_t ia = mesh.indices[i], ib = mesh.indices[i + 1], ic = mesh.indices[i + 2];
        const Vertex &a = mesh.vertices[ia], &b = mesh.vertices[ib], &c = mesh.vertices[ic];
        glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
        glm::vec2 d1 = b.uv - a.uv, d2 = c.uv - a.uv;
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-12f) continue;
        float r = 1.0f / det;
        glm::vec3 t = (e1 * d2.y - e2 * d1.y) * r, bt = (e2 * d1.x - e1 * d2.x) * r;
        for (uint32_t k : {ia, ib, ic}) {
            tan[k] += t;
            bit[k] += bt;
        }
    }
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        Vertex& v = mesh.vertices[i];
        glm::vec3 t = tan[i] - v.normal * glm::dot(v.normal, tan[i]);
        if (glm::dot(t, t) < 1e-20f) {
            glm::vec3 a = std::abs(v.normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            t = glm::cross(a, v.normal);
        }
        t = glm::normalize(t);
        float w = glm::dot(glm::cross(v.normal, t), bit[i]) < 0.0f ? -1.0f : 1.0f;
        v.tangent = glm::vec4(t, w);
    }
}

}  // namespace afterglow
