// glTF 2.0's skinned mesh attributes (specification section 3.7.3.3): JOINTS_n, unsigned byte or
// short indices into the skin's joints, and WEIGHTS_n, their weights, four per set.
#include "baker/gltf_skin_check.h"

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "baker/mesh_loader.h"
#include "core/input_error.h"

namespace boxcast {
using Json = nlohmann::json;
namespace {

constexpr int kFloatComponents = 5126;

std::string indexed(const char* array, size_t index) {
  return std::string(array) + "[" + std::to_string(index) + "]";
}

void checkPrimitive(const GltfDocument& doc, const Json& attributes, const std::string& field,
                    size_t joint_count, bool strict) {
  if (!attributes.is_object()) return;
  const bool joints = attributes.contains("JOINTS_0"), weights = attributes.contains("WEIGHTS_0");
  if (!joints && !weights) return;
  if (joints != weights)
    doc.fail(field,
             std::string(joints ? "JOINTS_0 without WEIGHTS_0" : "WEIGHTS_0 without JOINTS_0"));
  if (attributes.contains("JOINTS_1") || attributes.contains("WEIGHTS_1")) {
    const std::string what =
        "a second set of joints and weights (JOINTS_1), which assimp 5.2.5 does not read";
    if (strict) doc.fail(field, what);
    warnAboutMesh("boxcast: WARNING: " + doc.path().string() + ": " + field + ": " + what +
                  ": each vertex keeps its first four influences");
  }
  const Json& weight_ref = gltfMember(attributes, "WEIGHTS_0");
  const std::string weight_field = field + ".WEIGHTS_0", joint_field = field + ".JOINTS_0";
  const Json& accessors = gltfArray(doc, doc.json(), "accessors", "accessors");
  const size_t w = gltfIndex(doc, weight_ref, accessors.size(), weight_field, "accessor");
  const Json& component = gltfMember(accessors[w], "componentType");
  if (!component.is_number_integer() || component.get<int64_t>() != kFloatComponents)
    doc.fail(weight_field, "weights of componentType " + component.dump() +
                               ", which assimp 5.2.5 misreads (it takes skin weights for floats)");
  const std::vector<float> weight =
      doc.readFloats(weight_ref, weight_field, {"VEC4", Components::floats});
  const std::vector<float> joint = doc.readFloats(gltfMember(attributes, "JOINTS_0"), joint_field,
                                                  {"VEC4", Components::indices});
  if (weight.size() != joint.size())
    doc.fail(field, std::to_string(joint.size() / 4) + " JOINTS_0 and " +
                        std::to_string(weight.size() / 4) +
                        " WEIGHTS_0 (assimp would drop every weight)");
  for (size_t v = 0; 4 * v < weight.size(); ++v) {
    float sum = 0.0f;
    for (size_t k = 4 * v; k < 4 * v + 4; ++k) {
      if (!std::isfinite(weight[k]) || weight[k] < 0.0f)
        doc.fail(weight_field, "vertex " + std::to_string(v) + " has weight " +
                                   std::to_string(weight[k]) + " (NaN, infinite or negative)");
      if (weight[k] > 0.0f && joint[k] >= float(joint_count))
        doc.fail(joint_field, "vertex " + std::to_string(v) + " weighs joint " +
                                  std::to_string(int(joint[k])) + " of the skin's " +
                                  std::to_string(joint_count));
      sum += weight[k];
    }
    if (!(sum > 0.0f))
      doc.fail(weight_field, "vertex " + std::to_string(v) + "'s weights sum to 0");
  }
}

}  // namespace

void checkGltfSkinsForAssimp(const GltfDocument& doc) {
  const Json& skins = gltfArray(doc, doc.json(), "skins", "skins");
  for (size_t s = 0; s < skins.size(); ++s)
    if (gltfMember(skins[s], "inverseBindMatrices").is_null())
      doc.fail(
          indexed("skins", s),
          "no inverseBindMatrices (identities, as glTF allows), which assimp 5.2.5 cannot read");
}

void checkGltfSkinWeights(const GltfDocument& doc, bool strict) {
  checkGltfSkinsForAssimp(doc);
  const Json& nodes = gltfArray(doc, doc.json(), "nodes", "nodes");
  const Json& meshes = gltfArray(doc, doc.json(), "meshes", "meshes");
  const Json& skins = gltfArray(doc, doc.json(), "skins", "skins");
  std::set<std::pair<size_t, size_t>> checked;  // (mesh, skin): a mesh skinned twice alike once
  for (size_t g = 0; g < nodes.size(); ++g) {
    const Json& skin = gltfMember(nodes[g], "skin");
    const Json& mesh = gltfMember(nodes[g], "mesh");
    if (skin.is_null() || mesh.is_null()) continue;
    const std::string here = indexed("nodes", g);
    const size_t s = gltfIndex(doc, skin, skins.size(), here + ".skin", "skin");
    const size_t m = gltfIndex(doc, mesh, meshes.size(), here + ".mesh", "mesh");
    if (!checked.insert({m, s}).second) continue;
    const size_t joint_count =
        gltfArray(doc, skins[s], "joints", indexed("skins", s) + ".joints").size();
    const std::string mesh_field = indexed("meshes", m);
    const Json& primitives = gltfArray(doc, meshes[m], "primitives", mesh_field + ".primitives");
    for (size_t p = 0; p < primitives.size(); ++p)
      checkPrimitive(doc, gltfMember(primitives[p], "attributes"),
                     mesh_field + ".primitives[" + std::to_string(p) + "].attributes", joint_count,
                     strict);
  }
}

}  // namespace boxcast
