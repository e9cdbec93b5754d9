// The sampler-dimension map of render/dimensions.h, checked on real paths: a recording sampler
// runs under the real image loop and path tracer, on the Cornell box with depth > 1, NEE at
// every (diffuse) vertex, Russian roulette and branching, and no two requests of one camera
// sample (pixel, light, BSDF, roulette, at every vertex of every branch) may touch the same
// dimension. An overlap leaves the image unbiased, so no image test sees it; it only breaks the
// stratification that the sampler studies measure.
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/dimensions.h"
#include "render/embree_scene.h"
#include "render/job.h"
#include "render/lights.h"
#include "render/path_tracer.h"
#include "render/render_image.h"
#include "samplers/independent_sampler.h"
#include "scene/gltf_loader.h"

namespace mcrt {
namespace {

// An independent sampler that remembers, per camera sample, each request's first dimension
// and width (1 or 2), in request order.
class RecordingSampler final : public Sampler {
 public:
  struct Use {
    uint32_t dimension;
    uint32_t width;
  };
  using Key = std::tuple<uint32_t, uint32_t, uint32_t>;  // pixel x, pixel y, sample index

  explicit RecordingSampler(uint64_t seed) : values_(seed) {}
  double get_1d(const PixelSample& s, uint32_t dimension) const override {
    record(s, dimension, 1);
    return values_.get_1d(s, dimension);
  }
  glm::dvec2 get_2d(const PixelSample& s, uint32_t dimension) const override {
    record(s, dimension, 2);
    return values_.get_2d(s, dimension);
  }
  const std::map<Key, std::vector<Use>>& uses() const { return uses_; }

 private:
  void record(const PixelSample& s, uint32_t dimension, uint32_t width) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    uses_[Key{s.x, s.y, s.index}].push_back({dimension, width});
  }
  IndependentSampler values_;
  mutable std::mutex mutex_;
  mutable std::map<Key, std::vector<Use>> uses_;
};

TEST(DimensionMap, NoTwoUsesOfACameraSampleShareADimension) {
  for (int branching : {1, 3}) {
    const Job job = parse_job({{"scene", "configs/scenes/cornell-box.gltf"},
                               {"resolution", {6, 6}},
                               {"spp", 4},
                               {"integrator",
                                {{"max_depth", 6},
                                 {"nee", true},
                                 {"branching", branching},
                                 {"roulette", {{"mode", "fixed"}, {"p", 0.9}, {"start_depth", 0}}}}}});
    const SceneData scene = load_scene(job.scene);
    const EmbreeScene geometry(scene);
    const Lights lights(scene, geometry);
    const Camera camera(scene.cameras[0], int(job.width), int(job.height));
    const RecordingSampler sampler(3);
    const PathTracer tracer(scene, geometry, lights, sampler, job.integrator, glm::vec3(0.0f));
    RenderCounters counters;
    render_image(job, tracer, sampler, camera, 1, counters);

    ASSERT_EQ(sampler.uses().size(), size_t(6 * 6 * 4));
    uint32_t highest = 0, one_dimensional = 0;
    for (const auto& [key, uses] : sampler.uses()) {
      std::map<uint32_t, int> request_of;  // dimension -> index of the request that took it
      for (int r = 0; r < int(uses.size()); ++r) {
        for (uint32_t k = 0; k < uses[r].width; ++k) {
          const uint32_t dimension = uses[r].dimension + k;
          const auto [previous, inserted] = request_of.emplace(dimension, r);
          EXPECT_TRUE(inserted) << "branching " << branching << ", pixel " << std::get<0>(key) << ","
                                << std::get<1>(key) << " sample " << std::get<2>(key) << ": dimension "
                                << dimension << " taken by request " << previous->second << " (dim "
                                << uses[previous->second].dimension << ", width " << uses[previous->second].width
                                << ") and again by request " << r << " (dim " << uses[r].dimension << ", width "
                                << uses[r].width << ")";
          highest = std::max(highest, dimension);
        }
        one_dimensional += uses[r].width == 1;
      }
      // The film position comes first and takes dimensions 0-1, where every sampler is best
      // stratified (a literal, not kPixelDimension: the map itself is what is checked).
      EXPECT_EQ(uses.front().dimension, 0u);
      EXPECT_EQ(uses.front().width, 2u);
    }
    // The paths really went deep in every branch and rolled the roulette: the check was not vacuous.
    EXPECT_GT(highest, vertex_dimension(3, uint32_t(branching - 1), uint32_t(branching))) << branching;
    EXPECT_GT(one_dimensional, 100u) << branching;
    EXPECT_GT(counters.shadow_rays, 100u) << branching;
  }
}

}  // namespace
}  // namespace mcrt
