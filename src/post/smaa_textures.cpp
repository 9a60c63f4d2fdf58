#include "post/smaa_textures.h"

#include <algorithm>
#include <array>
#include <cmath>

// Geometry of the patterns as described by Jimenez et al. 2012 (section 2.1: "the revectorised
// line runs from the pixel's edge at a crossing end to the middle of the line") and by the
// reference generators iryoku/smaa Scripts/AreaTex.py and Scripts/SearchTex.py, whose layout,
// offsets, u-shape smoothing distance and search-delta rules are the facts used here.

namespace afterglow::post::smaa {

using glm::dvec2;

namespace {

// Distance below which u-shaped lines are flattened (AreaTex.py's SMOOTH_MAX_DISTANCE).
constexpr double kSmoothMaxDistance = 32.0;

// The part of the pixel column [x, x + 1] between the segment a→b (extended over the whole
// column) and the edge (y = 0), split by side: .x where the segment runs below the edge, .y
// above. Columns that do not overlap [a.x, b.x] get nothing; where the segment crosses the edge
// inside the column, each triangle counts only if the crossing lies on the segment.
dvec2 columnArea(dvec2 a, dvec2 b, double x) {
    const double x1 = x, x2 = x + 1.0;
    bool overlaps = (x1 >= a.x && x1 < b.x) || (x2 > a.x && x2 <= b.x);
    if (!overlaps) return {0.0, 0.0};
    const double slope = (b.y - a.y) / (b.x - a.x);
    const double y1 = a.y + slope * (x1 - a.x), y2 = a.y + slope * (x2 - a.x);
    if (std::signbit(y1) == std::signbit(y2) || std::abs(y1) < 1e-4 || std::abs(y2) < 1e-4) {
        double mean = 0.5 * (y1 + y2);  // a trapezoid on one side
        return mean < 0.0 ? dvec2(-mean, 0.0) : dvec2(0.0, mean);
    }
    const double xc = a.x - a.y / slope;  // where the segment meets the edge
    constexpr double kEps = 1e-9;         // a crossing at the segment's end is not past it (rounding either way)
    double t1 = xc > a.x + kEps ? 0.5 * std::abs(y1) * (xc - x1) : 0.0;
    double t2 = xc < b.x - kEps ? 0.5 * std::abs(y2) * (x2 - xc) : 0.0;
    return y1 < 0.0 ? dvec2(t1, t2) : dvec2(t2, t1);
}

// Short u-shapes (both ends bend the same way: a bump one pixel high) blend more than their two
// ramps give, toward sqrt(2a)/2 >= a, fading to the plain ramps at kSmoothMaxDistance pixels of
// length (AreaTex.py's smoothing of small u-patterns: a short bump is rounded, not kept flat).
dvec2 smoothU(double length, dvec2 a) {
    dvec2 flat = glm::sqrt(2.0 * a) * 0.5;
    return glm::mix(flat, a, std::clamp(length / kSmoothMaxDistance, 0.0, 1.0));
}

bool single(OrthoEnd e) { return e == kUp || e == kDown; }
OrthoEnd opposite(OrthoEnd e) { return e == kUp ? kDown : kUp; }

}  // namespace

glm::dvec2 orthoArea(OrthoEnd leftEnd, OrthoEnd rightEnd, double left, double right, double offset) {
    const double d = left + right + 1.0;
    // A crossing edge above the line bends it up to half a pixel, below it down; the subsample
    // offset moves both.
    auto height = [&](OrthoEnd e) { return e == kUp ? 0.5 + offset : offset - 0.5; };
    if (!single(leftEnd) && !single(rightEnd)) return {0.0, 0.0};  // no step to revectorise
    // An end crossed both ways continues as the opposite of the other end: a Z over the line.
    if (leftEnd == kBoth) return columnArea({0.0, height(opposite(rightEnd))}, {d, height(rightEnd)}, left);
    if (rightEnd == kBoth) return columnArea({0.0, height(leftEnd)}, {d, height(opposite(leftEnd))}, left);
    const dvec2 mid(0.5 * d, 0.0);
    // An L: only the half of the line nearer its bent end is filtered, so that it meets the
    // unfiltered straight line (no crossing) at the other half.
    if (!single(rightEnd)) return left <= right ? columnArea({0.0, height(leftEnd)}, mid, left) : dvec2(0.0);
    if (!single(leftEnd)) return left >= right ? columnArea(mid, {d, height(rightEnd)}, left) : dvec2(0.0);
    dvec2 l = columnArea({0.0, height(leftEnd)}, mid, left), r = columnArea(mid, {d, height(rightEnd)}, left);
    if (leftEnd == rightEnd) return smoothU(d, l) + smoothU(d, r);  // a U
    // A Z. With an offset, pixels near its ends may see L patterns instead (a shorter search):
    // the whole line and its two halves are averaged so that neither jumps.
    dvec2 z = columnArea({0.0, height(leftEnd)}, {d, height(rightEnd)}, left);
    return offset != 0.0 ? 0.5 * (z + l + r) : z;
}

namespace {

// Exact fraction of the unit square with lower corner `p` strictly right of the directed line
// a→b (normal (b.y − a.y, a.x − b.x)): the square clipped by the half-plane (Sutherland–Hodgman),
// then the shoelace formula.
double squareFraction(dvec2 a, dvec2 b, dvec2 p) {
    const dvec2 n(b.y - a.y, a.x - b.x);
    if (n == dvec2(0.0)) return 1.0;
    auto side = [&](dvec2 q) { return glm::dot(n, q - a); };
    const std::array<dvec2, 4> square = {p, p + dvec2(1, 0), p + dvec2(1, 1), p + dvec2(0, 1)};
    std::array<dvec2, 8> poly;
    size_t count = 0;
    for (size_t i = 0; i < 4; ++i) {
        dvec2 u = square[i], v = square[(i + 1) % 4];
        double su = side(u), sv = side(v);
        if (su > 0.0) poly[count++] = u;
        if ((su > 0.0) != (sv > 0.0)) poly[count++] = u + (v - u) * (su / (su - sv));
    }
    double twice = 0.0;
    for (size_t i = 0; i < count; ++i) {
        dvec2 u = poly[i], v = poly[(i + 1) % count];
        twice += u.x * v.y - v.x * u.y;
    }
    return 0.5 * std::abs(twice);
}

// Where a diagonal line may start for each crossing code at its left end, and end (before
// + (d, d)) at its right end. A code names one crossing edge (1, 2) and fixes the end; with none
// (0) or both (3) the end is not known, and the two possible lines are averaged (AreaTex.py:
// "we calculate a blend of both possibilities"). With no crossing at either end the first pair
// is the line y = x, through (0, 0) or equally (1, 1).
std::vector<dvec2> diagStarts(int code) {
    switch (code) {
        case 1:
            return {{1, 0}};
        case 2:
            return {{1, 1}};
        case 0:
            return {{0, 0}, {1, 0}};
        default:
            return {{1, 1}, {1, 0}};
    }
}
std::vector<dvec2> diagEnds(int code) {
    switch (code) {
        case 1:
            return {{1, 1}};
        case 2:
            return {{1, 0}};
        case 0:
            return {{0, 0}, {1, 0}};
        default:
            return {{1, 1}, {1, 0}};
    }
}

}  // namespace

glm::dvec2 diagArea(int leftEnd, int rightEnd, double left, double right, glm::dvec2 offset) {
    const double d = left + right + 1.0;
    std::vector<dvec2> starts = diagStarts(leftEnd), ends = diagEnds(rightEnd);
    const size_t lines = std::max(starts.size(), ends.size());
    dvec2 sum(0.0);
    for (size_t i = 0; i < lines; ++i) {
        // The subsample offset moves only the ends that have a crossing edge.
        dvec2 a = starts[std::min(i, starts.size() - 1)] + (leftEnd > 0 ? offset : dvec2(0.0));
        dvec2 b = ends[std::min(i, ends.size() - 1)] + dvec2(d) + (rightEnd > 0 ? offset : dvec2(0.0));
        // The pixel on the line (lower corner (1 + left, left)) and its opposite across the edge.
        double own = squareFraction(a, b, dvec2(1.0 + left, left)), other = squareFraction(a, b, dvec2(1.0 + left, 1.0 + left));
        sum += dvec2(1.0 - own, other);
    }
    return sum / double(lines);
}

namespace {

uint8_t unorm8(double v) { return uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }

void putArea(std::vector<uint8_t>& tex, int x, int y, dvec2 a) {
    size_t i = (size_t(y) * kAreaWidth + size_t(x)) * 2;
    tex[i] = unorm8(a.x);
    tex[i + 1] = unorm8(a.y);
}

}  // namespace

std::vector<uint8_t> makeAreaTexture() {
    std::vector<uint8_t> tex(size_t(kAreaWidth) * kAreaHeight * 2, 0);
    constexpr OrthoEnd kEnds[4] = {kNone, kUp, kDown, kBoth};
    for (int k = 0; k < 7; ++k)
        for (OrthoEnd l : kEnds)
            for (OrthoEnd r : kEnds)
                for (int i = 0; i < kOrthoCell; ++i)
                    for (int j = 0; j < kOrthoCell; ++j)
                        putArea(tex, kOrthoCell * l + i, kSubsampleRows * k + kOrthoCell * r + j,
                                orthoArea(l, r, double(i * i), double(j * j), kOrthoOffsets[k]));
    for (int k = 0; k < 5; ++k)
        for (int l = 0; l < 4; ++l)
            for (int r = 0; r < 4; ++r)
                for (int i = 0; i < kDiagCell; ++i)
                    for (int j = 0; j < kDiagCell; ++j)
                        putArea(tex, 5 * kOrthoCell + kDiagCell * l + i, kSubsampleRows * k + kDiagCell * r + j,
                                diagArea(l, r, double(i), double(j), kDiagOffsets[k]));
    return tex;
}

int searchAdvance(unsigned crossing, unsigned along, bool rightward) {
    auto bit = [](unsigned e, int k) { return (e >> k & 1u) != 0; };
    // Crossing edges at the near column stop a rightward search before it steps there (they
    // are the left edges of the next pixels), a leftward one only after the first step.
    bool nearCrossed = bit(crossing, 1) || bit(crossing, 3), farCrossed = bit(crossing, 0) || bit(crossing, 2);
    if (!bit(along, 3) || (rightward && nearCrossed)) return 0;
    if (!bit(along, 2) || (rightward ? farCrossed : nearCrossed)) return 1;
    return 2;
}

namespace {

// The bilinear fetch the searches make (3/4 on the near column, 7/8 on the line's row) gives
// each set of four edges a distinct value: 32 × value = e0 + 3 e1 + 7 e2 + 21 e3.
int fetchCode(unsigned edges) { return int(edges & 1u) + 3 * int(edges >> 1 & 1u) + 7 * int(edges >> 2 & 1u) + 21 * int(edges >> 3 & 1u); }

// The edges whose fetch reads `code`/32, or -1 where no set of edges gives it.
int edgesOfCode(int code) {
    for (unsigned e = 0; e < 16; ++e)
        if (fetchCode(e) == code) return int(e);
    return -1;
}

}  // namespace

std::vector<uint8_t> makeSearchTexture() {
    std::vector<uint8_t> tex(size_t(kSearchWidth) * kSearchHeight, 0);
    // The full table is 66 × 33: x = 32 × the crossing fetch (+ 33 for rightward searches), y =
    // 32 × the fetch along the line. Fetches without the line's own edge at the near column
    // (y < 21) advance 0, so rows 17..32 suffice (a lookup below them reads row 17, also 0);
    // they are kept upside down: row = 32 − y.
    for (uint32_t row = 0; row < kSearchHeight; ++row)
        for (uint32_t col = 0; col < kSearchWidth; ++col) {
            bool rightward = col >= 33;
            int crossing = edgesOfCode(int(rightward ? col - 33 : col)), along = edgesOfCode(32 - int(row));
            if (crossing < 0 || along < 0) continue;
            tex[row * kSearchWidth + col] = uint8_t(127 * searchAdvance(unsigned(crossing), unsigned(along), rightward));
        }
    return tex;
}

const std::vector<uint8_t>& areaTexture() {
    static const std::vector<uint8_t> tex = makeAreaTexture();
    return tex;
}

const std::vector<uint8_t>& searchTexture() {
    static const std::vector<uint8_t> tex = makeSearchTexture();
    return tex;
}

}  // namespace afterglow::post::smaa
