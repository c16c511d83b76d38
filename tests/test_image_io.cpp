// test_image_io.cpp — PNG and raw frame files, and atomic writing.
#include <gtest/gtest.h>
#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mode13/image_io.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using testing::read_file;
using testing::TempDir;



struct DecodedPng {
  bool ok = false;
  uint32_t width = 0, height = 0;
  uint32_t file_format = 0;  // the format stored in the file, as libpng reports it
  std::vector<uint8_t> rgb;
};

// Decodes with libpng's simplified read API.
DecodedPng read_png(const std::string& path) {
  DecodedPng out;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  out.width = image.width;
  out.height = image.height;
  out.file_format = image.format;
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  out.ok = png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) != 0;
  png_image_free(&image);
  return out;
}

// A palette whose 256 colours are all different, so a wrong lookup cannot go unseen.
Palette distinct_palette() {
  Palette p;
  for (int i = 0; i < 256; ++i) {
    p.colors[i] = Rgb{static_cast<uint8_t>(i), static_cast<uint8_t>(255 - i),
                      static_cast<uint8_t>((i * 73 + 19) & 255)};
  }
  return p;
}

// Every index, in a pattern that differs from row to row and column to column.
Frame test_frame() {
  Frame f;
  for (int y = 0; y < kFrameHeight; ++y) {
    for (int x = 0; x < kFrameWidth; ++x) {
      f.row(y)[x] = static_cast<uint8_t>(x * 7 + y * 13 + (x * y) / 5);
    }
  }
  return f;
}

std::string io_error_message(const std::function<void()>& write) {
  try {
    write();
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no IoError)";
}

TEST(WritePng, DecodesToTheFrameThroughThePalette) {
  TempDir dir;
  const std::string path = dir.path() + "/frame.png";
  const Frame frame = test_frame();
  for (const Palette& palette : {distinct_palette(), default_palette()}) {
    write_png(path, frame, palette);
    const DecodedPng png = read_png(path);
    ASSERT_TRUE(png.ok);
    EXPECT_EQ(png.width, 320u);
    EXPECT_EQ(png.height, 200u);
    EXPECT_EQ(png.file_format, static_cast<uint32_t>(PNG_FORMAT_RGB));  // 8-bit RGB, no alpha
    ASSERT_EQ(png.rgb.size(), 320u * 200u * 3u);
    int mismatches = 0;
    for (int y = 0; y < kFrameHeight; ++y) {
      for (int x = 0; x < kFrameWidth; ++x) {
        const Rgb want = palette.colors[frame.at(x, y)];
        const uint8_t* got = &png.rgb[(static_cast<size_t>(y) * kFrameWidth + x) * 3];
        if (got[0] != want.r || got[1] != want.g || got[2] != want.b) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0);
  }
  EXPECT_EQ(dir.entries(), std::set<std::string>{"frame.png"});
}

TEST(WritePng, RgbOfAnySize) {
  TempDir dir;
  const std::string path = dir.path() + "/small.png";
  const std::vector<uint8_t> rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9,  //
                                    10, 11, 12, 200, 201, 202, 255, 0, 128};
  write_png_rgb(path, rgb.data(), 3, 2);
  const DecodedPng png = read_png(path);
  ASSERT_TRUE(png.ok);
  EXPECT_EQ(png.width, 3u);
  EXPECT_EQ(png.height, 2u);
  EXPECT_EQ(png.rgb, rgb);
}

TEST(WritePng, BadSizeThrowsAndWritesNothing) {
  TempDir dir;
  const std::string path = dir.path() + "/empty.png";
  const uint8_t rgb[3] = {1, 2, 3};
  EXPECT_THROW(write_png_rgb(path, rgb, 0, 1), IoError);
  EXPECT_THROW(write_png_rgb(path, nullptr, 1, 1), IoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteIndices, IsExactlyTheFrameBytes) {
  TempDir dir;
  const std::string path = dir.path() + "/frame.raw";
  const Frame frame = test_frame();
  write_indices(path, frame);
  const std::string bytes = read_file(path);
  ASSERT_EQ(bytes.size(), 64000u);
  EXPECT_EQ(std::string(frame.pixels.begin(), frame.pixels.end()), bytes);
  EXPECT_EQ(static_cast<uint8_t>(bytes[321]), frame.at(1, 1));
}

TEST(WriteFileAtomically, ReplacesAnExistingFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.path() + "/out.bin";
  std::ofstream(path) << "old contents that are longer than the new ones";
  write_file_atomically(path, std::string("new\0bytes", 9));
  EXPECT_EQ(read_file(path), std::string("new\0bytes", 9));
  write_file_atomically(path, "");
  EXPECT_EQ(read_file(path), "");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"out.bin"});
}

TEST(WriteFileAtomically, NewFileGetsTheUsualPermissions) {
  TempDir dir;
  const std::string path = dir.path() + "/perm.bin";
  const mode_t mask = umask(022);
  write_file_atomically(path, "x");
  umask(mask);
  struct stat st{};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(WriteFileAtomically, MissingDirectoryThrowsIoErrorNamingThePath) {
  const std::string path = "/nonexistent-dir/x.png";
  const std::string message =
      io_error_message([&] { write_png(path, Frame{}, default_palette()); });
  EXPECT_TRUE(message.starts_with(path + ": cannot write: ")) << message;
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-dir"));
  EXPECT_NE(io_error_message([&] { write_indices(path, Frame{}); }), "(no IoError)");
}

TEST(WriteFileAtomically, DirectoryAsTargetThrowsAndLeavesNoTemporary) {
  TempDir dir;
  const std::string target = dir.path() + "/frame.png";
  std::filesystem::create_directory(target);
  const std::string message =
      io_error_message([&] { write_png(target, test_frame(), default_palette()); });
  EXPECT_TRUE(message.starts_with(target + ": cannot write: ")) << message;
  EXPECT_EQ(dir.entries(), std::set<std::string>{"frame.png"});
  EXPECT_TRUE(std::filesystem::is_directory(target));
  EXPECT_TRUE(std::filesystem::is_empty(target));
}

TEST(WriteFileAtomically, ReadOnlyDirectoryThrowsAndKeepsTheOldFile) {
  if (geteuid() == 0) GTEST_SKIP() << "root can write into a read-only directory";
  TempDir dir;
  const std::string path = dir.path() + "/keep.raw";
  std::ofstream(path) << "old";
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_read |
                                               std::filesystem::perms::owner_exec);
  EXPECT_THROW(write_indices(path, test_frame()), IoError);
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all);
  EXPECT_EQ(read_file(path), "old");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"keep.raw"});
}

}  // namespace
}  // namespace mode13
