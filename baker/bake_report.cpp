#include "baker/bake_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "baker/layer_grid_bake.h"
#include "baker/ray_scene.h"
#include "core/coverage.h"
#include "shaders/shared/cube_raycast.h"
#include "shaders/shared/shading.h"

namespace boxcast {
namespace {

// The camera of the accuracy tests and `bench accuracy` (runtime/image_metrics.h, cameraFor): the box
// centre seen from 1.4 diagonals away with a 45 degree field of view, so that the report's figures
// are what those images measure.
constexpr float kViewDistanceDiagonals = 1.4f;
constexpr float kFovYDegrees = 45.0f;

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

// body(x, y) for every pixel of a view, rows handed to every core in turn (the bake's own loop).
void forEachPixel(int pixels, const std::function<void(int, int)>& body) {
  BakeStats unused;
  forEachTexel(
      pixels, 0,
      [&](int x, int y, CrossingCollector&) {
        body(x, y);
        return BakeStats{};
      },
      unused);
}

// The rays of the view from direction d: from the eye, through each pixel's centre. Looking down -d
// with Camera::up()'s rule: +y unless the view is along y.
struct ViewRay {
  glm::vec3 eye, dir;
};
class ViewRays {
 public:
  ViewRays(const Box& box, glm::vec3 d, int pixels)
      : pixels_(static_cast<float>(pixels)),
        tan_half_(std::tan(glm::radians(kFovYDegrees) * 0.5f)),
        eye_(box.centre() + d * (kViewDistanceDiagonals * box.diagonal())),
        forward_(-d) {
    const glm::vec3 helper = std::abs(forward_.y) > 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    right_ = glm::normalize(glm::cross(forward_, helper));
    up_ = glm::cross(right_, forward_);
  }
  ViewRay operator()(int x, int y) const {
    const float sx = (2.0f * (static_cast<float>(x) + 0.5f) / pixels_ - 1.0f) * tan_half_;
    const float sy = (1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / pixels_) * tan_half_;
    return {eye_, glm::normalize(forward_ + sx * right_ + sy * up_)};
  }

 private:
  float pixels_, tan_half_;
  glm::vec3 eye_, forward_, right_, up_;
};

// Cap flags of layers l0..l0+3 of a grid as RGBA texels (raycast.h, "Caps"); none without caps.
std::vector<glm::vec4> capRgba(const PlanarLayers& g, int l0) {
  std::vector<glm::vec4> out(g.cap.empty() ? 0 : g.texelCount(), glm::vec4(0.0f));
  for (size_t t = 0; t < out.size(); ++t)
    for (int c = 0; c < 4; ++c)
      if (l0 + c < g.layer_count) out[t][c] = float(g.cap[t * g.layer_count + l0 + c]) / float(kCapFlag);
  return out;
}

// Layers l0..l0+3 of a grid as RGBA texels, with the flags that let the CPU sampler skip filtering
// where every texel is empty (the march's decisions are unchanged: cpu_layer_texture.h), and their
// cap flags.
struct ReportTexture {
  std::vector<glm::vec4> texels;
  std::vector<unsigned char> empty_cells, empty_distance;
  std::vector<glm::vec4> depth_bounds, block_bounds;
  std::vector<glm::vec4> caps;
  int resolution = 0;
  ReportTexture(const PlanarLayers& g, int l0)
      : texels(rgba(g, l0)),
        empty_cells(shader::emptyFilterCells(g.resolution, g.resolution, texels.data())),
        empty_distance(shader::emptyCellDistance(g.resolution, g.resolution, empty_cells)),
        depth_bounds(shader::cellDepthBounds(g.resolution, g.resolution, texels.data())),
        caps(capRgba(g, l0)),
        resolution(g.resolution) {
    block_bounds = shader::blockDepthBounds(texture(), depth_bounds);
  }
  shader::LayerTexture texture() const {
    shader::LayerTexture t{resolution, resolution, texels.data(), empty_cells.data(), empty_distance.data(),
                           depth_bounds.data()};
    t.block_bounds = block_bounds.empty() ? nullptr : block_bounds.data();
    return t;
  }
  // The depth texture itself where there are no caps (the search then reads none).
  shader::LayerTexture capTexture() const {
    return caps.empty() ? texture() : shader::LayerTexture{resolution, resolution, caps.data()};
  }
};

// What the impostor shows at a pixel: the hit fraction on eye -> back (negative: a miss) and the
// baked albedo there.
struct BakedHit {
  float t = -1.0f;
  glm::vec3 albedo{0.0f};
  glm::vec3 normal{0.0f};  // model space, any length
};

// The runtime's default light (runtime/camera.h, Light), which the accuracy tests' images are lit
// by: the report shades both sides with it, so that its colour error is theirs.
const glm::vec3 kReportLightDirection = glm::normalize(glm::vec3(0.4f, 0.8f, 0.6f));
constexpr float kReportLightColor = 0.9f, kReportAmbient = 0.15f;

glm::vec3 shadeForReport(glm::vec3 normal, glm::vec3 view_dir, glm::vec3 albedo) {
  if (glm::dot(normal, normal) <= 0.0f) normal = -view_dir;
  return glm::clamp(shader::shadeBlinnPhong(normal, -view_dir, kReportLightDirection, albedo,
                                            glm::vec3(kReportLightColor), kReportAmbient),
                    0.0f, 1.0f);
}

// Bilinear, clamped to the edge, at uv in [0,1]^2 with texel centres at (i + 0.5) / R: the GPU's
// sampler over layer `layer` of a pack's albedo or normals (8-bit values filtered as stored).
glm::vec3 sampleLayer(const PlanarLayers& g, const std::vector<glm::vec3>& values, glm::vec2 uv, int layer) {
  const float x = uv.x * float(g.resolution) - 0.5f, y = uv.y * float(g.resolution) - 0.5f;
  const float x0 = std::floor(x), y0 = std::floor(y);
  const float fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) {
    i = std::clamp(i, 0, g.resolution - 1);
    j = std::clamp(j, 0, g.resolution - 1);
    return values[g.index(i, j, std::clamp(layer, 0, g.layer_count - 1))];
  };
  const int i = int(x0), j = int(y0);
  return glm::mix(glm::mix(at(i, j), at(i + 1, j), fx), glm::mix(at(i, j + 1), at(i + 1, j + 1), fx), fy);
}

// The albedo and normal a hit at `uv` of layer `layer` shades with.
void readSurface(const PlanarLayers& g, glm::vec2 uv, int layer, BakedHit& hit) {
  hit.albedo = g.albedo.empty() ? glm::vec3(kDefaultAlbedo) : sampleLayer(g, g.albedo, uv, layer);
  hit.normal = sampleLayer(g, g.normal, uv, layer);
}

// `castBaked(eye_box, back_box, pixel_angle)` returns what the impostor shows on eye -> back; the
// mesh's side comes from `views`.
ReprojectionCheck compare(const ReportViews& views,
                          const std::function<BakedHit(glm::vec3, glm::vec3, float)>& castBaked) {
  const Box& box = views.box;
  const int pixels = views.pixels;
  const float diagonal = box.diagonal();
  const glm::vec3 size = box.size();
  const float pixel_angle = 2.0f * std::tan(glm::radians(kFovYDegrees) * 0.5f) / static_cast<float>(pixels);
  const size_t count = size_t(pixels) * size_t(pixels);
  uint64_t both = 0, either = 0;
  std::vector<float> errors;
  ReprojectionCheck check;
  check.silhouette_iou = 1.0;
  const std::vector<glm::vec3> dirs = viewDirections();
  for (size_t v = 0; v < dirs.size(); ++v) {
    const std::vector<float>& mesh_t = views.mesh_t[v];
    std::vector<uint8_t> mesh_mask(count), baked_mask(count);
    std::vector<float> view_errors(count, -1.0f), colour_errors(count, -1.0f);
    const ViewRays rays(box, dirs[v], pixels);
    forEachPixel(pixels, [&](int x, int y) {
      const ViewRay ray = rays(x, y);
      const size_t p = size_t(y) * size_t(pixels) + size_t(x);
      // Box coordinates are affine in model space: eye + s dir <-> eye_box + s dir_box.
      const glm::vec3 eye_box = box.toUnit(ray.eye), d_box = ray.dir / size;
      const float s_in = shader::boxEntryT(eye_box, d_box), s_out = shader::boxExitT(eye_box, d_box);
      float t_baked = -1.0f;
      glm::vec3 albedo(0.0f), normal(0.0f);
      if (s_in < s_out) {
        const BakedHit hit = castBaked(eye_box, eye_box + s_out * d_box, pixel_angle);
        if (hit.t >= 0.0f) t_baked = hit.t * s_out, albedo = hit.albedo, normal = hit.normal;
      }
      mesh_mask[p] = mesh_t[p] >= 0.0f;
      baked_mask[p] = t_baked >= 0.0f;
      if (mesh_mask[p] && baked_mask[p]) {
        view_errors[p] = std::abs(t_baked - mesh_t[p]) / diagonal;
        const glm::vec3 d = glm::abs(shadeForReport(normal, ray.dir, albedo) - views.mesh_color[v][p]) * 255.0f;
        colour_errors[p] = (d.x + d.y + d.z) / 3.0f;
      }
    });
    uint64_t view_both = 0, view_either = 0, view_mesh = 0, colour_pixels = 0;
    double view_colour = 0.0;
    // Colour away from either silhouette, as runtime/image_metrics.h measures it.
    const std::vector<uint8_t> inside = sharedInterior(mesh_mask, baked_mask, pixels, pixels);
    for (size_t p = 0; p < count; ++p) {
      view_mesh += mesh_mask[p];
      view_both += mesh_mask[p] && baked_mask[p];
      view_either += mesh_mask[p] || baked_mask[p];
      if (view_errors[p] >= 0.0f) errors.push_back(view_errors[p]);
      if (inside[p] && colour_errors[p] >= 0.0f) view_colour += colour_errors[p], ++colour_pixels;
    }
    if (colour_pixels > 0) check.color_error = std::max(check.color_error, view_colour / double(colour_pixels));
    both += view_both;
    either += view_either;
    if (view_either > 0)
      check.silhouette_iou = std::min(check.silhouette_iou, double(view_both) / double(view_either));
    const CoverageDiff diff = coverageDiff(mesh_mask, baked_mask, pixels, pixels);
    if (view_mesh > 0) {
      check.hole_fraction = std::max(check.hole_fraction, double(diff.holes) / double(view_mesh));
      check.phantom_fraction = std::max(check.phantom_fraction, double(diff.phantoms) / double(view_mesh));
    }
  }
  check.view_count = static_cast<int>(dirs.size());
  check.pooled_iou = either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    check.median_depth_error = errors[errors.size() / 2];
    check.p99_depth_error = errors[std::min(errors.size() - 1, errors.size() * 99 / 100)];
  }
  return check;
}

}  // namespace

ReportViews reportViews(const TriangleMesh& mesh, const Box& box, int pixels) {
  return reportViews(RayScene(mesh), mesh, box, pixels);
}

ReportViews reportViews(const RayScene& rays, const TriangleMesh& mesh, const Box& box, int pixels) {
  ReportViews views{box, pixels, {}, {}};
  for (const glm::vec3& d : viewDirections()) {
    std::vector<float>& t = views.mesh_t.emplace_back(size_t(pixels) * size_t(pixels));
    std::vector<glm::vec3>& color = views.mesh_color.emplace_back(size_t(pixels) * size_t(pixels));
    const ViewRays view(box, d, pixels);
    forEachPixel(pixels, [&](int x, int y) {
      const ViewRay ray = view(x, y);
      const size_t p = size_t(y) * size_t(pixels) + size_t(x);
      const Crossing hit = firstCrossing(rays, ray.eye, ray.dir, 4.0f * box.diagonal());
      t[p] = hit.t;
      if (hit.t >= 0.0f) {
        const glm::vec3* n = &mesh.corner_normals[3 * size_t(hit.prim)];
        const glm::vec3 normal = (1.0f - hit.u - hit.v) * n[0] + hit.u * n[1] + hit.v * n[2];
        color[p] = shadeForReport(normal, ray.dir, mesh.albedoAt(hit.prim, hit.u, hit.v));
      }
    });
  }
  return views;
}

ReprojectionCheck checkPlanar(const TriangleMesh& mesh, const PlanarLayers& layers, const Box& box, int pixels) {
  return checkPlanar(reportViews(mesh, box, pixels), layers);
}

ReprojectionCheck checkCube(const TriangleMesh& mesh, const CubeLayers& cube, const Box& box, int pixels) {
  return checkCube(reportViews(mesh, box, pixels), cube);
}

ReprojectionCheck checkPlanar(const ReportViews& views, const PlanarLayers& layers) {
  const Box& box = views.box;
  // More than 4 layers: each RGBA set is marched on its own and the nearer hit kept. Inside is the
  // union of all pairs, and both marches sample the same points, so the first inside sample of the
  // union is the first of either.
  std::vector<ReportTexture> sets;
  for (int l0 = 0; l0 < layers.layer_count; l0 += 4) sets.emplace_back(layers, l0);
  const shader::LayerPyramid no_pyramid;  // the default search reads none
  const bool caps = !layers.cap.empty();
  return compare(views, [&](glm::vec3 eye, glm::vec3 back, float pixel_angle) {
    BakedHit best;  // the depth the nearer hit writes, as the shader picks it (by t)
    float best_t = 0.0f;
    int best_layer = 0;
    for (size_t s = 0; s < sets.size(); ++s) {
      const shader::LayerTexture tex = sets[s].texture();
      const shader::PlanarHit hit = shader::castPlanarImpostorSearchCaps(
          tex, no_pyramid, sets[s].capTexture(), caps, glm::vec4(1, 1, 0, 0), eye, back, 0.0f, layers.axis,
          shader::kDefaultSearchMethod, shader::kDefaultSearchLinearSteps, shader::kDefaultSearchRefineSteps,
          pixel_angle, box.size());
      if (hit.hit && (best.t < 0.0f || hit.t < best_t))
        best.t = hit.surface_t, best_t = hit.t, best_layer = hit.layer + 4 * int(s);
    }
    // The albedo where the surface lies, in the inside sample's layer (impostor_common.glsl).
    if (best.t >= 0.0f)
      readSurface(layers, glm::vec2(shader::toLayerSpace(glm::mix(eye, back, best.t), layers.axis)), best_layer, best);
    return best;
  });
}

ReprojectionCheck checkCube(const ReportViews& views, const CubeLayers& cube) {
  const Box& box = views.box;
  // The shared march reads one RGBA texel (layers 0..3, then 4..7 of an 8-layer cube map): the
  // cube map's GPU layout; the nearer hit of the two marches, as the shader keeps it.
  std::vector<std::vector<ReportTexture>> sets;
  std::vector<shader::CubeLayerTexture> textures, cap_textures;
  for (int l0 = 0; l0 < cube.layer_count; l0 += 4) {
    std::vector<ReportTexture>& faces = sets.emplace_back();
    for (int f = 0; f < kCubeFaces; ++f) faces.emplace_back(cube.faces[f], l0);
  }
  for (const std::vector<ReportTexture>& faces : sets) {
    shader::CubeLayerTexture& tex = textures.emplace_back();
    shader::CubeLayerTexture& flags = cap_textures.emplace_back();
    for (int f = 0; f < kCubeFaces; ++f) tex.faces[f] = faces[size_t(f)].texture();
    for (int f = 0; f < kCubeFaces; ++f) flags.faces[f] = faces[size_t(f)].capTexture();
  }
  const bool caps = !cube.faces[0].cap.empty();
  const glm::vec3 centre_box = box.toUnit(cube.centre), box_to_radius = box.size() / cube.radius;
  return compare(views, [&](glm::vec3 eye, glm::vec3 back, float pixel_angle) {
    BakedHit best;  // the depth the nearer hit writes, as the shader picks it (by t)
    float best_t = 0.0f;
    int best_layer = 0;
    for (size_t s = 0; s < textures.size(); ++s) {
      const shader::CubeHit hit = shader::castCubeImpostorSearchCaps(
          textures[s], cap_textures[s], caps, glm::vec4(1, 1, 0, 0), centre_box, box_to_radius, eye, back, 0.0f,
          shader::kDefaultSearchMethod, shader::kDefaultSearchLinearSteps, shader::kDefaultSearchRefineSteps,
          pixel_angle, box.size());
      if (hit.hit && (best.t < 0.0f || hit.t < best_t))
        best.t = hit.surface_t, best_t = hit.t, best_layer = hit.layer + 4 * int(s);
    }
    if (best.t >= 0.0f) {
      const shader::CubeCoord c = shader::cubeFaceUv((glm::mix(eye, back, best.t) - centre_box) * box_to_radius);
      readSurface(cube.faces[std::clamp(c.face, 0, kCubeFaces - 1)], c.uv, best_layer, best);
    }
    return best;
  });
}

bool meetsAccuracyBar(const ReprojectionCheck& c) {
  return c.silhouette_iou >= kIouBar && c.hole_fraction <= kHoleBar && c.median_depth_error <= kDepthErrorBar;
}

std::string shortfallWarning(const std::string& pack, const RepresentationReport& r, int layers, int resolution,
                             size_t open_edges) {
  if (meetsAccuracyBar(r)) return "";
  const bool cube = r.representation == "cube";
  std::string why;
  char part[96];
  if (r.silhouette_iou < kIouBar) {
    std::snprintf(part, sizeof part, "worst-view IoU %.4f < %.2f", r.silhouette_iou, kIouBar);
    why += part;
  }
  if (r.hole_fraction > kHoleBar) {
    std::snprintf(part, sizeof part, "%sholes %.2f %% > %.0f %%", why.empty() ? "" : ", ", 100.0 * r.hole_fraction,
                  100.0 * kHoleBar);
    why += part;
  }
  if (r.median_depth_error > kDepthErrorBar) {
    std::snprintf(part, sizeof part, "%smedian depth error %.4f > %.3f", why.empty() ? "" : ", ", r.median_depth_error,
                  kDepthErrorBar);
    why += part;
  }
  // Layers that dropped crossings lose whole parts; otherwise the parts are thinner than a texel.
  const bool layers_short = layers < 8 && r.lost_surface_fraction > 1e-3;
  const std::string fix = layers_short ? (cube ? "more layers: --cube-layers 8" : "more layers: --layers 8")
                          : cube       ? "more texels: --cube-resolution " + std::to_string(2 * resolution)
                                       : "more texels: --resolution " + std::to_string(2 * resolution);
  // An open mesh's caps are flagged to a texel (raycast.h, "Caps"): its holes' rims want finer
  // texels, or the holes closed.
  const std::string remedy = open_edges > 0 ? "the mesh is open (" + std::to_string(open_edges) +
                                                  " boundary edges): the likely fix is " + fix + ", or closing its holes"
                                            : "the likely fix is " + fix;
  return "WARNING: " + pack + ": " + r.representation + " falls short of the accuracy bar (" + why + "); " + remedy;
}

std::string surfaceDescription(uint64_t boundary_edges) {
  return boundary_edges == 0 ? "closed"
                             : "open, " + std::to_string(boundary_edges) +
                                   " boundary edges: inside by the generalized winding number";
}

std::string formatReport(const std::vector<RepresentationReport>& report) {
  std::string text;
  for (const RepresentationReport& r : report) {
    char line[384];
    std::snprintf(line, sizeof line,
                  "  %-6s surface lost %.3f %%, max depth complexity %d, %d views: worst-view IoU %.4f, holes "
                  "%.2f %%, depth error median %.5f p99 %.5f (of the box diagonal), colour error %.2f levels\n",
                  r.representation.c_str(), 100.0 * r.lost_surface_fraction, r.max_depth_complexity, r.view_count,
                  r.silhouette_iou, 100.0 * r.hole_fraction, r.median_depth_error, r.p99_depth_error, r.color_error);
    text += line;
  }
  const auto has = [&](const char* name) {
    return std::any_of(report.begin(), report.end(), [&](const RepresentationReport& r) { return r.representation == name; });
  };
  if (has("planar") && has("cube"))
    text += "  representation auto draws " + automaticRepresentation(report, true, true) + " (it measures better, or as well)\n";
  return text;
}

}  // namespace boxcast
