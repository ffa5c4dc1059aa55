// Animation rigs read from real assets into core/rig.h's model: the node hierarchy and the bind
// mesh through assimp, as importAsset reads them (the same flattening, materials, uvs, colours and
// triangle order), with every vertex's influences; and the clips.
//
// The rest pose is the static import's mesh vertex for vertex wherever importAsset's placement is
// how the format poses the mesh at rest: unskinned meshes, morph targets at their defaults, MD2,
// and skins whose joints at rest are their bind pose. It is not where the file's skin says
// otherwise, and then the rig follows the format, as its viewers draw it, while importAsset places
// the unskinned mesh by its node: glTF inverse binds that are not the joints' rest, DirectX X
// (skinned vertices are in the model's space, the mesh's frame ignored), Collada (its bind shape
// matrix, not the node that instances the controller), an FBX whose nodes hold another frame than
// the bind pose.
//
// Where the clips come from:
//   glTF 2.0   the file's animations[], read by boxcast (gltf_animation.h: assimp 5.2.5 makes
//              every sampler linear and drops cubic-spline tangents);
//   Quake MD2  every frame of the file (md2_frames.h), keyed whole-mesh vertices;
//   FBX, Collada, X (and the other assimp formats)  assimp's aiAnimation node channels, linear.
#pragma once

#include <filesystem>

#include "baker/asset_import.h"
#include "core/rig.h"

namespace boxcast {

// Reads the rig of `path` (any assimp format of asset_formats.h). A file without animation gives
// a rig with no clips (callers check rig.clips.empty()), still with its nodes and influences.
//
//  - Skinned meshes: assimp's bones (mOffsetMatrix the inverse bind, each bone's joint the node of
//    its name), any number of weights per vertex, normalized to sum 1; a vertex no bone weighs
//    follows its mesh's node rigidly. A mesh without bones follows its node rigidly: one influence,
//    identity inverse bind, positions in the mesh's own space.
//  - Morph targets: each mesh's aiAnimMeshes, on the node that places the mesh (one target per
//    index on a node, over all the meshes it places), with their default weights.
//  - Clips: time shifted so that each clip starts at 0 (its earliest key, on any channel, is at
//    0: exporters key from frame 1, or from where the clip sat on a longer timeline, and the span
//    before it would hold a still pose); duration_s the last key's time after the shift. A clip
//    without a name is "clip<k>" (k its place in the file); a name used twice gets "_2", "_3"...
//    and a warning. assimp's ticks are seconds times mTicksPerSecond, 25 where it is 0 (assimp's
//    own default).
//  - model_from_root: what importAsset applies above the root (an FBX file's axes and units).
//
// InputError naming the file for what importAsset refuses, and for: a bone naming no node or a
// name several nodes share, weights that are NaN, negative or sum to 0 on a vertex, a channel
// naming no node, keys not increasing in time or not finite, a node transform that is not
// translation * rotation * scale (sheared), every malformed glTF sampler or skin attribute
// (gltf_skin_check.h) and MD2 header. glTF animations and skins and MD2 headers are read and
// checked before assimp sees the file, so that the error names the field. `strict` as for
// importAsset (missing textures, assimp's repairs), and a glTF second weight set refused.
//
// The bind mesh is what importAsset returns in the mesh's own spaces: not welded, no normals (each
// posed frame goes through finishMesh).
Rig importRig(const std::filesystem::path& path, bool strict);

// The rig of a reading that the static import (importAsset) may already have taken its mesh from:
// assimp reads nothing again (a bake reads its asset once). The same checks and errors, but those
// of the file's own glTF fields and MD2 header come after assimp's reading here; its repairs are
// said unless the static import of the reading said them.
Rig importRig(AssetScene& asset);

}  // namespace boxcast
