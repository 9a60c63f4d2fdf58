#pragma once
// Limits that keep a hostile or broken file from exhausting host or GPU memory. Each is checked
// where the data arrives and gives a one-line error naming the file and the limit. Process-wide;
// tests lower them to exercise each check.
#include <cstddef>

namespace afterglow {

struct Limits {
    int maxImageSize = 16384;         // texels per side of any image read
    size_t maxVertices = 50'000'000;  // per scene
    size_t maxIndices = 150'000'000;  // per scene
    size_t maxInstances = 100'000;    // model instances per scene (nodes included)
    size_t maxModels = 10'000;        // entries in a scene file's "models"
    size_t maxLights = 256;
    int maxOutputSize = 16384;                // pixels per side of a render (SSAA included)
    size_t maxFileBytes = size_t(2) << 30;    // any file read (scene, model, image)
    double maxImportSeconds = 600;            // one model import (assimp), before it is given up as stuck
    size_t maxImportBytes = size_t(8) << 30;  // memory one model import may allocate
};

Limits& limits();

// Sets limits for a scope and restores them after (tests).
struct ScopedLimits {
    explicit ScopedLimits(const Limits& l) : saved(limits()) { limits() = l; }
    ~ScopedLimits() { limits() = saved; }
    Limits saved;
};

}  // namespace afterglow
