// Fuzz target: .cube 3D LUTs, parsed from the bytes as they are; a LUT that parses is sampled
// inside, outside and at the edges of its domain (and at NaN) with both interpolations.
#include "asset/cube_lut.h"

#include <cmath>
#include <cstdint>
#include <string_view>

#include "core/error.h"

using namespace afterglow;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        CubeLut lut = parseCubeLut(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.cube");
        const glm::vec3 probes[] = {lut.domainMin,
                                    lut.domainMax,
                                    (lut.domainMin + lut.domainMax) * 0.5f,
                                    glm::vec3(-1e30f, 0.3f, 1e30f),
                                    glm::vec3(NAN, INFINITY, -INFINITY),
                                    glm::vec3(0.2f, 0.7f, 0.45f)};
        volatile float sink = 0.0f;
        for (glm::vec3 c : probes)
            for (bool tetrahedral : {false, true}) sink = sink + sampleCubeLut(lut, c, tetrahedral).r;
    } catch (const Error&) {}
    return 0;
}
