#include "app/frame_clock.h"

#include <algorithm>
#include <vector>

namespace afterglow::view {

double FrameClock::tick(double elapsed) {
    elapsed = std::max(elapsed, 0.0);
    double median = 1.0;  // before any history: only frames over a second count as stalls
    if (!recent_.empty()) {
        std::vector<double> sorted(recent_.begin(), recent_.end());
        std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
        median = sorted[sorted.size() / 2];
    }
    recent_.push_back(elapsed);
    if (recent_.size() > 16) recent_.pop_front();
    double stall = std::max(1.0, 4.0 * median);
    return elapsed > stall ? std::min(median, stall) : elapsed;
}

}  // namespace afterglow::view
