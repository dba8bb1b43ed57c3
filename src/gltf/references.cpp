// glTF 2.0 sections 3.2 (asset), 3.5 (nodes and scenes), 3.7 (skins) and the JSON
// schema's index properties; the glTF-Validator's codes UNDEFINED_PROPERTY,
// PATTERN_MISMATCH, UNKNOWN_ASSET_MAJOR_VERSION, UNRESOLVED_REFERENCE,
// DUPLICATE_ELEMENTS, SCENE_NON_ROOT_NODE, SKIN_SKELETON_INVALID,
// SKIN_NO_COMMON_ROOT, SKIN_IBM_INVALID_FORMAT and INVALID_IBM_ACCESSOR_COUNT.
#include "gltf/references.h"

#include <algorithm>
#include <cstring>
#include <set>

#include "gltf/json_util.h"

namespace animopt::gltf {
namespace {

// An index property: `path` from the root, '/'-separated; a segment "[]" is every
// element of an array, "*" every value of an object, and "pre*post" every object
// whose key starts with pre and ends with post (other values there are properties
// the schema does not know: a warning for the glTF-Validator). Where the path goes
// on, the value must be an array ("[]") or an object (TYPE_MISMATCH). `target` is
// the array it indexes (from the root), `what` one of its elements. Not listed, because the loader reads them
// and names their place better: animations, nodes' mesh, skin and children, skins'
// joints, and EXT_meshopt_compression's buffers (meshopt.cpp).
struct IndexProperty {
  const char* path;
  const char* target;
  const char* what;
};

const IndexProperty kIndexProperties[] = {
    {"scene", "scenes", "scene"},
    {"scenes/[]/nodes/[]", "nodes", "node"},
    {"nodes/[]/camera", "cameras", "camera"},
    {"nodes/[]/extensions/KHR_lights_punctual/light", "extensions/KHR_lights_punctual/lights", "light"},
    {"nodes/[]/extensions/EXT_mesh_gpu_instancing/attributes/*", "accessors", "accessor"},
    {"meshes/[]/primitives/[]/attributes/*", "accessors", "accessor"},
    {"meshes/[]/primitives/[]/indices", "accessors", "accessor"},
    {"meshes/[]/primitives/[]/material", "materials", "material"},
    {"meshes/[]/primitives/[]/targets/[]/*", "accessors", "accessor"},
    {"meshes/[]/primitives/[]/extensions/KHR_draco_mesh_compression/bufferView", "bufferViews", "bufferView"},
    {"meshes/[]/primitives/[]/extensions/KHR_materials_variants/mappings/[]/material", "materials", "material"},
    {"meshes/[]/primitives/[]/extensions/KHR_materials_variants/mappings/[]/variants/[]",
     "extensions/KHR_materials_variants/variants", "variant"},
    {"skins/[]/inverseBindMatrices", "accessors", "accessor"},
    {"skins/[]/skeleton", "nodes", "node"},
    {"materials/[]/normalTexture/index", "textures", "texture"},
    {"materials/[]/occlusionTexture/index", "textures", "texture"},
    {"materials/[]/emissiveTexture/index", "textures", "texture"},
    {"materials/[]/pbrMetallicRoughness/baseColorTexture/index", "textures", "texture"},
    {"materials/[]/pbrMetallicRoughness/metallicRoughnessTexture/index", "textures", "texture"},
    {"materials/[]/extensions/KHR_materials_*/*Texture/index", "textures", "texture"},
    {"textures/[]/source", "images", "image"},
    {"textures/[]/sampler", "samplers", "sampler"},
    {"images/[]/bufferView", "bufferViews", "bufferView"},
    {"accessors/[]/bufferView", "bufferViews", "bufferView"},
    {"accessors/[]/sparse/indices/bufferView", "bufferViews", "bufferView"},
    {"accessors/[]/sparse/values/bufferView", "bufferViews", "bufferView"},
    {"bufferViews/[]/buffer", "buffers", "buffer"},
};

std::vector<std::string> split(const char* path) {
  std::vector<std::string> parts;
  for (const char* at = path;;) {
    const char* slash = std::strchr(at, '/');
    parts.emplace_back(at, slash ? size_t(slash - at) : std::strlen(at));
    if (!slash) return parts;
    at = slash + 1;
  }
}

bool keyMatches(const std::string& pattern, const std::string& key) {
  const size_t star = pattern.find('*');
  if (star == std::string::npos) return pattern == key;
  const size_t tail = pattern.size() - star - 1;
  return key.size() >= star + tail && key.compare(0, star, pattern, 0, star) == 0 &&
         key.compare(key.size() - tail, tail, pattern, star + 1, tail) == 0;
}

// The number of elements of the array at `path` from the root (0 when absent).
size_t targetSize(const Json& root, const char* path) {
  const Json* at = &root;
  for (const std::string& key : split(path)) {
    auto it = at->is_object() ? at->find(key) : at->end();
    if (!at->is_object() || it == at->end()) return 0;
    at = &*it;
  }
  return at->is_array() ? at->size() : 0;
}

// "mesh 0 'Box'" for element 0 of the root array "meshes".
std::string rootPlace(const std::string& array, size_t index, const Json& element) {
  const std::string kind = array == "meshes" ? "mesh" : array.substr(0, array.size() - 1);
  return namedPlace(kind.c_str(), index, element);
}

class IndexWalk {
 public:
  IndexWalk(const Json& root, const IndexProperty& property, const std::set<uint64_t>& skipped_accessors)
      : property_(property),
        parts_(split(property.path)),
        limit_(targetSize(root, property.target)),
        skipped_(parts_[0] == "accessors" ? &skipped_accessors : nullptr) {}

  Status run(const Json& root) { return walk(root, 0, std::string(), std::string()); }

 private:
  // `value` is at parts_[0..depth); it is named by `element` (the root array's
  // element it is in: "mesh 0 'Box'") and `below` (the path from there).
  Status walk(const Json& value, size_t depth, const std::string& element, const std::string& below) {
    const std::string place = element.empty() ? below : below.empty() ? element : element + ", " + below;
    if (depth == parts_.size()) return checkIndex(value, place);
    const std::string& part = parts_[depth];
    if (part == "[]") {
      if (!value.is_array()) return invalidInput(place + ": not an array");
      for (size_t i = 0; i < value.size(); ++i) {
        const bool root_element = depth == 1;
        if (root_element && skipped_ && skipped_->count(i)) continue;
        const std::string named = root_element ? rootPlace(parts_[0], i, value[i]) : element;
        const std::string path = root_element ? std::string() : below + "[" + std::to_string(i) + "]";
        ANIMOPT_RETURN_IF_ERROR(walk(value[i], depth + 1, named, path));
      }
      return Status();
    }
    if (!value.is_object()) return invalidInput(place + ": not an object");
    const bool pattern = part != "*" && part.find('*') != std::string::npos;
    for (const auto& [key, child] : value.items()) {
      if (!keyMatches(part, key) || (pattern && !child.is_object())) continue;
      const std::string path = below.empty() ? key : below + "." + key;
      ANIMOPT_RETURN_IF_ERROR(walk(child, depth + 1, element, path));
    }
    return Status();
  }

  Status checkIndex(const Json& value, const std::string& place) const {
    const std::string what = property_.what;
    if (value.is_number_integer() && !value.is_number_unsigned())
      return invalidInput(place + ": " + what + " index " + std::to_string(value.get<int64_t>()) + " is negative");
    uint64_t index = 0;
    if (!asUnsigned(value, &index)) return invalidInput(place + ": not a " + what + " index (a non-negative integer)");
    if (index >= limit_)
      return invalidInput(place + ": " + what + " index " + std::to_string(index) + " out of range (" +
                          std::to_string(limit_) + " " + what + "s)");
    return Status();
  }

  const IndexProperty& property_;
  const std::vector<std::string> parts_;
  const size_t limit_;
  const std::set<uint64_t>* skipped_;  // root elements not walked
};

// "<major>.<minor>" (each saturated at 10^9); false when `text` is not of that form.
bool parseVersion(const std::string& text, uint64_t* major, uint64_t* minor) {
  const size_t dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) return false;
  uint64_t* field = major;
  *major = *minor = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if (i == dot) {
      field = minor;
      continue;
    }
    if (text[i] < '0' || text[i] > '9') return false;
    *field = std::min<uint64_t>(*field * 10 + uint64_t(text[i] - '0'), 1000000000);
  }
  return true;
}

Status readVersion(const Json& asset, const char* key, bool required, std::string* text, uint64_t* major,
                   uint64_t* minor) {
  auto it = asset.find(key);
  if (it == asset.end()) return required ? invalidInput(std::string("asset: '") + key + "' is missing") : Status();
  if (!it->is_string()) return invalidInput(std::string("asset: '") + key + "' is not a string");
  *text = it->get<std::string>();
  if (!parseVersion(*text, major, minor))
    return invalidInput(std::string("asset: ") + key + " '" + *text + "' is not of the form <major>.<minor>");
  return Status();
}

// `indices` (node indices, checked) lists each node once; `place` names the array.
Status checkDistinct(const Json& indices, const std::string& place) {
  std::set<uint64_t> seen;
  for (size_t i = 0; i < indices.size(); ++i)
    if (!seen.insert(indices[i].get<uint64_t>()).second)
      return invalidInput(place + "[" + std::to_string(i) + "]: node " + std::to_string(indices[i].get<uint64_t>()) +
                          " is listed twice");
  return Status();
}

// The root node of node n.
size_t rootOf(const std::vector<Node>& nodes, size_t n) {
  while (nodes[n].parent >= 0) n = size_t(nodes[n].parent);
  return n;
}

bool isAncestorOrSelf(const std::vector<Node>& nodes, size_t ancestor, size_t n) {
  for (int at = int(n); at >= 0; at = nodes[size_t(at)].parent)
    if (size_t(at) == ancestor) return true;
  return false;
}

}  // namespace

size_t nulByteAt(const std::string& uri) {
  for (size_t i = 0; i < uri.size(); ++i)
    if (uri[i] == '\0' || uri.compare(i, 3, "%00") == 0) return i;
  return std::string::npos;
}

Status checkAsset(const Json& root) {
  auto asset = root.find("asset");
  if (asset == root.end()) return invalidInput("'asset' is missing");
  if (!asset->is_object()) return invalidInput("'asset' is not an object");
  std::string version, min_version;
  uint64_t major = 0, minor = 0, min_major = 0, min_minor = 0;
  ANIMOPT_RETURN_IF_ERROR(readVersion(*asset, "version", true, &version, &major, &minor));
  if (major != 2) return unsupported("asset: glTF version " + version + " is not supported (2.x only)");
  ANIMOPT_RETURN_IF_ERROR(readVersion(*asset, "minVersion", false, &min_version, &min_major, &min_minor));
  // A file that needs a later 2.x than 2.0 may use what animopt cannot know about.
  if (min_major > 2 || (min_major == 2 && min_minor > 0))
    return unsupported("asset: minVersion " + min_version + " is above 2.0, the version animopt reads");
  return Status();
}

Status checkReferences(const Json& root) {
  // The accessors of animation samplers are checked where the loader reads them,
  // with the animation and sampler named.
  std::set<uint64_t> animation_accessors;
  for (const Json& animation : rootArray(root, "animations"))
    for (const Json& sampler : rootArray(animation, "samplers"))
      for (const char* key : {"input", "output"})
        if (auto it = sampler.find(key); it != sampler.end() && it->is_number_unsigned())
          animation_accessors.insert(it->get<uint64_t>());
  for (const IndexProperty& property : kIndexProperties)
    ANIMOPT_RETURN_IF_ERROR(IndexWalk(root, property, animation_accessors).run(root));
  return Status();
}

Status checkScenesAndSkins(const Json& root, const std::vector<Node>& nodes) {
  const Json& node_json = rootArray(root, "nodes");
  const Json& scenes = rootArray(root, "scenes");
  for (size_t s = 0; s < scenes.size(); ++s) {
    const std::string place = namedPlace("scene", s, scenes[s]);
    const Json& scene_nodes = rootArray(scenes[s], "nodes");
    ANIMOPT_RETURN_IF_ERROR(checkDistinct(scene_nodes, place + ", nodes"));
    for (size_t i = 0; i < scene_nodes.size(); ++i) {
      const size_t n = size_t(scene_nodes[i].get<uint64_t>());  // checkReferences: an index
      if (nodes[n].parent >= 0)
        return invalidInput(place + ", nodes[" + std::to_string(i) + "]: " + namedPlace("node", n, node_json[n]) +
                            " is not a root node (its parent is node " + std::to_string(nodes[n].parent) + ")");
    }
  }
  const Json& skins = rootArray(root, "skins");
  const Json& accessors = rootArray(root, "accessors");
  for (size_t s = 0; s < skins.size(); ++s) {
    const std::string place = namedPlace("skin", s, skins[s]);
    const Json& joints = rootArray(skins[s], "joints");
    ANIMOPT_RETURN_IF_ERROR(checkDistinct(joints, place + ", joints"));
    if (auto skeleton = skins[s].find("skeleton"); skeleton != skins[s].end()) {
      const size_t k = size_t(skeleton->get<uint64_t>());
      for (size_t j = 0; j < joints.size(); ++j)
        if (!isAncestorOrSelf(nodes, k, size_t(joints[j].get<uint64_t>())))
          return invalidInput(place + ": skeleton node " + std::to_string(k) + " is not a common root of the joints (joint " +
                              std::to_string(j) + ", node " + std::to_string(joints[j].get<uint64_t>()) +
                              ", is not below it)");
    } else {
      for (size_t j = 1; j < joints.size(); ++j)
        if (rootOf(nodes, size_t(joints[j].get<uint64_t>())) != rootOf(nodes, size_t(joints[0].get<uint64_t>())))
          return invalidInput(place + ": joints 0 and " + std::to_string(j) + " (nodes " +
                              std::to_string(joints[0].get<uint64_t>()) + " and " +
                              std::to_string(joints[j].get<uint64_t>()) + ") have no common root");
    }
    auto ibm = skins[s].find("inverseBindMatrices");
    if (ibm == skins[s].end()) continue;
    const size_t a = size_t(ibm->get<uint64_t>());
    const Json& accessor = accessors[a];
    const std::string here = place + ", inverseBindMatrices: accessor " + std::to_string(a);
    uint64_t count = 0;
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(accessor, "count", true, &count, here));
    const Json type = accessor.value("type", Json()), component = accessor.value("componentType", Json());
    if (type != "MAT4" || component != 5126)
      return invalidInput(here + " is " + (type.is_string() ? type.get<std::string>() : std::string("(no type)")) +
                          " of componentType " + (component.is_number() ? component.dump() : std::string("(none)")) +
                          ", not MAT4 of FLOAT (5126)");
    if (count < joints.size())
      return invalidInput(here + " has " + std::to_string(count) + " elements, fewer than the skin's " +
                          std::to_string(joints.size()) + " joints");
  }
  return Status();
}

}  // namespace animopt::gltf
