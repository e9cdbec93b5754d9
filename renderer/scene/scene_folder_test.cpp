// Tests of the one rule for what a scene may read (scene_folder.h), on a real folder with real
// symlinks: what resolves inside is accepted, every way out is refused naming the URI.
#include "scene/scene_folder.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace mcrt {
namespace {

namespace fs = std::filesystem;

class SceneFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("mcrt_scene_folder_test_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "scene" / "sub");
    std::ofstream(root_ / "scene" / "mesh.bin") << "bytes";
    std::ofstream(root_ / "secret.bin") << "secret";
    fs::create_symlink(root_ / "secret.bin", root_ / "scene" / "out-link.bin");
    fs::create_symlink(root_ / "scene" / "mesh.bin", root_ / "scene" / "in-link.bin");
  }
  void TearDown() override { fs::remove_all(root_); }

  void expect_refused(std::string_view uri, const std::string& why) {
    const SceneFolder folder(root_ / "scene");
    try {
      folder.resolve(uri);
      ADD_FAILURE() << "accepted " << uri;
    } catch (const InputError& error) {
      EXPECT_EQ(error.where().rfind("uri \"", 0), 0u) << error.what();
      EXPECT_NE(std::string(error.what()).find(why), std::string::npos) << error.what();
    }
  }

  fs::path root_;
};

TEST_F(SceneFolderTest, PathsInsideResolveToTheCanonicalFile) {
  const SceneFolder folder(root_ / "scene" / "sub" / "..");
  const fs::path mesh = fs::canonical(root_ / "scene" / "mesh.bin");
  EXPECT_EQ(folder.resolve("mesh.bin"), mesh);
  EXPECT_EQ(folder.resolve("sub/../mesh.bin"), mesh);
  EXPECT_EQ(folder.resolve("./mesh.bin"), mesh);
  EXPECT_EQ(folder.resolve("in-link.bin"), mesh);
}

TEST_F(SceneFolderTest, EveryWayOutIsRefused) {
  expect_refused("../secret.bin", "outside");
  expect_refused("sub/../../secret.bin", "outside");
  expect_refused("out-link.bin", "outside");
  expect_refused((root_ / "secret.bin").string(), "absolute");
  expect_refused("data:/../../secret.bin", "data:");
  expect_refused("DATA:application/octet-stream;base64,AAAA", "data:");
  expect_refused("file:///etc/passwd", "scheme");
  expect_refused("", "non-empty");
  expect_refused(std::string_view("mesh.bin\0../x", 13), "non-empty");
  expect_refused("sub", "no such file");
  expect_refused("missing.bin", "no such file");
}

TEST_F(SceneFolderTest, RefusalsQuoteAShortPrefix) {
  const std::string long_uri = "../" + std::string(10000, 'a');
  const SceneFolder folder(root_ / "scene");
  try {
    folder.resolve(long_uri);
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_LT(std::string(error.what()).size(), 300u) << error.what();
  }
}

TEST(BufferDataUri, OnlyTheTwoBase64FormsOfTheSpec) {
  EXPECT_TRUE(is_buffer_data_uri("data:application/octet-stream;base64,AAAA"));
  EXPECT_TRUE(is_buffer_data_uri("data:application/gltf-buffer;base64,AAAA"));
  EXPECT_FALSE(is_buffer_data_uri("data:text/plain;base64,AAAA"));
  EXPECT_FALSE(is_buffer_data_uri("data:application/octet-stream,AAAA"));
  EXPECT_FALSE(is_buffer_data_uri("data:/../../etc/shadow"));
}

}  // namespace
}  // namespace mcrt
