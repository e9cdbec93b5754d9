#include "samplers/hashed_permutation.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace mcrt {
namespace {

// permutation_element's images, recorded from the version before PermutationDomain existed: the
// stratified, Latin hypercube and multijitter samplers' bits rest on them, so they must not move.
TEST(HashedPermutation, ImagesAreTheRecordedOnes) {
  struct Recorded {
    uint32_t count;
    uint64_t key;
    std::array<uint32_t, 4> images;  // of elements 0, 1, count / 2, count - 1
  };
  const Recorded recorded[] = {
      {2u, 0x0123456789abcdefull, {0u, 1u, 1u, 1u}},
      {2u, 0xfedcba9876543210ull, {1u, 0u, 0u, 0u}},
      {3u, 0x0123456789abcdefull, {0u, 2u, 2u, 1u}},
      {3u, 0xfedcba9876543210ull, {0u, 1u, 1u, 2u}},
      {5u, 0x0123456789abcdefull, {1u, 0u, 4u, 3u}},
      {5u, 0xfedcba9876543210ull, {3u, 2u, 4u, 0u}},
      {16u, 0x0123456789abcdefull, {14u, 3u, 11u, 2u}},
      {16u, 0xfedcba9876543210ull, {4u, 5u, 3u, 0u}},
      {100u, 0x0123456789abcdefull, {35u, 46u, 28u, 27u}},
      {100u, 0xfedcba9876543210ull, {30u, 34u, 98u, 81u}},
      {1000003u, 0x0123456789abcdefull, {909293u, 797811u, 594327u, 246753u}},
      {1000003u, 0xfedcba9876543210ull, {781097u, 816672u, 789094u, 749289u}},
      {2147483649u, 0x0123456789abcdefull, {929874606u, 738814413u, 692509118u, 694917916u}},
      {2147483649u, 0xfedcba9876543210ull, {331415949u, 146277255u, 1548041044u, 1433866274u}},
  };
  for (const Recorded& r : recorded) {
    const std::array<uint32_t, 4> elements = {0u, 1u, r.count / 2, r.count - 1};
    const PermutationDomain domain(r.count);
    for (size_t e = 0; e < elements.size(); ++e) {
      EXPECT_EQ(permutation_element(elements[e], r.count, r.key), r.images[e]) << "count " << r.count;
      EXPECT_EQ(domain.element(elements[e], r.key), r.images[e]) << "count " << r.count;
    }
  }
}

// A domain's element() is a permutation of 0..count-1 for every key, counts 1 and 2 included.
TEST(HashedPermutation, DomainElementsArePermutations) {
  for (uint32_t count : {1u, 2u, 3u, 4u, 7u, 16u, 17u, 100u, 257u}) {
    const PermutationDomain domain(count);
    EXPECT_EQ(domain.count(), count);
    for (uint64_t key : {0ull, 1ull, 0x9e3779b97f4a7c15ull, 0xffffffffffffffffull}) {
      std::vector<int> hits(count, 0);
      for (uint32_t e = 0; e < count; ++e) ++hits[domain.element(e, key)];
      for (uint32_t v = 0; v < count; ++v) EXPECT_EQ(hits[v], 1) << "count " << count << " image " << v;
    }
  }
}

}  // namespace
}  // namespace mcrt
