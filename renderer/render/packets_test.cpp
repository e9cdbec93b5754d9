// The packet queries the path tracer relies on, against one-ray-at-a-time Embree: 16-wide
// closest hits agree with rtcIntersect1, 16-wide occlusion is exact on segments whose answer
// is known, and the shadow batch counts a term exactly when its segment is clear.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "render/embree_scene.h"
#include "render/shadow_batch.h"
#include "scene/gltf_loader.h"

namespace mcrt {
namespace {

// Rays from the middle of the Cornell box, uniformly in direction, with their rtcIntersect1 hits.
struct ProbeRays {
  std::vector<glm::vec3> origins, directions;
  std::vector<SurfaceHit> hits;
  std::vector<bool> found;
};

ProbeRays probe_rays(const EmbreeScene& geometry, const glm::vec3& origin, int count) {
  std::mt19937 rng(11);
  std::normal_distribution<float> normal;
  ProbeRays probes;
  for (int i = 0; i < count; ++i) {
    const glm::vec3 direction = glm::normalize(glm::vec3(normal(rng), normal(rng), normal(rng)));
    SurfaceHit hit{};
    probes.found.push_back(geometry.intersect(origin, direction, hit));
    probes.origins.push_back(origin);
    probes.directions.push_back(direction);
    probes.hits.push_back(hit);
  }
  return probes;
}

glm::vec3 box_middle(const SceneData& scene) {
  glm::vec3 low(INFINITY), high(-INFINITY);
  for (const glm::vec3& p : scene.positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  return 0.5f * (low + high);
}

class PacketsTest : public ::testing::Test {
 protected:
  const SceneData scene = load_scene("configs/scenes/cornell-box.gltf");
  const EmbreeScene geometry{scene};
  const glm::vec3 middle = box_middle(scene);
  const ProbeRays probes = probe_rays(geometry, middle, 16 * 40 + 7);
};

TEST_F(PacketsTest, PacketClosestHitsAgreeWithSingleRays) {
  int found = 0;
  for (bool coherent : {false, true})
    // Full packets and a partial last one: lanes beyond `count` must not disturb the others.
    for (size_t first = 0; first < probes.origins.size(); first += kPacketSize) {
      const int count = int(std::min<size_t>(kPacketSize, probes.origins.size() - first));
      SurfaceHit hits[kPacketSize];
      bool hit_found[kPacketSize];
      geometry.intersect(&probes.origins[first], &probes.directions[first], count, coherent, hits, hit_found);
      for (int i = 0; i < count; ++i) {
        ASSERT_EQ(hit_found[i], probes.found[first + i]) << first + i;
        if (!hit_found[i]) continue;
        ++found;
        const SurfaceHit& single = probes.hits[first + i];
        EXPECT_EQ(hits[i].triangle, single.triangle) << first + i;
        EXPECT_NEAR(hits[i].distance, single.distance, 1e-5f * single.distance) << first + i;
        EXPECT_LT(glm::length(hits[i].point - single.point), 1e-5f * single.distance) << first + i;
      }
    }
  // The box is open toward the camera only: most probes hit a wall, in each of the two passes.
  EXPECT_GT(found, int(probes.origins.size()));
}

TEST_F(PacketsTest, PacketOcclusionIsExactOnKnownSegments) {
  // Half-way to the first hit is clear; twice as far goes through the wall.
  std::vector<Segment> segments;
  std::vector<bool> expected;
  for (size_t i = 0; i < probes.origins.size(); ++i) {
    if (!probes.found[i]) continue;
    for (float scale : {0.5f, 2.0f}) {
      segments.push_back({middle, middle + scale * probes.hits[i].distance * probes.directions[i]});
      expected.push_back(scale > 1.0f);
    }
  }
  ASSERT_GT(segments.size(), 2u * kPacketSize);
  for (size_t first = 0; first < segments.size(); first += kPacketSize) {
    const int count = int(std::min<size_t>(kPacketSize, segments.size() - first));
    bool occluded[kPacketSize];
    geometry.occluded(&segments[first], count, occluded);
    for (int i = 0; i < count; ++i) EXPECT_EQ(occluded[i], expected[first + i]) << first + i;
  }
}

TEST_F(PacketsTest, ShadowBatchCountsExactlyTheClearTerms) {
  // 37 terms: two full packets and a partial one; term i contributes i (and 100 i in green).
  const size_t wall = std::find(probes.found.begin(), probes.found.end(), true) - probes.found.begin();
  ASSERT_LT(wall, probes.found.size());
  ShadowBatch batch(geometry);
  double expected_clear_sum = 0.0, expected_first_ten = 0.0;
  for (uint32_t i = 0; i < 37; ++i) {
    const bool clear = i % 3 != 0;
    const float scale = clear ? 0.5f : 2.0f;
    const glm::vec3 to = middle + scale * probes.hits[wall].distance * probes.directions[wall];
    batch.add(middle, to, glm::vec3(float(i), 100.0f * float(i), 0.0f));
    if (clear) expected_clear_sum += i;
    if (clear && i < 10) expected_first_ten += i;
  }
  EXPECT_EQ(batch.size(), 37u);
  batch.trace_pending();
  EXPECT_EQ(batch.visible_sum(0, 37).x, expected_clear_sum);
  EXPECT_EQ(batch.visible_sum(0, 37).y, 100.0 * expected_clear_sum);
  EXPECT_EQ(batch.visible_sum(0, 10).x, expected_first_ten);
  EXPECT_EQ(batch.visible_sum(10, 10).x, 0.0);
  batch.clear();
  EXPECT_EQ(batch.size(), 0u);
  // A run after clear() starts on a fresh packet: term i again reads its own segment's
  // visibility (a lane left over from the last run would shift every term onto its
  // predecessor's). Here every fourth term is blocked.
  double expected_second_run = 0.0;
  for (uint32_t i = 0; i < 21; ++i) {
    const bool clear = i % 4 != 0;
    const glm::vec3 to = middle + (clear ? 0.5f : 2.0f) * probes.hits[wall].distance * probes.directions[wall];
    batch.add(middle, to, glm::vec3(float(i), 0.0f, 0.0f));
    if (clear) expected_second_run += i;
  }
  batch.trace_pending();
  EXPECT_EQ(batch.visible_sum(0, 21).x, expected_second_run);
  EXPECT_EQ(batch.visible_sum(4, 5).x, 0.0);  // term 4 alone: blocked
  EXPECT_EQ(batch.visible_sum(5, 6).x, 5.0);
}

}  // namespace
}  // namespace mcrt
