// The image codec module (core/image_codec.h): OpenImageIO behind the ImageCodec interface. It is
// the only code that links OpenImageIO; the programs load it with dlopen.
#include <OpenImageIO/imageio.h>

#include "core/image_codec.h"

namespace boxcast {
namespace {

OIIO::TypeDesc typeOf(SampleType sample) {
  switch (sample) {
    case SampleType::UInt8: return OIIO::TypeDesc::UINT8;
    case SampleType::Half: return OIIO::TypeDesc::HALF;
    case SampleType::Float: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

SampleType sampleOf(OIIO::TypeDesc type) {
  if (type == OIIO::TypeDesc::HALF) return SampleType::Half;
  if (type == OIIO::TypeDesc::FLOAT || type == OIIO::TypeDesc::DOUBLE) return SampleType::Float;
  return SampleType::UInt8;
}

class OiioReader final : public ImageReader {
 public:
  explicit OiioReader(std::unique_ptr<OIIO::ImageInput> in) : in_(std::move(in)) {
    const OIIO::ImageSpec& spec = in_->spec();
    format_.width = spec.width;
    format_.height = spec.height;
    format_.channels = spec.nchannels;
    format_.sample = sampleOf(spec.format);
    format_.channel_names = spec.channelnames;
  }
  const ImageFormat& format() const override { return format_; }
  void readFloat(int channels, float* pixels) override {
    if (!in_->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels)) throw ImageCodecError(in_->geterror());
  }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  ImageFormat format_;
};

class OiioCodec final : public ImageCodec {
 public:
  void write(const std::filesystem::path& format_path, const std::filesystem::path& file_path, const ImageFormat& format,
             SampleType buffer, const void* pixels) const override {
    auto out = OIIO::ImageOutput::create(format_path.string());
    if (!out) throw ImageCodecError(OIIO::geterror(), true);
    OIIO::ImageSpec spec(format.width, format.height, format.channels, typeOf(format.sample));
    if (!format.channel_names.empty()) spec.channelnames = format.channel_names;
    // A pack is a function of its mesh and settings, byte for byte. OpenImageIO's OpenEXR and TIFF
    // writers stamp the time of writing into a spec without a DateTime; given one, they write that
    // instead, and an empty one records no time. (Its PNG and JPEG writers add none either way.)
    spec.attribute("DateTime", "");
    if (!out->open(file_path.string(), spec) || !out->write_image(typeOf(buffer), pixels) || !out->close())
      throw ImageCodecError(out->geterror());
  }
  std::unique_ptr<ImageReader> open(const std::filesystem::path& path) const override {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw ImageCodecError(OIIO::geterror());
    return std::make_unique<OiioReader>(std::move(in));
  }
};

}  // namespace
}  // namespace boxcast

extern "C" __attribute__((visibility("default"))) const boxcast::ImageCodec* boxcast_image_codec() {
  static const boxcast::OiioCodec codec;
  return &codec;
}
