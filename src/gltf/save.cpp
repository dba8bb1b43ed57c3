// Saving by patching the input's JSON document.
//
// Only animation samplers and the accessors and bufferViews they use change. Data
// that only the old samplers used is removed; every other bufferView's bytes are
// copied verbatim (keeping their offset modulo 4, so every alignment survives);
// new key data is appended in two bufferViews (times, values). All buffers become
// one: the GLB BIN chunk, or <stem>.bin beside a .gltf.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <unordered_map>

#include "gltf/accessor.h"
#include "gltf/document_impl.h"
#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/uri.h"

namespace animopt::gltf {
namespace {

constexpr int kFloatCode = 5126;
constexpr int kDropped = -2;  // a sampler removed with its channels

int componentCode(ComponentType type) {
  switch (type) {
    case ComponentType::kByte: return 5120;
    case ComponentType::kUnsignedByte: return 5121;
    case ComponentType::kShort: return 5122;
    case ComponentType::kUnsignedShort: return 5123;
    case ComponentType::kFloat: return kFloatCode;
  }
  return kFloatCode;
}

// Inverse of the spec's dequantization: exact for values that came from the same type.
// Writes componentBytes(type) bytes at `out`.
void encodeComponentTo(float value, ComponentType type, uint8_t* out) {
  switch (type) {
    case ComponentType::kFloat: std::memcpy(out, &value, 4); break;
    case ComponentType::kByte: { int8_t v = int8_t(std::lround(std::clamp(value, -1.0f, 1.0f) * 127.0f)); std::memcpy(out, &v, 1); break; }
    case ComponentType::kUnsignedByte: { uint8_t v = uint8_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f)); std::memcpy(out, &v, 1); break; }
    case ComponentType::kShort: { int16_t v = int16_t(std::lround(std::clamp(value, -1.0f, 1.0f) * 32767.0f)); std::memcpy(out, &v, 2); break; }
    case ComponentType::kUnsignedShort: { uint16_t v = uint16_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 65535.0f)); std::memcpy(out, &v, 2); break; }
  }
}

void encodeComponent(float value, ComponentType type, std::vector<uint8_t>* out) {
  uint8_t bytes[4];
  encodeComponentTo(value, type, bytes);
  out->insert(out->end(), bytes, bytes + componentBytes(type));
}

}  // namespace

// No allocation: the quantizers call it for every value of long channels.
float storedValue(float value, ComponentType type) {
  if (type == ComponentType::kFloat) return value;
  uint8_t bytes[4];
  encodeComponentTo(value, type, bytes);
  return decodeComponent(bytes, componentCode(type));
}

void storedValues(const float* values, size_t count, ComponentType type, float* out) {
  if (type != ComponentType::kShort) {
    for (size_t i = 0; i < count; ++i) out[i] = storedValue(values[i], type);
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    const float x = std::min(std::max(values[i], -1.0f), 1.0f) * 32767.0f;
    if (!(x == x)) {
      out[i] = storedValue(values[i], type);  // NaN
      continue;
    }
    // std::lround(x), halfway cases away from zero: in double, x + 0.5 (or - 0.5) is
    // exact for |x| >= 2^-30 (24 bits of x, from 2^14 down), and below that rounds
    // to within 2^-52 of 0.5, which still truncates to 0. (5 times quicker than the
    // clamp, lround and decode of storedValue.)
    const double rounded = double(x) + std::copysign(0.5, double(x));
    out[i] = std::max(float(int32_t(rounded)) / 32767.0f, -1.0f);
  }
}

uint32_t componentBytes(ComponentType type) { return componentSize(componentCode(type)); }

namespace {

struct NewAccessor {
  std::vector<uint8_t> bytes;
  int component_code = kFloatCode;
  bool normalized = false;
  std::string type;
  uint64_t count = 0;
  bool is_input = false;
  float min = 0, max = 0;
  uint64_t byte_offset = 0;  // inside its bufferView
};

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

std::string baseName(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string stemOf(const std::string& name) {
  std::string base = baseName(name);
  auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

void remapIndex(Json& value, const std::vector<int>& map) {
  const int old = asIndex(value);
  if (old >= 0 && size_t(old) < map.size() && map[size_t(old)] >= 0) value = map[size_t(old)];
}

// Where an unknown extension may name accessors or bufferViews by index, removing
// one would renumber those after it: of the elements to drop, only those after the
// last one that stays go, and none that such an extension's numbers name.
void dropOnlyTheTail(std::vector<uint8_t>* drop, const std::set<uint64_t>& named) {
  size_t end = drop->size();
  while (end > 0 && (*drop)[end - 1] && !named.count(end - 1)) --end;
  std::fill(drop->begin(), drop->begin() + ptrdiff_t(end), 0);
}

}  // namespace

uint64_t storedKeyBytes(const Sampler& sampler, uint64_t keys, Interpolation interpolation) {
  const uint64_t values = uint64_t(sampler.curve.dimension) * (interpolation == Interpolation::kCubicSpline ? 3 : 1);
  return keys * (4 + values * componentSize(componentCode(sampler.output_component)));
}

Result<std::vector<OutputFile>> saveMemory(const Document& document, const std::vector<SamplerEdit>& edits,
                                           FileFormat format, const std::string& name, SaveStats* out_stats,
                                           const std::string& generator) {
  const Document::Impl& doc = document.impl();
  Json root = doc.json;
  if (!generator.empty()) {
    if (!root.contains("asset") || !root["asset"].is_object()) root["asset"] = Json::object();
    root["asset"]["generator"] = generator;
  }

  // 1. What each sampler becomes.
  std::map<std::pair<uint32_t, uint32_t>, const SamplerEdit*> edit_of;
  for (const SamplerEdit& edit : edits) {
    if (edit.animation >= doc.animations.size() || edit.sampler >= doc.animations[edit.animation].samplers.size())
      return outputFailure("edit for a sampler that does not exist");
    const Sampler& sampler = doc.animations[edit.animation].samplers[edit.sampler];
    if (!sampler.simplifiable) return outputFailure("edit for a sampler that cannot be simplified");
    const size_t keys = sampler.curve.keyCount();
    if (edit.drop) {
      edit_of[{edit.animation, edit.sampler}] = &edit;
      continue;
    }
    if (edit.replace) {
      const Curve& r = edit.replacement;
      // glTF accessors hold finite numbers only (the loader refuses others).
      if (!std::all_of(r.values.begin(), r.values.end(), [](float v) { return std::isfinite(v); }) ||
          !std::all_of(r.times.begin(), r.times.end(), [](float t) { return std::isfinite(t); }))
        return outputFailure("a replacement curve with a value that is not finite");
      if (r.keyCount() == 0 || r.dimension != sampler.curve.dimension || r.path != sampler.curve.path ||
          r.values.size() != r.keyCount() * r.stride() ||
          !std::is_sorted(r.times.begin(), r.times.end(), [](float a, float b) { return a <= b; }))
        return outputFailure("a replacement curve that does not fit its sampler");
      edit_of[{edit.animation, edit.sampler}] = &edit;
      continue;
    }
    if (edit.kept.empty() || edit.kept.back() >= keys ||
        !std::is_sorted(edit.kept.begin(), edit.kept.end(), [](uint32_t a, uint32_t b) { return a <= b; }))
      return outputFailure("edit with kept keys that are not ascending indices of the sampler");
    if (edit.interpolation == Interpolation::kCubicSpline &&
        (sampler.curve.interpolation != Interpolation::kCubicSpline || edit.kept.size() != keys))
      return outputFailure("CUBICSPLINE output needs every key of a CUBICSPLINE input");
    edit_of[{edit.animation, edit.sampler}] = &edit;
  }

  // Identical new accessors (component type, input or output, type and bytes) are
  // written once: found by a hash of their bytes, then compared (no copy of them).
  std::vector<NewAccessor> new_accessors;
  std::unordered_multimap<uint64_t, int> new_index_of;
  auto hashOf = [](int component_code, bool is_input, const std::string& type, const std::vector<uint8_t>& bytes) {
    uint64_t hash = 1469598103934665603ull;  // FNV-1a, 8 bytes at a time
    size_t i = 0;
    for (; i + 8 <= bytes.size(); i += 8) {
      uint64_t word;
      std::memcpy(&word, bytes.data() + i, 8);
      hash = (hash ^ word) * 1099511628211ull;
    }
    for (; i < bytes.size(); ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
    hash = (hash ^ uint64_t(uint32_t(component_code))) * 1099511628211ull;
    hash = (hash ^ uint64_t(is_input)) * 1099511628211ull;
    return hash ^ std::hash<std::string>()(type);
  };
  // The index of the new accessor with these fields and bytes, or -1.
  auto findAccessor = [&](uint64_t hash, int component_code, bool is_input, const std::string& type,
                          const std::vector<uint8_t>& bytes) {
    const auto range = new_index_of.equal_range(hash);
    for (auto it = range.first; it != range.second; ++it) {
      const NewAccessor& other = new_accessors[size_t(it->second)];
      if (other.component_code == component_code && other.is_input == is_input && other.type == type &&
          other.bytes == bytes)
        return it->second;
    }
    return -1;
  };
  auto addAccessor = [&](NewAccessor accessor) {
    const uint64_t hash = hashOf(accessor.component_code, accessor.is_input, accessor.type, accessor.bytes);
    const int found = findAccessor(hash, accessor.component_code, accessor.is_input, accessor.type, accessor.bytes);
    if (found >= 0) return found;
    const int index = int(new_accessors.size());
    new_index_of.emplace(hash, index);
    new_accessors.push_back(std::move(accessor));
    return index;
  };
  // (animation, sampler) -> new accessor indices, -1 where the sampler is unchanged.
  std::vector<std::vector<std::pair<int, int>>> rewritten(doc.animations.size());
  std::vector<std::vector<Interpolation>> new_interpolation(doc.animations.size());
  // Writes keys `kept` of `source` as new accessors for sampler (a, s).
  auto rewrite = [&](size_t a, size_t s, const Curve& source, const std::vector<uint32_t>& kept,
                     Interpolation interpolation, const SamplerEdit* edit) {
    const Sampler& sampler = doc.animations[a].samplers[s];
    const Curve& curve = sampler.curve;
    NewAccessor input;
    input.is_input = true;
    input.type = "SCALAR";
    input.count = kept.size();
    input.min = source.times[kept[0]];
    input.max = source.times[kept.back()];
    input.bytes.reserve(4 * kept.size());
    for (uint32_t k : kept) encodeComponent(source.times[k], ComponentType::kFloat, &input.bytes);
    NewAccessor output;
    // Repaired (renormalized) rotations are written as floats: quantizing them again
    // would move them by up to half a step, outside what was verified.
    const ComponentType stored = edit && edit->set_output_component ? edit->output_component
                                 : sampler.repaired                      ? ComponentType::kFloat
                                                                         : sampler.output_component;
    output.component_code = componentCode(stored);
    output.normalized = stored != ComponentType::kFloat;
    output.type = curve.path == Path::kRotation ? "VEC4" : curve.path == Path::kWeights ? "SCALAR" : "VEC3";
    const uint32_t per_element = curve.path == Path::kWeights ? 1 : curve.dimension;
    const bool cubic_out = interpolation == Interpolation::kCubicSpline;
    output.bytes.reserve(kept.size() * (cubic_out ? source.stride() : curve.dimension) * componentBytes(stored));
    for (uint32_t k : kept) {
      const float* p = cubic_out ? source.values.data() + size_t(k) * source.stride() : source.keyValue(k);
      const size_t n = cubic_out ? source.stride() : curve.dimension;
      for (size_t i = 0; i < n; ++i) encodeComponent(p[i], stored, &output.bytes);
    }
    output.count = kept.size() * (curve.dimension / per_element) * (cubic_out ? 3 : 1);
    rewritten[a][s] = {addAccessor(std::move(input)), addAccessor(std::move(output))};
    new_interpolation[a][s] = interpolation;
  };
  auto everyKey = [](const Curve& curve) {
    std::vector<uint32_t> all(curve.keyCount());
    for (size_t k = 0; k < all.size(); ++k) all[k] = uint32_t(k);
    return all;
  };
  for (size_t a = 0; a < doc.animations.size(); ++a) {
    const Animation& animation = doc.animations[a];
    rewritten[a].assign(animation.samplers.size(), {-1, -1});
    new_interpolation[a].resize(animation.samplers.size());
    for (size_t s = 0; s < animation.samplers.size(); ++s) {
      const Sampler& sampler = animation.samplers[s];
      const Curve& curve = sampler.curve;
      new_interpolation[a][s] = curve.interpolation;
      if (!sampler.simplifiable) continue;
      auto it = edit_of.find({uint32_t(a), uint32_t(s)});
      if (it != edit_of.end() && it->second->drop) {
        rewritten[a][s] = {kDropped, kDropped};
      } else if (it != edit_of.end() && it->second->replace) {
        const Curve& replacement = it->second->replacement;
        rewrite(a, s, replacement, everyKey(replacement), replacement.interpolation, it->second);
      } else if (it != edit_of.end()) {
        // Every edited sampler is rewritten, changed or not.
        rewrite(a, s, curve, it->second->kept, it->second->interpolation, it->second);
      } else if (sampler.repaired) {
        rewrite(a, s, curve, everyKey(curve), curve.interpolation, nullptr);
      }
    }
  }
  // An unchanged sampler whose data shares a bufferView with data that goes is
  // rewritten too (every key, bit for bit), so that the old view is freed whole
  // rather than kept with its dead bytes; repeated, since each rewrite frees more.
  // Views that anything but simplifiable samplers use stay as they are.
  if (!doc.unknown_references) {
    const Json& accessors_in = rootArray(doc.json, "accessors");
    const size_t views = rootArray(doc.json, "bufferViews").size();
    auto viewOf = [&](size_t accessor) {
      return accessor < accessors_in.size() && accessors_in[accessor].is_object() && accessors_in[accessor].contains("bufferView")
                 ? asIndex(accessors_in[accessor]["bufferView"]) : -1;
    };
    std::vector<uint8_t> pinned(views, 0);  // used by something other than a simplifiable sampler
    {
      std::vector<uint8_t> animation_owned(accessors_in.size(), 0);
      for (const Animation& animation : doc.animations)
        for (const Sampler& sampler : animation.samplers)
          if (sampler.simplifiable) animation_owned[sampler.input_accessor] = animation_owned[sampler.output_accessor] = 1;
      forEachMeshAccessorRef(doc.json, [&](const Json& v) {
        const int i = asIndex(v);
        if (i >= 0 && size_t(i) < animation_owned.size()) animation_owned[size_t(i)] = 0;
      });
      for (const Animation& animation : doc.animations)
        for (const Sampler& sampler : animation.samplers)
          if (!sampler.simplifiable) animation_owned[sampler.input_accessor] = animation_owned[sampler.output_accessor] = 0;
      for (size_t i = 0; i < accessors_in.size(); ++i) {
        if (animation_owned[i]) continue;
        forEachAccessorBufferViewRef(accessors_in[i], [&](const Json& v) {
          const int bv = asIndex(v);
          if (bv >= 0 && size_t(bv) < views) pinned[size_t(bv)] = 1;
        });
      }
      for (size_t i = 0; i < accessors_in.size(); ++i) {
        if (!animation_owned[i] || !accessors_in[i].is_object() || !accessors_in[i].contains("sparse")) continue;
        const int bv = viewOf(i);  // sparse data is left where it is
        if (bv >= 0 && size_t(bv) < views) pinned[size_t(bv)] = 1;
      }
      forEachOtherBufferViewRef(doc.json, [&](const Json& v) {
        const int bv = asIndex(v);
        if (bv >= 0 && size_t(bv) < views) pinned[size_t(bv)] = 1;
      });
    }
    // Unchanged samplers whose key times are those of a rewritten sampler, or of
    // another such sampler, are rewritten too (every key, bit for bit), so that they
    // read one times accessor, where their own data is free to go. Not in a copy (no
    // edits): that writes every byte as it was.
    std::map<std::vector<uint8_t>, std::vector<std::pair<size_t, size_t>>> unchanged_by_times;
    for (size_t a = 0; a < doc.animations.size() && !edits.empty(); ++a)
      for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s) {
        const Sampler& sampler = doc.animations[a].samplers[s];
        auto ownView = [&](uint32_t accessor) {  // a view only simplifiable samplers use
          const int bv = viewOf(accessor);
          return bv >= 0 && size_t(bv) < views && !pinned[size_t(bv)];
        };
        if (!sampler.simplifiable || rewritten[a][s].first != -1 || sampler.curve.times.empty() ||
            !ownView(sampler.input_accessor) || !ownView(sampler.output_accessor))
          continue;
        std::vector<uint8_t> times;
        for (float t : sampler.curve.times) encodeComponent(t, ComponentType::kFloat, &times);
        unchanged_by_times[std::move(times)].push_back({a, s});
      }
    for (auto& [times, group] : unchanged_by_times) {
      const uint32_t first_input = doc.animations[group[0].first].samplers[group[0].second].input_accessor;
      bool one_accessor = true;  // already: nothing to gain, unless a rewritten sampler has these times
      for (const auto& [a, s] : group) one_accessor = one_accessor && doc.animations[a].samplers[s].input_accessor == first_input;
      const std::string scalar = "SCALAR";
      if (one_accessor &&
          findAccessor(hashOf(kFloatCode, true, scalar, times), kFloatCode, true, scalar, times) < 0)
        continue;
      for (const auto& [a, s] : group) {
        const Sampler& sampler = doc.animations[a].samplers[s];
        rewrite(a, s, sampler.curve, everyKey(sampler.curve), sampler.curve.interpolation, nullptr);
      }
    }
    for (bool more = true; more;) {
      more = false;
      std::vector<uint8_t> still_used(accessors_in.size(), 0), freed_view(views, 0);
      for (size_t a = 0; a < doc.animations.size(); ++a)
        for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s)
          if (rewritten[a][s].first == -1) {
            const Sampler& sampler = doc.animations[a].samplers[s];
            still_used[sampler.input_accessor] = still_used[sampler.output_accessor] = 1;
          }
      for (size_t a = 0; a < doc.animations.size(); ++a)
        for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s) {
          if (rewritten[a][s].first == -1) continue;
          const Sampler& sampler = doc.animations[a].samplers[s];
          for (uint32_t accessor : {sampler.input_accessor, sampler.output_accessor}) {
            const int bv = viewOf(accessor);
            if (!still_used[accessor] && bv >= 0 && size_t(bv) < views && !pinned[size_t(bv)]) freed_view[size_t(bv)] = 1;
          }
        }
      for (size_t a = 0; a < doc.animations.size(); ++a)
        for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s) {
          const Sampler& sampler = doc.animations[a].samplers[s];
          if (!sampler.simplifiable || rewritten[a][s].first != -1) continue;
          const int in_view = viewOf(sampler.input_accessor), out_view = viewOf(sampler.output_accessor);
          const bool shares = (in_view >= 0 && size_t(in_view) < views && freed_view[size_t(in_view)]) ||
                              (out_view >= 0 && size_t(out_view) < views && freed_view[size_t(out_view)]);
          if (!shares) continue;
          rewrite(a, s, sampler.curve, everyKey(sampler.curve), sampler.curve.interpolation, nullptr);
          more = true;
        }
    }
  }

  // 2. Which old accessors and bufferViews survive.
  const size_t accessor_count = rootArray(root, "accessors").size();
  const size_t view_count = rootArray(root, "bufferViews").size();
  std::vector<uint8_t> used_elsewhere(accessor_count, 0), used_by_old(accessor_count, 0), used_by_new(accessor_count, 0);
  forEachMeshAccessorRef(root, [&](Json& v) {
    const int i = asIndex(v);
    if (i >= 0 && size_t(i) < accessor_count) used_elsewhere[size_t(i)] = 1;
  });
  for (size_t a = 0; a < doc.animations.size(); ++a)
    for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s) {
      const Sampler& sampler = doc.animations[a].samplers[s];
      used_by_old[sampler.input_accessor] = used_by_old[sampler.output_accessor] = 1;
      if (rewritten[a][s].first == -1) used_by_new[sampler.input_accessor] = used_by_new[sampler.output_accessor] = 1;
    }
  std::vector<uint8_t> old_only(accessor_count, 0);  // data that only the old samplers read
  for (size_t i = 0; i < accessor_count; ++i) old_only[i] = used_by_old[i] && !used_by_new[i] && !used_elsewhere[i];
  std::vector<uint8_t> drop_accessor = old_only;
  if (doc.unknown_references) dropOnlyTheTail(&drop_accessor, doc.unknown_numbers);
  std::vector<int> accessor_map(accessor_count, -1);
  int next_accessor = 0;
  for (size_t i = 0; i < accessor_count; ++i)
    if (!drop_accessor[i]) accessor_map[i] = next_accessor++;
  // view_live: read by data that stays in use.
  std::vector<uint8_t> view_kept(view_count, 0), view_used(view_count, 0), view_live(view_count, 0);
  Json& accessors_json = root["accessors"];
  if (!accessors_json.is_array()) accessors_json = Json::array();
  for (size_t i = 0; i < accessor_count; ++i)
    forEachAccessorBufferViewRef(accessors_json[i], [&](Json& v) {
      const int bv = asIndex(v);
      if (bv < 0 || size_t(bv) >= view_count) return;
      view_used[size_t(bv)] = 1;
      if (accessor_map[i] >= 0) view_kept[size_t(bv)] = 1;
      if (!old_only[i]) view_live[size_t(bv)] = 1;
    });
  forEachOtherBufferViewRef(root, [&](Json& v) {
    const int bv = asIndex(v);
    if (bv >= 0 && size_t(bv) < view_count) view_kept[size_t(bv)] = view_live[size_t(bv)] = 1;
  });
  for (size_t v = 0; v < view_count; ++v) {
    const bool released = v < doc.released_views.size() && doc.released_views[v];
    if (!view_used[v] && !released) view_kept[v] = 1;  // unreferenced views stay as they are
  }
  uint64_t dead_bytes = 0;
  if (doc.unknown_references) {
    std::vector<uint8_t> drop_view(view_count, 0);
    for (size_t v = 0; v < view_count; ++v) drop_view[v] = !view_kept[v];
    dropOnlyTheTail(&drop_view, doc.unknown_numbers);
    const Json& views = rootArray(doc.json, "bufferViews");
    for (size_t v = 0; v < view_count; ++v) {
      view_kept[v] = !drop_view[v];
      if (view_kept[v] && view_used[v] && !view_live[v]) dead_bytes += unsignedField(views[v], "byteLength");
    }
  }
  bool any_view_dropped = false;
  for (size_t v = 0; v < view_count; ++v) any_view_dropped = any_view_dropped || !view_kept[v];

  // 3. One output buffer: old views (verbatim), then the new times and values.
  std::vector<uint8_t> bin;
  // Reserved beyond the old bytes: the new accessors (each 4-aligned) and, in a GLB,
  // room for what goes before the BIN chunk (header, JSON, chunk header), so that
  // the file is made in bin's own memory (see 5): the input's JSON, 512 bytes a new
  // accessor and 64 KiB. A JSON that grows more (numbers the input wrote shorter
  // than they are written back) is put together with bin in a new buffer instead.
  uint64_t room = 0;
  for (const NewAccessor& accessor : new_accessors) room += accessor.bytes.size() + 3;
  if (format == FileFormat::kGlb) room += 28 + doc.json_bytes + 512 * new_accessors.size() + 65536;
  std::vector<int> view_map(view_count, -1);
  std::vector<uint64_t> view_offset(view_count, 0);
  const Json& views_in = rootArray(doc.json, "bufferViews");
  auto viewField = [&](size_t v, const char* key) -> uint64_t {
    auto it = views_in[v].find(key);
    return (it != views_in[v].end() && it->is_number_unsigned()) ? it->get<uint64_t>() : 0;
  };
  auto viewBuffer = [&](size_t v) { return size_t(viewField(v, "buffer")); };
  if (!any_view_dropped && !doc.compact_buffers) {
    // Whole buffers back to back, each at a multiple of 4: every old offset stays valid.
    std::vector<uint64_t> buffer_base(doc.buffers.size(), 0);
    uint64_t total = 0;
    for (size_t b = 0; b < doc.buffers.size(); ++b) total = ((total + 3) & ~uint64_t(3)) + bufferSize(doc, b);
    bin.reserve(size_t(total + room));
    for (size_t b = 0; b < doc.buffers.size(); ++b) {
      const uint64_t size = bufferSize(doc, b);
      bin.resize((bin.size() + 3) & ~size_t(3), 0);
      buffer_base[b] = bin.size();
      bin.resize(bin.size() + size_t(size));
      ANIMOPT_RETURN_IF_ERROR(copyBufferBytes(doc, b, 0, size, bin.data() + buffer_base[b]));
    }
    for (size_t v = 0; v < view_count; ++v) {
      view_map[v] = int(v);
      view_offset[v] = buffer_base[std::min(viewBuffer(v), doc.buffers.size() - 1)] + viewField(v, "byteOffset");
    }
  } else {
    uint64_t total = room;
    for (size_t v = 0; v < view_count; ++v)
      if (view_kept[v]) total += viewField(v, "byteLength") + 6;
    bin.reserve(size_t(total));
    int next_view = 0;
    for (size_t v = 0; v < view_count; ++v) {
      if (!view_kept[v]) continue;
      const uint64_t offset = viewField(v, "byteOffset"), length = viewField(v, "byteLength");
      const uint64_t size = bufferSize(doc, viewBuffer(v));
      if (offset > size || length > size - offset)
        return outputFailure("bufferView " + std::to_string(v) + " exceeds its buffer; cannot copy it");
      bin.resize((bin.size() + 3) & ~size_t(3), 0);
      bin.resize(bin.size() + offset % 4, 0);
      view_map[v] = next_view++;
      view_offset[v] = bin.size();
      bin.resize(bin.size() + size_t(length));
      ANIMOPT_RETURN_IF_ERROR(copyBufferBytes(doc, viewBuffer(v), offset, length, bin.data() + view_offset[v]));
    }
  }
  // Every new accessor in one bufferView (times first, then values; each 4-aligned):
  // a view costs JSON bytes, and nothing gains from two.
  int new_view = -1;
  uint64_t new_view_offset = 0, new_view_length = 0;
  int next_view_index = 0;
  for (size_t v = 0; v < view_count; ++v) next_view_index = std::max(next_view_index, view_map[v] + 1);
  for (int part = 0; part < 2; ++part) {
    for (NewAccessor& accessor : new_accessors) {
      if (accessor.is_input != (part == 0)) continue;
      bin.resize((bin.size() + 3) & ~size_t(3), 0);
      if (new_view < 0) new_view_offset = bin.size(), new_view = next_view_index++;
      accessor.byte_offset = bin.size() - new_view_offset;
      bin.insert(bin.end(), accessor.bytes.begin(), accessor.bytes.end());
      std::vector<uint8_t>().swap(accessor.bytes);  // in bin now
    }
  }
  if (new_view >= 0) new_view_length = bin.size() - new_view_offset;

  // 4. The JSON patch.
  Json views_out = Json::array();
  for (size_t v = 0; v < view_count; ++v) {
    if (view_map[v] < 0) continue;
    Json view = views_in[v];
    view["buffer"] = 0;
    if (view_offset[v] != 0 || view.contains("byteOffset")) view["byteOffset"] = view_offset[v];
    views_out.push_back(std::move(view));
  }
  if (new_view >= 0)
    views_out.push_back(Json{{"buffer", 0}, {"byteOffset", new_view_offset}, {"byteLength", new_view_length}});

  Json accessors_out = Json::array();
  for (size_t i = 0; i < accessor_count; ++i) {
    if (accessor_map[i] < 0) continue;
    Json accessor = accessors_json[i];
    forEachAccessorBufferViewRef(accessor, [&](Json& v) { remapIndex(v, view_map); });
    accessors_out.push_back(std::move(accessor));
  }
  for (const NewAccessor& accessor : new_accessors) {
    Json a = Json::object();
    a["bufferView"] = new_view;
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
  const int first_new_accessor = next_accessor;

  forEachMeshAccessorRef(root, [&](Json& v) { remapIndex(v, accessor_map); });
  forEachOtherBufferViewRef(root, [&](Json& v) { remapIndex(v, view_map); });
  if (auto animations = root.find("animations"); animations != root.end() && animations->is_array()) {
    for (size_t a = 0; a < animations->size() && a < doc.animations.size(); ++a) {
      Json& samplers = (*animations)[a]["samplers"];
      // Dropped samplers go with their channels; the others are renumbered.
      std::vector<int> sampler_map(samplers.size(), -1);
      int next_sampler = 0;
      for (size_t s = 0; s < samplers.size(); ++s)
        if (rewritten[a][s].first != kDropped) sampler_map[s] = next_sampler++;
      if (next_sampler < int(samplers.size())) {
        Json kept_channels = Json::array();
        for (Json& channel : (*animations)[a]["channels"]) {
          const int old_sampler = asIndex(channel.value("sampler", Json()));
          if (old_sampler < 0 || size_t(old_sampler) >= sampler_map.size() || sampler_map[size_t(old_sampler)] < 0)
            continue;
          channel["sampler"] = sampler_map[size_t(old_sampler)];
          kept_channels.push_back(std::move(channel));
        }
        if (kept_channels.empty()) return outputFailure("an edit would remove every channel of animation " + std::to_string(a));
        (*animations)[a]["channels"] = std::move(kept_channels);
      }
      for (size_t s = 0; s < samplers.size(); ++s) {
        Json& sampler = samplers[s];
        const auto [input, output] = rewritten[a][s];
        if (input == kDropped) continue;
        if (input >= 0) {
          sampler["input"] = first_new_accessor + input;
          sampler["output"] = first_new_accessor + output;
          const Interpolation interpolation = new_interpolation[a][s];
          if (sampler.contains("interpolation") || interpolation != Interpolation::kLinear)
            sampler["interpolation"] = interpolationName(interpolation);
        } else {
          remapIndex(sampler["input"], accessor_map);
          remapIndex(sampler["output"], accessor_map);
        }
      }
      if (next_sampler < int(samplers.size())) {
        Json kept_samplers = Json::array();
        for (size_t s = 0; s < samplers.size(); ++s)
          if (sampler_map[s] >= 0) kept_samplers.push_back(std::move(samplers[s]));
        samplers = std::move(kept_samplers);
      }
    }
  }

  if (accessors_out.empty()) root.erase("accessors");
  else root["accessors"] = std::move(accessors_out);
  if (views_out.empty()) root.erase("bufferViews");
  else root["bufferViews"] = std::move(views_out);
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
  }

  const std::string text = root.dump();
  std::vector<uint8_t>& main_bytes = files[0].bytes;
  if (format == FileFormat::kGltf) {
    main_bytes.assign(text.begin(), text.end());
    if (!bin.empty()) files.push_back(OutputFile{bin_name, std::move(bin)});
  } else {
    const size_t json_padded = (text.size() + 3) & ~size_t(3);
    const size_t bin_padded = (bin.size() + 3) & ~size_t(3);
    const size_t total = 12 + 8 + json_padded + (bin.empty() ? 0 : 8 + bin_padded);
    if (total > UINT32_MAX) return outputFailure("the GLB would exceed 4 GiB");
    // The header, the JSON chunk and the BIN chunk's header, then bin. Where bin has
    // the room (reserved in 3), they go in front of it in its own memory: a large
    // buffer (a copy of a long take) is not held twice.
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
      main_bytes = std::move(head);
    } else {
      put32(uint32_t(bin_padded));
      put32(0x004E4942);
      bin.resize(bin_padded, 0);
      if (bin.capacity() >= head.size() + bin.size()) {
        bin.insert(bin.begin(), head.begin(), head.end());  // within its capacity: moved, not copied
        main_bytes = std::move(bin);
      } else {
        main_bytes = std::move(head);
        main_bytes.reserve(total);
        main_bytes.insert(main_bytes.end(), bin.begin(), bin.end());
      }
      std::vector<uint8_t>().swap(bin);
    }
  }

  if (out_stats) {
    SaveStats stats;
    for (const OutputFile& file : files) stats.file_bytes += file.bytes.size();
    stats.json_bytes = text.size();
    stats.animation_bytes_per_animation = animationAccessorBytes(root, &stats.animation_bytes);
    stats.split = sizeSplitOf(root, stats.json_bytes, stats.file_bytes);
    stats.dead_animation_bytes = dead_bytes;
    *out_stats = stats;
  }
  return files;
}

namespace {

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

// Temporary files of saves in progress, for removeTemporaryFiles() in a signal
// handler: fixed slots, no allocation, no locks.
constexpr int kTempSlots = 64;
constexpr size_t kTempPathMax = 4096;
char g_temp_path[kTempSlots][kTempPathMax];
std::atomic<int> g_temp_used[kTempSlots];

int registerTemp(const char* path) {
  const size_t n = std::strlen(path);
  if (n >= kTempPathMax) return -1;
  for (int slot = 0; slot < kTempSlots; ++slot) {
    int expected = 0;
    if (!g_temp_used[slot].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_temp_path[slot], path, n + 1);
    g_temp_used[slot].store(2);  // readable
    return slot;
  }
  return -1;  // more than kTempSlots at once: still removed on errors, not on signals
}

void unregisterTemp(int slot) {
  if (slot >= 0) g_temp_used[slot].store(0);
}

void heldSignals(sigset_t* set) {
  sigemptyset(set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(set, sig);
}

// A written temporary file beside its target, renamed over it at commit.
struct Staged {
  std::string temp, target;
  int slot = -1;
};

void discard(std::vector<Staged>* staged) {
  for (Staged& file : *staged) {
    ::unlink(file.temp.c_str());
    unregisterTemp(file.slot);
  }
  staged->clear();
}

// ANIMOPT_TEST_SLOW_WRITE=<microseconds>: sleeps after every 64 KiB written (tests
// kill the process while it writes).
useconds_t slowWriteMicros() {
  const char* value = std::getenv("ANIMOPT_TEST_SLOW_WRITE");
  return value ? useconds_t(std::strtoul(value, nullptr, 10)) : 0;
}

Status stage(const std::string& path, const std::vector<uint8_t>& bytes, std::vector<Staged>* staged) {
  std::string temp = path + ".animopt-XXXXXX";
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  // Created and registered with the terminating signals held back, so that the
  // handler never misses a file that exists.
  sigset_t held, previous;
  heldSignals(&held);
  sigprocmask(SIG_BLOCK, &held, &previous);
  const int fd = mkstemp(name.data());
  const int create_errno = errno;
  if (fd >= 0) staged->push_back(Staged{name.data(), path, registerTemp(name.data())});
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  if (fd < 0) return outputFailure(path + ": cannot create a temporary file: " + std::strerror(create_errno));
  const useconds_t slow = slowWriteMicros();
  size_t written = 0;
  while (written < bytes.size()) {
    const size_t chunk = std::min<size_t>(bytes.size() - written, size_t(1) << 16);
    const ssize_t n = ::write(fd, bytes.data() + written, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return outputFailure(path + ": cannot write: " + reason);
    }
    written += size_t(n);
    if (slow) ::usleep(slow);
  }
  fchmod(fd, 0644);
  if (::close(fd) != 0) return outputFailure(path + ": cannot write: " + std::strerror(errno));
  return Status();
}

// Renames every staged file over its target in order, with SIGINT, SIGTERM, SIGHUP
// and SIGQUIT held back meanwhile: a polite kill lands before the first rename
// (the handler removes the temporary files) or after the last.
Status commit(std::vector<Staged>* staged) {
  sigset_t held, previous;
  heldSignals(&held);
  sigprocmask(SIG_BLOCK, &held, &previous);
  Status status;
  size_t done = 0;
  for (; done < staged->size(); ++done) {
    Staged& file = (*staged)[done];
    if (std::rename(file.temp.c_str(), file.target.c_str()) != 0) {
      status = outputFailure(file.target + ": cannot write: " + std::strerror(errno));
      break;
    }
    unregisterTemp(file.slot);
  }
  staged->erase(staged->begin(), staged->begin() + ptrdiff_t(done));
  discard(staged);
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  return status;
}

std::string dirOf(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// A relative image URI resolves against the file that names it: when the output
// goes to another folder, the image files go along (same relative names), so the
// output does not point at nothing. Missing or unsafe ones are left alone.
void copyExternalImages(const Document::Impl& doc, const std::string& out_dir, std::vector<OutputFile>* files) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path in_dir = fs::weakly_canonical(doc.base_dir.empty() ? "." : doc.base_dir, error);
  const fs::path target_dir = fs::weakly_canonical(out_dir.empty() ? "." : out_dir, error);
  if (doc.base_dir.empty() || in_dir == target_dir) return;
  for (const Json& image : rootArray(doc.json, "images")) {
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;
    const std::string name = uriDecode(uri);
    const fs::path relative(name);
    if (name.empty() || relative.is_absolute() ||
        std::any_of(relative.begin(), relative.end(), [](const fs::path& part) { return part == ".."; }))
      continue;
    const fs::path source = fs::weakly_canonical(in_dir / relative, error);
    if (error || !fs::is_regular_file(source, error)) continue;
    const std::string source_text = source.string(), base_text = in_dir.string() + "/";
    if (source_text.compare(0, base_text.size(), base_text) != 0) continue;  // a link out of the folder
    std::ifstream in(source, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.bad()) files->push_back(OutputFile{name, std::move(bytes)});
  }
}

}  // namespace

Status writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::vector<Staged> staged;
  Status status = stage(path, bytes, &staged);
  if (!status.ok()) {
    discard(&staged);
    return status;
  }
  return commit(&staged);
}

void removeTemporaryFiles() noexcept {
  for (int slot = 0; slot < kTempSlots; ++slot)
    if (g_temp_used[slot].load() == 2) ::unlink(g_temp_path[slot]);
}

Status saveFile(const Document& document, const std::vector<SamplerEdit>& edits, const std::string& path,
                bool allow_overwrite_input, SaveStats* out_stats, const std::string& generator, bool never_larger) {
  Result<FileFormat> format = formatFromPath(path);
  if (!format.ok()) return outputFailure(format.status().message());
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveMemory(document, edits, format.value(), baseName(path), &stats, generator);
  if (!files.ok()) return files.status();
  if (never_larger && stats.file_bytes >= document.fileBytes() && (!edits.empty() || !generator.empty())) {
    // Nothing made it smaller: the input as it is (generator too).
    const uint64_t dead_bytes = stats.dead_animation_bytes;  // of the output not written: the report says why
    files = saveMemory(document, {}, format.value(), baseName(path), &stats);
    if (!files.ok()) return files.status();
    stats.kept_input = true;
    stats.dead_animation_bytes = dead_bytes;
  }
  if (out_stats) *out_stats = stats;
  const Document::Impl& doc = document.impl();
  // Files the input consists of: never written over unless asked.
  std::vector<std::string> inputs = {doc.path};
  const Json& buffers = rootArray(doc.json, "buffers");
  for (const Json& buffer : buffers)
    if (buffer.is_object() && buffer.contains("uri") && buffer["uri"].is_string() &&
        buffer["uri"].get<std::string>().rfind("data:", 0) != 0)
      inputs.push_back(doc.base_dir + "/" + uriDecode(buffer["uri"].get<std::string>()));
  const std::string dir = dirOf(path);
  copyExternalImages(doc, dir, &files.value());
  for (const OutputFile& file : files.value()) {
    const std::string target = dir + file.name;
    for (const std::string& input : inputs)
      if (sameFile(target, input) && !allow_overwrite_input)
        return outputFailure(target + ": is an input file; refusing to write over it (use --in-place)");
  }
  // Every file is written in full beside its target first; then all are renamed
  // over their targets, the main file last: it never names a .bin or an image that
  // is not in place yet. On any failure every temporary file is removed.
  std::vector<OutputFile>& outputs = files.value();
  std::rotate(outputs.begin(), outputs.begin() + 1, outputs.end());
  std::vector<Staged> staged;
  for (const OutputFile& file : outputs) {
    const auto slash = file.name.find_last_of('/');
    if (slash != std::string::npos) {
      std::error_code ignored;
      std::filesystem::create_directories(dir + file.name.substr(0, slash), ignored);
    }
    Status status = stage(dir + file.name, file.bytes, &staged);
    if (!status.ok()) {
      discard(&staged);
      return status;
    }
  }
  return commit(&staged);
}

}  // namespace animopt::gltf
