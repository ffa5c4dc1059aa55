// Image files (PNG, EXR, ...) through OpenImageIO, which the programs do not link: it is loaded on
// first use, from a module of its own (core/image_codec_oiio.cpp, dlopen). Debian's OpenImageIO
// brings some 260 shared libraries (its plugins' codecs, GDAL, DICOM, OpenCV), and loading them at
// process start cost more than reading a 50k-triangle mesh; a command needs images only once it
// has read, baked or rendered something. preloadImageCodec() starts that load on a thread of its
// own as a command starts, so it overlaps the command's own work.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace boxcast {

enum class SampleType : uint8_t { UInt8, Half, Float };

// What an image file holds, or is to hold.
struct ImageFormat {
  int width = 0, height = 0, channels = 0;
  SampleType sample = SampleType::UInt8;
  std::vector<std::string> channel_names;  // empty: the file format's default names
};

// The codec's reason for a failure, without the file's name (the caller names the file and what
// it was for). `unknown_format`: no writer for the file name's extension.
class ImageCodecError : public std::runtime_error {
 public:
  explicit ImageCodecError(const std::string& why, bool unknown_format = false)
      : std::runtime_error(why), unknown_format_(unknown_format) {}
  bool unknownFormat() const { return unknown_format_; }

 private:
  bool unknown_format_;
};

// An opened image: its header is read, its pixels not yet (a caller checks the header first).
class ImageReader {
 public:
  virtual ~ImageReader() = default;
  virtual const ImageFormat& format() const = 0;
  // The first `channels` channels of every pixel, interleaved, as float. Throws ImageCodecError.
  virtual void readFloat(int channels, float* pixels) = 0;
};

class ImageCodec {
 public:
  virtual ~ImageCodec() = default;
  // Writes `pixels` (interleaved, of type `buffer`) to `file_path` as `format`, in the file format
  // that `format_path`'s extension names (they differ when writing under a temporary name).
  // Throws ImageCodecError.
  virtual void write(const std::filesystem::path& format_path, const std::filesystem::path& file_path,
                     const ImageFormat& format, SampleType buffer, const void* pixels) const = 0;
  // Throws ImageCodecError when the file cannot be opened as an image.
  virtual std::unique_ptr<ImageReader> open(const std::filesystem::path& path) const = 0;
};

// The codec's open() and readFloat() for a file the user gave: a failure is bad input, an
// InputError naming `path` with `failure` ("cannot read texture") and the codec's reason.
std::unique_ptr<ImageReader> openImage(const std::filesystem::path& path, const std::string& failure);
void readImagePixels(ImageReader& image, const std::filesystem::path& path, int channels, float* pixels,
                     const std::string& failure);

// The codec, loaded on the first call (waiting for a preload under way). Throws std::runtime_error
// when the module cannot be loaded: an installation fault, not bad input.
const ImageCodec& imageCodec();

// Starts loading the codec on a thread of its own and returns at once; a later imageCodec() waits
// for it. Calling it again, or after the codec is loaded, does nothing.
void preloadImageCodec();

// Waits until a preload under way has finished and its thread has ended (returns at once when
// none was started). A program must call it before it exits: exit() runs the static destructors
// while the preload thread may still be inside dlopen running the modules' static constructors, or
// past the load, ending, running the thread-exit destructors of the per-thread state those modules
// made, both of which read the state being torn down (ASan caught libproj's, under OpenImageIO,
// crashing a bad-input exit the first way, and once a crash the second way, whose report then hung
// on the loader's lock).
void awaitImageCodecPreload();

// The module's entry point, looked up by name after dlopen.
inline constexpr const char* kImageCodecEntry = "boxcast_image_codec";

}  // namespace boxcast
