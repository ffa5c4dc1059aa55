#include "raytrace/ray_tracer.h"

#include <atomic>
#include <cmath>
#include <limits>

#include "core/thread_pool.h"
#include "raytrace/optics.h"
#include "light_disc.h"
#include "shading.h"

namespace boxcast {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// A branch whose share of the pixel falls below this adds less than a tenth of an 8-bit level:
// it is not traced, so a glass path does not fork at every surface down to the bounce limit.
constexpr float kNegligibleWeight = 1e-4f;

class PathTracer {
 public:
  PathTracer(const TracedScene& scene, const Environment& environment, const TraceSettings& settings)
      : scene_(scene), environment_(environment), s_(settings), e_(settings.effects) {}

  // A ray in the open (outside every volume).
  glm::vec3 outside(glm::vec3 o, glm::vec3 d, float t_near, int bounces, float weight) const {
    if (bounces > s_.max_bounces) return environment_.radiance(d);
    const std::optional<SurfaceHit> hit = scene_.intersect(o, d, t_near, kInfinity);
    if (!hit) return environment_.radiance(d);
    return surface(*hit, d, bounces, weight);
  }

  // The colour leaving `hit` toward -d.
  glm::vec3 surface(const SurfaceHit& hit, glm::vec3 d, int bounces, float weight) const {
    const TracedObject& object = scene_.object(hit.object);
    const bool transparent = object.material && (e_.refraction || e_.absorption);
    const bool mirror = object.material && e_.reflection;
    const bool entering = glm::dot(hit.face_normal, d) < 0.0f;
    // Seen from outside, the normal faces the eye (the rasteriser's two-sided shading).
    const glm::vec3 n = glm::dot(hit.normal, d) > 0.0f ? -hit.normal : hit.normal;
    const glm::vec3 front = entering ? hit.face_normal : -hit.face_normal;  // the side d comes from
    const float offset = scene_.surfaceOffset(hit.object, hit.point);
    const float cos_i = std::max(0.0f, -glm::dot(d, n));
    const float reflectance = mirror ? schlickReflectance(cos_i, object.material->normalReflectance()) : 0.0f;
    glm::vec3 reflected(0.0f);
    if (reflectance * weight > kNegligibleWeight)
      reflected = reflectance *
                  outside(hit.point + offset * front, reflectDirection(d, n), 0.0f, bounces + 1, weight * reflectance);
    if (transparent && entering) {
      glm::vec3 t = d;
      const float eta = e_.refraction ? 1.0f / object.material->ior : 1.0f;
      // A shading normal can bend a grazing ray back out of the face; the face's own normal cannot.
      if (e_.refraction && (!refractDirection(d, n, eta, t) || glm::dot(t, hit.face_normal) >= 0.0f))
        refractDirection(d, hit.face_normal, eta, t);
      const float share = 1.0f - reflectance;
      glm::vec3 transmitted(0.0f);
      if (share * weight > kNegligibleWeight)
        transmitted = inside(hit.object, hit.point, hit.point - offset * hit.face_normal, t, bounces + 1, weight * share);
      return reflected + share * transmitted;
    }
    return reflected + (1.0f - reflectance) * lit(hit, d, n, front, offset);
  }

  // Blinn-Phong as the mesh shader computes it, the light's part scaled by the share of the
  // light's samples (light_disc.h; one for a hard light) whose shadow ray meets no caster. A
  // sample below the surface's horizon is not cast, as the impostor's search does not.
  glm::vec3 lit(const SurfaceHit& hit, glm::vec3 d, glm::vec3 n, glm::vec3 front, float offset) const {
    const glm::vec3 to_light = glm::normalize(s_.light.direction_to_light);
    glm::vec3 light_color = s_.light.color;
    if (e_.shadows || e_.self_shadowing) {
      const ShadowCasters casters = e_.shadows && e_.self_shadowing ? ShadowCasters::all
                                    : e_.shadows                    ? ShadowCasters::other_objects
                                                                    : ShadowCasters::same_object;
      const int samples = std::max(s_.light.shadow_samples, 1);
      int blocked = 0;
      for (int k = 0; k < samples; ++k) {
        const glm::vec3 l = shader::lightDiscSample(to_light, s_.light.angular_radius, k, samples);
        if (glm::dot(n, l) <= 0.0f) continue;
        // Leave from the side the light is on, so the ray does not start behind its own face.
        const glm::vec3 side = glm::dot(front, l) >= 0.0f ? front : -front;
        blocked += scene_.occluded(hit.point + offset * side, l, 0.0f, kInfinity, casters, hit.object);
      }
      light_color *= 1.0f - float(blocked) / float(samples);
    }
    return shader::shadeBlinnPhong(n, -d, to_light, hit.albedo, light_color, s_.light.ambient);
  }

  // A ray inside object `object`'s volume: it entered (or was reflected) at surface point `from`,
  // starts at o just inside, and leaves at the next face. The path it absorbs over is from `from`.
  glm::vec3 inside(uint32_t object_index, glm::vec3 from, glm::vec3 o, glm::vec3 d, int bounces, float weight) const {
    if (bounces > s_.max_bounces) return glm::vec3(0.0f);  // lost inside: absorbed
    const std::optional<SurfaceHit> hit = scene_.intersect(o, d, 0.0f, kInfinity);
    if (!hit) return environment_.radiance(d);  // an open mesh: the ray left through a hole
    const Material& m = *scene_.object(object_index).material;
    const glm::vec3 kept = e_.absorption ? beerLambert(m, glm::distance(from, hit->point)) : glm::vec3(1.0f);
    // The exit face, as seen from inside: its normal against d.
    const glm::vec3 n_in = glm::dot(hit->normal, d) > 0.0f ? -hit->normal : hit->normal;
    const glm::vec3 face_out = glm::dot(hit->face_normal, d) > 0.0f ? hit->face_normal : -hit->face_normal;
    const float offset = scene_.surfaceOffset(hit->object, hit->point);
    const float eta = e_.refraction ? m.ior : 1.0f;
    glm::vec3 t;
    bool leaves = refractDirection(d, n_in, eta, t);
    if (leaves && glm::dot(t, face_out) <= 0.0f) leaves = refractDirection(d, -face_out, eta, t);
    if (!leaves)  // total internal reflection: all of it stays inside
      return kept * inside(object_index, hit->point, hit->point - offset * face_out, reflectDirection(d, n_in),
                           bounces + 1, weight);
    // Schlick on the thinner side: the angle of the ray that leaves.
    const float reflectance =
        e_.reflection ? schlickReflectance(glm::dot(t, face_out), m.normalReflectance()) : 0.0f;
    glm::vec3 out(0.0f), back(0.0f);
    if ((1.0f - reflectance) * weight > kNegligibleWeight)
      out = outside(hit->point + offset * face_out, t, 0.0f, bounces + 1, weight * (1.0f - reflectance));
    if (reflectance * weight > kNegligibleWeight)
      back = inside(object_index, hit->point, hit->point - offset * face_out, reflectDirection(d, n_in), bounces + 1,
                    weight * reflectance);
    return kept * ((1.0f - reflectance) * out + reflectance * back);
  }

 private:
  const TracedScene& scene_;
  const Environment& environment_;
  const TraceSettings& s_;
  const TracedEffects& e_;
};

}  // namespace

CameraRay cameraRay(const Camera& camera, uint32_t width, uint32_t height, uint32_t x, uint32_t y) {
  const float tan_half = std::tan(glm::radians(camera.fov_y_degrees) * 0.5f);
  const float aspect = float(width) / float(height);
  const float ndc_x = 2.0f * (float(x) + 0.5f) / float(width) - 1.0f;
  const float ndc_y = 2.0f * (float(y) + 0.5f) / float(height) - 1.0f;  // -1 on the top row
  const glm::mat4 to_world = glm::inverse(camera.view());
  const glm::vec3 view_dir(ndc_x * aspect * tan_half, -ndc_y * tan_half, -1.0f);
  CameraRay ray;
  ray.origin = camera.eye;
  ray.direction = glm::normalize(glm::vec3(to_world * glm::vec4(view_dir, 0.0f)));
  ray.depth_per_t = 1.0f / glm::length(view_dir);  // view depth is the -z component
  // The rasteriser clips at view depth = near.
  ray.t_near = camera.near_plane / ray.depth_per_t;
  return ray;
}

glm::vec3 traceRadiance(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                        glm::vec3 o, glm::vec3 d, float t_near, int bounces) {
  return PathTracer(scene, environment, settings).outside(o, d, t_near, bounces, 1.0f);
}

TracedPixel tracePixel(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                       const CameraRay& ray) {
  const std::optional<SurfaceHit> hit = scene.intersect(ray.origin, ray.direction, ray.t_near, kInfinity);
  if (!hit) return {settings.background, kInfinity};
  const glm::vec3 c = PathTracer(scene, environment, settings).surface(*hit, ray.direction, 0, 1.0f);
  return {glm::vec4(c, 1.0f), hit->t * ray.depth_per_t};
}

TracedImage traceImage(const TracedScene& scene, const Environment& environment, const TraceSettings& settings,
                       const Camera& camera, uint32_t width, uint32_t height) {
  TracedImage image{width, height, std::vector<uint8_t>(size_t(width) * height * 4),
                    std::vector<float>(size_t(width) * height)};
  std::atomic<uint32_t> next_row{0};
  auto worker = [&](unsigned) {
    for (uint32_t y; (y = next_row.fetch_add(1)) < height;) {
      for (uint32_t x = 0; x < width; ++x) {
        const TracedPixel p = tracePixel(scene, environment, settings, cameraRay(camera, width, height, x, y));
        const size_t i = size_t(y) * width + x;
        image.view_depth[i] = p.view_depth;
        for (int c = 0; c < 4; ++c)  // UNORM8, as the colour target stores it
          image.rgba[4 * i + c] = uint8_t(std::lround(std::clamp(p.color[c], 0.0f, 1.0f) * 255.0f));
      }
    }
  };
  ThreadPool pool;
  pool.forEachWorker(std::min(ThreadPool::resolveThreads(settings.threads), std::max(height, 1u)), worker);
  return image;
}

}  // namespace boxcast
