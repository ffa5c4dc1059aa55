#include "baker/rig_frames.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>

#include "baker/mesh_loader.h"
#include "core/input_error.h"
#include "core/thread_pool.h"

namespace boxcast {

TriangleMesh posedMesh(const Rig& rig, const LocalPose& pose, const std::filesystem::path& source) {
  TriangleMesh mesh = rig.bind_mesh;
  mesh.positions = posedPositions(rig, pose);
  mesh.corner_normals.clear();
  return finishMesh(source, std::move(mesh), false);
}

namespace {

size_t keyCount(const Clip& clip) { return clip.vertex_keys.times.size(); }

}  // namespace

double loopPeriod(const Clip& clip) {
  if (keyCount(clip) < 2) return clip.duration_s;
  return clip.duration_s + clip.duration_s / double(keyCount(clip) - 1);
}

LocalPose sampleClipPose(const Rig& rig, size_t clip, double time_s, bool loop) {
  const Clip& c = rig.clips.at(clip);
  if (!loop || keyCount(c) < 2 || time_s <= c.duration_s) return samplePose(rig, clip, time_s);
  const double interval = loopPeriod(c) - c.duration_s;
  const float towards_first = float(std::clamp((time_s - c.duration_s) / interval, 0.0, 1.0));
  return blendPoses(samplePose(rig, clip, c.duration_s), samplePose(rig, clip, 0.0), towards_first);
}

ClipEntry clipEntryFor(const Clip& clip, int first_frame, double fps, bool loop) {
  if (!(fps > 0.0)) fps = keyCount(clip) >= 2 ? double(keyCount(clip) - 1) / clip.duration_s : 24.0;
  ClipEntry entry;
  entry.name = clip.name;
  entry.first_frame = first_frame;
  entry.loop = loop;
  const double span = loop ? loopPeriod(clip) : clip.duration_s;
  if (!(span > 0.0)) {
    entry.frame_count = 1;
    entry.frames_per_second = fps;
    return entry;
  }
  if (loop) {
    entry.frame_count = std::max(1, int(std::lround(span * fps)));
    entry.frames_per_second = entry.frame_count / span;
  } else {
    entry.frame_count = int(std::lround(span * fps)) + 1;
    entry.frames_per_second = (entry.frame_count - 1) / span;
  }
  return entry;
}

namespace {

std::string clipList(const Rig& rig) {
  std::string list;
  for (const Clip& c : rig.clips) list += (list.empty() ? "" : ", ") + c.name;
  return list.empty() ? "none" : list;
}

}  // namespace

RigFrames poseClipFrames(const Rig& rig, const std::filesystem::path& source, const std::vector<std::string>& names,
                         const std::vector<std::string>& once, double fps, int max_frames, unsigned threads) {
  std::vector<size_t> chosen;
  if (names.empty()) {
    for (size_t c = 0; c < rig.clips.size(); ++c) chosen.push_back(c);
  } else {
    for (const std::string& name : names) {
      const int c = rig.findClip(name);
      if (c < 0) throw InputError("--clips", "'" + name + "' is not a clip of " + source.string() + " (its clips: " + clipList(rig) + ")");
      chosen.push_back(size_t(c));
    }
  }
  if (chosen.empty()) throw InputError(source, "has no animation clips to bake");
  for (const std::string& name : once) {
    const int c = rig.findClip(name);
    if (c < 0 || std::find(chosen.begin(), chosen.end(), size_t(c)) == chosen.end())
      throw InputError("--once", "'" + name + "' is not a clip this bake holds (" + source.string() + ")");
  }
  RigFrames out;
  out.animation.source = "rig";
  // (clip, time, loop) of every frame, in table order.
  struct FrameTime {
    size_t clip;
    double time_s;
    bool loop;
  };
  std::vector<FrameTime> times;
  for (size_t c : chosen) {
    const bool loop = std::find(once.begin(), once.end(), rig.clips[c].name) == once.end();
    const ClipEntry entry = clipEntryFor(rig.clips[c], int(times.size()), fps, loop);
    for (int k = 0; k < entry.frame_count; ++k) times.push_back({c, k / entry.frames_per_second, loop});
    out.animation.clips.push_back(entry);
    if (int(times.size()) > max_frames)
      throw InputError("--clips", source.string() + ": the clips take more than " + std::to_string(max_frames) +
                                      " frames the atlas can hold at these resolutions; name fewer with --clips, or lower --fps or the resolution");
  }
  out.animation.frame_count = int(times.size());
  out.meshes.resize(times.size());
  // Frames pose independently: one per worker at a time, the first error kept.
  ThreadPool pool;
  const unsigned workers = ThreadPool::workersFor(threads, uint32_t(times.size()), 2);
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto body = [&](unsigned w) {
    for (uint32_t f = sliceBegin(uint32_t(times.size()), workers, w); f < sliceBegin(uint32_t(times.size()), workers, w + 1); ++f) {
      try {
        out.meshes[f] = posedMesh(rig, sampleClipPose(rig, times[f].clip, times[f].time_s, times[f].loop), source);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  pool.forEachWorker(workers, body);
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace boxcast
