// A document as one self-contained model for a web page (see include/animopt/gltf/embed.h).
#include "animopt/gltf/embed.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "animopt/gltf/files.h"

namespace animopt::gltf {
namespace {

namespace fs = std::filesystem;
using PageJson = nlohmann::json;  // keys sorted, as the page has always been written

// A 1x1 grey PNG: stands in for an image that is not there.
constexpr const char* kGreyPixel =
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAAAAAA6fptVAAAACklEQVR4nGNoAAAAggCBd81ytgAAAABJRU5ErkJggg==";

std::string base64(const uint8_t* data, size_t size) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t a = data[i], b = i + 1 < size ? data[i + 1] : 0, c = i + 2 < size ? data[i + 2] : 0;
    const uint32_t triple = (a << 16) | (b << 8) | c;
    out += kDigits[(triple >> 18) & 63];
    out += kDigits[(triple >> 12) & 63];
    out += i + 1 < size ? kDigits[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[triple & 63] : '=';
  }
  return out;
}

bool readFile(const std::string& path, std::vector<uint8_t>* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out->assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return !in.bad();
}

// The JSON chunk of a GLB that saveMemory wrote (well formed by construction).
PageJson glbJson(const std::vector<uint8_t>& glb) {
  if (glb.size() < 20) return PageJson::object();
  uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);
  if (20 + uint64_t(length) > glb.size()) return PageJson::object();
  return PageJson::parse(glb.begin() + 20, glb.begin() + 20 + length, nullptr, false);
}

std::string imageMime(const PageJson& image, const std::string& name) {
  if (image.contains("mimeType") && image["mimeType"].is_string()) return image["mimeType"].get<std::string>();
  std::string extension = fs::path(name).extension().string();
  for (char& c : extension) c = char(std::tolower(uint8_t(c)));
  if (extension == ".png") return "image/png";
  if (extension == ".webp") return "image/webp";
  if (extension == ".ktx2") return "image/ktx2";
  return "image/jpeg";
}

// Why an image cannot be shown, "" where it can.
const char* whyNot(ImageLocation location) {
  switch (location) {
    case ImageLocation::kInside: return "";
    case ImageLocation::kRemote: return "not a local file (the page works offline)";
    case ImageLocation::kNotFound: return "not found";
    case ImageLocation::kDataUri:
    case ImageLocation::kOutside: return "outside the file's folder";
  }
  return "";
}

// The images that the GLB still names by a relative URI (those of a .gltf, or of a
// .glb that points outside itself), as data URIs keyed by that URI. Only files inside
// the document's folder are read (as saveFile copies them); others and missing ones
// become a grey pixel with a warning.
PageJson externalImages(const Document& doc, const std::string& label, const PageJson& json,
                        std::vector<std::string>* warnings) {
  PageJson images = PageJson::object();
  if (!json.contains("images") || !json["images"].is_array()) return images;
  const std::string base = fs::path(doc.path()).parent_path().string();
  for (size_t index = 0; index < json["images"].size(); ++index) {
    const PageJson& image = json["images"][index];
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0 || images.contains(uri)) continue;
    const ImagePath path = resolveImagePath(base, uri);
    std::string why = whyNot(path.location);
    std::vector<uint8_t> bytes;
    if (why.empty() && !readFile(path.path, &bytes)) why = "unreadable";
    if (!why.empty()) {
      warnings->push_back(label + " " + fs::path(doc.path()).filename().string() + ": image " + std::to_string(index) +
                          " '" + uri + "': " + why + "; shown grey");
      images[uri] = kGreyPixel;
    } else {
      images[uri] = "data:" + imageMime(image, path.name) + ";base64," + base64(bytes.data(), bytes.size());
    }
  }
  return images;
}

bool usesDraco(const PageJson& json) {
  if (!json.contains("extensionsUsed") || !json["extensionsUsed"].is_array()) return false;
  for (const PageJson& name : json["extensionsUsed"])
    if (name == "KHR_draco_mesh_compression") return true;
  return false;
}

std::string dumped(const PageJson& json) { return json.dump(-1, ' ', true, PageJson::error_handler_t::replace); }

}  // namespace

Result<EmbeddedModel> embeddedModel(const Document& doc, const std::string& label) {
  const std::string file = fs::path(doc.path()).filename().string();
  Result<std::vector<OutputFile>> glb = saveMemory(doc, {}, FileFormat::kGlb, "view.glb");
  if (!glb.ok()) return Status(glb.status().code(), file + ": " + glb.status().message());
  const std::vector<uint8_t>& bytes = glb.value()[0].bytes;
  const PageJson json = glbJson(bytes);
  EmbeddedModel model;
  model.draco = usesDraco(json);
  PageJson entry = PageJson::object();
  entry["label"] = label;
  entry["file"] = file;
  entry["file_bytes"] = doc.fileBytes();
  entry["animation_bytes"] = doc.animationBytes();
  entry["reference_size"] = doc.referenceSize();
  entry["images"] = externalImages(doc, label, json, &model.warnings);
  entry["warnings"] = model.warnings;
  entry["glb_bytes"] = bytes.size();
  entry["glb"] = base64(bytes.data(), bytes.size());
  model.json = dumped(entry);
  return model;
}

std::string jsonString(const std::string& text) { return dumped(PageJson(text)); }

}  // namespace animopt::gltf
