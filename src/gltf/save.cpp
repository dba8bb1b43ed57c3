// Saving by patching the input's JSON document (the steps: save_steps.h).
//
// Only animation samplers and the accessors and bufferViews they use change. Data
// that only the old samplers used is removed; every other bufferView's bytes are
// copied verbatim; new key data is appended. All buffers become one: the GLB BIN
// chunk, or <stem>.bin beside a .gltf.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "animopt/gltf/files.h"
#include "gltf/accessor.h"
#include "gltf/atomic_write.h"
#include "gltf/json_util.h"
#include "gltf/meshopt_views.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {
namespace {

// Steps 4b and 5 with compress, with *out_root the JSON written. root and buffer:
// the output without 4b.
Result<std::vector<OutputFile>> compressedContainer(const Document::Impl& doc, Json& root, OutputBuffer& buffer,
                                                    FileFormat format, const std::string& name, Json* out_root,
                                                    uint64_t* out_json_bytes, CompressedSplit* out_split) {
  std::vector<FilteredView> filters(rootArray(root, "bufferViews").size());
  for (NewView& view : buffer.new_views)
    if (view.filter != MeshoptFilter::kNone && size_t(view.index) < filters.size())
      filters[size_t(view.index)] = FilteredView{view.filter, view.filter_stride, std::move(view.codec)};
  std::vector<uint8_t> compressed_bin;
  const uint64_t fallback = compressViews(root, buffer.bin, filters, &compressed_bin, out_split);
  if (fallback > 0) buffer.bin = std::move(compressed_bin);
  *out_root = std::move(root);
  return container(doc, *out_root, std::move(buffer.bin), format, name, fallback, out_json_bytes);
}

// saveMemory without never_larger.
Result<std::vector<OutputFile>> saveOnce(const Document& document, const std::vector<SamplerEdit>& edits,
                                         FileFormat format, const std::string& name, const std::string& generator,
                                         bool compress, SaveStats* out_stats) {
  const Document::Impl& doc = document.impl();
  Json root = doc.json;
  if (!generator.empty()) {
    if (!root.contains("asset") || !root["asset"].is_object()) root["asset"] = Json::object();
    root["asset"]["generator"] = generator;
  }
  SamplerPlan plan;
  ANIMOPT_RETURN_IF_ERROR(planSamplers(doc, edits, &plan));
  const KeptElements kept = keptElements(doc, plan, root);
  OutputBuffer buffer;
  ANIMOPT_RETURN_IF_ERROR(buildBuffer(doc, kept, format, compress, &plan, &buffer));
  ANIMOPT_RETURN_IF_ERROR(patchJson(doc, plan, kept, buffer, root));
  uint64_t json_bytes = 0;
  CompressedSplit compressed;
  Json written;
  Result<std::vector<OutputFile>> files =
      compress ? compressedContainer(doc, root, buffer, format, name, &written, &json_bytes, &compressed)
               : container(doc, root, std::move(buffer.bin), format, name, 0, &json_bytes);
  if (!files.ok() || !out_stats) return files;
  const Json& out_root = compress ? written : root;
  SaveStats stats;
  for (const OutputFile& file : files.value()) stats.file_bytes += file.bytes.size();
  stats.json_bytes = json_bytes;
  stats.animation_bytes_per_animation = animationAccessorBytes(out_root, &stats.animation_bytes);
  stats.split = sizeSplitOf(out_root, stats.json_bytes, stats.file_bytes);
  stats.compressed = compressed;
  stats.dead_animation_bytes = kept.dead_bytes;
  *out_stats = stats;
  return files;
}

// saveOnce, and with compress never larger than the same save without it (that one
// where it is not larger).
Result<std::vector<OutputFile>> saveSmaller(const Document& document, const std::vector<SamplerEdit>& edits,
                                            FileFormat format, const std::string& name, const std::string& generator,
                                            bool compress, SaveStats* out_stats) {
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveOnce(document, edits, format, name, generator, compress, &stats);
  if (!files.ok() || !compress) {
    if (out_stats) *out_stats = stats;
    return files;
  }
  SaveStats plain_stats;
  Result<std::vector<OutputFile>> plain = saveOnce(document, edits, format, name, generator, false, &plain_stats);
  if (!plain.ok()) return plain;
  if (plain_stats.file_bytes <= stats.file_bytes) files = std::move(plain), stats = plain_stats;
  if (out_stats) *out_stats = stats;
  return files;
}

}  // namespace

Result<std::vector<OutputFile>> saveMemory(const Document& document, const std::vector<SamplerEdit>& edits,
                                           FileFormat format, const std::string& name, const SaveOptions& options,
                                           SaveStats* out_stats) {
  const bool compress = options.compress;
  if (!options.never_larger) return saveSmaller(document, edits, format, name, options.generator, compress, out_stats);
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveSmaller(document, edits, format, name, options.generator, compress, &stats);
  if (!files.ok()) return files;
  if (stats.file_bytes >= document.fileBytes() && (!edits.empty() || !options.generator.empty())) {
    // Nothing made it smaller: the input as it is (generator too; compressed where asked).
    const uint64_t dead_bytes = stats.dead_animation_bytes;  // of the output not written: the report says why
    files = saveSmaller(document, {}, format, name, std::string(), compress, &stats);
    if (!files.ok()) return files;
    stats.kept_input = true;
    stats.dead_animation_bytes = dead_bytes;
  }
  if (out_stats) *out_stats = stats;
  return files;
}

namespace {

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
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
    const ImagePath image_path = resolveImagePath(doc.base_dir, image["uri"].get<std::string>());
    if (image_path.location != ImageLocation::kInside) continue;
    std::ifstream in(image_path.path, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.bad()) files->push_back(OutputFile{image_path.name, std::move(bytes)});
  }
}

}  // namespace

Status saveFile(const Document& document, const std::vector<SamplerEdit>& edits, const std::string& path,
                const SaveOptions& options, SaveStats* out_stats) {
  Result<FileFormat> format = formatFromPath(path);
  if (!format.ok()) return outputFailure(format.status().message());
  SaveStats stats;
  Result<std::vector<OutputFile>> files = saveMemory(document, edits, format.value(), baseName(path), options, &stats);
  if (!files.ok()) return files.status();
  if (out_stats) *out_stats = stats;
  const Document::Impl& doc = document.impl();
  // Files the input consists of: never written over unless asked.
  std::vector<std::string> inputs = {doc.path};
  const Json& buffers = rootArray(doc.json, "buffers");
  for (const Json& buffer : buffers)
    if (buffer.is_object() && buffer.contains("uri") && buffer["uri"].is_string() &&
        buffer["uri"].get<std::string>().rfind("data:", 0) != 0)
      inputs.push_back(doc.base_dir + "/" +
                       percentDecode(buffer["uri"].get<std::string>(), MalformedEscape::kKeep).text);
  const std::string dir = dirOf(path);
  copyExternalImages(doc, dir, &files.value());
  for (const OutputFile& file : files.value()) {
    const std::string target = dir + file.name;
    for (const std::string& input : inputs)
      if (sameFile(target, input) && !options.allow_overwrite_input)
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
