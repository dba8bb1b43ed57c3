// Step 1 of saveMemory (see save_steps.h): what each sampler becomes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

#include "animopt/gltf/meshopt_encode.h"
#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/meshopt_views.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

// Every edit fits its sampler; fills (animation, sampler) -> edit.
Status checkEdits(const Document::Impl& doc, const std::vector<SamplerEdit>& edits,
                  std::map<std::pair<uint32_t, uint32_t>, const SamplerEdit*>* edit_of) {
  for (const SamplerEdit& edit : edits) {
    if (edit.animation >= doc.animations.size() || edit.sampler >= doc.animations[edit.animation].samplers.size())
      return outputFailure("edit for a sampler that does not exist");
    const Sampler& sampler = doc.animations[edit.animation].samplers[edit.sampler];
    if (!sampler.simplifiable) return outputFailure("edit for a sampler that cannot be simplified");
    const size_t keys = sampler.curve.keyCount();
    if (edit.drop) {
      (*edit_of)[{edit.animation, edit.sampler}] = &edit;
      continue;
    }
    const Interpolation played = edit.replace ? edit.replacement.interpolation : edit.interpolation;
    if (Status filter = checkMeshoptFilter(edit.filter, edit.filter_bits, sampler.curve.path, played); !filter.ok())
      return outputFailure("edit with a filter that does not fit its sampler: " + filter.message());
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
      (*edit_of)[{edit.animation, edit.sampler}] = &edit;
      continue;
    }
    if (edit.kept.empty() || edit.kept.back() >= keys ||
        !std::is_sorted(edit.kept.begin(), edit.kept.end(), [](uint32_t a, uint32_t b) { return a <= b; }))
      return outputFailure("edit with kept keys that are not ascending indices of the sampler");
    if (edit.interpolation == Interpolation::kCubicSpline &&
        (sampler.curve.interpolation != Interpolation::kCubicSpline || edit.kept.size() != keys))
      return outputFailure("CUBICSPLINE output needs every key of a CUBICSPLINE input");
    (*edit_of)[{edit.animation, edit.sampler}] = &edit;
  }
  return Status();
}

uint64_t hashOf(int component_code, bool is_input, const std::string& type, const std::vector<uint8_t>& bytes) {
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
}

class Planner {
 public:
  Planner(const Document::Impl& doc, SamplerPlan* plan) : doc_(doc), plan_(*plan) {}

  // The edited, dropped and repaired samplers.
  void planEdited(const std::map<std::pair<uint32_t, uint32_t>, const SamplerEdit*>& edit_of) {
    plan_.rewritten.resize(doc_.animations.size());
    plan_.new_interpolation.resize(doc_.animations.size());
    for (size_t a = 0; a < doc_.animations.size(); ++a) {
      const Animation& animation = doc_.animations[a];
      plan_.rewritten[a].assign(animation.samplers.size(), {-1, -1});
      plan_.new_interpolation[a].resize(animation.samplers.size());
      for (size_t s = 0; s < animation.samplers.size(); ++s) {
        const Sampler& sampler = animation.samplers[s];
        plan_.new_interpolation[a][s] = sampler.curve.interpolation;
        if (!sampler.simplifiable) continue;
        auto it = edit_of.find({uint32_t(a), uint32_t(s)});
        if (it != edit_of.end() && it->second->drop) {
          plan_.rewritten[a][s] = {kDropped, kDropped};
        } else if (it != edit_of.end()) {
          // Every edited sampler is rewritten, changed or not.
          rewrite(a, s, editedKeys(sampler, it->second));
        } else if (sampler.repaired) {
          rewrite(a, s, editedKeys(sampler, nullptr));
        }
      }
    }
  }

  // An unchanged sampler whose data shares a bufferView with data that goes is
  // rewritten too (every key, bit for bit), so that the old view is freed whole
  // rather than kept with its dead bytes; repeated, since each rewrite frees more.
  // Views that anything but simplifiable samplers use stay as they are.
  void planSharing(bool any_edit) {
    const Json& accessors_in = rootArray(doc_.json, "accessors");
    const size_t views = rootArray(doc_.json, "bufferViews").size();
    const std::vector<uint8_t> pinned = pinnedViews();
    if (any_edit) rewriteSameTimes(pinned);
    for (bool more = true; more;) {
      more = false;
      std::vector<uint8_t> still_used(accessors_in.size(), 0), freed_view(views, 0);
      for (size_t a = 0; a < doc_.animations.size(); ++a)
        for (size_t s = 0; s < doc_.animations[a].samplers.size(); ++s)
          if (plan_.rewritten[a][s].first == -1) {
            const Sampler& sampler = doc_.animations[a].samplers[s];
            still_used[sampler.input_accessor] = still_used[sampler.output_accessor] = 1;
          }
      for (size_t a = 0; a < doc_.animations.size(); ++a)
        for (size_t s = 0; s < doc_.animations[a].samplers.size(); ++s) {
          if (plan_.rewritten[a][s].first == -1) continue;
          const Sampler& sampler = doc_.animations[a].samplers[s];
          for (uint32_t accessor : {sampler.input_accessor, sampler.output_accessor}) {
            const int bv = viewOf(accessor);
            if (!still_used[accessor] && bv >= 0 && size_t(bv) < views && !pinned[size_t(bv)]) freed_view[size_t(bv)] = 1;
          }
        }
      for (size_t a = 0; a < doc_.animations.size(); ++a)
        for (size_t s = 0; s < doc_.animations[a].samplers.size(); ++s) {
          const Sampler& sampler = doc_.animations[a].samplers[s];
          if (!sampler.simplifiable || plan_.rewritten[a][s].first != -1) continue;
          const int in_view = viewOf(sampler.input_accessor), out_view = viewOf(sampler.output_accessor);
          const bool shares = (in_view >= 0 && size_t(in_view) < views && freed_view[size_t(in_view)]) ||
                              (out_view >= 0 && size_t(out_view) < views && freed_view[size_t(out_view)]);
          if (!shares) continue;
          rewrite(a, s, editedKeys(sampler, nullptr));
          more = true;
        }
    }
  }

 private:
  int viewOf(size_t accessor) const {
    const Json& accessors_in = rootArray(doc_.json, "accessors");
    return accessor < accessors_in.size() && accessors_in[accessor].is_object() && accessors_in[accessor].contains("bufferView")
               ? asIndex(accessors_in[accessor]["bufferView"]) : -1;
  }

  // Per bufferView: used by something other than a simplifiable sampler.
  std::vector<uint8_t> pinnedViews() const {
    const Json& accessors_in = rootArray(doc_.json, "accessors");
    const size_t views = rootArray(doc_.json, "bufferViews").size();
    std::vector<uint8_t> pinned(views, 0);
    std::vector<uint8_t> animation_owned(accessors_in.size(), 0);
    for (const Animation& animation : doc_.animations)
      for (const Sampler& sampler : animation.samplers)
        if (sampler.simplifiable) animation_owned[sampler.input_accessor] = animation_owned[sampler.output_accessor] = 1;
    forEachMeshAccessorRef(doc_.json, [&](const Json& v) {
      const int i = asIndex(v);
      if (i >= 0 && size_t(i) < animation_owned.size()) animation_owned[size_t(i)] = 0;
    });
    for (const Animation& animation : doc_.animations)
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
    forEachOtherBufferViewRef(doc_.json, [&](const Json& v) {
      const int bv = asIndex(v);
      if (bv >= 0 && size_t(bv) < views) pinned[size_t(bv)] = 1;
    });
    return pinned;
  }

  // Unchanged samplers whose key times are those of a rewritten sampler, or of
  // another such sampler, are rewritten too (every key, bit for bit), so that they
  // read one times accessor, where their own data is free to go. Not in a copy (no
  // edits): that writes every byte as it was.
  void rewriteSameTimes(const std::vector<uint8_t>& pinned) {
    const size_t views = pinned.size();
    std::map<std::vector<uint8_t>, std::vector<std::pair<size_t, size_t>>> unchanged_by_times;
    for (size_t a = 0; a < doc_.animations.size(); ++a)
      for (size_t s = 0; s < doc_.animations[a].samplers.size(); ++s) {
        const Sampler& sampler = doc_.animations[a].samplers[s];
        auto ownView = [&](uint32_t accessor) {  // a view only simplifiable samplers use
          const int bv = viewOf(accessor);
          return bv >= 0 && size_t(bv) < views && !pinned[size_t(bv)];
        };
        if (!sampler.simplifiable || plan_.rewritten[a][s].first != -1 || sampler.curve.times.empty() ||
            !ownView(sampler.input_accessor) || !ownView(sampler.output_accessor))
          continue;
        std::vector<uint8_t> times;
        for (float t : sampler.curve.times) encodeComponent(t, ComponentType::kFloat, &times);
        unchanged_by_times[std::move(times)].push_back({a, s});
      }
    for (auto& [times, group] : unchanged_by_times) {
      const uint32_t first_input = doc_.animations[group[0].first].samplers[group[0].second].input_accessor;
      bool one_accessor = true;  // already: nothing to gain, unless a rewritten sampler has these times
      for (const auto& [a, s] : group) one_accessor = one_accessor && doc_.animations[a].samplers[s].input_accessor == first_input;
      const std::string scalar = "SCALAR";
      if (one_accessor && findAccessor(hashOf(kFloatCode, true, scalar, times), kFloatCode, true, scalar, times) < 0)
        continue;
      for (const auto& [a, s] : group) rewrite(a, s, editedKeys(doc_.animations[a].samplers[s], nullptr));
    }
  }

  // Identical new accessors (component type, input or output, type and bytes) are
  // written once: found by a hash of their bytes, then compared (no copy of them).
  // The index of the new accessor with these fields and bytes, or -1.
  // Filtered ones also by their filter and its output.
  int findAccessor(uint64_t hash, int component_code, bool is_input, const std::string& type,
                   const std::vector<uint8_t>& bytes, MeshoptFilter filter = MeshoptFilter::kNone,
                   const std::vector<uint8_t>& codec = {}) const {
    const auto range = new_index_of_.equal_range(hash);
    for (auto it = range.first; it != range.second; ++it) {
      const NewAccessor& other = plan_.new_accessors[size_t(it->second)];
      if (other.component_code == component_code && other.is_input == is_input && other.type == type &&
          other.bytes == bytes && other.filter == filter && other.codec == codec)
        return it->second;
    }
    return -1;
  }

  int addAccessor(NewAccessor accessor) {
    const uint64_t hash = hashOf(accessor.component_code, accessor.is_input, accessor.type, accessor.bytes);
    const int found = findAccessor(hash, accessor.component_code, accessor.is_input, accessor.type, accessor.bytes,
                                   accessor.filter, accessor.codec);
    if (found >= 0) return found;
    const int index = int(plan_.new_accessors.size());
    new_index_of_.emplace(hash, index);
    plan_.new_accessors.push_back(std::move(accessor));
    return index;
  }

  // Writes `keys` as new accessors for sampler (a, s).
  void rewrite(size_t a, size_t s, const EditedKeys& keys) {
    const Curve& curve = doc_.animations[a].samplers[s].curve;
    const Curve& source = *keys.source;
    const std::vector<uint32_t>& kept = keys.kept;
    NewAccessor input;
    input.is_input = true;
    input.type = "SCALAR";
    input.count = kept.size();
    input.min = source.times[kept[0]];
    input.max = source.times[kept.back()];
    input.bytes.reserve(4 * kept.size());
    for (uint32_t k : kept) encodeComponent(source.times[k], ComponentType::kFloat, &input.bytes);
    NewAccessor output;
    const ComponentType stored = keys.stored;
    output.component_code = componentCode(stored);
    output.normalized = stored != ComponentType::kFloat;
    output.type = curve.path == Path::kRotation ? "VEC4" : curve.path == Path::kWeights ? "SCALAR" : "VEC3";
    const uint32_t per_element = curve.path == Path::kWeights ? 1 : curve.dimension;
    const bool cubic_out = keys.interpolation == Interpolation::kCubicSpline;
    const size_t per_key = cubic_out ? source.stride() : curve.dimension;
    std::vector<float> values;
    values.reserve(kept.size() * per_key);
    for (uint32_t k : kept) {
      const float* p = cubic_out ? source.values.data() + size_t(k) * source.stride() : source.keyValue(k);
      values.insert(values.end(), p, p + per_key);
    }
    if (keys.filter != MeshoptFilter::kNone) {
      FilteredBytes filtered =
          filterMeshopt(values.data(), values.size(), meshoptComponents(curve.path), keys.filter, keys.filter_bits);
      output.filter = keys.filter;
      output.bytes = std::move(filtered.decoded);
      output.codec = std::move(filtered.codec);
    } else {
      output.bytes.reserve(values.size() * componentBytes(stored));
      for (float v : values) encodeComponent(v, stored, &output.bytes);
    }
    output.count = kept.size() * (curve.dimension / per_element) * (cubic_out ? 3 : 1);
    plan_.rewritten[a][s] = {addAccessor(std::move(input)), addAccessor(std::move(output))};
    plan_.new_interpolation[a][s] = keys.interpolation;
  }

  const Document::Impl& doc_;
  SamplerPlan& plan_;
  std::unordered_multimap<uint64_t, int> new_index_of_;
};

}  // namespace

Status planSamplers(const Document::Impl& doc, const std::vector<SamplerEdit>& edits, SamplerPlan* out) {
  std::map<std::pair<uint32_t, uint32_t>, const SamplerEdit*> edit_of;
  ANIMOPT_RETURN_IF_ERROR(checkEdits(doc, edits, &edit_of));
  Planner planner(doc, out);
  planner.planEdited(edit_of);
  if (!doc.unknown_references) planner.planSharing(!edits.empty());
  return Status();
}

}  // namespace animopt::gltf
