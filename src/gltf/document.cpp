// Document's accessors and the output format of a file name (see gltf_io.h).
#include <algorithm>
#include <cctype>

#include "gltf/document_impl.h"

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

}  // namespace animopt::gltf
