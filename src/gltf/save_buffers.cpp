// Steps 2 and 3 of saveMemory (see save_steps.h): the old accessors and bufferViews
// that survive, and the one output buffer. Data that only the old samplers used is
// removed; every other bufferView's bytes are copied verbatim (keeping their offset
// modulo 4, so every alignment survives); new key data is appended in one bufferView
// (times, then values).
#include <algorithm>
#include <set>

#include "gltf/json_refs.h"
#include "gltf/json_util.h"
#include "gltf/meshopt_views.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

// Where an unknown extension may name accessors or bufferViews by index, removing
// one would renumber those after it: of the elements to drop, only those after the
// last one that stays go, and none that such an extension's numbers name.
void dropOnlyTheTail(std::vector<uint8_t>* drop, const std::set<uint64_t>& named) {
  size_t end = drop->size();
  while (end > 0 && (*drop)[end - 1] && !named.count(end - 1)) --end;
  std::fill(drop->begin(), drop->begin() + ptrdiff_t(end), 0);
}

// Per old accessor: read only by the old samplers (none that stays as it is, no mesh).
std::vector<uint8_t> oldOnlyAccessors(const Document::Impl& doc, const SamplerPlan& plan, Json& root) {
  const size_t accessor_count = rootArray(root, "accessors").size();
  std::vector<uint8_t> used_elsewhere(accessor_count, 0), used_by_old(accessor_count, 0), used_by_new(accessor_count, 0);
  forEachMeshAccessorRef(root, [&](Json& v) {
    const int i = asIndex(v);
    if (i >= 0 && size_t(i) < accessor_count) used_elsewhere[size_t(i)] = 1;
  });
  for (size_t a = 0; a < doc.animations.size(); ++a)
    for (size_t s = 0; s < doc.animations[a].samplers.size(); ++s) {
      const Sampler& sampler = doc.animations[a].samplers[s];
      used_by_old[sampler.input_accessor] = used_by_old[sampler.output_accessor] = 1;
      if (plan.rewritten[a][s].first == -1) used_by_new[sampler.input_accessor] = used_by_new[sampler.output_accessor] = 1;
    }
  std::vector<uint8_t> old_only(accessor_count, 0);
  for (size_t i = 0; i < accessor_count; ++i) old_only[i] = used_by_old[i] && !used_by_new[i] && !used_elsewhere[i];
  return old_only;
}

}  // namespace

KeptElements keptElements(const Document::Impl& doc, const SamplerPlan& plan, Json& root) {
  KeptElements kept;
  const size_t accessor_count = rootArray(root, "accessors").size();
  const size_t view_count = rootArray(root, "bufferViews").size();
  kept.old_only = oldOnlyAccessors(doc, plan, root);
  const std::vector<uint8_t>& old_only = kept.old_only;
  std::vector<uint8_t> drop_accessor = old_only;
  if (doc.unknown_references) dropOnlyTheTail(&drop_accessor, doc.unknown_numbers);
  kept.accessor_map.assign(accessor_count, -1);
  for (size_t i = 0; i < accessor_count; ++i)
    if (!drop_accessor[i]) kept.accessor_map[i] = kept.next_accessor++;
  // view_live: read by data that stays in use.
  std::vector<uint8_t>& view_kept = kept.view_kept;
  view_kept.assign(view_count, 0);
  std::vector<uint8_t> view_used(view_count, 0), view_live(view_count, 0);
  Json& accessors_json = root["accessors"];
  if (!accessors_json.is_array()) accessors_json = Json::array();
  for (size_t i = 0; i < accessor_count; ++i)
    forEachAccessorBufferViewRef(accessors_json[i], [&](Json& v) {
      const int bv = asIndex(v);
      if (bv < 0 || size_t(bv) >= view_count) return;
      view_used[size_t(bv)] = 1;
      if (kept.accessor_map[i] >= 0) view_kept[size_t(bv)] = 1;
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
  if (doc.unknown_references) {
    std::vector<uint8_t> drop_view(view_count, 0);
    for (size_t v = 0; v < view_count; ++v) drop_view[v] = !view_kept[v];
    dropOnlyTheTail(&drop_view, doc.unknown_numbers);
    const Json& views = rootArray(doc.json, "bufferViews");
    for (size_t v = 0; v < view_count; ++v) {
      view_kept[v] = !drop_view[v];
      if (view_kept[v] && view_used[v] && !view_live[v]) kept.dead_bytes += unsignedField(views[v], "byteLength");
    }
  }
  for (size_t v = 0; v < view_count; ++v) kept.any_view_dropped = kept.any_view_dropped || !view_kept[v];
  return kept;
}

namespace {

uint64_t viewField(const Json& view, const char* key) {
  auto it = view.find(key);
  return (it != view.end() && it->is_number_unsigned()) ? it->get<uint64_t>() : 0;
}

// Whole buffers back to back, each at a multiple of 4: every old offset stays valid.
Status copyWholeBuffers(const Document::Impl& doc, uint64_t room, OutputBuffer* out) {
  const Json& views_in = rootArray(doc.json, "bufferViews");
  std::vector<uint8_t>& bin = out->bin;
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
  for (size_t v = 0; v < out->view_map.size(); ++v) {
    out->view_map[v] = int(v);
    const size_t buffer = size_t(viewField(views_in[v], "buffer"));
    out->view_offset[v] = buffer_base[std::min(buffer, doc.buffers.size() - 1)] + viewField(views_in[v], "byteOffset");
  }
  return Status();
}

// The kept views one after another, each at its old offset modulo 4.
Status copyKeptViews(const Document::Impl& doc, const KeptElements& kept, uint64_t room, OutputBuffer* out) {
  const Json& views_in = rootArray(doc.json, "bufferViews");
  std::vector<uint8_t>& bin = out->bin;
  const size_t view_count = out->view_map.size();
  uint64_t total = room;
  for (size_t v = 0; v < view_count; ++v)
    if (kept.view_kept[v]) total += viewField(views_in[v], "byteLength") + 6;
  bin.reserve(size_t(total));
  int next_view = 0;
  for (size_t v = 0; v < view_count; ++v) {
    if (!kept.view_kept[v]) continue;
    const uint64_t offset = viewField(views_in[v], "byteOffset"), length = viewField(views_in[v], "byteLength");
    const size_t buffer = size_t(viewField(views_in[v], "buffer"));
    const uint64_t size = bufferSize(doc, buffer);
    if (offset > size || length > size - offset)
      return outputFailure("bufferView " + std::to_string(v) + " exceeds its buffer; cannot copy it");
    bin.resize((bin.size() + 3) & ~size_t(3), 0);
    bin.resize(bin.size() + offset % 4, 0);
    out->view_map[v] = next_view++;
    out->view_offset[v] = bin.size();
    bin.resize(bin.size() + size_t(length));
    ANIMOPT_RETURN_IF_ERROR(copyBufferBytes(doc, buffer, offset, length, bin.data() + out->view_offset[v]));
  }
  return Status();
}

}  // namespace

namespace {

// Which new view an accessor goes in: one for all without compress; with it, the
// times, then values by element size and filter.
struct ViewKey {
  bool is_input = true;
  uint64_t element_bytes = 0;
  MeshoptFilter filter = MeshoptFilter::kNone;
  bool operator==(const ViewKey& o) const {
    return is_input == o.is_input && element_bytes == o.element_bytes && filter == o.filter;
  }
};

ViewKey viewKeyOf(const NewAccessor& accessor, bool compress) {
  if (!compress) return ViewKey{};
  const uint64_t element = uint64_t(componentSize(accessor.component_code)) * componentCount(accessor.type);
  return ViewKey{accessor.is_input, element, accessor.filter};
}

}  // namespace

Status buildBuffer(const Document::Impl& doc, const KeptElements& kept, FileFormat format, bool compress,
                   SamplerPlan* plan, OutputBuffer* out) {
  const size_t view_count = kept.view_kept.size();
  // Reserved beyond the old bytes: the new accessors (each 4-aligned) and, in a GLB,
  // room for what goes before the BIN chunk (header, JSON, chunk header), so that
  // the file is made in bin's own memory (see container): the input's JSON, 512
  // bytes a new accessor and 64 KiB. A JSON that grows more (numbers the input wrote
  // shorter than they are written back) is put together with bin in a new buffer
  // instead.
  uint64_t room = 0;
  for (const NewAccessor& accessor : plan->new_accessors) room += accessor.bytes.size() + 3;
  if (format == FileFormat::kGlb) room += 28 + doc.json_bytes + 512 * plan->new_accessors.size() + 65536;
  out->view_map.assign(view_count, -1);
  out->view_offset.assign(view_count, 0);
  if (!kept.any_view_dropped && !doc.compact_buffers) ANIMOPT_RETURN_IF_ERROR(copyWholeBuffers(doc, room, out));
  else ANIMOPT_RETURN_IF_ERROR(copyKeptViews(doc, kept, room, out));
  // The new accessors' views (times first, then values; each accessor 4-aligned):
  // without compress one, since a view costs JSON bytes and nothing gains from two.
  std::vector<ViewKey> keys;
  for (int part = 0; part < 2; ++part)
    for (const NewAccessor& accessor : plan->new_accessors)
      if (accessor.is_input == (part == 0)) {
        const ViewKey key = viewKeyOf(accessor, compress);
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
      }
  std::vector<uint8_t>& bin = out->bin;
  int next_view_index = 0;
  for (size_t v = 0; v < view_count; ++v) next_view_index = std::max(next_view_index, out->view_map[v] + 1);
  for (const ViewKey& key : keys) {
    NewView view;
    bool started = false;
    view.index = next_view_index++;
    view.filter = key.filter;
    for (int part = 0; part < 2; ++part) {
      for (NewAccessor& accessor : plan->new_accessors) {
        if (accessor.is_input != (part == 0) || !(viewKeyOf(accessor, compress) == key)) continue;
        bin.resize((bin.size() + 3) & ~size_t(3), 0);
        if (!started) view.offset = bin.size(), started = true;
        accessor.byte_offset = bin.size() - view.offset;
        accessor.view = int(out->new_views.size());
        bin.insert(bin.end(), accessor.bytes.begin(), accessor.bytes.end());
        std::vector<uint8_t>().swap(accessor.bytes);  // in bin now
        view.length = bin.size() - view.offset;
        if (accessor.filter != MeshoptFilter::kNone) {
          view.filter_stride = filteredStride(accessor.filter, uint32_t(key.element_bytes / 4));
          view.codec.resize(size_t(accessor.byte_offset), 0);
          view.codec.insert(view.codec.end(), accessor.codec.begin(), accessor.codec.end());
          std::vector<uint8_t>().swap(accessor.codec);
        }
      }
    }
    if (compress) {  // a whole number of 4-byte strides
      bin.resize((bin.size() + 3) & ~size_t(3), 0);
      view.length = bin.size() - view.offset;
    }
    out->new_views.push_back(std::move(view));
  }
  return Status();
}

}  // namespace animopt::gltf
