#pragma once
// The two look-up tables of SMAA's blending-weight pass (Jimenez, Echevarria, Sousa, Gutierrez
// 2012, "SMAA: Enhanced Subpixel Morphological Antialiasing", section 2 and figures 3–6),
// computed here at first use instead of being shipped as data.
//
// The area texture answers "how much of this pixel does the revectorised edge cover?" for a
// line through the pixel given by the crossing edges at its two ends and the distances to them;
// the search texture says how far the last step of a line search got from one bilinear fetch of
// four edges. Layout, subsample offsets and the patterns' geometry follow the description in
// the reference implementation's generators (iryoku/smaa, Scripts/AreaTex.py and
// Scripts/SearchTex.py); the code is ours, and the diagonal areas are exact half-plane areas
// where AreaTex.py counts 30×30 samples.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace afterglow::post::smaa {

// The area texture, RG8: 160 × 560. Rows [80k, 80k + 80) hold subsample offset k (SMAA 1x reads
// k = 0; the others serve the temporal and multisample modes). Columns [0, 80): the orthogonal
// patterns, a 5 × 5 grid of 16 × 16 cells indexed by the crossing-edge codes (OrthoEnd) at the
// line's left and right ends; within a cell, texel (i, j) holds the area for distances i² and j²
// (the weight pass reads it at sqrt(distance), so 16 texels reach 225 pixels). Columns
// [80, 160): the diagonal patterns, a 4 × 4 grid of 20 × 20 cells indexed by the diagonal
// crossing codes, distances unsquared. R is the area on one side of the edge, G on the other.
inline constexpr uint32_t kAreaWidth = 160, kAreaHeight = 560;
inline constexpr int kOrthoCell = 16, kDiagCell = 20, kSubsampleRows = 80;
// The search texture, R8: 64 × 16 (the 66 × 33 table of both search directions, cropped to the
// rows a search can end on and flipped vertically, as the weight pass addresses it).
inline constexpr uint32_t kSearchWidth = 64, kSearchHeight = 16;

// Subsample offsets of the area texture's rows, in pixels (AreaTex.py's SUBSAMPLE_OFFSETS_*).
inline constexpr double kOrthoOffsets[7] = {0.0, -0.25, 0.25, -0.125, 0.125, -0.375, 0.375};
inline constexpr glm::dvec2 kDiagOffsets[5] = {{0.0, 0.0}, {0.25, -0.25}, {-0.25, 0.25}, {0.125, -0.125}, {-0.125, 0.125}};

// The crossing edge at one end of an orthogonal line, numbered as the weight pass reads it:
// round(4 × a bilinear fetch between the two rows (or columns) either side of the line), where
// the far one weighs 1/4 and the near one 3/4.
enum OrthoEnd { kNone = 0, kUp = 1, kDown = 3, kBoth = 4 };

// The area of pixel `left` (of a line left + right + 1 pixels long) on each side of the
// revectorised edge, for crossing edges `leftEnd`, `rightEnd` and the line moved by `offset`
// pixels (0 for SMAA 1x). .x: where the reconstructed line runs below the edge, .y: above.
glm::dvec2 orthoArea(OrthoEnd leftEnd, OrthoEnd rightEnd, double left, double right, double offset);

// The same for a diagonal line, with crossing codes 0..3 at each end (two bits, as the weight
// pass merges them: 2 × one edge + the other) and a 2D subsample offset.
glm::dvec2 diagArea(int leftEnd, int rightEnd, double left, double right, glm::dvec2 offset);

// How many pixels (0, 1 or 2) a search's last step still advances, from the four horizontal
// edges it fetched along the line (`along`) and the four crossing edges (`crossing`). Bit k is
// edge k of the fetch's 2 × 2 footprint: 0 the other row, far column; 1 the other row, near
// column; 2 the line's row, far column; 3 the line's row, near column (near: weighted 3/4).
int searchAdvance(unsigned crossing, unsigned along, bool rightward);

std::vector<uint8_t> makeAreaTexture();    // RG8, kAreaWidth × kAreaHeight, row-major
std::vector<uint8_t> makeSearchTexture();  // R8, kSearchWidth × kSearchHeight

// Made once per process (the area texture takes a few milliseconds).
const std::vector<uint8_t>& areaTexture();
const std::vector<uint8_t>& searchTexture();

}  // namespace afterglow::post::smaa
