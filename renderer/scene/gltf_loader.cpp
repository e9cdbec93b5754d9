#include "scene/gltf_loader.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <fstream>
#include <iterator>
#include <new>
#include <numbers>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "scene/float_range.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_materials.h"
#include "scene/scene_folder.h"
#include "scene/warning_tally.h"
#include "util/input_error.h"
#include "util/json_depth.h"
#include "util/printable.h"

namespace mcrt {
namespace {

// Limits that keep a small hostile file (nodes instancing one mesh many times) from exhausting
// memory; the heaviest shipped scene has about 1 M triangles.
constexpr size_t kMaxTriangles = 50'000'000;
constexpr size_t kMaxVertices = 150'000'000;
// The largest coordinate the renderer traces. Embree rejects (asserts on) a ray whose origin
// exceeds FLT_LARGE = 1.844e18 in any coordinate, and hit points, offsets and bounding boxes
// must stay below it too; float spacing at 1e15 is already 1.3e8, so nothing real lives beyond.
// A node placed beyond it (a camera, a mesh) is refused; a vertex beyond it is an exporter bug
// and its triangles are dropped and counted.
constexpr double kMaxCoordinate = 1e15;

// The renderer uses no textures, so images are never decoded (also keeps stb_image, compiled
// into Debian's tinygltf, away from untrusted bytes). Counts what it skipped.
bool skip_image_decoding(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                         const unsigned char*, int, void* skipped_images) {
  ++*static_cast<size_t*>(skipped_images);
  return true;
}

// The JSON of a glTF file: the whole of a .gltf, the first chunk of a .glb (glTF 2.0 spec,
// 4.4.3: a 12-byte header, then chunk length, chunk type, chunk data). A .glb whose first
// chunk length does not fit is scanned whole: tinygltf refuses it anyway.
std::string_view json_text(std::string_view bytes, bool binary) {
  if (!binary || bytes.size() < 20) return bytes;
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, sizeof length);
  return length <= bytes.size() - 20 ? bytes.substr(20, length) : bytes.substr(12);
}

// tinygltf's error text, one short printable line: it quotes URIs and values whole. A line
// keeps its own words and about kQuotedPrefixBytes of what it quotes.
constexpr size_t kParserLineBytes = kQuotedPrefixBytes + 40;

std::string short_parser_error(const std::string& error) {
  std::istringstream lines(error);
  std::string joined;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    if (!joined.empty()) joined += "; ";
    joined += printable_prefix(line, kParserLineBytes);
  }
  return joined.empty() ? "unreadable" : joined;
}

// Each external buffer's byteLength, told to `folder` before tinygltf reads the file, which it
// would otherwise read whole (gigabytes behind a byteLength of 12) before comparing.
void expect_buffer_sizes(std::string_view json, SceneFolder& folder) {
  const nlohmann::json document = nlohmann::json::parse(json, nullptr, false);
  if (!document.is_object() || !document.contains("buffers") || !document["buffers"].is_array()) return;
  for (const nlohmann::json& buffer : document["buffers"]) {
    if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
    if (!buffer.contains("byteLength") || !buffer["byteLength"].is_number_unsigned()) continue;
    const std::string uri = buffer["uri"].get<std::string>();
    if (uri.substr(0, 5) == "data:") continue;
    folder.expect_at_most(uri, buffer["byteLength"].get<uint64_t>() + 3);
  }
}

tinygltf::Model parse_gltf(std::string_view bytes, SceneFolder& folder, WarningTally& warnings) {
  if (bytes.size() > UINT_MAX) throw InputError("size", "at most 4 GiB");
  const auto size = static_cast<unsigned int>(bytes.size());
  // Binary glTF starts with the magic "glTF" (glTF 2.0 spec, 4.4.2); anything else is JSON.
  const bool binary = bytes.substr(0, 4) == "glTF";
  require_nesting_at_most(json_text(bytes, binary), kMaxGltfNesting, "JSON");
  expect_buffer_sizes(json_text(bytes, binary), folder);
  tinygltf::TinyGLTF parser;
  size_t skipped_images = 0;
  parser.SetImageLoader(&skip_image_decoding, &skipped_images);
  parser.SetFsCallbacks(folder.callbacks());
  tinygltf::Model model;
  std::string error, warning;
  bool parsed = false;
  try {
    if (binary) {
      parsed = parser.LoadBinaryFromMemory(&model, &error, &warning,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           size, folder.base_dir());
    } else {
      parsed = parser.LoadASCIIFromString(&model, &error, &warning, bytes.data(), size,
                                          folder.base_dir());
    }
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& parse_failure) {  // tinygltf's JSON library may throw
    error = parse_failure.what();
  }
  // A refused URI first: tinygltf only saw "not found" (or, for an image, a warning).
  if (folder.refusal()) throw *folder.refusal();
  if (!parsed) throw InputError("not a valid glTF 2.0 file", short_parser_error(error));
  for (size_t i = 0; i < model.buffers.size(); ++i) {
    const std::string& uri = model.buffers[i].uri;
    if (uri.substr(0, 5) == "data:" && !is_buffer_data_uri(uri)) {
      throw InputError("buffers[" + std::to_string(i) + "].uri " + quoted_prefix(uri),
                       "expected data:application/octet-stream;base64,… or data:application/gltf-buffer;base64,…");
    }
  }
  std::istringstream lines(warning);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) warnings.add("tinygltf warning: " + printable_prefix(line, kParserLineBytes));
  }
  warnings.add("images not decoded", skipped_images);
  return model;
}

bool is_finite(const glm::dmat4& m) {
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) {
      if (!std::isfinite(m[column][row])) return false;
    }
  }
  return true;
}

bool is_traceable(const glm::dvec3& p) {
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate;
}

void require_traceable_position(const glm::dvec3& p, const std::string& key) {
  if (is_traceable(p)) return;
  std::ostringstream got;
  got << "placed at (" << p.x << ", " << p.y << ", " << p.z << "); expected every coordinate within ±"
      << kMaxCoordinate << ", the largest the renderer traces";
  throw InputError(key, got.str());
}

// The node's local transform: `matrix` (column-major) or T * R * S (glTF 2.0 spec, 3.5.3).
glm::dmat4 local_transform(const tinygltf::Node& node, const std::string& key) {
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) throw InputError(key + ".matrix", "16 numbers");
    return glm::make_mat4(node.matrix.data());
  }
  glm::dmat4 transform(1.0);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) throw InputError(key + ".translation", "3 numbers");
    transform = glm::translate(transform, glm::make_vec3(node.translation.data()));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) throw InputError(key + ".rotation", "a quaternion [x, y, z, w]");
    const glm::dquat rotation(node.rotation[3], node.rotation[0], node.rotation[1],
                              node.rotation[2]);
    const double norm = glm::length(rotation);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      throw InputError(key + ".rotation", "a nonzero, finite quaternion");
    }
    transform = transform * glm::mat4_cast(rotation / norm);
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) throw InputError(key + ".scale", "3 numbers");
    transform = glm::scale(transform, glm::make_vec3(node.scale.data()));
  }
  return transform;
}

// Triangles of a primitive's vertex sequence (glTF 2.0 spec, 3.7.2.1, "Topology types"), all
// counter-clockwise = front as the file meant them.
std::vector<glm::uvec3> assemble_triangles(const std::vector<uint32_t>& sequence, int mode) {
  std::vector<glm::uvec3> triangles;
  const size_t n = sequence.size();
  if (n < 3) return triangles;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (size_t i = 0; i + 2 < n; i += 3) {
      triangles.emplace_back(sequence[i], sequence[i + 1], sequence[i + 2]);
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    // p_i = {v_i, v_(i + 1 + i%2), v_(i + 2 - i%2)}: every other triangle swaps its last two.
    for (size_t i = 0; i + 2 < n; ++i) {
      triangles.emplace_back(sequence[i], sequence[i + 1 + i % 2], sequence[i + 2 - i % 2]);
    }
  } else {  // TRIANGLE_FAN: p_i = {v_(i+1), v_(i+2), v_0}
    for (size_t i = 0; i + 2 < n; ++i) {
      triangles.emplace_back(sequence[i + 1], sequence[i + 2], sequence[0]);
    }
  }
  return triangles;
}

// Zero area up to rounding: |e1 x e2| (twice the area) tiny against the squared edge lengths,
// a scale-free test (an equilateral triangle scores 0.29, so 1e-9 only catches slivers of
// collinear points).
bool is_degenerate(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::dvec3 ab = glm::dvec3(b) - glm::dvec3(a);
  const glm::dvec3 ac = glm::dvec3(c) - glm::dvec3(a);
  const glm::dvec3 bc = glm::dvec3(c) - glm::dvec3(b);
  const double edges = glm::dot(ab, ab) + glm::dot(ac, ac) + glm::dot(bc, bc);
  return glm::length(glm::cross(ab, ac)) <= 1e-9 * edges;
}

// Turns the parsed model into SceneData: walks the node tree of the default scene, instancing
// meshes and cameras with composed transforms.
class SceneBuilder {
 public:
  explicit SceneBuilder(const tinygltf::Model& model, WarningTally& warnings)
      : model_(model), warnings_(warnings) {
    for (size_t i = 0; i < model.materials.size(); ++i) {
      scene_.materials.push_back(convert_material(model.materials[i], static_cast<int>(i), warnings));
    }
  }

  SceneData build() {
    walk_nodes(root_nodes());
    warnings_.add("triangles dropped: degenerate (zero area)", degenerate_triangles_);
    warnings_.add("of them emissive, their light lost: too small for float at their coordinates",
                  degenerate_emitters_);
    warnings_.add("triangles dropped: non-finite or absurd (|x| > 1e15) vertex",
                  non_finite_triangles_);
    warnings_.add("textures ignored", model_.textures.size());
    warnings_.add("skins ignored", model_.skins.size());
    warnings_.add("animations ignored", model_.animations.size());
    warnings_.add("KHR_lights_punctual lights ignored", model_.lights.size());
    if (scene_.triangles.empty()) throw InputError("scene", "no triangles to render");
    scene_.warnings = warnings_.lines();
    for (std::string& warning : float_range_warnings(scene_)) scene_.warnings.push_back(std::move(warning));
    return std::move(scene_);
  }

 private:
  std::vector<int> root_nodes() const {
    if (!model_.scenes.empty()) {
      const int chosen = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (static_cast<size_t>(chosen) >= model_.scenes.size()) {
        throw InputError("scene", "the index of an existing scene");
      }
      return model_.scenes[chosen].nodes;
    }
    // No scenes: every node that is nobody's child is a root.
    std::vector<char> is_child(model_.nodes.size(), 0);
    for (const tinygltf::Node& node : model_.nodes) {
      for (int child : node.children) {
        if (child >= 0 && static_cast<size_t>(child) < is_child.size()) is_child[child] = 1;
      }
    }
    std::vector<int> roots;
    for (size_t i = 0; i < is_child.size(); ++i) {
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }
    return roots;
  }

  // Depth-first, parents before children, children in file order (the camera order). An
  // explicit stack: a deep hostile hierarchy must not overflow the call stack.
  void walk_nodes(const std::vector<int>& roots) {
    struct Pending {
      int node;
      glm::dmat4 world_from_parent;
    };
    std::vector<Pending> pending;
    for (auto root = roots.rbegin(); root != roots.rend(); ++root) {
      pending.push_back({*root, glm::dmat4(1.0)});
    }
    std::vector<char> visited(model_.nodes.size(), 0);
    while (!pending.empty()) {
      const Pending next = pending.back();
      pending.pop_back();
      const std::string key = "nodes[" + std::to_string(next.node) + "]";
      if (next.node < 0 || static_cast<size_t>(next.node) >= model_.nodes.size()) {
        throw InputError(key, "no such node");
      }
      if (visited[next.node]) throw InputError(key, "reached twice: the node graph is not a tree");
      visited[next.node] = 1;
      const tinygltf::Node& node = model_.nodes[next.node];
      const glm::dmat4 world_from_node = next.world_from_parent * local_transform(node, key);
      if (!is_finite(world_from_node)) throw InputError(key, "a finite transform");
      require_traceable_position(glm::dvec3(world_from_node[3]), key);
      if (node.mesh >= 0) add_mesh_instance(node.mesh, world_from_node);
      if (node.camera >= 0) add_camera(node.camera, world_from_node);
      count_unsupported_extensions(node.extensions);
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
        pending.push_back({*child, world_from_node});
      }
    }
  }

  void add_mesh_instance(int mesh_index, const glm::dmat4& world_from_object) {
    const std::string key = "meshes[" + std::to_string(mesh_index) + "]";
    if (static_cast<size_t>(mesh_index) >= model_.meshes.size()) {
      throw InputError(key, "no such mesh");
    }
    // A mirroring transform turns counter-clockwise into clockwise: swap two vertices so the
    // file's front faces stay front (glTF 2.0 spec, 3.7.4, on negative determinants).
    const bool mirrored = glm::determinant(glm::dmat3(world_from_object)) < 0.0;
    const auto& primitives = model_.meshes[mesh_index].primitives;
    for (size_t p = 0; p < primitives.size(); ++p) {
      add_primitive(primitives[p], key + ".primitives[" + std::to_string(p) + "]",
                    world_from_object, mirrored);
    }
  }

  void add_primitive(const tinygltf::Primitive& primitive, const std::string& key,
                     const glm::dmat4& world_from_object, bool mirrored) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warnings_.add("non-triangle primitives (points, lines) ignored");
      return;
    }
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) {
      throw InputError(key + ".attributes", "a POSITION accessor");
    }
    if (primitive.attributes.count("NORMAL")) {
      warnings_.add("NORMAL attributes ignored (the renderer shades with geometric normals)");
    }
    if (!primitive.targets.empty()) warnings_.add("morph targets ignored");
    count_unsupported_extensions(primitive.extensions);
    const uint32_t material = material_slot(primitive.material, key);

    const std::vector<glm::vec3> positions = read_positions(model_, position->second);
    std::vector<uint32_t> sequence;
    if (primitive.indices >= 0) {
      sequence = read_indices(model_, primitive.indices);
      for (uint32_t index : sequence) {
        if (index >= positions.size()) {
          throw InputError(key + ".indices", "indices below the vertex count " +
                                                 std::to_string(positions.size()));
        }
      }
    } else {
      sequence.resize(positions.size());
      std::iota(sequence.begin(), sequence.end(), 0u);
    }
    if (scene_.positions.size() + positions.size() > kMaxVertices) {
      throw InputError(key, "at most " + std::to_string(kMaxVertices) + " vertices in a scene");
    }

    const auto base = static_cast<uint32_t>(scene_.positions.size());
    std::vector<char> usable(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
      const glm::dvec3 world = glm::dvec3(world_from_object * glm::dvec4(positions[i], 1.0));
      usable[i] = is_traceable(world);
      scene_.positions.emplace_back(world);
    }
    for (glm::uvec3 triangle : assemble_triangles(sequence, mode)) {
      if (mirrored) std::swap(triangle.y, triangle.z);
      if (!usable[triangle.x] || !usable[triangle.y] || !usable[triangle.z]) {
        ++non_finite_triangles_;
        continue;
      }
      triangle += glm::uvec3(base);
      if (is_degenerate(scene_.positions[triangle.x], scene_.positions[triangle.y],
                        scene_.positions[triangle.z])) {
        ++degenerate_triangles_;
        degenerate_emitters_ += scene_.materials[material].is_emissive();
        continue;
      }
      if (scene_.triangles.size() >= kMaxTriangles) {
        throw InputError(key, "at most " + std::to_string(kMaxTriangles) + " triangles in a scene");
      }
      scene_.triangles.push_back(triangle);
      scene_.triangle_material.push_back(material);
    }
  }

  uint32_t material_slot(int material_index, const std::string& key) {
    if (material_index >= 0) {
      if (static_cast<size_t>(material_index) >= model_.materials.size()) {
        throw InputError(key + ".material", "the index of an existing material");
      }
      return static_cast<uint32_t>(material_index);
    }
    warnings_.add("primitives without a material: white Lambertian 0.8");
    if (!default_slot_) {
      default_slot_ = static_cast<uint32_t>(scene_.materials.size());
      scene_.materials.push_back(default_material());
    }
    return *default_slot_;
  }

  void add_camera(int camera_index, const glm::dmat4& world_from_node) {
    const std::string key = "cameras[" + std::to_string(camera_index) + "]";
    if (static_cast<size_t>(camera_index) >= model_.cameras.size()) {
      throw InputError(key, "no such camera");
    }
    const tinygltf::Camera& camera = model_.cameras[camera_index];
    if (camera.type == "orthographic") {
      warnings_.add("orthographic cameras ignored");
      return;
    }
    if (camera.type != "perspective") throw InputError(key + ".type", "\"perspective\"");
    const double yfov = camera.perspective.yfov;
    if (!(yfov > 0.0 && yfov < std::numbers::pi)) {
      throw InputError(key + ".perspective.yfov", "radians in (0, pi)");
    }
    // Keep rotation and translation only. Gram-Schmidt from the view axis: the camera still
    // looks down its node's -Z, up is the node's +Y made orthogonal to it, right completes a
    // right-handed frame (this also undoes a mirroring node).
    const glm::dvec3 node_y(world_from_node[1]);
    const glm::dvec3 node_z(world_from_node[2]);
    const glm::dvec3 up = node_y - glm::dot(node_y, node_z) / glm::dot(node_z, node_z) * node_z;
    if (!(glm::length(node_z) > 0.0) || !(glm::length(up) > 0.0)) {
      throw InputError(key, "a camera node whose transform is not singular");
    }
    const glm::dvec3 z_axis = glm::normalize(node_z);
    const glm::dvec3 y_axis = glm::normalize(up);
    glm::dmat4 rigid(1.0);
    rigid[0] = glm::dvec4(glm::cross(y_axis, z_axis), 0.0);
    rigid[1] = glm::dvec4(y_axis, 0.0);
    rigid[2] = glm::dvec4(z_axis, 0.0);
    rigid[3] = world_from_node[3];
    double largest_change = 0.0;
    for (int column = 0; column < 3; ++column) {
      for (int row = 0; row < 3; ++row) {
        largest_change = std::max(largest_change,
                                  std::abs(rigid[column][row] - world_from_node[column][row]));
      }
    }
    if (largest_change > 1e-6) warnings_.add("cameras on scaled nodes: scale removed");
    scene_.cameras.push_back({camera.name, rigid, yfov});
  }

  void count_unsupported_extensions(const tinygltf::ExtensionMap& extensions) {
    for (const auto& [extension, value] : extensions) {
      warnings_.add("uses of unsupported extension " + extension + " ignored");
    }
  }

  const tinygltf::Model& model_;
  WarningTally& warnings_;
  SceneData scene_;
  std::optional<uint32_t> default_slot_;
  size_t degenerate_triangles_ = 0;
  size_t degenerate_emitters_ = 0;  // of those, emissive: a light too small for float at its place
  size_t non_finite_triangles_ = 0;
};

SceneData load_from_bytes(std::string_view bytes, const std::filesystem::path& base_dir,
                          const std::string& source_name) {
  try {
    WarningTally warnings;
    SceneFolder folder(base_dir);
    const tinygltf::Model model = parse_gltf(bytes, folder, warnings);
    SceneData scene = SceneBuilder(model, warnings).build();
    scene.files_read = folder.files_read();
    return scene;
  } catch (const InputError& error) {
    throw InputError(source_name, error.what());
  }
}

}  // namespace

SceneData load_scene(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::error_code not_regular;
  if (!file || !std::filesystem::is_regular_file(path, not_regular)) {
    throw InputError(path.string(), "cannot be read as a file");
  }
  const uintmax_t size = std::filesystem::file_size(path, not_regular);
  if (!not_regular && size > SceneFolder::kMaxFileBytes) {
    throw InputError(path.string(), std::to_string(size) + " bytes, more than the 2 GiB a scene file may have; "
                                    "refused before reading");
  }
  const std::string bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  if (file.bad()) throw InputError(path.string(), "read error");
  return load_from_bytes(bytes, path.parent_path(), path.string());
}

SceneData load_scene_from_memory(std::string_view bytes, const std::filesystem::path& base_dir) {
  return load_from_bytes(bytes, base_dir, "<memory>");
}

}  // namespace mcrt
