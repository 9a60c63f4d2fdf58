#pragma once
// Image metrics for the study: PSNR, SSIM and LDR-FLIP, on display-referred 8-bit images (the
// PNGs a user looks at), plus error-map colouring.
#include <glm/glm.hpp>
#include <limits>
#include <vector>

#include "asset/image.h"

namespace afterglow::analysis {

// Mean over RGB of squared differences of values in [0,1]; PSNR = 10 log10(1 / MSE), +inf when
// the images are identical.
double psnr(const Image& a, const Image& b);

// SSIM (Wang, Bovik, Sheikh & Simoncelli 2004): on luma (Rec. 709 weights of the encoded
// values), 11×11 Gaussian window with sigma 1.5, C1 = (0.01)², C2 = (0.03)²; the mean of the
// SSIM map over the windows wholly inside the image (the 5-pixel border band dropped), the
// convention of Wang et al.'s reference code and scikit-image (gaussian_weights=True,
// use_sample_covariance=False). Images under 11 pixels a side average the whole map.
double ssim(const Image& a, const Image& b);

// LDR-FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating Images"), with
// its published constants; `pixelsPerDegree` 67 is its default viewing condition (a 0.7 m wide
// 4K monitor at 0.7 m). Returns the per-pixel error map in [0,1] (row-major) and its mean.
struct FlipResult {
    std::vector<float> map;
    double mean = 0.0;
};
FlipResult flip(const Image& reference, const Image& test, double pixelsPerDegree = 67.0);

// PSNR over the pixels where mask > 0 only.
double psnrMasked(const Image& a, const Image& b, const std::vector<float>& mask);
// Mean of `values` where mask > 0.
double maskedMean(const std::vector<float>& values, const std::vector<float>& mask);
// Linear HDR → display: Hill's ACES fit then sRGB (the renderer's default tone mapping).
Image displayEncode(const Image& hdr);

// The magma colour map (a polynomial fit by Matt Zucker, public domain), t in [0,1].
glm::vec3 magma(float t);
// An 8-bit image of an error map through magma.
Image colourMap(const std::vector<float>& values, int width, int height, float maxValue = 1.0f);
// |a - b| per pixel (max over channels), scaled so `scale` maps to 1, through magma.
Image differenceHeatmap(const Image& a, const Image& b, float scale = 0.25f);

}  // namespace afterglow::analysis
