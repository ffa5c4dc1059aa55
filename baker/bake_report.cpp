#include "baker/bake_report.h"

#include <algorithm>
#include <cstdio>
#include <functional>

#include "baker/ray_scene.h"
#include "shaders/shared/cube_raycast.h"

namespace boxcast {
namespace {

constexpr int kLinearSteps = 96;
constexpr int kRefineSteps = 10;

std::vector<glm::vec3> viewDirections() {
  std::vector<glm::vec3> dirs;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f}) {
      glm::vec3 d(0.0f);
      d[a] = s;
      dirs.push_back(d);
    }
  for (int k = 0; k < 8; ++k)
    dirs.push_back(glm::normalize(glm::vec3(k & 1 ? 1.0f : -1.0f, k & 2 ? 1.0f : -1.0f, k & 4 ? 1.0f : -1.0f)));
  return dirs;
}

// Layers l0..l0+3 of a grid as RGBA texels (missing layers empty = 1, like the pack's files).
std::vector<glm::vec4> rgba(const PlanarLayers& g, int l0) {
  std::vector<glm::vec4> out(g.texelCount(), glm::vec4(1.0f));
  for (size_t t = 0; t < out.size(); ++t)
    for (int c = 0; c < 4; ++c)
      if (l0 + c < g.layer_count) out[t][c] = g.depth[t * g.layer_count + l0 + c];
  return out;
}

// `castBaked(eye_box, back_box)` returns the hit fraction on eye -> back, or a negative miss.
ReprojectionCheck compare(const TriangleMesh& mesh, const Box& box, int pixels,
                          const std::function<float(glm::vec3, glm::vec3)>& castBaked) {
  const RayScene rays(mesh);
  const float diagonal = box.diagonal();
  const glm::vec3 size = box.size();
  uint64_t both = 0, either = 0;
  std::vector<float> errors;
  const std::vector<glm::vec3> dirs = viewDirections();
  for (const glm::vec3& d : dirs) {
    const glm::vec3 helper = std::abs(d.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
    const glm::vec3 right = glm::normalize(glm::cross(helper, d)), up = glm::cross(d, right);
    for (int y = 0; y < pixels; ++y)
      for (int x = 0; x < pixels; ++x) {
        const float sx = ((static_cast<float>(x) + 0.5f) / static_cast<float>(pixels) - 0.5f) * diagonal;
        const float sy = ((static_cast<float>(y) + 0.5f) / static_cast<float>(pixels) - 0.5f) * diagonal;
        const glm::vec3 origin = box.centre() + sx * right + sy * up - d * diagonal;
        const float t_mesh = firstHit(rays, origin, d, 2.0f * diagonal);
        // Box coordinates are affine in model space: origin + s d <-> eye_box + s d_box.
        const glm::vec3 eye_box = box.toUnit(origin), d_box = d / size;
        const float s_in = shader::boxEntryT(eye_box, d_box), s_out = shader::boxExitT(eye_box, d_box);
        float t_baked = -1.0f;
        if (s_in < s_out) {
          const float f = castBaked(eye_box, eye_box + s_out * d_box);
          if (f >= 0.0f) t_baked = f * s_out;
        }
        const bool mesh_hit = t_mesh >= 0.0f, baked_hit = t_baked >= 0.0f;
        either += mesh_hit || baked_hit;
        if (mesh_hit && baked_hit) {
          ++both;
          errors.push_back(std::abs(t_baked - t_mesh) / diagonal);
        }
      }
  }
  ReprojectionCheck check;
  check.view_count = static_cast<int>(dirs.size());
  check.silhouette_iou = either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    check.median_depth_error = errors[errors.size() / 2];
    check.p99_depth_error = errors[std::min(errors.size() - 1, errors.size() * 99 / 100)];
  }
  return check;
}

}  // namespace

ReprojectionCheck checkPlanar(const TriangleMesh& mesh, const PlanarLayers& layers, const Box& box, int pixels) {
  // More than 4 layers: each RGBA set is marched on its own and the nearer hit kept. Inside is the
  // union of all pairs, and both marches sample the same points, so the first inside sample of the
  // union is the first of either.
  std::vector<std::vector<glm::vec4>> sets;
  for (int l0 = 0; l0 < layers.layer_count; l0 += 4) sets.push_back(rgba(layers, l0));
  return compare(mesh, box, pixels, [&](glm::vec3 eye, glm::vec3 back) {
    float best = -1.0f;
    for (const std::vector<glm::vec4>& set : sets) {
      const shader::LayerTexture tex{layers.resolution, layers.resolution, set.data()};
      const shader::PlanarHit hit =
          shader::castPlanarImpostor(tex, eye, back, 0.0f, layers.axis, kLinearSteps, kRefineSteps);
      if (hit.hit && (best < 0.0f || hit.t < best)) best = hit.t;
    }
    return best;
  });
}

ReprojectionCheck checkCube(const TriangleMesh& mesh, const CubeLayers& cube, const Box& box, int pixels) {
  // The shared march reads one RGBA texel (layers 0..3): the cube map's GPU layout.
  std::vector<std::vector<glm::vec4>> faces;
  shader::CubeLayerTexture tex;
  for (int f = 0; f < kCubeFaces; ++f) faces.push_back(rgba(cube.faces[f], 0));
  for (int f = 0; f < kCubeFaces; ++f) tex.faces[f] = {cube.resolution, cube.resolution, faces[f].data()};
  const glm::vec3 centre_box = box.toUnit(cube.centre), box_to_radius = box.size() / cube.radius;
  return compare(mesh, box, pixels, [&](glm::vec3 eye, glm::vec3 back) {
    const shader::CubeHit hit = shader::castCubeImpostor(tex, glm::vec4(1, 1, 0, 0), centre_box, box_to_radius, eye,
                                                         back, 0.0f, kLinearSteps, kRefineSteps);
    return hit.hit ? hit.t : -1.0f;
  });
}

std::string formatReport(const std::vector<RepresentationReport>& report) {
  std::string text;
  for (const RepresentationReport& r : report) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "  %-6s surface lost %.3f %%, max depth complexity %d, %d views: silhouette IoU %.4f, depth "
                  "error median %.5f p99 %.5f (of the box diagonal)\n",
                  r.representation.c_str(), 100.0 * r.lost_surface_fraction, r.max_depth_complexity, r.view_count,
                  r.silhouette_iou, r.median_depth_error, r.p99_depth_error);
    text += line;
  }
  return text;
}

}  // namespace boxcast
