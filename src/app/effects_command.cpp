#include <fmt/format.h>

#include <cstdio>

#include "app/commands.h"
#include "post/registry.h"

namespace afterglow {

int runEffects(bool namesOnly) {
    if (namesOnly) {
        std::printf("%s\n", fmt::format("{}", fmt::join(post::effectNames(), " ")).c_str());
        return 0;
    }
    // In the default order: the name, the stage and what it does, then its variants.
    for (const post::Effect& e : post::effects()) {
        std::printf("%-12s %-8s %s\n", e.name.c_str(), post::stageName(e.stage), e.summary.c_str());
        if (!e.variants().empty())
            std::printf("%-21s %s: %s\n", "", e.variantKey.c_str(), fmt::format("{}", fmt::join(e.variants(), ", ")).c_str());
    }
    return 0;
}

}  // namespace afterglow
