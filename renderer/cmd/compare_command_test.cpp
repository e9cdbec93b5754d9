#include "cmd/compare_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace mcrt {
namespace {

namespace fs = std::filesystem;

// Each test writes its EXRs into a folder of its own, removed afterwards.
class CompareCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::path(::testing::TempDir()) / ("mcrt_compare_" + std::string(test->name()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  // Writes a width x 1 EXR from per-pixel (R, G, B) plus an "spp" AOV the metrics must ignore.
  std::string write(const std::string& name, const std::vector<std::vector<float>>& rgb) {
    Image image{static_cast<int>(rgb.size()), 1, {"R", "G", "B", "spp"}, {}};
    for (const auto& pixel : rgb) {
      image.data.insert(image.data.end(), pixel.begin(), pixel.end());
      image.data.push_back(1000.0f);
    }
    const fs::path path = folder_ / name;
    write_exr(path, image);
    return path.string();
  }

  int run(const std::vector<std::string>& args) {
    out_.str("");
    errors_.str("");
    return compare_command(args, out_, errors_);
  }

  fs::path folder_;
  std::ostringstream out_, errors_;
};

TEST_F(CompareCommandTest, PrintsHandComputedMetricsAsOneJsonLine) {
  // d = test - reference over the six samples: 0.5, 0, 0, 0, 0, 1. By hand (docs/job.md):
  //   RMSE    = sqrt((0.25 + 1) / 6)                          = 0.456435...
  //   rel MSE = (0.25 / (0 + 0.01) + 1 / (1 + 0.01)) / 6      = 4.331683...
  //   MAE     = (0.5 + 1) / 6                                 = 0.25
  //   mean error = (0.5 + 1) / 6                              = 0.25
  //   display RMSE = sqrt(sRGB(0.5)^2 / 6), 2 and 1 both clamp = 0.300208...
  //   masked RMSE: null, the reference has no emitter_fraction channel
  const std::string test = write("test.exr", {{0.5f, 0.0f, 0.0f}, {1.0f, 1.0f, 2.0f}});
  const std::string reference = write("reference.exr", {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}});
  ASSERT_EQ(run({test, reference}), 0) << errors_.str();
  EXPECT_EQ(errors_.str(), "");
  const std::string line = out_.str();
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "exactly one line: " << line;
  const nlohmann::json metrics = nlohmann::json::parse(line);
  EXPECT_EQ(metrics.size(), 7u) << line;
  EXPECT_NEAR(metrics.at("rmse").get<double>(), 0.45643546458763845, 1e-12);
  EXPECT_NEAR(metrics.at("rel_mse").get<double>(), 4.3316831683168315, 1e-12);
  EXPECT_DOUBLE_EQ(metrics.at("mae").get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(metrics.at("mean_error").get<double>(), 0.25);
  EXPECT_NEAR(metrics.at("rmse_display").get<double>(), 0.7353569830524495 / std::sqrt(6.0), 1e-7);
  EXPECT_TRUE(metrics.at("rmse_masked").is_null());
  EXPECT_TRUE(metrics.at("rmse_masked_pixels").is_null());
}

TEST_F(CompareCommandTest, IdenticalImagesHaveZeroError) {
  const std::string image = write("same.exr", {{0.2f, 0.4f, 0.8f}});
  ASSERT_EQ(run({image, image}), 0) << errors_.str();
  const nlohmann::json metrics = nlohmann::json::parse(out_.str());
  EXPECT_EQ(metrics.at("rmse").get<double>(), 0.0);
  EXPECT_EQ(metrics.at("rel_mse").get<double>(), 0.0);
  EXPECT_EQ(metrics.at("mae").get<double>(), 0.0);
}

TEST_F(CompareCommandTest, WrongArgumentCountExitsTwo) {
  const std::string image = write("one.exr", {{0.0f, 0.0f, 0.0f}});
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{}, {image}, {image, image, image}}) {
    EXPECT_EQ(run(args), 2) << args.size() << " arguments";
    EXPECT_EQ(out_.str(), "");
    EXPECT_NE(errors_.str().find("expected two arguments"), std::string::npos) << errors_.str();
  }
}

TEST_F(CompareCommandTest, MissingFileExitsTwoNamingIt) {
  const std::string present = write("present.exr", {{0.0f, 0.0f, 0.0f}});
  const std::string absent = (folder_ / "absent.exr").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{absent, present}, {present, absent}}) {
    EXPECT_EQ(run(args), 2);
    EXPECT_EQ(out_.str(), "");
    EXPECT_NE(errors_.str().find(absent), std::string::npos) << errors_.str();
    EXPECT_NE(errors_.str().find("no such file"), std::string::npos) << errors_.str();
  }
}

TEST_F(CompareCommandTest, SizeMismatchExitsTwoNamingBothFilesAndSizes) {
  const std::string small = write("small.exr", {{0.0f, 0.0f, 0.0f}});
  const std::string wide = write("wide.exr", {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}});
  EXPECT_EQ(run({small, wide}), 2);
  EXPECT_EQ(out_.str(), "");
  const std::string message = errors_.str();
  EXPECT_NE(message.find(small), std::string::npos) << message;
  EXPECT_NE(message.find(wide), std::string::npos) << message;
  EXPECT_NE(message.find("1x1"), std::string::npos) << message;
  EXPECT_NE(message.find("2x1"), std::string::npos) << message;
}

}  // namespace
}  // namespace mcrt
