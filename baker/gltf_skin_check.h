// A glTF file's skin weights, checked before assimp reads them. Debian's assimp 5.2.5 reads
// JOINTS_0 and WEIGHTS_0 only; it reads the weights as floats whatever their component type (a
// normalized byte weight comes out as garbage), drops every weight of a primitive whose two counts
// differ, and drops weights that are not positive or name a joint past the skin, all without a
// word. What it would get wrong is refused here instead.
#pragma once

#include "baker/gltf_document.h"

namespace boxcast {

// For every primitive of every skinned node's mesh: InputError naming the file and the attribute
// for JOINTS_0 without WEIGHTS_0 (or the reverse), counts that differ, weights that are not floats,
// a weight NaN, infinite or negative, a vertex whose weights sum to 0, a weighted joint index past
// the skin's joints. A second set (JOINTS_1, more than four influences), which assimp ignores,
// warns naming the file (strict: InputError).
void checkGltfSkinWeights(const GltfDocument& doc, bool strict);

// What crashes assimp 5.2.5's glTF reader in a file the specification allows: a skin without
// inverseBindMatrices (it reads them through a null reference). InputError naming the skin.
void checkGltfSkinsForAssimp(const GltfDocument& doc);

}  // namespace boxcast
