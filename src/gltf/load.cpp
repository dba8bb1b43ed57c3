// Loading: the driver of the steps in load_steps.h, and which buffers stay in their
// files (read again from there when written) rather than in memory.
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

#include "gltf/document_impl.h"
#include "gltf/json_util.h"
#include "gltf/load_steps.h"
#include "gltf/meshopt.h"
#include "gltf/references.h"
#include "gltf/tinygltf_bridge.h"

namespace animopt::gltf {
namespace {

constexpr size_t kMaxJsonDepth = 512;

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

// What the JSON checks found: the container's parts and the external buffer files.
struct Parsed {
  const uint8_t* json_text = nullptr;
  size_t json_size = 0;
  size_t bin_size = SIZE_MAX, bin_offset = 0;
  std::vector<std::pair<std::string, uint64_t>> external;  // canonical path, byteLength
  std::vector<size_t> external_buffers;                    // the buffer of each
  bool meshopt = false;
};

// The container, the JSON text parsed into doc.json, and every check made before tinygltf.
Status parseJson(const uint8_t* data, size_t size, const std::string& base_dir, const LoadOptions& options,
                 Document::Impl& doc, Parsed* out) {
  if (size == 0) return invalidInput("the file is empty");
  ANIMOPT_RETURN_IF_ERROR(
      parseContainer(data, size, doc, &out->json_text, &out->json_size, &out->bin_size, &out->bin_offset));
  const uint8_t* json_text = out->json_text;
  const size_t json_size = out->json_size;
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
  ANIMOPT_RETURN_IF_ERROR(checkBuffersJson(doc.json, doc.format, out->bin_size, base_dir, options.max_file_bytes,
                                           &out->external, &out->external_buffers));
  ANIMOPT_RETURN_IF_ERROR(checkReferences(doc.json));
  out->meshopt = usesMeshopt(doc.json);
  return Status();
}

// The JSON tinygltf reads where it differs from the file's (json is then set).
struct TinyJson {
  Json json;
  bool meshopt = false, numbers = false, draco_indices = false, cut = false;
  bool patched() const { return meshopt || numbers || draco_indices || cut; }
};

// A copy with stand-ins for meshopt fallback buffers and plain integers where the
// file wrote 1e9; and without the "indices" of KHR_draco_mesh_compression
// primitives: tinygltf 2.7.0 refuses an indices accessor without a bufferView,
// which is how every such primitive is written (animopt reads meshes from the JSON
// itself).
TinyJson tinyJson(const Json& json, bool meshopt) {
  TinyJson tiny;
  tiny.meshopt = meshopt;
  if (meshopt) tiny.json = withLoadableFallbacks(json);
  tiny.numbers = meshopt ? integralNumbers(tiny.json) : [&] {
    Json copy = json;
    if (!integralNumbers(copy)) return false;
    tiny.json = std::move(copy);
    return true;
  }();
  {
    const Json& source = (meshopt || tiny.numbers) ? tiny.json : json;
    const Json& accessors = rootArray(source, "accessors");
    for (const Json& mesh : rootArray(source, "meshes"))
      for (const Json& primitive : rootArray(mesh, "primitives")) {
        if (!primitive.is_object() || !primitive.contains("indices") || !primitive.contains("extensions")) continue;
        const Json& index = primitive["indices"];
        if (!index.is_number_unsigned() || index.get<uint64_t>() >= accessors.size()) continue;
        const Json& accessor = accessors[size_t(index.get<uint64_t>())];
        if (accessor.is_object() && !accessor.contains("bufferView")) tiny.draco_indices = true;
      }
  }
  if (tiny.draco_indices) {
    if (!meshopt && !tiny.numbers) tiny.json = json;
    const Json& accessors = rootArray(tiny.json, "accessors");
    std::vector<uint8_t> no_view(accessors.size(), 0);
    for (size_t a = 0; a < accessors.size(); ++a)
      no_view[a] = accessors[a].is_object() && !accessors[a].contains("bufferView");
    for (Json& mesh : tiny.json["meshes"])
      if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
        for (Json& primitive : mesh["primitives"])
          if (primitive.is_object() && primitive.contains("indices") && primitive["indices"].is_number_unsigned() &&
              primitive["indices"].get<uint64_t>() < no_view.size() && no_view[primitive["indices"].get<uint64_t>()])
            primitive.erase("indices");
  }
  return tiny;
}

// Buffers that stay in their files (loadFile, no meshopt to decode): a GLB's BIN
// chunk that buffer 0 is, and external files that one buffer each reads.
struct LeftInFiles {
  uint64_t bin_length = 0;       // buffer 0's byteLength, where it stays in the GLB file
  std::vector<uint64_t> left;    // per buffer: its byteLength where left
  std::vector<uint64_t> tiny_length;  // per buffer left: the bytes tinygltf gets
  std::vector<std::pair<std::string, uint64_t>> tiny_sizes;  // what tinygltf reads of each file
};

// tinygltf reads a copy of the JSON in which the buffers left in their files are
// cut to the bytes it reads itself (the images in their bufferViews, whose bytes it
// does not decode; else 1 byte), the curves are decoded from the files
// (Document::Impl::sources), and so no second copy of a large buffer is ever held:
// the file's bytes go before the curves are made.
LeftInFiles leftInFiles(const Json& json, FileFormat format, const Parsed& parsed, bool may_leave, TinyJson* tiny) {
  LeftInFiles out;
  const std::vector<std::pair<std::string, uint64_t>>& external = parsed.external;
  out.left.assign(rootArray(json, "buffers").size(), 0);
  out.tiny_sizes = external;
  std::vector<uint64_t>& left = out.left;
  if (may_leave) {
    const Json& buffers_json = rootArray(json, "buffers");
    if (format == FileFormat::kGlb && parsed.bin_size != SIZE_MAX && !buffers_json.empty() &&
        buffers_json[0].is_object() && !buffers_json[0].contains("uri") && buffers_json[0].contains("byteLength") &&
        buffers_json[0]["byteLength"].is_number_unsigned() && buffers_json[0]["byteLength"].get<uint64_t>() > 0 &&
        buffers_json[0]["byteLength"].get<uint64_t>() <= parsed.bin_size)
      left[0] = out.bin_length = buffers_json[0]["byteLength"].get<uint64_t>();
    for (size_t i = 0; i < external.size(); ++i) {
      const size_t uses = size_t(std::count_if(external.begin(), external.end(),
                                               [&](const auto& e) { return e.first == external[i].first; }));
      if (uses == 1 && parsed.external_buffers[i] < left.size()) left[parsed.external_buffers[i]] = external[i].second;
    }
  }
  tiny->cut = std::any_of(left.begin(), left.end(), [](uint64_t l) { return l > 0; });
  out.tiny_length.assign(left.size(), 0);
  if (!tiny->cut) return out;
  std::vector<uint64_t>& tiny_length = out.tiny_length;
  const Json& views = rootArray(json, "bufferViews");
  for (size_t b = 0; b < left.size(); ++b)
    if (left[b] > 0) tiny_length[b] = 1;
  for (const Json& image : rootArray(json, "images")) {
    uint64_t v = 0, buffer = 0, offset = 0, length = 0;
    if (!image.is_object() || !readUnsigned(image, "bufferView", true, &v, "").ok() || v >= views.size()) continue;
    (void)readUnsigned(views[size_t(v)], "buffer", false, &buffer, "");
    (void)readUnsigned(views[size_t(v)], "byteOffset", false, &offset, "");
    (void)readUnsigned(views[size_t(v)], "byteLength", false, &length, "");
    if (buffer < left.size() && left[buffer] > 0)
      tiny_length[buffer] = std::max(tiny_length[buffer], std::min(left[buffer], offset + length));
  }
  if (!(tiny->meshopt || tiny->numbers || tiny->draco_indices)) tiny->json = json;
  for (size_t b = 0; b < left.size(); ++b)
    if (left[b] > 0) tiny->json["buffers"][b]["byteLength"] = tiny_length[b];
  for (size_t i = 0; i < external.size(); ++i)
    if (left[parsed.external_buffers[i]] > 0) out.tiny_sizes[i].second = tiny_length[parsed.external_buffers[i]];
  return out;
}

// tinygltf's load of the file (or of the bytes around its patched JSON) into doc.buffers;
// the buffers left in their files are read from there from now on (doc.sources).
Status loadBuffers(const uint8_t* data, size_t size, const std::string& base_dir, const LoadOptions& options,
                   const Parsed& parsed, const TinyJson& tiny, const LeftInFiles& files, std::vector<uint8_t>* owned,
                   const std::shared_ptr<const OpenFile>& file, Document::Impl& doc, TinyLoadResult* out_tiny) {
  std::vector<uint8_t> patched;
  if (files.bin_length > 0) {
    patched = glbWithBin(tiny.json.dump(), data + parsed.bin_offset, size_t(files.tiny_length[0]));
  } else if (tiny.patched()) {
    const std::string json = tiny.json.dump();
    if (owned && doc.format == FileFormat::kGlb && json.size() <= parsed.json_size) {
      // The file's own bytes, which `owned` holds: the JSON chunk (where
      // parseContainer found it) written over in place, padded with spaces as GLB
      // pads it, the other chunks where they are. No second copy of a large file.
      uint8_t* chunk = owned->data() + (parsed.json_text - data);
      std::memcpy(chunk, json.data(), json.size());
      std::memset(chunk + json.size(), ' ', parsed.json_size - json.size());
    } else {
      patched = rebuildContainer(json, data, size, doc.format);
    }
  }
  TinyLoadResult& loaded = *out_tiny;
  loaded = !patched.empty() ? tinyLoad(patched.data(), patched.size(), doc.format == FileFormat::kGlb, base_dir,
                                       options.max_file_bytes, files.tiny_sizes)
                            : tinyLoad(data, size, doc.format == FileFormat::kGlb, base_dir, options.max_file_bytes,
                                       files.tiny_sizes);
  if (!loaded.ok) {
    std::string message = firstLine(loaded.error.empty() ? std::string("tinygltf could not load the file") : loaded.error);
    return invalidInput(message);
  }
  doc.buffers = std::move(loaded.buffers);
  const std::vector<uint64_t>& left = files.left;
  if (doc.buffers.size() != left.size()) return invalidInput("buffers could not be resolved");
  if (!tiny.cut) return Status();
  doc.sources.resize(doc.buffers.size());
  if (files.bin_length > 0) doc.sources[0] = BufferSource{file, parsed.bin_offset, files.bin_length};
  for (size_t i = 0; i < parsed.external.size(); ++i) {
    const size_t b = parsed.external_buffers[i];
    if (left[b] == 0) continue;
    for (const auto& [path, opened] : loaded.opened)
      if (path == parsed.external[i].first && opened->size >= left[b]) doc.sources[b] = BufferSource{opened, 0, left[b]};
    if (!doc.sources[b].file)
      return invalidInput("buffer " + std::to_string(b) + ": '" + parsed.external[i].first + "' could not be read");
  }
  for (size_t b = 0; b < left.size(); ++b)
    if (left[b] > 0) std::vector<uint8_t>().swap(doc.buffers[b]);
  return Status();
}

// What will be read again from files (loadFile only) once the curves are decoded:
// the BIN chunk where buffer 0 holds it verbatim, and external buffers (the first
// bytes of the file tinygltf read).
std::vector<BufferSource> laterSources(const uint8_t* data, const Parsed& parsed, const LeftInFiles& files,
                                       const TinyLoadResult& tiny, const std::shared_ptr<const OpenFile>& file,
                                       const Document::Impl& doc) {
  std::vector<BufferSource> sources(doc.buffers.size());
  const Json& buffers_json = rootArray(doc.json, "buffers");
  if (files.bin_length == 0 && file && parsed.bin_size != SIZE_MAX && !doc.buffers.empty() && !buffers_json.empty() &&
      buffers_json[0].is_object() && !buffers_json[0].contains("uri") && doc.buffers[0].size() <= parsed.bin_size &&
      std::memcmp(doc.buffers[0].data(), data + parsed.bin_offset, doc.buffers[0].size()) == 0)
    sources[0] = BufferSource{file, parsed.bin_offset, doc.buffers[0].size()};
  for (size_t i = 0; file && i < parsed.external.size(); ++i) {
    const size_t b = parsed.external_buffers[i];
    if (files.left[b] > 0) continue;  // in its file already
    for (const auto& [path, opened] : tiny.opened)
      if (b < doc.buffers.size() && path == parsed.external[i].first && opened->size >= doc.buffers[b].size()) {
        sources[b] = BufferSource{opened, 0, doc.buffers[b].size()};
        break;
      }
  }
  return sources;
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
  Parsed parsed;
  ANIMOPT_RETURN_IF_ERROR(parseJson(data, size, base_dir, options, doc, &parsed));
  TinyJson tiny = tinyJson(doc.json, parsed.meshopt);
  const LeftInFiles files = leftInFiles(doc.json, doc.format, parsed, file && owned && !parsed.meshopt, &tiny);
  TinyLoadResult loaded;
  ANIMOPT_RETURN_IF_ERROR(loadBuffers(data, size, base_dir, options, parsed, tiny, files, owned, file, doc, &loaded));
  std::vector<BufferSource> sources = laterSources(data, parsed, files, loaded, file, doc);
  if (owned) std::vector<uint8_t>().swap(*owned);  // `data` is gone from here on
  // External buffers count in the size of the input.
  const Json& buffers = rootArray(doc.json, "buffers");
  for (size_t b = 0; b < buffers.size(); ++b) {
    auto uri = buffers[b].find("uri");
    if (uri != buffers[b].end() && uri->is_string() && uri->get<std::string>().rfind("data:", 0) != 0)
      doc.file_bytes += bufferSize(doc, b);
  }
  if (parsed.meshopt) ANIMOPT_RETURN_IF_ERROR(decodeMeshopt(doc, options.max_decoded_bytes));
  ANIMOPT_RETURN_IF_ERROR(checkViewRanges(doc));
  ANIMOPT_RETURN_IF_ERROR(readDocumentView(doc, options));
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
