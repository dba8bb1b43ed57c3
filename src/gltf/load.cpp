// Loading: bytes -> (our GLB checks, JSON depth check) -> tinygltf (syntax, buffers)
// -> nlohmann ordered_json (the document we patch) -> our typed, validated view.
#include <sys/stat.h>

#include <cerrno>
#include <climits>
#include <cstdlib>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "animopt/rotation.h"
#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_util.h"
#include "gltf/meshopt.h"
#include "gltf/references.h"
#include "gltf/scene.h"
#include "gltf/tinygltf_bridge.h"

namespace animopt::gltf {

Document::Document() : impl_(std::make_unique<Impl>()) {}
Document::~Document() = default;
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;
const std::string& Document::path() const { return impl_->path; }
FileFormat Document::format() const { return impl_->format; }
uint64_t Document::fileBytes() const { return impl_->file_bytes; }
uint64_t Document::animationBytes() const { return impl_->animation_bytes; }
const std::vector<uint64_t>& Document::animationBytesPerAnimation() const { return impl_->animation_bytes_per; }
uint64_t Document::jsonBytes() const { return impl_->json_bytes; }
double Document::curveSeconds() const { return impl_->curve_seconds; }
std::string Document::generator() const {
  auto asset = impl_->json.find("asset");
  if (asset == impl_->json.end() || !asset->is_object()) return std::string();
  auto generator = asset->find("generator");
  return generator != asset->end() && generator->is_string() ? generator->get<std::string>() : std::string();
}
const std::vector<Node>& Document::nodes() const { return impl_->nodes; }
const std::vector<Skin>& Document::skins() const { return impl_->skins; }
const std::vector<Animation>& Document::animations() const { return impl_->animations; }
const std::vector<double>& Document::restWorldMatrices() const { return impl_->world_matrices; }
double Document::referenceSize() const { return impl_->reference_size; }
const std::string& Document::referenceBasis() const { return impl_->reference_basis; }
std::vector<std::string> Document::warnings() const { return impl_->warnings; }

Result<FileFormat> formatFromPath(const std::string& path) {
  auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "glb") return FileFormat::kGlb;
  if (ext == "gltf") return FileFormat::kGltf;
  return usageError(path + ": the output must end in .gltf or .glb");
}

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;
constexpr size_t kMaxJsonDepth = 512;
// Bytes of the parsed JSON document (nlohmann ordered_json) per byte of text, at most.
constexpr uint64_t kJsonOverhead = 16;

// Extensions whose presence changes nothing animopt reads or writes, or that it
// handles; any other required extension is refused.
const std::set<std::string>& knownExtensions() {
  static const std::set<std::string> known = {
      "KHR_draco_mesh_compression", "KHR_mesh_quantization", "KHR_texture_transform", "KHR_texture_basisu",
      "KHR_materials_clearcoat", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_iridescence",
      "KHR_materials_sheen", "KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_unlit",
      "KHR_materials_variants", "KHR_materials_volume", "KHR_materials_anisotropy", "KHR_materials_dispersion",
      "KHR_materials_pbrSpecularGlossiness", "KHR_lights_punctual", "KHR_xmp_json_ld", "KHR_animation_pointer",
      "EXT_texture_webp", "EXT_texture_avif", "EXT_mesh_gpu_instancing", "EXT_lights_image_based",
      "MSFT_texture_dds", "KHR_materials_diffuse_transmission",
      "EXT_meshopt_compression"};  // decoded on load (meshopt.cpp)
  return known;
}

uint32_t readU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The deepest nesting of arrays and objects, stopping at limit + 1 (nlohmann and
// tinygltf parse recursively: a 1,000,000-deep file would overflow the stack).
size_t jsonDepth(const uint8_t* text, size_t size, size_t limit) {
  size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const uint8_t c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// The whole file, read through `file`, which stays open (see Document::Impl::sources).
Result<std::vector<uint8_t>> readWholeFile(const std::string& path, uint64_t max_bytes, OpenFile* file) {
  struct stat info;
  if (stat(path.c_str(), &info) != 0) return invalidInput("cannot open: " + std::string(std::strerror(errno)));
  if (S_ISDIR(info.st_mode)) return invalidInput("is a directory");
  if (!S_ISREG(info.st_mode)) return invalidInput("not a regular file");
  if (!file->open(path)) return invalidInput("cannot open: " + std::string(std::strerror(errno)));
  if (file->size > max_bytes)
    return invalidInput("file of " + std::to_string(file->size) + " bytes exceeds the limit of " +
                        std::to_string(max_bytes) + " bytes (--max-memory / 3)");
  std::vector<uint8_t> bytes(size_t(file->size));
  if (!file->read(0, bytes.size(), bytes.data())) return invalidInput("cannot read");
  return bytes;
}

std::string firstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

Status readFloats(const Json& object, const char* key, size_t count, float* out, const std::string& place) {
  auto it = object.find(key);
  if (it == object.end()) return Status();
  if (!it->is_array() || it->size() != count)
    return invalidInput(place + ": '" + key + "' is not an array of " + std::to_string(count) + " numbers");
  for (size_t i = 0; i < count; ++i) {
    const Json& v = (*it)[i];
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      return invalidInput(place + ": '" + key + "' element " + std::to_string(i) + " is not a finite number");
    out[i] = v.get<float>();
  }
  return Status();
}

class Loader {
 public:
  Loader(Document::Impl& doc, const LoadOptions& options) : doc_(doc), options_(options) {}

  Status run() {
    ANIMOPT_RETURN_IF_ERROR(checkExtensions());
    ANIMOPT_RETURN_IF_ERROR(readMeshes());
    ANIMOPT_RETURN_IF_ERROR(readNodes());
    ANIMOPT_RETURN_IF_ERROR(readSkins());
    ANIMOPT_RETURN_IF_ERROR(checkScenesAndSkins(doc_.json, doc_.nodes));
    const auto start = std::chrono::steady_clock::now();
    ANIMOPT_RETURN_IF_ERROR(readAnimations());
    doc_.curve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    computeWorldAndReference(doc_);
    if (!options_.keep_curves) releaseCurves();
    return Status();
  }

 private:
  Status checkExtensions() {
    const Json& root = doc_.json;
    auto names = [&](const char* key, std::vector<std::string>* out) -> Status {
      auto it = root.find(key);
      if (it == root.end()) return Status();
      if (!it->is_array()) return invalidInput(std::string("'") + key + "' is not an array");
      for (const Json& name : *it) {
        if (!name.is_string()) return invalidInput(std::string("'") + key + "' holds a non-string");
        out->push_back(name.get<std::string>());
      }
      return Status();
    };
    std::vector<std::string> used, required;
    ANIMOPT_RETURN_IF_ERROR(names("extensionsUsed", &used));
    ANIMOPT_RETURN_IF_ERROR(names("extensionsRequired", &required));
    for (const std::string& name : required)
      if (!knownExtensions().count(name)) return unsupported("required extension " + name + " is not supported");
    std::set<std::string> unknown;
    for (const std::string& name : used)
      if (!knownExtensions().count(name)) unknown.insert(name);
    if (unknown.empty()) return Status();
    // An unknown extension can name an accessor or a bufferView only by a number
    // in its JSON: one that holds none is as safe as a known one.
    std::set<std::string> holding_numbers;
    scanUnknownExtensions(root, unknown, &holding_numbers);
    for (const std::string& name : used) {
      if (!unknown.count(name)) continue;
      if (holding_numbers.count(name)) {
        doc_.unknown_references = true;
        doc_.warnings.push_back("extension " + name + " is unknown and holds numbers (it might name accessors or "
                                "bufferViews by index): kept as it is; every accessor and bufferView keeps its index");
      } else {
        doc_.warnings.push_back("extension " + name + " is unknown and holds no number (it can name no accessor or "
                                "bufferView): kept as it is, and treated as a known one");
      }
    }
    return Status();
  }

  // Every `extensions.<name>` object of the document (at any depth; `extras` are
  // not extensions) whose name is in `unknown`: the names whose JSON holds a number
  // go to *out_holding, and the non-negative integers among those numbers to
  // doc_.unknown_numbers.
  void scanUnknownExtensions(const Json& value, const std::set<std::string>& unknown, std::set<std::string>* out_holding) {
    if (value.is_array()) {
      for (const Json& element : value) scanUnknownExtensions(element, unknown, out_holding);
      return;
    }
    if (!value.is_object()) return;
    for (const auto& [key, child] : value.items()) {
      if (key == "extras") continue;
      if (key == "extensions" && child.is_object())
        for (const auto& [name, extension] : child.items())
          if (unknown.count(name) && collectNumbers(extension)) out_holding->insert(name);
      scanUnknownExtensions(child, unknown, out_holding);
    }
  }

  // Whether `value` holds a number; its non-negative integers go to doc_.unknown_numbers.
  bool collectNumbers(const Json& value) {
    if (value.is_number()) {
      const double number = value.get<double>();  // 2.0 may be an index too; 2.5 and -1 are none
      if (value.is_number_unsigned()) doc_.unknown_numbers.insert(value.get<uint64_t>());
      else if (number >= 0 && number < 9.0e15 && std::floor(number) == number) doc_.unknown_numbers.insert(uint64_t(number));
      return true;
    }
    bool any = false;
    if (value.is_array() || value.is_object())
      for (const Json& element : value) any = collectNumbers(element) || any;
    return any;
  }

  Status readMeshes() {
    const Json& meshes = rootArray(doc_.json, "meshes");
    mesh_targets_.assign(meshes.size(), 0);
    for (size_t m = 0; m < meshes.size(); ++m) {
      const Json& mesh = meshes[m];
      if (!mesh.is_object()) return invalidInput(namedPlace("mesh", m, mesh) + ": not an object");
      auto primitives = mesh.find("primitives");
      if (primitives != mesh.end() && primitives->is_array() && !primitives->empty()) {
        const Json& first = (*primitives)[0];
        auto targets = first.is_object() ? first.find("targets") : first.end();
        if (first.is_object() && targets != first.end() && targets->is_array())
          mesh_targets_[m] = uint32_t(targets->size());
      }
      auto weights = mesh.find("weights");
      if (mesh_targets_[m] == 0 && weights != mesh.end() && weights->is_array())
        mesh_targets_[m] = uint32_t(weights->size());
    }
    return Status();
  }

  Status readNodes() {
    const Json& nodes = rootArray(doc_.json, "nodes");
    doc_.nodes.resize(nodes.size());
    for (size_t n = 0; n < nodes.size(); ++n) {
      const Json& object = nodes[n];
      const std::string place = namedPlace("node", n, object);
      if (!object.is_object()) return invalidInput(place + ": not an object");
      Node& node = doc_.nodes[n];
      if (auto it = object.find("name"); it != object.end() && it->is_string()) node.name = it->get<std::string>();
      ANIMOPT_RETURN_IF_ERROR(readIndex(object, "mesh", false, mesh_targets_.size(), &node.mesh, place, "mesh"));
      if (node.mesh >= 0) node.morph_target_count = mesh_targets_[size_t(node.mesh)];
      ANIMOPT_RETURN_IF_ERROR(
          readIndex(object, "skin", false, rootArray(doc_.json, "skins").size(), &node.skin, place, "skin"));
      ANIMOPT_RETURN_IF_ERROR(readFloats(object, "translation", 3, node.translation, place));
      ANIMOPT_RETURN_IF_ERROR(readFloats(object, "rotation", 4, node.rotation, place));
      ANIMOPT_RETURN_IF_ERROR(readFloats(object, "scale", 3, node.scale, place));
      if (object.contains("matrix")) {
        ANIMOPT_RETURN_IF_ERROR(readFloats(object, "matrix", 16, node.matrix, place));
        node.has_matrix = true;
        decomposeMatrix(node);
      }
      auto children = object.find("children");
      if (children != object.end()) {
        if (!children->is_array()) return invalidInput(place + ": 'children' is not an array");
        for (size_t c = 0; c < children->size(); ++c) {
          const Json& child = (*children)[c];
          if (!child.is_number_integer() || child.get<int64_t>() < 0 || uint64_t(child.get<int64_t>()) >= nodes.size())
            return invalidInput(place + ": child " + std::to_string(c) + " is not a node index in 0.." +
                                std::to_string(nodes.size() - 1));
          node.children.push_back(int(child.get<int64_t>()));
        }
      }
    }
    for (size_t n = 0; n < doc_.nodes.size(); ++n) {
      for (int child : doc_.nodes[n].children) {
        if (size_t(child) == n) return invalidInput(namedPlace("node", n, nodes[n]) + ": is its own child");
        Node& c = doc_.nodes[size_t(child)];
        if (c.parent >= 0)
          return invalidInput(namedPlace("node", size_t(child), nodes[size_t(child)]) + ": has two parents (nodes " +
                              std::to_string(c.parent) + " and " + std::to_string(n) + ")");
        c.parent = int(n);
      }
    }
    // With one parent each, a node is in a cycle iff it cannot reach a root.
    std::vector<uint8_t> state(doc_.nodes.size(), 0);  // 0 unknown, 1 reaches a root, 2 on the current walk
    std::vector<size_t> walk;
    for (size_t n = 0; n < doc_.nodes.size(); ++n) {
      size_t at = n;
      walk.clear();
      while (state[at] == 0) {
        state[at] = 2;
        walk.push_back(at);
        if (doc_.nodes[at].parent < 0) break;
        at = size_t(doc_.nodes[at].parent);
      }
      if (state[at] == 2 && doc_.nodes[at].parent >= 0)
        return invalidInput(namedPlace("node", at, nodes[at]) + ": is part of a cycle in the node hierarchy");
      for (size_t w : walk) state[w] = 1;
    }
    return Status();
  }

  Status readSkins() {
    const Json& skins = rootArray(doc_.json, "skins");
    for (size_t s = 0; s < skins.size(); ++s) {
      const Json& object = skins[s];
      const std::string place = namedPlace("skin", s, object);
      if (!object.is_object()) return invalidInput(place + ": not an object");
      Skin skin;
      if (auto it = object.find("name"); it != object.end() && it->is_string()) skin.name = it->get<std::string>();
      auto joints = object.find("joints");
      if (joints == object.end() || !joints->is_array()) return invalidInput(place + ": 'joints' is missing");
      for (size_t j = 0; j < joints->size(); ++j) {
        const Json& joint = (*joints)[j];
        if (!joint.is_number_integer() || joint.get<int64_t>() < 0 ||
            uint64_t(joint.get<int64_t>()) >= doc_.nodes.size())
          return invalidInput(place + ": joint " + std::to_string(j) + " is not a node index");
        skin.joints.push_back(int(joint.get<int64_t>()));
      }
      doc_.skins.push_back(std::move(skin));
    }
    return Status();
  }

  // The memory that decoding the animation curves will take, from the counts the
  // file declares, against the limit: checked before any curve is allocated.
  Status checkMemory() const {
    uint64_t bytes = 0;
    for (const std::vector<uint8_t>& buffer : doc_.buffers) bytes += buffer.size();
    bytes += doc_.json_bytes * kJsonOverhead;
    const Json& accessors = rootArray(doc_.json, "accessors");
    std::set<uint64_t> counted;
    uint64_t largest = 0, largest_bytes = 0;
    for (const Json& animation : rootArray(doc_.json, "animations")) {
      if (!animation.is_object() || !animation.contains("samplers") || !animation["samplers"].is_array()) continue;
      for (const Json& sampler : animation["samplers"]) {
        if (!sampler.is_object()) continue;
        for (const char* key : {"input", "output"}) {
          auto it = sampler.find(key);
          if (it == sampler.end() || !it->is_number_unsigned() || it->get<uint64_t>() >= accessors.size()) continue;
          if (!counted.insert(it->get<uint64_t>()).second) continue;
          const Json& accessor = accessors[size_t(it->get<uint64_t>())];
          auto count = accessor.is_object() ? accessor.find("count") : accessor.end();
          auto type = accessor.is_object() ? accessor.find("type") : accessor.end();
          if (count == accessor.end() || !count->is_number_unsigned() || type == accessor.end() || !type->is_string())
            continue;
          uint64_t elements = std::min<uint64_t>(count->get<uint64_t>(), uint64_t(1) << 56);
          // A count its bufferView cannot hold fails its own range check, by name.
          auto view = accessor.find("bufferView");
          const Json& views = rootArray(doc_.json, "bufferViews");
          if (view != accessor.end() && view->is_number_unsigned() && view->get<uint64_t>() < views.size()) {
            uint64_t length = 0;
            (void)readUnsigned(views[size_t(view->get<uint64_t>())], "byteLength", false, &length, "");
            elements = std::min(elements, length + 1);
          }
          const uint64_t accessor_bytes = elements * componentCount(type->get<std::string>()) * 4;
          bytes += accessor_bytes;
          if (accessor_bytes > largest_bytes) {
            largest_bytes = accessor_bytes;
            largest = it->get<uint64_t>();
          }
        }
      }
    }
    if (bytes > options_.max_memory_bytes)
      return invalidInput("accessor " + std::to_string(largest) + ": " + std::to_string(largest_bytes >> 20) +
                          " MiB of animation data; loading needs about " + std::to_string(bytes >> 20) + " MiB, more than the memory limit of " +
                          std::to_string(options_.max_memory_bytes >> 20) + " MiB (--max-memory)");
    return Status();
  }

  Status readAnimations() {
    ANIMOPT_RETURN_IF_ERROR(checkMemory());
    const Json& animations = rootArray(doc_.json, "animations");
    for (size_t a = 0; a < animations.size(); ++a) {
      const Json& object = animations[a];
      const std::string place = namedPlace("animation", a, object);
      if (!object.is_object()) return invalidInput(place + ": not an object");
      Animation animation;
      if (auto it = object.find("name"); it != object.end() && it->is_string()) animation.name = it->get<std::string>();
      auto samplers = object.find("samplers");
      auto channels = object.find("channels");
      if (samplers == object.end() || !samplers->is_array()) return invalidInput(place + ": 'samplers' is missing");
      if (channels == object.end() || !channels->is_array()) return invalidInput(place + ": 'channels' is missing");
      animation.samplers.resize(samplers->size());
      std::vector<const Json*> sampler_objects(samplers->size());
      for (size_t s = 0; s < samplers->size(); ++s) {
        const Json& sampler = (*samplers)[s];
        const std::string sampler_place = place + ", sampler " + std::to_string(s);
        if (!sampler.is_object()) return invalidInput(sampler_place + ": not an object");
        sampler_objects[s] = &sampler;
        int input = -1, output = -1;
        const size_t accessor_count = rootArray(doc_.json, "accessors").size();
        ANIMOPT_RETURN_IF_ERROR(readIndex(sampler, "input", true, accessor_count, &input, sampler_place, "accessor"));
        ANIMOPT_RETURN_IF_ERROR(readIndex(sampler, "output", true, accessor_count, &output, sampler_place, "accessor"));
        Sampler& target = animation.samplers[s];
        target.input_accessor = uint32_t(input);
        target.output_accessor = uint32_t(output);
        target.curve.interpolation = Interpolation::kLinear;
        if (auto it = sampler.find("interpolation"); it != sampler.end()) {
          const std::string name = it->is_string() ? it->get<std::string>() : std::string("(not a string)");
          if (name == "LINEAR") target.curve.interpolation = Interpolation::kLinear;
          else if (name == "STEP") target.curve.interpolation = Interpolation::kStep;
          else if (name == "CUBICSPLINE") target.curve.interpolation = Interpolation::kCubicSpline;
          else return invalidInput(sampler_place + ": unknown interpolation '" + name + "'");
        }
      }
      std::set<std::pair<int, int>> targets;
      std::vector<int> sampler_path(samplers->size(), -1);  // the core path each sampler was decoded as
      std::vector<uint8_t> sampler_passthrough(samplers->size(), 0);
      for (size_t c = 0; c < channels->size(); ++c) {
        const Json& object_channel = (*channels)[c];
        const std::string channel_place = place + ", channel " + std::to_string(c);
        if (!object_channel.is_object()) return invalidInput(channel_place + ": not an object");
        Channel channel;
        int sampler_index = -1;
        ANIMOPT_RETURN_IF_ERROR(
            readIndex(object_channel, "sampler", true, samplers->size(), &sampler_index, channel_place, "sampler"));
        channel.sampler = uint32_t(sampler_index);
        auto target = object_channel.find("target");
        if (target == object_channel.end() || !target->is_object())
          return invalidInput(channel_place + ": 'target' is missing");
        auto path_it = target->find("path");
        if (path_it == target->end() || !path_it->is_string())
          return invalidInput(channel_place + ": target 'path' is missing");
        const std::string path = path_it->get<std::string>();
        ANIMOPT_RETURN_IF_ERROR(readIndex(*target, "node", false, doc_.nodes.size(), &channel.node, channel_place, "node"));
        bool core = true;
        if (path == "translation") channel.path = Path::kTranslation;
        else if (path == "rotation") channel.path = Path::kRotation;
        else if (path == "scale") channel.path = Path::kScale;
        else if (path == "weights") channel.path = Path::kWeights;
        else if (path == "pointer") core = false;  // KHR_animation_pointer: passed through
        else return invalidInput(channel_place + ": unknown target path '" + path + "'");
        Sampler& sampler = animation.samplers[channel.sampler];
        sampler.used = true;
        channel.core_path = core && channel.node >= 0;
        if (!channel.core_path) {
          sampler_passthrough[channel.sampler] = 1;
        } else {
          if (!targets.insert({channel.node, int(channel.path)}).second)
            return invalidInput(channel_place + ": node " + std::to_string(channel.node) + " " + path +
                                " is animated twice in this animation");
          if (channel.path == Path::kWeights && doc_.nodes[size_t(channel.node)].morph_target_count == 0)
            return invalidInput(channel_place + ": weights of node " + std::to_string(channel.node) +
                                ", which has no morph targets");
          int& decoded = sampler_path[channel.sampler];
          const uint32_t targets_here =
              channel.path == Path::kWeights ? doc_.nodes[size_t(channel.node)].morph_target_count : 0;
          if (decoded < 0) {
            ANIMOPT_RETURN_IF_ERROR(decodeSampler(place + ", sampler " + std::to_string(channel.sampler), channel.path,
                                                  targets_here, &sampler));
            decoded = int(channel.path);
          } else if (!compatible(Path(decoded), sampler.curve.dimension, channel.path, targets_here)) {
            return invalidInput(channel_place + ": shares sampler " + std::to_string(channel.sampler) +
                                " with a channel of another kind");
          }
        }
        animation.channels.push_back(channel);
      }
      for (size_t s = 0; s < animation.samplers.size(); ++s)
        animation.samplers[s].simplifiable = sampler_path[s] >= 0 && !sampler_passthrough[s];
      doc_.animations.push_back(std::move(animation));
    }
    doc_.animation_bytes_per = animationAccessorBytes(doc_.json, &doc_.animation_bytes);
    return Status();
  }

  // LoadOptions::keep_curves false: the curves go, unless a sampler was repaired (a
  // copy rewrites it, and the samplers sharing its bufferViews, from their curves).
  void releaseCurves() {
    for (const Animation& animation : doc_.animations)
      for (const Sampler& sampler : animation.samplers)
        if (sampler.repaired) return;
    for (Animation& animation : doc_.animations)
      for (Sampler& sampler : animation.samplers) {
        sampler.curve.times = KeyTimes();
        std::vector<float>().swap(sampler.curve.values);
      }
  }

  static bool compatible(Path decoded, uint32_t dimension, Path path, uint32_t targets) {
    if (decoded == path) return path != Path::kWeights || dimension == targets;
    return (decoded == Path::kTranslation || decoded == Path::kScale) &&
           (path == Path::kTranslation || path == Path::kScale);
  }

  Status decodeSampler(const std::string& place, Path path, uint32_t morph_targets, Sampler* sampler) {
    Curve& curve = sampler->curve;
    curve.path = path;
    AccessorData input, output;
    // Samplers that share an input accessor share its decoded times (KeyTimes).
    auto decoded = decoded_times_.find(sampler->input_accessor);
    if (decoded != decoded_times_.end()) {
      input.count = decoded->second.size();
    } else {
      ANIMOPT_RETURN_IF_ERROR(readAccessor(doc_, int(sampler->input_accessor), AccessorRule::kTimes,
                                           options_.max_decoded_bytes, place + " input", &input));
      for (uint64_t k = 0; k < input.count; ++k) {
        const float t = input.values[size_t(k)];
        if (t < 0.0f) return invalidInput(place + ": input time " + std::to_string(t) + " at key " + std::to_string(k) +
                                          " is negative");
        if (k > 0 && !(t > input.values[size_t(k - 1)]))
          return invalidInput(place + ": input times not increasing at key " + std::to_string(k));
      }
    }
    if (curve.interpolation == Interpolation::kCubicSpline && input.count < 2)
      return invalidInput(place + ": CUBICSPLINE needs at least 2 keys, has " + std::to_string(input.count));
    AccessorRule rule = AccessorRule::kVec3Float;
    curve.dimension = 3;
    if (path == Path::kRotation) {
      rule = AccessorRule::kRotation;
      curve.dimension = 4;
    } else if (path == Path::kWeights) {
      rule = AccessorRule::kWeights;
      curve.dimension = morph_targets;
    }
    ANIMOPT_RETURN_IF_ERROR(readAccessor(doc_, int(sampler->output_accessor), rule, options_.max_decoded_bytes,
                                         place + " output", &output));
    const uint64_t per_key = uint64_t(curve.dimension / output.components) *
                             (curve.interpolation == Interpolation::kCubicSpline ? 3 : 1);
    if (output.count != input.count * per_key)
      {
      std::string why;
      if (curve.interpolation == Interpolation::kCubicSpline) why = "3 per key for CUBICSPLINE";
      if (path == Path::kWeights) why += (why.empty() ? "x" : ", x") + std::to_string(morph_targets) + " morph targets";
      return invalidInput(place + ": output has " + std::to_string(output.count) + " elements where " +
                          std::to_string(input.count) + " keys need " + std::to_string(input.count * per_key) +
                          (why.empty() ? std::string() : " (" + why + ")"));
    }
    sampler->output_component = output.component;
    if (decoded != decoded_times_.end()) {
      curve.times = decoded->second;
    } else {
      curve.times = std::move(input.values);
      decoded_times_.emplace(sampler->input_accessor, curve.times);
    }
    curve.values = std::move(output.values);
    if (path == Path::kRotation) {
      const size_t stride = curve.stride();
      const size_t offset = curve.interpolation == Interpolation::kCubicSpline ? 4 : 0;
      for (size_t k = 0; k < curve.keyCount(); ++k) {
        float* q = curve.values.data() + k * stride + offset;
        const double length = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3]);
        if (length < 1e-6) return invalidInput(place + ": rotation of length 0 at key " + std::to_string(k));
        if (std::fabs(length - 1.0) > 0.005) {
          for (int c = 0; c < 4; ++c) q[c] = float(q[c] / length);
          sampler->repaired = true;
        }
      }
      if (sampler->repaired)
        doc_.warnings.push_back(place + ": rotations that are not unit length were normalized");
    }
    return Status();
  }

  Document::Impl& doc_;
  const LoadOptions& options_;
  std::vector<uint32_t> mesh_targets_;
  std::map<uint64_t, KeyTimes> decoded_times_;  // per input accessor
};

Status parseContainer(const uint8_t* data, size_t size, Document::Impl& doc, const uint8_t** json_text,
                      size_t* json_size, size_t* bin_size, size_t* bin_offset) {
  *bin_size = SIZE_MAX;  // no BIN chunk
  const bool is_glb = size >= 4 && readU32(data) == kGlbMagic;
  doc.format = is_glb ? FileFormat::kGlb : FileFormat::kGltf;
  if (!is_glb) {
    *json_text = data;
    *json_size = size;
    return Status();
  }
  if (size < 20) return invalidInput("GLB: truncated header (" + std::to_string(size) + " bytes)");
  const uint32_t version = readU32(data + 4), length = readU32(data + 8);
  if (version != 2) return invalidInput("GLB: version " + std::to_string(version) + " is not 2");
  if (length != size)
    return invalidInput("GLB: header length " + std::to_string(length) + " differs from the file size " +
                        std::to_string(size));
  size_t at = 12;
  bool has_bin = false;
  for (int chunk = 0; at < size; ++chunk) {
    if (size - at < 8) return invalidInput("GLB: truncated chunk header at byte " + std::to_string(at));
    const uint32_t chunk_length = readU32(data + at), chunk_type = readU32(data + at + 4);
    if (chunk_length > size - at - 8)
      return invalidInput("GLB: chunk " + std::to_string(chunk) + " of " + std::to_string(chunk_length) +
                          " bytes at byte " + std::to_string(at) + " runs past the end of the file");
    if (chunk_length % 4 != 0)
      return invalidInput("GLB: chunk " + std::to_string(chunk) + " length " + std::to_string(chunk_length) +
                          " is not a multiple of 4");
    if (chunk == 0) {
      if (chunk_type != kChunkJson) return invalidInput("GLB: the first chunk is not JSON");
      *json_text = data + at + 8;
      *json_size = chunk_length;
    } else if (chunk == 1 && chunk_type == kChunkBin) {
      has_bin = true;
      *bin_size = chunk_length;
      *bin_offset = at + 8;
    } else if (chunk_type == kChunkJson || chunk_type == kChunkBin) {
      return invalidInput("GLB: unexpected chunk " + std::to_string(chunk));
    }
    at += 8 + size_t(chunk_length);
  }
  if (!*json_text) return invalidInput("GLB: no JSON chunk");
  (void)has_bin;
  return Status();
}

// A GLB's header and JSON chunk (padded with spaces) for `json`, followed by `tail`
// bytes of zeros for the caller's chunks: out.data() + *tail_at.
std::vector<uint8_t> glbHead(const std::string& json, size_t tail, size_t* tail_at) {
  const size_t padded = (json.size() + 3) & ~size_t(3);
  std::vector<uint8_t> out(20 + padded + tail, 0);
  std::memcpy(out.data() + 20, json.data(), json.size());
  std::memset(out.data() + 20 + json.size(), ' ', padded - json.size());
  const uint32_t header[5] = {kGlbMagic, 2, uint32_t(out.size()), uint32_t(padded), kChunkJson};
  std::memcpy(out.data(), header, sizeof header);
  *tail_at = 20 + padded;
  return out;
}

// The same container (.gltf text, or GLB with the original BIN chunk) around new JSON text.
std::vector<uint8_t> rebuildContainer(const std::string& json, const uint8_t* data, size_t size, FileFormat format) {
  if (format == FileFormat::kGltf) return std::vector<uint8_t>(json.begin(), json.end());
  // Chunks after the JSON chunk, as they are (parseContainer checked their lengths).
  const size_t rest = 12 + 8 + size_t(readU32(data + 12));
  size_t at = 0;
  std::vector<uint8_t> out = glbHead(json, size - rest, &at);
  if (size > rest) std::memcpy(out.data() + at, data + rest, size - rest);
  return out;
}

// A GLB of the JSON text and `length` bytes of a BIN chunk (padded with zeros).
std::vector<uint8_t> glbWithBin(const std::string& json, const uint8_t* bin, size_t length) {
  const size_t bin_padded = (length + 3) & ~size_t(3);
  size_t at = 0;
  std::vector<uint8_t> out = glbHead(json, 8 + bin_padded, &at);
  const uint32_t bin_header[2] = {uint32_t(bin_padded), kChunkBin};
  std::memcpy(out.data() + at, bin_header, sizeof bin_header);
  std::memcpy(out.data() + at + 8, bin, length);
  return out;
}

// What tinygltf would refuse with a message naming no place: checked first.
Status checkBufferViewsJson(const Json& root) {
  const Json& views = rootArray(root, "bufferViews");
  const size_t buffers = rootArray(root, "buffers").size();
  for (size_t v = 0; v < views.size(); ++v) {
    const std::string place = "bufferView " + std::to_string(v);
    if (!views[v].is_object()) return invalidInput(place + ": not an object");
    int buffer = -1;
    uint64_t stride = 0, value = 0;
    ANIMOPT_RETURN_IF_ERROR(readIndex(views[v], "buffer", true, buffers, &buffer, place, "buffer"));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteOffset", false, &value, place));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteLength", true, &value, place));
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(views[v], "byteStride", false, &stride, place));
    if (views[v].contains("byteStride") && (stride < 4 || stride > 252 || stride % 4 != 0))
      return invalidInput(place + ": byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
  }
  return Status();
}

std::string shortUri(const std::string& uri) { return uri.size() > 240 ? uri.substr(0, 237) + "..." : uri; }

// Strict percent-decoding; false on a bad escape (its position in *bad).
bool percentDecode(const std::string& uri, std::string* out, size_t* bad) {
  out->clear();
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      *out += uri[i];
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(uint8_t(uri[i + 1])) || !std::isxdigit(uint8_t(uri[i + 2]))) {
      *bad = i;
      return false;
    }
    *out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
    i += 2;
  }
  return true;
}

// A NUL byte in a buffer's or an image's URI names no file, and where the name is
// used it cuts it short (so that "a.bin%00b" would read a.bin).
Status checkUrisJson(const Json& root) {
  for (const auto& [kind, key] : {std::pair<const char*, const char*>{"buffer", "buffers"}, {"image", "images"}}) {
    const Json& list = rootArray(root, key);
    for (size_t i = 0; i < list.size(); ++i) {
      auto uri = list[i].find("uri");
      if (uri == list[i].end() || !uri->is_string()) continue;
      if (const size_t at = nulByteAt(uri->get<std::string>()); at != std::string::npos)
        return invalidInput(std::string(kind) + " " + std::to_string(i) + ": URI holds a NUL byte at character " +
                            std::to_string(at));
    }
  }
  return Status();
}

// Buffers checked before tinygltf, which reports these without naming the buffer
// (or with the whole data URI in the message). Fills the expected size of every
// external file: a longer file is valid, and only byteLength bytes of it are read.
Status checkBuffersJson(const Json& root, FileFormat format, size_t bin_size, const std::string& base_dir,
                        uint64_t max_file_bytes, std::vector<std::pair<std::string, uint64_t>>* external,
                        std::vector<size_t>* external_buffers) {
  const Json& buffers = rootArray(root, "buffers");
  for (size_t b = 0; b < buffers.size(); ++b) {
    const Json& buffer = buffers[b];
    const std::string place = "buffer " + std::to_string(b);
    if (!buffer.is_object()) return invalidInput(place + ": not an object");
    uint64_t length = 0;
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(buffer, "byteLength", true, &length, place));
    if (length == 0) return invalidInput(place + ": byteLength is 0");
    auto uri_it = buffer.find("uri");
    if (uri_it == buffer.end()) {
      // An EXT_meshopt_compression fallback buffer ("fallback": true) has no data.
      const Json* meshopt = buffer.contains("extensions") && buffer["extensions"].is_object() &&
                                    buffer["extensions"].contains("EXT_meshopt_compression")
                                ? &buffer["extensions"]["EXT_meshopt_compression"]
                                : nullptr;
      if (meshopt && meshopt->is_object() && meshopt->contains("fallback") && (*meshopt)["fallback"] == true) continue;
      if (format != FileFormat::kGlb || b != 0) return invalidInput(place + ": 'uri' is missing");
      if (bin_size == SIZE_MAX) return invalidInput(place + ": the GLB has no BIN chunk");
      if (length > bin_size)
        return invalidInput(place + ": byteLength " + std::to_string(length) + " exceeds the GLB BIN chunk (" +
                            std::to_string(bin_size) + " bytes)");
      continue;
    }
    if (!uri_it->is_string()) return invalidInput(place + ": 'uri' is not a string");
    const std::string uri = uri_it->get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      if (comma == std::string::npos) return invalidInput(place + ": data URI has no ',' before its data");
      const std::string header = uri.substr(5, comma - 5);
      const std::string base64 = ";base64";
      if (header.size() < base64.size() || header.compare(header.size() - base64.size(), base64.size(), base64) != 0)
        return invalidInput(place + ": data URI is not base64");
      const std::string mime = header.substr(0, header.size() - base64.size());
      if (mime != "application/octet-stream" && mime != "application/gltf-buffer")
        return invalidInput(place + ": data URI media type '" + mime +
                            "' is not application/octet-stream or application/gltf-buffer");
      size_t payload = 0, padding = 0;
      for (size_t i = comma + 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == '=') { ++padding; continue; }
        if (padding || !(std::isalnum(uint8_t(c)) || c == '+' || c == '/'))
          return invalidInput(place + ": data URI is not valid base64 (character " + std::to_string(i - comma - 1) + ")");
        ++payload;
      }
      const uint64_t decoded = uint64_t(payload) * 3 / 4;
      if (decoded < length)
        return invalidInput(place + ": data URI holds " + std::to_string(decoded) + " bytes where byteLength is " +
                            std::to_string(length));
      continue;
    }
    std::string name;
    size_t bad = 0;
    if (!percentDecode(uri, &name, &bad))
      return invalidInput(place + ": URI '" + shortUri(uri) + "' has a bad percent escape at character " + std::to_string(bad));
    if (name.empty()) return invalidInput(place + ": 'uri' is empty");
    if (name[0] == '/' || uri.find("://") != std::string::npos || (name.size() > 1 && name[1] == ':'))
      return invalidInput(place + ": URI '" + shortUri(uri) + "' is absolute: only files beside the input are read");
    for (size_t start = 0; start <= name.size();) {
      size_t end = name.find('/', start);
      if (end == std::string::npos) end = name.size();
      if (name.compare(start, end - start, "..") == 0 && end - start == 2)
        return invalidInput(place + ": URI '" + shortUri(uri) + "' leaves the input's folder");
      start = end + 1;
    }
    if (base_dir.empty()) return invalidInput(place + ": external file '" + shortUri(name) + "' with no folder to read it from");
    const std::string path = base_dir + "/" + name;
    struct stat info;
    if (stat(path.c_str(), &info) != 0) return invalidInput(place + ": '" + shortUri(name) + "' not found beside the input");
    if (S_ISDIR(info.st_mode)) return invalidInput(place + ": '" + shortUri(name) + "' is a directory");
    if (!S_ISREG(info.st_mode)) return invalidInput(place + ": '" + shortUri(name) + "' is not a regular file");
    if (uint64_t(info.st_size) < length)
      return invalidInput(place + ": '" + shortUri(name) + "' has " + std::to_string(info.st_size) +
                          " bytes where byteLength is " + std::to_string(length));
    if (length > max_file_bytes)
      return invalidInput(place + ": byteLength " + std::to_string(length) + " exceeds the file limit (--max-memory / 3)");
    char resolved[PATH_MAX], base[PATH_MAX];
    if (!realpath(path.c_str(), resolved) || !realpath(base_dir.c_str(), base))
      return invalidInput(place + ": '" + shortUri(name) + "' cannot be resolved");
    const std::string canonical(resolved), folder(base);
    if (canonical.compare(0, folder.size() + 1, folder + "/") != 0)
      return invalidInput(place + ": '" + shortUri(name) + "' leaves the input's folder (through a link)");
    external->emplace_back(canonical, length);
    external_buffers->push_back(b);
  }
  return Status();
}

// Accessor fields tinygltf reports without naming the accessor.
Status checkAccessorsJson(const Json& root) {
  const Json& accessors = rootArray(root, "accessors");
  for (size_t a = 0; a < accessors.size(); ++a) {
    const std::string place = "accessor " + std::to_string(a);
    if (!accessors[a].is_object()) return invalidInput(place + ": not an object");
    auto sparse = accessors[a].find("sparse");
    if (sparse == accessors[a].end()) continue;
    if (!sparse->is_object()) return invalidInput(place + " sparse: not an object");
    uint64_t count = 0;
    ANIMOPT_RETURN_IF_ERROR(readUnsigned(*sparse, "count", true, &count, place + " sparse"));
    for (const char* part : {"indices", "values"}) {
      auto it = sparse->find(part);
      if (it == sparse->end() || !it->is_object()) return invalidInput(place + " sparse: '" + part + "' is missing");
    }
  }
  return Status();
}

// Every bufferView inside the bytes its buffer really has (the writer copies them all).
Status checkViewRanges(const Document::Impl& doc) {
  const Json& views = rootArray(doc.json, "bufferViews");
  for (size_t v = 0; v < views.size(); ++v) {
    uint64_t offset = 0, length = 0, buffer = 0;
    (void)readUnsigned(views[v], "byteOffset", false, &offset, "");
    (void)readUnsigned(views[v], "byteLength", false, &length, "");
    (void)readUnsigned(views[v], "buffer", false, &buffer, "");
    if (buffer >= doc.buffers.size()) continue;
    const uint64_t size = bufferSize(doc, size_t(buffer));
    const bool meshopt_fallback = size <= 1 && !views[v].contains("extensions") &&
                                  rootArray(doc.json, "buffers")[size_t(buffer)].contains("extensions");
    if (meshopt_fallback) continue;
    if (offset > size || length > size - offset)
      return invalidInput("bufferView " + std::to_string(v) + ": bytes " + std::to_string(offset) + ".." +
                          std::to_string(offset + length) + " exceed buffer " + std::to_string(buffer) + " (" +
                          std::to_string(size) + " bytes)");
  }
  return Status();
}

// tinygltf 2.7.0 refuses integers written with an exponent or a fraction part of
// zero (1e9, 3.0), which JSON and the glTF validator accept: it gets them as
// integers. True when anything was changed.
bool integralNumbers(Json& value) {
  bool changed = false;
  if (value.is_object() || value.is_array()) {
    for (Json& child : value) changed = integralNumbers(child) || changed;
  } else if (value.is_number_float()) {
    const double x = value.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 9.0e15) {
      if (x >= 0) value = uint64_t(x);
      else value = int64_t(x);
      changed = true;
    }
  }
  return changed;
}

// loadMemory; with `file` (the file that `owned` holds whole, and `data` points
// into), `owned` is freed as soon as tinygltf has its copy, and the buffers that are
// ranges of files (a BIN chunk that buffer 0 holds verbatim, external .bin files)
// are let go once the curves are decoded, to be read again when written
// (Document::Impl::sources).
Result<Document> load(const uint8_t* data, size_t size, const std::string& base_dir, const std::string& name,
                      const LoadOptions& options, std::vector<uint8_t>* owned,
                      const std::shared_ptr<const OpenFile>& file) {
  Document document;
  Document::Impl& doc = document.impl();
  doc.path = name;
  doc.base_dir = base_dir;
  doc.file_bytes = size;
  const uint8_t* json_text = nullptr;
  size_t json_size = 0;
  if (size == 0) return invalidInput("the file is empty");
  size_t bin_size = SIZE_MAX, bin_offset = 0;
  ANIMOPT_RETURN_IF_ERROR(parseContainer(data, size, doc, &json_text, &json_size, &bin_size, &bin_offset));
  doc.json_bytes = json_size;
  if (jsonDepth(json_text, json_size, kMaxJsonDepth) > kMaxJsonDepth)
    return invalidInput("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  try {
    doc.json = Json::parse(json_text, json_text + json_size);
  } catch (const std::exception& e) {
    std::string what = e.what();
    auto colon = what.find("] ");
    return invalidInput("invalid JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  if (!doc.json.is_object()) return invalidInput("the JSON document is not an object");
  ANIMOPT_RETURN_IF_ERROR(checkAsset(doc.json));
  ANIMOPT_RETURN_IF_ERROR(checkBufferViewsJson(doc.json));
  ANIMOPT_RETURN_IF_ERROR(checkAccessorsJson(doc.json));
  ANIMOPT_RETURN_IF_ERROR(checkUrisJson(doc.json));
  std::vector<std::pair<std::string, uint64_t>> external;
  std::vector<size_t> external_buffers;  // the buffer of each
  ANIMOPT_RETURN_IF_ERROR(
      checkBuffersJson(doc.json, doc.format, bin_size, base_dir, options.max_file_bytes, &external, &external_buffers));
  ANIMOPT_RETURN_IF_ERROR(checkReferences(doc.json));
  const bool meshopt = usesMeshopt(doc.json);
  // What tinygltf reads: the file, or a copy with stand-ins for meshopt fallback
  // buffers and plain integers where the file wrote 1e9.
  Json for_tiny = meshopt ? withLoadableFallbacks(doc.json) : Json();
  const bool numbers = meshopt ? integralNumbers(for_tiny) : [&] {
    Json copy = doc.json;
    if (!integralNumbers(copy)) return false;
    for_tiny = std::move(copy);
    return true;
  }();
  // tinygltf 2.7.0 refuses an indices accessor without a bufferView, which is how
  // every KHR_draco_mesh_compression primitive is written: its copy goes without
  // those "indices" (animopt reads meshes from the JSON itself).
  bool draco_indices = false;
  {
    const Json& source = (meshopt || numbers) ? for_tiny : doc.json;
    const Json& accessors = rootArray(source, "accessors");
    for (const Json& mesh : rootArray(source, "meshes"))
      for (const Json& primitive : rootArray(mesh, "primitives")) {
        if (!primitive.is_object() || !primitive.contains("indices") || !primitive.contains("extensions")) continue;
        const Json& index = primitive["indices"];
        if (!index.is_number_unsigned() || index.get<uint64_t>() >= accessors.size()) continue;
        const Json& accessor = accessors[size_t(index.get<uint64_t>())];
        if (accessor.is_object() && !accessor.contains("bufferView")) draco_indices = true;
      }
  }
  if (draco_indices) {
    if (!meshopt && !numbers) for_tiny = doc.json;
    const Json& accessors = rootArray(for_tiny, "accessors");
    std::vector<uint8_t> no_view(accessors.size(), 0);
    for (size_t a = 0; a < accessors.size(); ++a)
      no_view[a] = accessors[a].is_object() && !accessors[a].contains("bufferView");
    for (Json& mesh : for_tiny["meshes"])
      if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
        for (Json& primitive : mesh["primitives"])
          if (primitive.is_object() && primitive.contains("indices") && primitive["indices"].is_number_unsigned() &&
              primitive["indices"].get<uint64_t>() < no_view.size() && no_view[primitive["indices"].get<uint64_t>()])
            primitive.erase("indices");
  }
  // Buffers that stay in their files (loadFile, no meshopt to decode): a GLB's BIN
  // chunk that buffer 0 is, and external files that one buffer each reads. tinygltf
  // reads a copy of the JSON in which they are cut to the bytes it reads itself (the
  // images in their bufferViews, whose bytes it does not decode; else 1 byte), the
  // curves are decoded from the files (Document::Impl::sources), and so no second
  // copy of a large buffer is ever held: the file's bytes go before the curves are
  // made.
  uint64_t bin_length = 0;           // buffer 0's byteLength, where it stays in the GLB file
  std::vector<uint64_t> left(rootArray(doc.json, "buffers").size(), 0);  // per buffer: its byteLength where left
  std::vector<std::pair<std::string, uint64_t>> tiny_sizes = external;  // what tinygltf reads of each file
  if (file && owned && !meshopt) {
    const Json& buffers_json = rootArray(doc.json, "buffers");
    if (doc.format == FileFormat::kGlb && bin_size != SIZE_MAX && !buffers_json.empty() && buffers_json[0].is_object() &&
        !buffers_json[0].contains("uri") && buffers_json[0].contains("byteLength") &&
        buffers_json[0]["byteLength"].is_number_unsigned() && buffers_json[0]["byteLength"].get<uint64_t>() > 0 &&
        buffers_json[0]["byteLength"].get<uint64_t>() <= bin_size)
      left[0] = bin_length = buffers_json[0]["byteLength"].get<uint64_t>();
    for (size_t i = 0; i < external.size(); ++i) {
      const size_t uses = size_t(std::count_if(external.begin(), external.end(),
                                               [&](const auto& e) { return e.first == external[i].first; }));
      if (uses == 1 && external_buffers[i] < left.size()) left[external_buffers[i]] = external[i].second;
    }
  }
  const bool cut = std::any_of(left.begin(), left.end(), [](uint64_t l) { return l > 0; });
  std::vector<uint64_t> tiny_length(left.size(), 0);  // per buffer left: the bytes tinygltf gets
  if (cut) {
    const Json& views = rootArray(doc.json, "bufferViews");
    for (size_t b = 0; b < left.size(); ++b)
      if (left[b] > 0) tiny_length[b] = 1;
    for (const Json& image : rootArray(doc.json, "images")) {
      uint64_t v = 0, buffer = 0, offset = 0, length = 0;
      if (!image.is_object() || !readUnsigned(image, "bufferView", true, &v, "").ok() || v >= views.size()) continue;
      (void)readUnsigned(views[size_t(v)], "buffer", false, &buffer, "");
      (void)readUnsigned(views[size_t(v)], "byteOffset", false, &offset, "");
      (void)readUnsigned(views[size_t(v)], "byteLength", false, &length, "");
      if (buffer < left.size() && left[buffer] > 0)
        tiny_length[buffer] = std::max(tiny_length[buffer], std::min(left[buffer], offset + length));
    }
    if (!(meshopt || numbers || draco_indices)) for_tiny = doc.json;
    for (size_t b = 0; b < left.size(); ++b)
      if (left[b] > 0) for_tiny["buffers"][b]["byteLength"] = tiny_length[b];
    for (size_t i = 0; i < external.size(); ++i)
      if (left[external_buffers[i]] > 0) tiny_sizes[i].second = tiny_length[external_buffers[i]];
  }
  std::vector<uint8_t> patched;
  if (bin_length > 0) {
    patched = glbWithBin(for_tiny.dump(), data + bin_offset, size_t(tiny_length[0]));
  } else if (meshopt || numbers || draco_indices || cut) {
    const std::string json = for_tiny.dump();
    if (owned && doc.format == FileFormat::kGlb && json.size() <= json_size) {
      // The file's own bytes, which `owned` holds: the JSON chunk (where
      // parseContainer found it) written over in place, padded with spaces as GLB
      // pads it, the other chunks where they are. No second copy of a large file.
      uint8_t* chunk = owned->data() + (json_text - data);
      std::memcpy(chunk, json.data(), json.size());
      std::memset(chunk + json.size(), ' ', json_size - json.size());
    } else {
      patched = rebuildContainer(json, data, size, doc.format);
    }
  }
  TinyLoadResult tiny = !patched.empty() ? tinyLoad(patched.data(), patched.size(), doc.format == FileFormat::kGlb,
                                                    base_dir, options.max_file_bytes, tiny_sizes)
                                         : tinyLoad(data, size, doc.format == FileFormat::kGlb, base_dir,
                                                    options.max_file_bytes, tiny_sizes);
  if (!tiny.ok) {
    std::string message = firstLine(tiny.error.empty() ? std::string("tinygltf could not load the file") : tiny.error);
    return invalidInput(message);
  }
  doc.buffers = std::move(tiny.buffers);
  if (doc.buffers.size() != left.size()) return invalidInput("buffers could not be resolved");
  if (cut) {
    // The buffers left in their files are read from there from now on.
    doc.sources.resize(doc.buffers.size());
    if (bin_length > 0) doc.sources[0] = BufferSource{file, bin_offset, bin_length};
    for (size_t i = 0; i < external.size(); ++i) {
      const size_t b = external_buffers[i];
      if (left[b] == 0) continue;
      for (const auto& [path, opened] : tiny.opened)
        if (path == external[i].first && opened->size >= left[b]) doc.sources[b] = BufferSource{opened, 0, left[b]};
      if (!doc.sources[b].file) return invalidInput("buffer " + std::to_string(b) + ": '" + external[i].first + "' could not be read");
    }
    for (size_t b = 0; b < left.size(); ++b)
      if (left[b] > 0) std::vector<uint8_t>().swap(doc.buffers[b]);
  }
  // What will be read again from files (loadFile only): the BIN chunk where buffer 0
  // holds it verbatim, and external buffers (the first bytes of the file tinygltf read).
  std::vector<BufferSource> sources(doc.buffers.size());
  const Json& buffers_json = rootArray(doc.json, "buffers");
  if (bin_length == 0 && file && bin_size != SIZE_MAX && !doc.buffers.empty() && !buffers_json.empty() &&
      buffers_json[0].is_object() && !buffers_json[0].contains("uri") && doc.buffers[0].size() <= bin_size &&
      std::memcmp(doc.buffers[0].data(), data + bin_offset, doc.buffers[0].size()) == 0)
    sources[0] = BufferSource{file, bin_offset, doc.buffers[0].size()};
  for (size_t i = 0; file && i < external.size(); ++i) {
    const size_t b = external_buffers[i];
    if (left[b] > 0) continue;  // in its file already
    for (const auto& [path, opened] : tiny.opened)
      if (b < doc.buffers.size() && path == external[i].first && opened->size >= doc.buffers[b].size()) {
        sources[b] = BufferSource{opened, 0, doc.buffers[b].size()};
        break;
      }
  }
  if (owned) std::vector<uint8_t>().swap(*owned);  // `data` is gone from here on
  std::vector<uint8_t>().swap(patched);
  // External buffers count in the size of the input.
  const Json& buffers = rootArray(doc.json, "buffers");
  for (size_t b = 0; b < buffers.size(); ++b) {
    auto uri = buffers[b].find("uri");
    if (uri != buffers[b].end() && uri->is_string() && uri->get<std::string>().rfind("data:", 0) != 0)
      doc.file_bytes += bufferSize(doc, b);
  }
  if (meshopt) ANIMOPT_RETURN_IF_ERROR(decodeMeshopt(doc, options.max_decoded_bytes));
  ANIMOPT_RETURN_IF_ERROR(checkViewRanges(doc));
  Loader loader(doc, options);
  ANIMOPT_RETURN_IF_ERROR(loader.run());
  for (size_t b = 0; b < sources.size(); ++b) {
    if (!sources[b].file || b >= doc.buffers.size() || doc.buffers[b].size() != sources[b].size) continue;
    doc.sources.resize(doc.buffers.size());
    doc.sources[b] = sources[b];
    std::vector<uint8_t>().swap(doc.buffers[b]);
  }
  return document;
}

}  // namespace

Result<Document> loadMemory(const uint8_t* data, size_t size, const std::string& base_dir, const std::string& name,
                            const LoadOptions& options) {
  return load(data, size, base_dir, name, options, nullptr, nullptr);
}

Result<Document> loadFile(const std::string& path, const LoadOptions& options) {
  // The file, tinygltf's copy of its buffers and ours: three times its size.
  auto file = std::make_shared<OpenFile>();
  Result<std::vector<uint8_t>> bytes =
      readWholeFile(path, std::min(options.max_file_bytes, options.max_memory_bytes / 3), file.get());
  if (!bytes.ok()) return Status(bytes.status().code(), bytes.status().message());
  auto slash = path.find_last_of('/');
  std::string base_dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
  if (base_dir.empty()) base_dir = "/";
  const uint8_t* data = bytes->data();
  const size_t size = bytes->size();
  return load(data, size, base_dir, path, options, &bytes.value(), file);
}

}  // namespace animopt::gltf
