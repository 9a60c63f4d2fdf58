#pragma once
// Closed-form ambient occlusion of simple geometry, the value the ray-traced reference
// (analysis/raytrace.h) and the screen-space AO passes are checked against.
#include <algorithm>
#include <cmath>

namespace afterglow::test {

// A point on an infinite floor at distance d from an infinite perpendicular wall, occlusion counted
// within radius R (hard cutoff): cosine-weighted directions are uniform on the unit disk (Malley),
// and the ray toward the wall hits it within R iff its horizontal component toward the wall is
// >= d/R, a disk segment. Visibility = 1 - (acos(a) - a*sqrt(1-a^2))/pi, a = d/R (1 for a >= 1; 1/2 at the crease).
//
// Derivation: with the floor normal as z, Malley's method makes the unit direction
// (x, y, sqrt(1 - x^2 - y^2)) cosine-distributed when (x, y) is uniform on the unit disk. Let x
// point toward the wall. The ray reaches the wall's plane after a length s with s*x = d, so it
// is blocked within R iff x > 0 and d/x <= R, i.e. x >= a; the wall being infinite, every such
// ray does hit it, at height s*z <= R, and nothing else blocks a ray that leaves the floor
// upward. The blocked set is the segment of the unit disk beyond the chord x = a, of area
// acos(a) - a*sqrt(1 - a^2); the disk's area is pi. Checks: a = 0 gives pi/2 (half the disk:
// visibility 1/2), a = 1 gives 0.
inline double wallVisibility(double d, double R) {
    double a = std::clamp(d / R, 0.0, 1.0);
    const double pi = 3.14159265358979323846;
    return 1.0 - (std::acos(a) - a * std::sqrt(1.0 - a * a)) / pi;
}

}  // namespace afterglow::test
