// The typed, validated view of a loaded document (see load_steps.h: readDocumentView):
// meshes' morph target counts, nodes, skins, and the animation curves decoded and
// checked.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "animopt/rotation.h"
#include "gltf/accessor.h"
#include "gltf/json_util.h"
#include "gltf/load_steps.h"
#include "gltf/references.h"
#include "gltf/scene.h"

namespace animopt::gltf {
namespace {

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

}  // namespace

Status readDocumentView(Document::Impl& doc, const LoadOptions& options) { return Loader(doc, options).run(); }

}  // namespace animopt::gltf
