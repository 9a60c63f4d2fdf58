#pragma once
// Colour grading on display values, after the tone mapper: exposure, white balance
// (temperature/tint as a von Kries adaptation in CAT16's LMS), a channel mixer, contrast around
// mid grey, saturation and vibrance in linear display light; lift/gamma/gain on the encoded
// values; then a 3D LUT from a .cube file. A per-pixel effect: the chain fuses it with its
// pointwise neighbours (vignette, film grain) into one pass. Why display-referred: a .cube
// look is authored on display images (Resolve, Photoshop), its identity and its tests are exact
// there, and the grade means the same whichever tone mapping operator runs before it.
#include "post/effect.h"
#include "post/registry.h"

namespace afterglow::post {

enum class LutInterpolation { trilinear, tetrahedral };
AFTERGLOW_CHOICE(LutInterpolation, "trilinear", "tetrahedral")

struct GradingSettings {
    bool enabled = false;
    float exposure = 0.0f;                          // EV on linear display light: ×2^exposure
    float temperature = 6500.0f;                    // K, the light the image is balanced for: above 6500 warmer, below cooler
    float tint = 0.0f;                              // -1 green .. +1 magenta
    float contrast = 1.0f;                          // slope in log2 around mid grey (0.18 linear)
    float saturation = 1.0f;                        // 0 grey, 1 unchanged
    float vibrance = 0.0f;                          // saturation that spares saturated colours: -1..1
    glm::vec3 lift{0.0f}, gamma{1.0f}, gain{1.0f};  // per channel, on encoded values
    glm::vec3 mixerRed{1, 0, 0}, mixerGreen{0, 1, 0}, mixerBlue{0, 0, 1};  // output channel = dot(row, input)
    FilePath lut;                                                          // a .cube 3D LUT on encoded values, applied last; empty: none
    LutInterpolation interpolation = LutInterpolation::tetrahedral;

    template <class V>
    void visit(V& v) {
        v.field("enabled", enabled);
        v.field("exposure", exposure, -10.0f, 10.0f);
        v.field("temperature", temperature, 1667.0f, 25000.0f);
        v.field("tint", tint, -1.0f, 1.0f);
        v.field("contrast", contrast, 0.0f, 4.0f);
        v.field("saturation", saturation, 0.0f, 4.0f);
        v.field("vibrance", vibrance, -1.0f, 1.0f);
        v.field("lift", lift);
        v.field("gamma", gamma);
        v.field("gain", gain);
        v.field("mixer_red", mixerRed);
        v.field("mixer_green", mixerGreen);
        v.field("mixer_blue", mixerBlue);
        v.field("lut", lut);
        v.choice("interpolation", interpolation);
    }
};

// The white-balance matrix on linear sRGB: adapts the white of `temperature` K (the Planckian
// locus, moved by `tint`) to the white of 6500 K (so 6500 K and tint 0 give the identity).
glm::mat3 whiteBalance(float temperature, float tint);
// The CIE 1931 xy chromaticity of a black body at `kelvin` (1667..25000 K; Kim et al. 2002).
glm::vec2 planckianXy(float kelvin);

// The registry entry (post/registry.cpp lists it).
Effect gradingEffect();

}  // namespace afterglow::post
