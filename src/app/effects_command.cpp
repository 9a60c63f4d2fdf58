#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "app/commands.h"
#include "post/registry.h"

namespace afterglow {

int runEffects(bool namesOnly) {
    if (namesOnly) {
        std::printf("%s\n", fmt::format("{}", fmt::join(post::effectNames(), " ")).c_str());
        return 0;
    }
    // In the default order: the name, the stage and what it does, then its variants; the name
    // column as wide as the longest name.
    size_t width = 0;
    for (const post::Effect& e : post::effects()) width = std::max(width, e.name.size());
    for (const post::Effect& e : post::effects()) {
        std::printf("%s\n", fmt::format("{:<{}} {:<8} {}", e.name, width, post::stageName(e.stage), e.summary).c_str());
        if (!e.variants().empty())
            std::printf("%s\n", fmt::format("{:<{}} {}: {}", "", width + 9, e.variantKey, fmt::join(e.variants(), ", ")).c_str());
    }
    return 0;
}

}  // namespace afterglow
