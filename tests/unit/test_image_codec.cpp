// The image codec module (core/image_codec.h): pixels survive a round trip in every sample type,
// failures say which kind they are, the program does not link OpenImageIO (the point of the
// module), and a program whose module is missing fails with one line and the internal status.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_fixture.h"
#include "core/image_codec.h"

namespace {

namespace fs = std::filesystem;
using boxcast::ImageCodecError;
using boxcast::ImageFormat;
using boxcast::SampleType;

class ImageCodecFiles : public boxcast::test::CliFixture {};

std::vector<float> readBack(const fs::path& path, ImageFormat& format) {
  auto in = boxcast::imageCodec().open(path);
  format = in->format();
  std::vector<float> pixels(static_cast<size_t>(format.width) * format.height * format.channels);
  in->readFloat(format.channels, pixels.data());
  return pixels;
}

TEST_F(ImageCodecFiles, PixelsSurviveARoundTripInEverySampleType) {
  // 3 x 2 pixels, 3 channels: values every type holds exactly (k / 255 is exact in 8 bits only).
  const std::vector<uint8_t> bytes = {0, 1, 2, 127, 128, 129, 253, 254, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90};
  boxcast::imageCodec().write(dir_ / "a.png", dir_ / "a.png", ImageFormat{3, 2, 3, SampleType::UInt8, {}},
                              SampleType::UInt8, bytes.data());
  ImageFormat format;
  std::vector<float> back = readBack(dir_ / "a.png", format);
  EXPECT_EQ(format.width, 3);
  EXPECT_EQ(format.height, 2);
  EXPECT_EQ(format.channels, 3);
  EXPECT_EQ(format.sample, SampleType::UInt8);
  for (size_t i = 0; i < bytes.size(); ++i) EXPECT_FLOAT_EQ(back[i], bytes[i] / 255.0f) << i;

  const std::vector<float> depth = {0.0f, 0.25f, 0.5f, 1.0f, 0.125f, 0.75f, -2.0f, 1024.0f};  // exact in half
  boxcast::imageCodec().write(dir_ / "h.exr", dir_ / "h.exr", ImageFormat{2, 1, 4, SampleType::Half, {}},
                              SampleType::Float, depth.data());
  back = readBack(dir_ / "h.exr", format);
  EXPECT_EQ(format.sample, SampleType::Half);
  EXPECT_EQ(back, depth);

  const std::vector<float> z = {0.1f, 1e-7f, 3.14159274f, 1e30f};  // not exact in half: float is kept
  boxcast::imageCodec().write(dir_ / "z.exr", dir_ / "z.exr", ImageFormat{4, 1, 1, SampleType::Float, {"Z"}},
                              SampleType::Float, z.data());
  back = readBack(dir_ / "z.exr", format);
  EXPECT_EQ(format.sample, SampleType::Float);
  EXPECT_EQ(format.channel_names, std::vector<std::string>{"Z"});
  EXPECT_EQ(back, z);
}

TEST_F(ImageCodecFiles, TheFormatComesFromTheFormatPathNotTheFileName) {
  const std::vector<uint8_t> rgb(2 * 2 * 3, 200);
  boxcast::imageCodec().write(dir_ / "final.png", dir_ / ".final.partial", ImageFormat{2, 2, 3, SampleType::UInt8, {}},
                              SampleType::UInt8, rgb.data());
  // A PNG under a name without its extension: the signature says so.
  std::FILE* f = std::fopen((dir_ / ".final.partial").c_str(), "rb");
  ASSERT_NE(f, nullptr);
  unsigned char magic[4] = {};
  EXPECT_EQ(std::fread(magic, 1, 4, f), 4u);
  std::fclose(f);
  EXPECT_EQ(magic[1], 'P');
  EXPECT_EQ(magic[2], 'N');
  EXPECT_EQ(magic[3], 'G');
}

TEST_F(ImageCodecFiles, FailuresSayWhetherTheFormatIsUnknown) {
  const std::vector<uint8_t> rgb(3, 0);
  try {
    boxcast::imageCodec().write(dir_ / "a.nosuchformat", dir_ / "a.nosuchformat",
                                ImageFormat{1, 1, 3, SampleType::UInt8, {}}, SampleType::UInt8, rgb.data());
    FAIL() << "wrote an unknown format";
  } catch (const ImageCodecError& e) {
    EXPECT_TRUE(e.unknownFormat()) << e.what();
  }
  try {
    boxcast::imageCodec().write(dir_ / "a.png", dir_ / "no_such_folder" / "a.png",
                                ImageFormat{1, 1, 3, SampleType::UInt8, {}}, SampleType::UInt8, rgb.data());
    FAIL() << "wrote into a missing folder";
  } catch (const ImageCodecError& e) {
    EXPECT_FALSE(e.unknownFormat()) << e.what();
  }
  write("junk.png", "not an image at all");
  EXPECT_THROW(boxcast::imageCodec().open(dir_ / "junk.png"), ImageCodecError);
  EXPECT_THROW(boxcast::imageCodec().open(dir_ / "missing.exr"), ImageCodecError);
}

// The module exists so that starting a program does not load OpenImageIO's ~260 libraries.
TEST(ImageCodecModule, TheProgramDoesNotLinkOpenImageIO) {
  const std::string cmd = std::string("readelf -d '") + BOXCAST_EXE + "'";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string dynamic;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) dynamic.append(buffer, n);
  ASSERT_EQ(pclose(pipe), 0) << cmd;
  ASSERT_NE(dynamic.find("(NEEDED)"), std::string::npos) << dynamic;  // readelf worked
  EXPECT_EQ(dynamic.find("OpenImageIO"), std::string::npos) << dynamic;
}

TEST_F(ImageCodecFiles, AMissingModuleIsOneLineAndAnInternalFailure) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const boxcast::test::CliRun r = boxcast("bake tri.obj -o out.pack", "BOXCAST_IMAGE_CODEC=/no/such/module.so");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find("image support (OpenImageIO) could not be loaded"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/no/such/module.so"), std::string::npos) << r.err;
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find("out"), std::string::npos) << "left behind: " << entry.path();
}

}  // namespace
