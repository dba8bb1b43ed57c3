// URI percent-decoding and image path resolution (animopt/gltf/files.h).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "animopt/gltf/files.h"
#include "gltf_builder.h"

namespace animopt::gltf::testing {
namespace {

TEST(PercentDecode, DecodesEscapesOfEitherCase) {
  const PercentDecoded d = percentDecode("my%20model%2fa%2F%41.bin");
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(d.text, "my model/a/A.bin");
  EXPECT_EQ(d.bad_escape_at, std::string::npos);
  EXPECT_EQ(percentDecode("plain.bin").text, "plain.bin");
}

TEST(PercentDecode, RefuseStopsAtTheFirstBadEscape) {
  // '%' at 1 is followed by "2g": not two hex digits.
  const PercentDecoded d = percentDecode("a%2g%41", MalformedEscape::kRefuse);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.bad_escape_at, 1u);
  EXPECT_EQ(d.text, "a");
  // A '%' too near the end: "b%4" at 1, "%" at 0.
  EXPECT_EQ(percentDecode("b%4").bad_escape_at, 1u);
  EXPECT_EQ(percentDecode("%").bad_escape_at, 0u);
}

TEST(PercentDecode, KeepLeavesBadEscapesAsTheyAre) {
  const PercentDecoded d = percentDecode("a%2g%41%", MalformedEscape::kKeep);
  EXPECT_EQ(d.text, "a%2gA%");
  EXPECT_EQ(d.bad_escape_at, 1u);  // the first one, reported all the same
  EXPECT_EQ(percentDecode("100%", MalformedEscape::kKeep).text, "100%");
  EXPECT_EQ(percentDecode("x%20", MalformedEscape::kKeep).text, "x ");
}

// dir/img.png, dir/sub/in x.png, dir/link.png -> other/outside.png, other/outside.png.
class ImagePathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_.file("sub"));
    writeFile(dir_.file("img.png"), {1, 2, 3});
    writeFile(dir_.file("sub/in x.png"), {4});
    writeFile(other_.file("outside.png"), {5});
    ASSERT_EQ(::symlink(other_.file("outside.png").c_str(), dir_.file("link.png").c_str()), 0);
  }
  std::string canonical(const std::string& path) const { return std::filesystem::canonical(path).string(); }
  TempDir dir_, other_;
};

TEST_F(ImagePathTest, AFileInsideTheFolderResolves) {
  const ImagePath a = resolveImagePath(dir_.path(), "img.png");
  EXPECT_EQ(a.location, ImageLocation::kInside);
  EXPECT_EQ(a.name, "img.png");
  EXPECT_EQ(a.path, canonical(dir_.file("img.png")));
  const ImagePath b = resolveImagePath(dir_.path() + "/", "sub/in%20x.png");
  EXPECT_EQ(b.location, ImageLocation::kInside);
  EXPECT_EQ(b.name, "sub/in x.png");
  EXPECT_EQ(b.path, canonical(dir_.file("sub/in x.png")));
}

TEST_F(ImagePathTest, DotDotAbsoluteAndLinksOutAreRefused) {
  EXPECT_EQ(resolveImagePath(dir_.path(), "../" + std::filesystem::path(other_.path()).filename().string() +
                                              "/outside.png").location,
            ImageLocation::kOutside);
  EXPECT_EQ(resolveImagePath(dir_.path(), "sub/../img.png").location, ImageLocation::kOutside);  // a ".." part
  EXPECT_EQ(resolveImagePath(dir_.path(), other_.file("outside.png")).location, ImageLocation::kOutside);
  EXPECT_EQ(resolveImagePath(dir_.path(), dir_.file("img.png")).location, ImageLocation::kOutside);  // absolute
  EXPECT_EQ(resolveImagePath(dir_.path(), "link.png").location, ImageLocation::kOutside);
  EXPECT_EQ(resolveImagePath(dir_.path(), "").location, ImageLocation::kOutside);
  EXPECT_TRUE(resolveImagePath(dir_.path(), "link.png").path.empty());
}

TEST_F(ImagePathTest, DataRemoteAndMissing) {
  EXPECT_EQ(resolveImagePath(dir_.path(), "data:image/png;base64,AAAA").location, ImageLocation::kDataUri);
  EXPECT_EQ(resolveImagePath(dir_.path(), "https://example.com/a.png").location, ImageLocation::kRemote);
  const ImagePath missing = resolveImagePath(dir_.path(), "missing%2Epng");
  EXPECT_EQ(missing.location, ImageLocation::kNotFound);
  EXPECT_EQ(missing.name, "missing.png");
  EXPECT_EQ(resolveImagePath(dir_.path(), "sub").location, ImageLocation::kNotFound);  // a folder
}

// A .gltf naming two buffers (one a data URI, one twice), three images (one a data
// URI, one missing) beside the files of ImagePathTest.
TEST_F(ImagePathTest, ReferencedFilesListsBuffersThenImagesOnce) {
  const std::string json =
      R"({"asset":{"version":"2.0"},"buffers":[{"uri":"my%20data.bin","byteLength":1},)"
      R"({"uri":"data:application/octet-stream;base64,AA==","byteLength":1},{"uri":"my%20data.bin","byteLength":1}],)"
      R"("images":[{"uri":"sub/in%20x.png"},{"uri":"data:image/png;base64,AAAA"},{"uri":"missing.png"},)"
      R"({"uri":"img.png"},{"uri":"link.png"}]})";
  writeFile(dir_.file("a.gltf"), std::vector<uint8_t>(json.begin(), json.end()));
  writeFile(dir_.file("my data.bin"), {0});
  Result<std::vector<std::string>> files = referencedFiles(dir_.file("a.gltf"));
  ASSERT_TRUE(files.ok()) << files.status().message();
  EXPECT_EQ(files.value(), (std::vector<std::string>{dir_.file("my data.bin"), dir_.file("sub/in x.png"),
                                                     dir_.file("img.png")}));
  // A GLB names its files in its JSON chunk; a relative path gives relative names.
  const uint32_t length = uint32_t(json.size());
  std::vector<uint8_t> glb = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i) glb.push_back(uint8_t(length >> (8 * i)));
  glb.insert(glb.end(), {'J', 'S', 'O', 'N'});
  glb.insert(glb.end(), json.begin(), json.end());
  writeFile(dir_.file("a.glb"), glb);
  ASSERT_EQ(::chdir(dir_.path().c_str()), 0);
  files = referencedFiles("a.glb");
  ASSERT_TRUE(files.ok()) << files.status().message();
  EXPECT_EQ(files.value(), (std::vector<std::string>{"my data.bin", "sub/in x.png", "img.png"}));
  ASSERT_EQ(::chdir("/"), 0);
}

TEST(ReferencedFiles, UnreadableAndNotJson) {
  EXPECT_EQ(referencedFiles("/nonexistent/a.gltf").status().code(), StatusCode::kInvalidInput);
  TempDir dir;
  writeFile(dir.file("x.gltf"), {'[', ']'});
  EXPECT_EQ(referencedFiles(dir.file("x.gltf")).status().code(), StatusCode::kInvalidInput);
  writeFile(dir.file("t.glb"), {'g', 'l', 'T', 'F', 2, 0, 0, 0, 40, 0, 0, 0, 200, 0, 0, 0, 'J', 'S', 'O', 'N', '{'});
  EXPECT_NE(referencedFiles(dir.file("t.glb")).status().message().find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace animopt::gltf::testing
