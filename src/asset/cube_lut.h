#pragma once
// 3D colour lookup tables in the .cube format (Adobe's "Cube LUT Specification 1.0", 2013, as
// DaVinci Resolve writes it), read strictly: anything the spec does not allow is a one-line error
// naming the file and the line. sampleCubeLut is the CPU reference a GPU version is tested against.
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace afterglow {

constexpr uint32_t kCubeLutMaxSize = 256;  // the spec's largest LUT_3D_SIZE

struct CubeLut {
    std::string title;                           // TITLE "..." if present
    uint32_t size = 0;                           // N (LUT_3D_SIZE), 2..256; table holds N*N*N entries
    glm::vec3 domainMin{0.0f}, domainMax{1.0f};  // DOMAIN_MIN / DOMAIN_MAX (or LUT_3D_INPUT_RANGE)
    std::vector<glm::vec3> table;                // in file order: red fastest, index = r + N*(g + N*b)
};

// Throws Error(name, "line L: <problem>"), or Error(name, <problem>) for one of the whole file
// (too few entries, no LUT_3D_SIZE).
CubeLut parseCubeLut(std::string_view text, const std::string& name);
CubeLut loadCubeLut(const std::filesystem::path& path);  // throws Error(path, ...)

// table[i] = the lattice point itself, domain 0..1. Throws Error for a size outside 2..256.
CubeLut identityCubeLut(uint32_t size);

// The LUT's output for colour c: c maps from the domain onto the lattice (clamped to it, NaN to
// the domain's minimum), then trilinear interpolation or tetrahedral (the cube split along its
// black-white diagonal into 6 tetrahedra, Kasson et al. 1995, as Resolve does). A LUT that is not
// well formed (a default CubeLut) returns c unchanged.
glm::vec3 sampleCubeLut(const CubeLut& lut, glm::vec3 c, bool tetrahedral);

}  // namespace afterglow
