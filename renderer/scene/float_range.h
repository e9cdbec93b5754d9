#pragma once
// What single-precision tracing cannot resolve about a scene's geometry, for the result line
// (and so for `mcrt plan`, which shows the scene's warnings before anything runs), and the one
// exact rescaling the renderer applies before tracing. With both, and the ray offsets of
// render/ray_offset.h, the image does not depend on the scene's scale: the Cornell box renders
// the same image from 1e-12 to 1e12 (stability_test.cpp).
#include <string>
#include <vector>

#include "scene/scene_data.h"

namespace mcrt {

// Coordinates under float's smallest normal number (1.2e-38) are subnormal: they keep fewer
// than 24 bits, so the file's own geometry is rounded (scale_to_unit_extent cannot restore it).
inline constexpr double kSmallestNormal = 1.1754943508222875e-38;
// A triangle whose shortest edge spans fewer float steps than this at its coordinates is
// narrower than a few ray offsets (about 7 float steps each): rays leaving it or its
// neighbours may pass through it.
inline constexpr double kMinEdgeInFloatSteps = 16.0;

// One line per kind of trouble, with its count; empty for a scene float resolves.
std::vector<std::string> float_range_warnings(const SceneData& scene);

// The power of two that brings the extent of the scene's triangles into [1, 2): 1 for an
// empty or degenerate scene.
double unit_extent_scale(const SceneData& scene);

// Scales the scene's positions and camera positions by unit_extent_scale(), exactly (a power
// of two changes no digit of a float), so that the renderer traces every scene at the size where
// Embree's products of three coordinates stay far from float's underflow and overflow: the
// Cornell box in mm at scale 1e12 (coordinates 5.6e14) overflows them, at 1e-14 they are
// subnormal. The image is unchanged: radiance is independent of scale, and areas, distances
// and pdfs scale together. Returns the scale.
double scale_to_unit_extent(SceneData& scene);

}  // namespace mcrt
