#pragma once
// The channels of an AFF `k NAME { ... }` block (aff-format.md §5), module-internal.

#include <string>

#include "lvbrt/base/diagnostics.h"
#include "lvbrt/io/aff_cursor.h"
#include "lvbrt/scene/animation.h"

namespace lvbrt {

/// Reads the `transl`, `rot`, `scale` and `visibility` channels that follow the `{` of
/// `k name`, up to and including the closing `}`. Each channel may appear once; key times
/// that do not increase and rotation axes of non-unit length are warned about.
Animation read_keyframe_channels(AffCursor& cur, const std::string& name, const FileLoc& loc, Diagnostics& diag);

}  // namespace lvbrt
