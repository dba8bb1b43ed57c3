// Steps 4 and 5 of saveMemory (see save_steps.h): the JSON patch, and the files
// around it (a .gltf with its .bin, or one GLB).
#include <cctype>
#include <cstring>

#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

void remapIndex(Json& value, const std::vector<int>& map) {
  const int old = asIndex(value);
  if (old >= 0 && size_t(old) < map.size() && map[size_t(old)] >= 0) value = map[size_t(old)];
}

// Percent-encodes a file name for a URI (RFC 3986 unreserved characters pass).
std::string uriEncode(const std::string& name) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') out += char(c);
    else { out += '%'; out += kHex[c >> 4]; out += kHex[c & 15]; }
  }
  return out;
}

std::string stemOf(const std::string& name) {
  std::string base = baseName(name);
  auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

// The kept old bufferViews, renumbered into buffer 0, then the new accessors' view.
Json viewsOut(const Document::Impl& doc, const OutputBuffer& buffer) {
  const Json& views_in = rootArray(doc.json, "bufferViews");
  Json views_out = Json::array();
  for (size_t v = 0; v < buffer.view_map.size(); ++v) {
    if (buffer.view_map[v] < 0) continue;
    Json view = views_in[v];
    view["buffer"] = 0;
    if (buffer.view_offset[v] != 0 || view.contains("byteOffset")) view["byteOffset"] = buffer.view_offset[v];
    views_out.push_back(std::move(view));
  }
  for (const NewView& view : buffer.new_views)
    views_out.push_back(Json{{"buffer", 0}, {"byteOffset", view.offset}, {"byteLength", view.length}});
  return views_out;
}

// The kept old accessors (their views renumbered), then the new ones.
Json accessorsOut(const SamplerPlan& plan, const KeptElements& kept, const OutputBuffer& buffer, Json& root) {
  Json& accessors_json = root["accessors"];
  Json accessors_out = Json::array();
  for (size_t i = 0; i < kept.accessor_map.size(); ++i) {
    if (kept.accessor_map[i] < 0) continue;
    Json accessor = accessors_json[i];
    forEachAccessorBufferViewRef(accessor, [&](Json& v) { remapIndex(v, buffer.view_map); });
    accessors_out.push_back(std::move(accessor));
  }
  for (const NewAccessor& accessor : plan.new_accessors) {
    Json a = Json::object();
    a["bufferView"] = buffer.new_views[size_t(accessor.view)].index;
    if (accessor.byte_offset) a["byteOffset"] = accessor.byte_offset;
    a["componentType"] = accessor.component_code;
    if (accessor.normalized) a["normalized"] = true;
    a["count"] = accessor.count;
    a["type"] = accessor.type;
    if (accessor.is_input) {
      a["min"] = Json::array({double(accessor.min)});
      a["max"] = Json::array({double(accessor.max)});
    }
    accessors_out.push_back(std::move(a));
  }
  return accessors_out;
}

// Animation a's samplers and channels: dropped samplers go with their channels; the
// others are renumbered and point at their new accessors.
Status patchAnimation(const SamplerPlan& plan, const KeptElements& kept, size_t a, Json& animation) {
  const int first_new_accessor = kept.next_accessor;
  Json& samplers = animation["samplers"];
  std::vector<int> sampler_map(samplers.size(), -1);
  int next_sampler = 0;
  for (size_t s = 0; s < samplers.size(); ++s)
    if (plan.rewritten[a][s].first != kDropped) sampler_map[s] = next_sampler++;
  if (next_sampler < int(samplers.size())) {
    Json kept_channels = Json::array();
    for (Json& channel : animation["channels"]) {
      const int old_sampler = asIndex(channel.value("sampler", Json()));
      if (old_sampler < 0 || size_t(old_sampler) >= sampler_map.size() || sampler_map[size_t(old_sampler)] < 0)
        continue;
      channel["sampler"] = sampler_map[size_t(old_sampler)];
      kept_channels.push_back(std::move(channel));
    }
    if (kept_channels.empty()) return outputFailure("an edit would remove every channel of animation " + std::to_string(a));
    animation["channels"] = std::move(kept_channels);
  }
  for (size_t s = 0; s < samplers.size(); ++s) {
    Json& sampler = samplers[s];
    const auto [input, output] = plan.rewritten[a][s];
    if (input == kDropped) continue;
    if (input >= 0) {
      sampler["input"] = first_new_accessor + input;
      sampler["output"] = first_new_accessor + output;
      const Interpolation interpolation = plan.new_interpolation[a][s];
      if (sampler.contains("interpolation") || interpolation != Interpolation::kLinear)
        sampler["interpolation"] = interpolationName(interpolation);
    } else {
      remapIndex(sampler["input"], kept.accessor_map);
      remapIndex(sampler["output"], kept.accessor_map);
    }
  }
  if (next_sampler < int(samplers.size())) {
    Json kept_samplers = Json::array();
    for (size_t s = 0; s < samplers.size(); ++s)
      if (sampler_map[s] >= 0) kept_samplers.push_back(std::move(samplers[s]));
    samplers = std::move(kept_samplers);
  }
  return Status();
}

}  // namespace

std::string baseName(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

Status patchJson(const Document::Impl& doc, const SamplerPlan& plan, const KeptElements& kept,
                 const OutputBuffer& buffer, Json& root) {
  Json views_out = viewsOut(doc, buffer);
  Json accessors_out = accessorsOut(plan, kept, buffer, root);
  forEachMeshAccessorRef(root, [&](Json& v) { remapIndex(v, kept.accessor_map); });
  forEachOtherBufferViewRef(root, [&](Json& v) { remapIndex(v, buffer.view_map); });
  if (auto animations = root.find("animations"); animations != root.end() && animations->is_array())
    for (size_t a = 0; a < animations->size() && a < doc.animations.size(); ++a)
      ANIMOPT_RETURN_IF_ERROR(patchAnimation(plan, kept, a, (*animations)[a]));
  if (accessors_out.empty()) root.erase("accessors");
  else root["accessors"] = std::move(accessors_out);
  if (views_out.empty()) root.erase("bufferViews");
  else root["bufferViews"] = std::move(views_out);
  return Status();
}

namespace {

// The GLB of `text` and bin: the header, the JSON chunk and the BIN chunk's header,
// then bin. Where bin has the room (reserved by buildBuffer), they go in front of it
// in its own memory: a large buffer (a copy of a long take) is not held twice.
Status glbFile(const std::string& text, std::vector<uint8_t> bin, std::vector<uint8_t>* main_bytes) {
  const size_t json_padded = (text.size() + 3) & ~size_t(3);
  const size_t bin_padded = (bin.size() + 3) & ~size_t(3);
  const size_t total = 12 + 8 + json_padded + (bin.empty() ? 0 : 8 + bin_padded);
  if (total > UINT32_MAX) return outputFailure("the GLB would exceed 4 GiB");
  std::vector<uint8_t> head;
  head.reserve(28 + json_padded);
  auto put32 = [&](uint32_t v) {
    const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
    head.insert(head.end(), b, b + 4);
  };
  put32(0x46546C67);
  put32(2);
  put32(uint32_t(total));
  put32(uint32_t(json_padded));
  put32(0x4E4F534A);
  head.insert(head.end(), text.begin(), text.end());
  head.resize(head.size() + (json_padded - text.size()), ' ');
  if (bin.empty()) {
    *main_bytes = std::move(head);
    return Status();
  }
  put32(uint32_t(bin_padded));
  put32(0x004E4942);
  bin.resize(bin_padded, 0);
  if (bin.capacity() >= head.size() + bin.size()) {
    bin.insert(bin.begin(), head.begin(), head.end());  // within its capacity: moved, not copied
    *main_bytes = std::move(bin);
  } else {
    *main_bytes = std::move(head);
    main_bytes->reserve(total);
    main_bytes->insert(main_bytes->end(), bin.begin(), bin.end());
  }
  return Status();
}

}  // namespace

Result<std::vector<OutputFile>> container(const Document::Impl& doc, Json& root, std::vector<uint8_t> bin,
                                          FileFormat format, const std::string& name, uint64_t fallback_bytes,
                                          uint64_t* out_json_bytes) {
  std::vector<OutputFile> files(1);
  files[0].name = name;
  const std::string bin_name = stemOf(name) + ".bin";
  if (bin.empty()) {
    root.erase("buffers");
  } else {
    Json buffer = Json::object();
    const Json& buffers_in = rootArray(doc.json, "buffers");
    if (!buffers_in.empty() && buffers_in[0].is_object()) buffer = buffers_in[0];
    buffer["byteLength"] = bin.size();
    if (format == FileFormat::kGlb) buffer.erase("uri");
    else buffer["uri"] = uriEncode(bin_name);
    // Keep key order: uri before byteLength as glTF writers do, when it was absent.
    root["buffers"] = Json::array({std::move(buffer)});
    if (fallback_bytes > 0)
      root["buffers"].push_back(
          Json{{"byteLength", fallback_bytes}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  }
  const std::string text = root.dump();
  *out_json_bytes = text.size();
  if (format == FileFormat::kGltf) {
    files[0].bytes.assign(text.begin(), text.end());
    if (!bin.empty()) files.push_back(OutputFile{bin_name, std::move(bin)});
  } else {
    ANIMOPT_RETURN_IF_ERROR(glbFile(text, std::move(bin), &files[0].bytes));
  }
  return files;
}

}  // namespace animopt::gltf
