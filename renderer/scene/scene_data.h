#pragma once
// A loaded scene as the renderer models it: world-space triangles, the few materials the
// shipped scenes use, and the cameras. Units are the file's (the Cornell box is in mm).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace mcrt {

enum class MaterialKind {
  lambertian,  // metallicFactor 0: diffuse with albedo base_color
  mirror,      // metallicFactor 1, roughnessFactor 0: ideal specular reflection tinted by base_color
  dielectric,  // KHR_materials_transmission 1 with KHR_materials_ior: smooth glass, exact Fresnel
};

struct Material {
  std::string name;
  MaterialKind kind = MaterialKind::lambertian;
  glm::vec3 base_color{1.0f};
  // Emitted radiance: emissiveFactor x KHR_materials_emissive_strength. A triangle with
  // nonzero emission is an area light. It emits from its front face (counter-clockwise
  // winding, as glTF defines front) only, unless double_sided.
  glm::vec3 emission{0.0f};
  float ior = 1.5f;
  bool double_sided = false;

  bool is_emissive() const { return emission.x > 0.0f || emission.y > 0.0f || emission.z > 0.0f; }
};

struct PerspectiveCamera {
  std::string name;
  glm::dmat4 world_from_camera{1.0};  // glTF convention: the camera looks down its local -Z, up +Y
  double yfov_radians = 0.0;
};

struct SceneData {
  std::vector<glm::vec3> positions;        // world space, node transforms applied
  std::vector<glm::uvec3> triangles;       // indices into positions, counter-clockwise = front
  std::vector<uint32_t> triangle_material; // one per triangle, index into materials
  std::vector<Material> materials;
  std::vector<PerspectiveCamera> cameras;  // in node traversal order
  // Everything in the file that the renderer does not model or had to repair, each kind
  // listed once with its count (e.g. "3 textures ignored", "12 degenerate triangles dropped").
  std::vector<std::string> warnings;
  // Every external file the scene read (buffers, images), canonical; the scene file not included.
  std::vector<std::filesystem::path> files_read;
};

}  // namespace mcrt
