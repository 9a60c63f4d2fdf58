#pragma once
// How far the viewer's camera moves per frame: by the real time the frame took, so motion is
// frame-rate independent at any rate this machine gives (lavapipe runs the viewer at 1-10 FPS),
// except across a stall (a shader reload, a renderer rebuild, the window dragged), which would
// otherwise jump the camera. A stall is a frame longer than max(1 s, 4× the median of the last
// 16 frames); it moves by that median instead. A slower rate that lasts (SSAA switched on) stops
// counting as a stall within a few frames, as the median follows it.
#include <deque>

namespace afterglow::view {

class FrameClock {
public:
    // `elapsed`: seconds since the last frame; returns the seconds to move by.
    double tick(double elapsed);

private:
    std::deque<double> recent_;
};

}  // namespace afterglow::view
