#include "core/limits.h"

namespace afterglow {
Limits& limits() {
    static Limits l;
    return l;
}
}  // namespace afterglow
