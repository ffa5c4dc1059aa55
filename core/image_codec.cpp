// Loads the image codec module (core/image_codec.h) once, on a preload thread or on first use.
#include "core/image_codec.h"

#include <dlfcn.h>

#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <utility>

#include "core/input_error.h"

namespace boxcast {
namespace {

struct CodecLoad {
  std::mutex mutex;
  std::condition_variable loaded;
  bool started = false, done = false;
  const ImageCodec* codec = nullptr;
  std::string error;
  std::thread preload;  // joined by awaitImageCodecPreload
};

// Never destroyed: a preload thread may still be inside dlopen while the program exits (glibc's
// exit waits for the loader's lock, then this state must still be there for the thread).
CodecLoad& state() {
  static CodecLoad* load = new CodecLoad;
  return *load;
}

// BOXCAST_IMAGE_CODEC names another module (a test, a moved build); else the one this build made.
std::string modulePath() {
  const char* path = std::getenv("BOXCAST_IMAGE_CODEC");
  return path && *path ? path : BOXCAST_IMAGE_CODEC_PATH;
}

void load(CodecLoad& s) {
  const std::string path = modulePath();
  const ImageCodec* codec = nullptr;
  std::string error;
  // Lazy binding: of OpenImageIO's libraries' functions only the few a command calls get resolved.
  if (void* module = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL)) {
    using Entry = const ImageCodec* (*)();
    if (auto entry = reinterpret_cast<Entry>(dlsym(module, kImageCodecEntry)))
      codec = entry();
    else
      error = path + ": no entry point " + kImageCodecEntry;
  } else {
    const char* why = dlerror();
    error = why ? why : path + ": cannot be loaded";
  }
  std::lock_guard lock(s.mutex);
  s.codec = codec;
  s.error = "image support (OpenImageIO) could not be loaded: " + error;
  s.done = true;
  s.loaded.notify_all();
}

// True when the caller is the one to load.
bool claim(CodecLoad& s) {
  std::lock_guard lock(s.mutex);
  if (s.started) return false;
  s.started = true;
  return true;
}

}  // namespace

void preloadImageCodec() {
  CodecLoad& s = state();
  if (!claim(s)) return;
  std::thread preload([&s] { load(s); });
  std::lock_guard lock(s.mutex);
  s.preload = std::move(preload);
}

void awaitImageCodecPreload() {
  CodecLoad& s = state();
  std::thread preload;
  {
    std::unique_lock lock(s.mutex);
    s.loaded.wait(lock, [&] { return !s.started || s.done; });
    preload = std::move(s.preload);
  }
  // Past the load the thread still ends, and the loaded modules' thread-exit destructors run then.
  if (preload.joinable()) preload.join();
}

const ImageCodec& imageCodec() {
  CodecLoad& s = state();
  if (claim(s)) load(s);
  std::unique_lock lock(s.mutex);
  s.loaded.wait(lock, [&] { return s.done; });
  if (!s.codec) throw std::runtime_error(s.error);
  return *s.codec;
}

std::unique_ptr<ImageReader> openImage(const std::filesystem::path& path, const std::string& failure) {
  try {
    return imageCodec().open(path);
  } catch (const ImageCodecError& e) {
    throw InputError(path, failure + ": " + e.what());
  }
}

void readImagePixels(ImageReader& image, const std::filesystem::path& path, int channels, float* pixels,
                     const std::string& failure) {
  try {
    image.readFloat(channels, pixels);
  } catch (const ImageCodecError& e) {
    throw InputError(path, failure + ": " + e.what());
  }
}

}  // namespace boxcast
