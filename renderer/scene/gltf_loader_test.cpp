// Tests of the glTF loader: the shipped scenes load with exactly their data, every topology and
// transform rule of the glTF 2.0 spec, and bad input gives InputError naming the file.
// Runs from the project root (CTest's working directory), where configs/scenes lives.
#include "scene/gltf_loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "util/input_error.h"

namespace mcrt {
namespace {

const std::filesystem::path kScenes = "configs/scenes";

glm::dvec3 normal_of(const SceneData& scene, size_t triangle) {
  const glm::uvec3 t = scene.triangles[triangle];
  const glm::dvec3 a(scene.positions[t.x]), b(scene.positions[t.y]), c(scene.positions[t.z]);
  return glm::cross(b - a, c - a);  // counter-clockwise: points out of the front face
}

double area_of(const SceneData& scene, size_t triangle) {
  return 0.5 * glm::length(normal_of(scene, triangle));
}

glm::dvec3 centroid_of(const SceneData& scene, size_t triangle) {
  const glm::uvec3 t = scene.triangles[triangle];
  return (glm::dvec3(scene.positions[t.x]) + glm::dvec3(scene.positions[t.y]) +
          glm::dvec3(scene.positions[t.z])) / 3.0;
}

size_t material_named(const SceneData& scene, const std::string& name) {
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (scene.materials[i].name == name) return i;
  }
  ADD_FAILURE() << "no material " << name;
  return 0;
}

std::vector<size_t> triangles_with_material(const SceneData& scene, size_t material) {
  std::vector<size_t> found;
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    if (scene.triangle_material[i] == material) found.push_back(i);
  }
  return found;
}

void expect_vec3_near(glm::dvec3 actual, glm::dvec3 expected, double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

// ---------------------------------------------------------------------------------------------
// The Cornell box and its variants

TEST(CornellBox, HasThePublishedGeometry) {
  const SceneData scene = load_scene(kScenes / "cornell-box.gltf");
  // Floor, back, left, right: 2 each; ceiling around the light: 8; light: 2; blocks: 5 x 2 each.
  EXPECT_EQ(scene.triangles.size(), 38u);
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();

  const auto light = triangles_with_material(scene, material_named(scene, "light"));
  ASSERT_EQ(light.size(), 2u);
  double light_area = 0.0;
  for (size_t t : light) {
    light_area += area_of(scene, t);
    const glm::dvec3 n = glm::normalize(normal_of(scene, t));
    expect_vec3_near(n, {0.0, -1.0, 0.0}, 1e-12);  // emits downward only
    for (int v = 0; v < 3; ++v) EXPECT_EQ(scene.positions[scene.triangles[t][v]].y, 548.8f);
  }
  EXPECT_NEAR(light_area, 130.0 * 105.0, 1e-3);

  // The ceiling covers the rest of the 556 x 559.2 rectangle: no gap, no overlap.
  const auto white = triangles_with_material(scene, material_named(scene, "white"));
  double ceiling_area = 0.0;
  for (size_t t : white) {
    if (centroid_of(scene, t).y > 548.0) ceiling_area += area_of(scene, t);
  }
  EXPECT_NEAR(ceiling_area + light_area, 556.0 * 559.2, 1e-2);

  // Every wall faces into the box.
  const glm::dvec3 inside(278.0, 274.4, 279.6);
  for (const char* wall : {"red", "green"}) {
    for (size_t t : triangles_with_material(scene, material_named(scene, wall))) {
      EXPECT_GT(glm::dot(normal_of(scene, t), inside - centroid_of(scene, t)), 0.0) << wall;
    }
  }
}

TEST(CornellBox, HasThePublishedMaterials) {
  const SceneData scene = load_scene(kScenes / "cornell-box.gltf");
  ASSERT_EQ(scene.materials.size(), 4u);
  const Material& white = scene.materials[material_named(scene, "white")];
  const Material& red = scene.materials[material_named(scene, "red")];
  const Material& green = scene.materials[material_named(scene, "green")];
  const Material& light = scene.materials[material_named(scene, "light")];
  for (const Material* m : {&white, &red, &green, &light}) {
    EXPECT_EQ(m->kind, MaterialKind::lambertian) << m->name;
    EXPECT_FALSE(m->double_sided) << m->name;
  }
  expect_vec3_near(white.base_color, {0.73, 0.73, 0.73}, 1e-7);
  expect_vec3_near(red.base_color, {0.63, 0.065, 0.05}, 1e-7);
  expect_vec3_near(green.base_color, {0.14, 0.45, 0.091}, 1e-7);
  expect_vec3_near(light.base_color, {0.73, 0.73, 0.73}, 1e-7);
  expect_vec3_near(light.emission, {17.0, 12.0, 4.0}, 1e-5);
  EXPECT_FALSE(white.is_emissive());
}

TEST(CornellBox, HasThePublishedCamera) {
  const SceneData scene = load_scene(kScenes / "cornell-box.gltf");
  ASSERT_EQ(scene.cameras.size(), 1u);
  const glm::dmat4& m = scene.cameras[0].world_from_camera;
  expect_vec3_near(glm::dvec3(m[3]), {278.0, 273.0, -800.0}, 1e-9);
  expect_vec3_near(-glm::dvec3(m[2]), {0.0, 0.0, 1.0}, 1e-12);  // looks down local -Z
  expect_vec3_near(glm::dvec3(m[1]), {0.0, 1.0, 0.0}, 1e-12);
  EXPECT_NEAR(scene.cameras[0].yfov_radians, 2.0 * std::atan(12.5 / 35.0), 1e-12);
  // The red wall (x ~ 550) is on the image's left: opposite the camera's right axis.
  EXPECT_LT(glm::dot(glm::dvec3(m[0]), glm::dvec3(550.0, 273.0, 280.0) - glm::dvec3(m[3])), 0.0);
}

struct Variant {
  const char* file;
  double scale;
  double offset;
  double light_area;
  double light_red;
};

class CornellVariant : public testing::TestWithParam<Variant> {};

TEST_P(CornellVariant, BakesTheTransformIntoVerticesAndCamera) {
  const Variant v = GetParam();
  const SceneData scene = load_scene(kScenes / v.file);
  EXPECT_EQ(scene.triangles.size(), 38u);
  EXPECT_TRUE(scene.warnings.empty());
  const auto light = triangles_with_material(scene, material_named(scene, "light"));
  double area = 0.0;
  for (size_t t : light) area += area_of(scene, t);
  EXPECT_NEAR(area / v.light_area, 1.0, 1e-3) << v.file;  // float vertices: relative 1e-3
  EXPECT_NEAR(scene.materials[material_named(scene, "light")].emission.x / v.light_red, 1.0, 1e-6);
  const glm::dvec3 eye(scene.cameras.at(0).world_from_camera[3]);
  expect_vec3_near(eye, glm::dvec3(278.0, 273.0, -800.0) * v.scale + v.offset,
                   1e-9 * (v.scale * 800.0 + v.offset));
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, CornellVariant,
    testing::Values(Variant{"cornell-box-scale-1e-4.gltf", 1e-4, 0.0, 13650.0 * 1e-8, 17.0},
                    Variant{"cornell-box-scale-1e4.gltf", 1e4, 0.0, 13650.0 * 1e8, 17.0},
                    Variant{"cornell-box-offset-1e5.gltf", 1.0, 1e5, 13650.0, 17.0},
                    Variant{"cornell-box-tiny-light.gltf", 1.0, 0.0, 13650.0 * 1e-6, 17e6}));

TEST(CornellSpheres, HasAMirrorAndAGlassSphere) {
  const SceneData scene = load_scene(kScenes / "cornell-spheres.gltf");
  const Material& mirror = scene.materials[material_named(scene, "mirror")];
  const Material& glass = scene.materials[material_named(scene, "glass")];
  EXPECT_EQ(mirror.kind, MaterialKind::mirror);
  expect_vec3_near(mirror.base_color, {1.0, 1.0, 1.0}, 0.0);
  EXPECT_EQ(glass.kind, MaterialKind::dielectric);
  EXPECT_FLOAT_EQ(glass.ior, 1.5f);
  // The box without blocks (18) and two icospheres of 20 * 4^5 facets.
  EXPECT_EQ(scene.triangles.size(), 18u + 2u * 20480u);
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(ShippedScenes, AllLoadWithoutWarnings) {
  for (const char* file : {"furnace.gltf", "furnace-albedo-0.5.gltf", "furnace-cube.gltf",
                           "closed-sphere-albedo-0.5.gltf", "closed-box-albedo-0.99.gltf",
                           "disk-light.gltf"}) {
    const SceneData scene = load_scene(kScenes / file);
    EXPECT_FALSE(scene.triangles.empty()) << file;
    EXPECT_TRUE(scene.warnings.empty()) << file << ": " << scene.warnings.front();
    EXPECT_EQ(scene.cameras.size(), 1u) << file;
  }
}

TEST(ShippedScenes, ClosedEnclosuresFaceTheirCentre) {
  for (const char* file : {"closed-sphere-albedo-0.5.gltf", "closed-box-albedo-0.99.gltf"}) {
    const SceneData scene = load_scene(kScenes / file);
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
      ASSERT_GT(glm::dot(normal_of(scene, t), -centroid_of(scene, t)), 0.0) << file << " " << t;
    }
    EXPECT_TRUE(scene.materials.at(0).is_emissive());
  }
}

TEST(ShippedScenes, DiskLightFacesDownAndIsOutOfView) {
  const SceneData scene = load_scene(kScenes / "disk-light.gltf");
  const auto disk = triangles_with_material(scene, material_named(scene, "disk_light"));
  ASSERT_EQ(disk.size(), 256u);
  double area = 0.0;
  for (size_t t : disk) {
    EXPECT_LT(normal_of(scene, t).y, 0.0);
    area += area_of(scene, t);
  }
  EXPECT_NEAR(area, std::acos(-1.0) * 0.01, 1e-8);  // area-matched 256-gon of radius 0.1
  const PerspectiveCamera& camera = scene.cameras.at(0);
  const glm::dvec3 eye(camera.world_from_camera[3]);
  const glm::dvec3 view = -glm::dvec3(camera.world_from_camera[2]);
  // The image centre looks at the origin; the disk is further off-axis than the half diagonal.
  EXPECT_NEAR(glm::dot(view, glm::normalize(-eye)), 1.0, 1e-12);
  const double to_disk = std::acos(glm::dot(view, glm::normalize(glm::dvec3(0, 1, 0) - eye)));
  EXPECT_GT(to_disk, std::atan(std::sqrt(2.0) * std::tan(camera.yfov_radians / 2)) + 0.1);
}

TEST(ShippedScenes, BrokenGeometryLoadsWithCountedWarnings) {
  const SceneData scene = load_scene(kScenes / "broken-geometry.gltf");
  EXPECT_EQ(scene.triangles.size(), 2u);
  const std::vector<std::string> expected = {
      "1 images not decoded",
      "1 uses of unsupported extension KHR_materials_clearcoat ignored",
      "1 NORMAL attributes ignored (the renderer shades with geometric normals)",
      "2 triangles dropped: degenerate (zero area)",
      "2 triangles dropped: non-finite or absurd (|x| > 1e15) vertex",
      "1 textures ignored",
  };
  EXPECT_EQ(scene.warnings, expected);
}

// ---------------------------------------------------------------------------------------------
// Tiny binary glTF files built in the test

// One mesh of `positions` (xyz floats, optionally padded to `stride` bytes) drawn with `mode`,
// optionally indexed; `extra` is merged into the top-level JSON (null removes a key).
struct TinyGlb {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  int index_type = 5125;  // UNSIGNED_INT
  int mode = 4;
  size_t stride = 0;
  nlohmann::json extra = nlohmann::json::object();

  std::string bytes() const {
    std::string bin;
    const size_t element = stride ? stride : 12;
    const size_t vertices = positions.size() / 3;
    for (size_t v = 0; v < vertices; ++v) {
      std::string slot(element, '\0');
      std::memcpy(slot.data(), &positions[3 * v], 12);
      bin += slot;
    }
    const size_t index_size = index_type == 5121 ? 1 : index_type == 5123 ? 2 : 4;
    const size_t index_offset = bin.size();
    for (uint32_t index : indices) bin.append(reinterpret_cast<const char*>(&index), index_size);
    while (bin.size() % 4) bin += '\0';

    nlohmann::json primitive = {{"attributes", {{"POSITION", 0}}}, {"mode", mode}};
    nlohmann::json accessors = nlohmann::json::array(
        {{{"bufferView", 0}, {"componentType", 5126}, {"count", vertices}, {"type", "VEC3"}}});
    nlohmann::json views = nlohmann::json::array(
        {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", vertices * element}}});
    if (stride) views[0]["byteStride"] = stride;
    if (!indices.empty()) {
      primitive["indices"] = 1;
      accessors.push_back({{"bufferView", 1}, {"componentType", index_type},
                           {"count", indices.size()}, {"type", "SCALAR"}});
      views.push_back({{"buffer", 0}, {"byteOffset", index_offset},
                       {"byteLength", indices.size() * index_size}});
    }
    nlohmann::json gltf = {{"asset", {{"version", "2.0"}}},
                           {"scenes", {{{"nodes", {0}}}}},
                           {"nodes", {{{"mesh", 0}}}},
                           {"meshes", {{{"primitives", {primitive}}}}},
                           {"accessors", accessors},
                           {"bufferViews", views},
                           {"buffers", {{{"byteLength", bin.size()}}}}};
    gltf.merge_patch(extra);
    return glb(gltf.dump(), bin);
  }

  // glTF 2.0 spec, 4.4: header, JSON chunk (space-padded), BIN chunk (zero-padded).
  static std::string glb(std::string json, const std::string& bin) {
    while (json.size() % 4) json += ' ';
    std::string out = "glTF";
    auto u32 = [&out](uint32_t value) { out.append(reinterpret_cast<const char*>(&value), 4); };
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<uint32_t>(json.size()));
    out += "JSON" + json;
    u32(static_cast<uint32_t>(bin.size()));
    out += std::string("BIN\0", 4) + bin;
    return out;
  }
};

// Expects InputError whose message names `where` (the file) and contains `part`.
void expect_input_error(const std::function<void()>& load_it, const std::string& where,
                        const std::string& part) {
  try {
    load_it();
    ADD_FAILURE() << "no InputError; expected one about " << part;
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), where);
    EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
}

// A unit quad in z = 0 as four corners, counter-clockwise seen from +z.
const std::vector<float> kQuadCorners = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

SceneData load(const TinyGlb& file) { return load_scene_from_memory(file.bytes(), "."); }

void expect_all_face_plus_z(const SceneData& scene) {
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const glm::dvec3 n = glm::normalize(normal_of(scene, t));
    expect_vec3_near(n, {0.0, 0.0, 1.0}, 1e-6);
  }
}

TEST(Topology, NonIndexedTriangles) {
  TinyGlb file;
  file.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
  const SceneData scene = load(file);
  ASSERT_EQ(scene.triangles.size(), 2u);
  expect_all_face_plus_z(scene);
  EXPECT_EQ(scene.warnings, std::vector<std::string>{
                                "1 primitives without a material: white Lambertian 0.8"});
  ASSERT_EQ(scene.materials.size(), 1u);
  expect_vec3_near(scene.materials[0].base_color, {0.8, 0.8, 0.8}, 1e-7);
}

TEST(Topology, IndexedWithEveryIndexWidth) {
  for (int index_type : {5121, 5123, 5125}) {
    TinyGlb file;
    file.positions = kQuadCorners;
    file.indices = {0, 1, 2, 0, 2, 3};
    file.index_type = index_type;
    const SceneData scene = load(file);
    ASSERT_EQ(scene.triangles.size(), 2u) << index_type;
    EXPECT_EQ(scene.triangles[1], glm::uvec3(0, 2, 3)) << index_type;
    expect_all_face_plus_z(scene);
  }
}

TEST(Topology, StripAlternatesWindingSoAllFacesStayFront) {
  TinyGlb file;
  // A zig-zag strip of three quads' worth: 0-1 bottom, 2-3 next, ...
  file.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0};
  file.mode = 5;
  const SceneData scene = load(file);
  ASSERT_EQ(scene.triangles.size(), 4u);
  expect_all_face_plus_z(scene);
}

TEST(Topology, FanAroundTheFirstVertex) {
  TinyGlb file;
  file.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0};
  file.mode = 6;
  const SceneData scene = load(file);
  ASSERT_EQ(scene.triangles.size(), 3u);
  for (const glm::uvec3& t : scene.triangles) EXPECT_EQ(t.z, 0u);
  expect_all_face_plus_z(scene);
}

TEST(Topology, ByteStrideIsHonoured) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.indices = {0, 1, 2, 0, 2, 3};
  file.stride = 20;
  const SceneData scene = load(file);
  ASSERT_EQ(scene.positions.size(), 4u);
  expect_vec3_near(scene.positions[2], {1.0, 1.0, 0.0}, 0.0);
  expect_vec3_near(scene.positions[3], {0.0, 1.0, 0.0}, 0.0);
}

TEST(Topology, PointsAndLinesAreSkippedWithAWarning) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"mode", 1}},
                                             {{"attributes", {{"POSITION", 0}}}, {"mode", 6}}}}}}}};
  const SceneData scene = load(file);
  EXPECT_EQ(scene.triangles.size(), 2u);
  EXPECT_EQ(scene.warnings.front(), "1 non-triangle primitives (points, lines) ignored");
  file.extra = {{"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"mode", 0}}}}}}}};
  expect_input_error([&] { load(file); }, "<memory>", "no triangles");
}

TEST(Transforms, ChildrenComposeParentTrsAndMatrix) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"scenes", {{{"nodes", {1}}}}},
                {"nodes",
                 {{{"mesh", 0}, {"translation", {0, 0, 5}}},
                  {{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1}}, {"children", {0}}}}}};
  const SceneData scene = load(file);
  // world = matrix(scale 2, then +10 x) * translate(0, 0, 5): corner (1, 1, 0) -> (12, 2, 10).
  expect_vec3_near(scene.positions[2], {12.0, 2.0, 10.0}, 1e-6);
  expect_all_face_plus_z(scene);
}

TEST(Transforms, RotationQuaternionIsApplied) {
  TinyGlb file;
  file.positions = kQuadCorners;
  const double half = std::sqrt(0.5);  // 90 degrees about +y: +x -> -z, +z -> +x
  file.extra = {{"nodes", {{{"mesh", 0}, {"rotation", {0, half, 0, half}}}}}};
  const SceneData scene = load(file);
  expect_vec3_near(scene.positions[1], {0.0, 0.0, -1.0}, 1e-6);
  expect_vec3_near(glm::normalize(normal_of(scene, 0)), {1.0, 0.0, 0.0}, 1e-6);
}

TEST(Transforms, MirroringNodeKeepsFrontFacesFront) {
  TinyGlb file;
  file.positions = kQuadCorners;
  // Mirror in z: the quad's front (+z) becomes -z. The winding flip keeps it the front.
  file.extra = {{"nodes", {{{"mesh", 0}, {"scale", {1, 1, -1}}, {"translation", {0, 0, 3}}}}}};
  const SceneData scene = load(file);
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    expect_vec3_near(glm::normalize(normal_of(scene, t)), {0.0, 0.0, -1.0}, 1e-6);
  }
  // Without the flip, a mirror in x would show the back face: check that case too.
  file.extra = {{"nodes", {{{"mesh", 0}, {"scale", {-1, 1, 1}}}}}};
  expect_all_face_plus_z(load(file));
}

TEST(Transforms, WithoutScenesAllRootNodesAreDrawn) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.indices = {0, 1, 2, 0, 2, 3};
  file.extra = {{"scenes", nullptr},
                {"nodes", {{{"mesh", 0}}, {{"mesh", 0}, {"translation", {0, 0, 1}}}}}};
  EXPECT_EQ(load(file).triangles.size(), 4u);
}

TEST(Cameras, InTraversalOrderWithScaleRemoved) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"cameras",
       {{{"type", "perspective"}, {"name", "a"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}},
        {{"type", "perspective"}, {"name", "b"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}},
        {{"type", "orthographic"},
         {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}}}},
      {"nodes",
       {{{"mesh", 0}, {"children", {2}}},
        {{"camera", 0}, {"scale", {3, 3, 3}}, {"translation", {1, 2, 3}}, {"children", {3}}},
        {{"camera", 1}},
        {{"camera", 2}}}}};
  const SceneData scene = load(file);
  ASSERT_EQ(scene.cameras.size(), 2u);
  EXPECT_EQ(scene.cameras[0].name, "b");  // node 0's child comes before root node 1
  EXPECT_EQ(scene.cameras[1].name, "a");
  EXPECT_DOUBLE_EQ(scene.cameras[1].yfov_radians, 0.5);
  const glm::dmat4& m = scene.cameras[1].world_from_camera;
  expect_vec3_near(glm::dvec3(m[3]), {1.0, 2.0, 3.0}, 0.0);
  expect_vec3_near(glm::dvec3(m[0]), {1.0, 0.0, 0.0}, 1e-12);  // scale 3 removed
  EXPECT_EQ(scene.warnings, (std::vector<std::string>{
                                "1 primitives without a material: white Lambertian 0.8",
                                "1 cameras on scaled nodes: scale removed",
                                "1 orthographic cameras ignored"}));
}

// ---------------------------------------------------------------------------------------------
// Bad input: InputError naming the file and the offending part

TEST(BadInput, AccessorBeyondItsBufferView) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 5},
                                {"type", "VEC3"}}}}};
  expect_input_error([&] { load(file); }, "<memory>", "accessors[0]");
}

TEST(BadInput, HugeCountCannotOverflowTheBoundsCheck) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"accessors", {{{"bufferView", 0}, {"componentType", 5126},
                                {"count", 1537228672809129301ull}, {"type", "VEC3"}}}}};
  EXPECT_THROW(load(file), InputError);
}

TEST(BadInput, IndexBeyondTheVertices) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.indices = {0, 1, 4};
  expect_input_error([&] { load(file); }, "<memory>", "meshes[0].primitives[0].indices");
}

TEST(BadInput, WrongComponentTypes) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.indices = {0, 1, 2};
  file.index_type = 5126;  // float indices
  expect_input_error([&] { load(file); }, "<memory>", "accessors[1].componentType");
}

TEST(BadInput, NodeCycle) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"nodes", {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}}}};
  expect_input_error([&] { load(file); }, "<memory>", "not a tree");
}

TEST(BadInput, UnknownMaterialIndex) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"material", 3}}}}}}}};
  expect_input_error([&] { load(file); }, "<memory>", "meshes[0].primitives[0].material");
}

TEST(BadInput, BaseColorOutOfRange) {
  TinyGlb file;
  file.positions = kQuadCorners;
  file.extra = {{"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", {2, 0, 0, 1}}}}}}}};
  expect_input_error([&] { load(file); }, "<memory>", "materials[0].pbrMetallicRoughness");
}

TEST(BadInput, NotGltfAndEmptyAndTruncated) {
  expect_input_error([] { load_scene_from_memory("hello", "."); }, "<memory>", "glTF");
  expect_input_error([] { load_scene_from_memory("", "."); }, "<memory>", "glTF");
  TinyGlb file;
  file.positions = kQuadCorners;
  const std::string bytes = file.bytes();
  expect_input_error([&] { load_scene_from_memory(bytes.substr(0, bytes.size() - 20), "."); },
                     "<memory>", "glTF");
}

TEST(BadInput, MissingAndUnreadableFilesAreNamed) {
  expect_input_error([] { load_scene("configs/scenes/no-such-scene.gltf"); },
                     "configs/scenes/no-such-scene.gltf", "cannot be read");
  expect_input_error([] { load_scene("configs/scenes"); }, "configs/scenes", "cannot be read");
}

TEST(BadInput, FileErrorsNameThePath) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "mcrt_gltf_loader_test_empty.gltf";
  std::ofstream(path) << "{\"asset\": {\"version\": \"2.0\"}}";
  expect_input_error([&] { load_scene(path); }, path.string(), "no triangles");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace mcrt
