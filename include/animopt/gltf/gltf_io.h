// Loading and saving glTF 2.0 files (.gltf with external files or data URIs, .glb).
//
// Loading validates everything animopt reads (tinygltf 2.7.0 checks little; see
// shared FIELD-NOTES): indices, byte ranges, strides, component types per path,
// counts, finite and strictly increasing times, finite values, node hierarchy.
// Saving patches the input's JSON: only animation samplers and the accessors and
// bufferViews they use change; all other JSON and every other byte range is kept
// verbatim. No tinygltf or JSON type appears here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "animopt/curve.h"
#include "animopt/export.h"
#include "animopt/status.h"
#include "animopt/world.h"

namespace animopt::gltf {

enum class FileFormat : uint8_t { kGltf, kGlb };

// Output format from a file name: ".glb" -> kGlb, ".gltf" -> kGltf (case-insensitive).
ANIMOPT_API Result<FileFormat> formatFromPath(const std::string& path);

struct Node {
  std::string name;                    // may be empty
  int parent = -1;                     // -1: a root
  std::vector<int> children;
  int mesh = -1;
  int skin = -1;
  uint32_t morph_target_count = 0;     // of its mesh, 0 without mesh
  // Rest local transform; when the node has a matrix it is decomposed into TRS as well.
  bool has_matrix = false;
  float matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // column-major
  float translation[3] = {0, 0, 0};
  float rotation[4] = {0, 0, 0, 1};    // x, y, z, w
  float scale[3] = {1, 1, 1};
};

struct Skin {
  std::string name;
  std::vector<int> joints;  // node indices
};

// How a sampler's output is stored in the file.
enum class ComponentType : uint8_t { kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort };

struct Sampler {
  uint32_t input_accessor = 0;
  uint32_t output_accessor = 0;
  ComponentType output_component = ComponentType::kFloat;  // normalized when not kFloat
  // Decoded data: times in seconds, values dequantized to float per the spec.
  // path/dimension are those of the first channel that uses the sampler.
  Curve curve;
  bool used = false;         // referenced by at least one channel
  bool simplifiable = false; // used only by channels with a node target and a core path
  bool repaired = false;     // rotations normalized on load: must be rewritten on save
};

// Bytes that `keys` keys of this sampler take as stored: a float time and the
// values in the output's component type (x3 for CUBICSPLINE) each.
ANIMOPT_API uint64_t storedKeyBytes(const Sampler& sampler, uint64_t keys, Interpolation interpolation);

struct Channel {
  uint32_t sampler = 0;  // index into Animation::samplers
  int node = -1;         // -1: no node target (e.g. KHR_animation_pointer): passed through
  Path path = Path::kTranslation;
  bool core_path = false;  // translation, rotation, scale or weights with a node
};

struct Animation {
  std::string name;  // may be empty
  std::vector<Channel> channels;
  std::vector<Sampler> samplers;
};

// A loaded file: the typed, validated view plus (privately) the JSON and the bytes.
// Where a file's bytes go. Animation times: the samplers' input accessors; values:
// their output accessors (count x element size, each accessor once); mesh: the
// bufferViews of mesh accessors and Draco data; images: embedded images (bufferViews
// and data URIs); json: the JSON text; other: the rest (skins, padding, containers,
// unreferenced data).
struct SizeSplit {
  uint64_t animation_times = 0;
  uint64_t animation_values = 0;
  uint64_t mesh = 0;
  uint64_t images = 0;
  uint64_t json = 0;
  uint64_t other = 0;
};

// The bufferViews of a file by kind, with EXT_meshopt_compression: `encoded` the bytes
// stored in the file (a compressed view's stream, else the view's bytes), `decoded`
// the views' byteLength. Kinds: animation (views only animation samplers' accessors
// read), mesh (primitives' accessors and Draco streams), images, other (skins, the
// rest, unreferenced views). views_compressed counts the views that carry the
// extension. All zero for a file without the extension.
struct CompressedSplit {
  uint64_t views_compressed = 0;
  uint64_t animation_encoded = 0, animation_decoded = 0;
  uint64_t mesh_encoded = 0, mesh_decoded = 0;
  uint64_t images_encoded = 0, images_decoded = 0;
  uint64_t other_encoded = 0, other_decoded = 0;
};

class ANIMOPT_API Document {
 public:
  Document();
  ~Document();
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;

  const std::string& path() const;      // as given to loadFile, or the name given to loadMemory
  FileFormat format() const;
  uint64_t fileBytes() const;           // the main file plus external buffers it loaded
  uint64_t animationBytes() const;      // bytes of the accessors that animation samplers use
  const std::vector<uint64_t>& animationBytesPerAnimation() const;  // the same per animation
  uint64_t jsonBytes() const;           // bytes of the JSON text
  // Bytes of the JSON text of the animations and of the accessors and bufferViews only
  // they use, each object written compactly plus 1 byte for its comma (docs/bytes.md,
  // "Measures"); computed from the JSON on each call.
  uint64_t animationJsonBytes() const;
  uint64_t animationCost() const;       // animationBytes() + animationJsonBytes(), in bytes
  std::string generator() const;        // asset.generator, or "" when absent
  SizeSplit sizeSplit() const;          // of the input as loaded (compressed views: as decoded)
  CompressedSplit compressedSplit() const;  // of the input's EXT_meshopt_compression views
  double curveSeconds() const;          // of the load's time: decoding the animation curves

  const std::vector<Node>& nodes() const;
  const std::vector<Skin>& skins() const;
  const std::vector<Animation>& animations() const;  // curves empty if loaded without keep_curves

  // Rest-pose world matrix of a node (column-major 16 floats, double precision).
  const std::vector<double>& restWorldMatrices() const;  // 16 per node
  // Diagonal of the rest-pose box used to turn "N%" tolerances into model units,
  // and how it was found ("skin joints", "animated nodes + descendants", "all nodes",
  // "mesh bounds", or "unit (no extent)" = 1.0).
  double referenceSize() const;
  const std::string& referenceBasis() const;

  std::vector<std::string> warnings() const;

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The node hierarchy and rest pose of doc for world-space measurement, with the
// largest displacement of each morph target (from its POSITION accessor bounds).
ANIMOPT_API Skeleton skeletonOf(const Document& doc);

// The channels of animation `animation` that target a node with a core path, each
// pointing at its sampler's curve in doc (valid while doc lives).
ANIMOPT_API std::vector<ChannelRef> channelsOf(const Document& doc, size_t animation);

struct LoadOptions {
  // Refuse, before allocating, a file whose loading would need more memory than
  // this (the file, its buffers, the JSON document and the decoded animation
  // curves, estimated from the sizes and counts the file declares), bytes.
  uint64_t max_memory_bytes = uint64_t(4) << 30;  // 4 GiB
  // Refuse files (main file or any external buffer) larger than this, bytes.
  uint64_t max_file_bytes = uint64_t(4) << 30;  // 4 GiB
  // Refuse an animation accessor whose decoded floats would exceed this, bytes.
  uint64_t max_decoded_bytes = uint64_t(1) << 30;  // 1 GiB
  // false: every animation accessor is decoded and checked as ever (a bad one is
  // still refused), but the curves are not held afterwards: each Sampler::curve
  // keeps its path, dimension and interpolation, with no times or values. For a
  // caller that only writes the document again without edits (`copy`); where the
  // load repaired a sampler (its rewrite needs the curves), every curve is held.
  bool keep_curves = true;
};

// Loads and validates a file. Never throws. Failures: kInvalidInput (unreadable,
// malformed or invalid, message names the place), kUnsupported (valid but not
// handled, e.g. required extensions animopt does not know). The document keeps the
// file open: a GLB's BIN chunk is not held in memory once the curves are decoded,
// and saving reads it again from there (a file changed in place since loading is
// then a kOutputFailure).
ANIMOPT_API Result<Document> loadFile(const std::string& path, const LoadOptions& options = {});

// The same from memory; external files are looked up in base_dir (empty: none allowed).
ANIMOPT_API Result<Document> loadMemory(const uint8_t* data, size_t size, const std::string& base_dir,
                                        const std::string& name, const LoadOptions& options = {});

// An EXT_meshopt_compression filter on a sampler's output values (the lossy part of
// the compressed encoding; see animopt/gltf/meshopt_encode.h for the exact rules).
enum class MeshoptFilter : uint8_t {
  kNone,         // the values as stored (lossless)
  kQuaternion,   // rotations: 4 x SHORT normalized, filter_bits 4..16
  kExponential,  // translations, scales, weights: FLOAT, filter_bits = mantissa bits 1..24
};

// The reduced form of one sampler: which original keys to keep and how to play them.
struct SamplerEdit {
  uint32_t animation = 0;
  uint32_t sampler = 0;
  std::vector<uint32_t> kept;  // ascending key indices into the original sampler
  Interpolation interpolation = Interpolation::kLinear;
  // Remove the sampler and every channel that uses it (kept is then ignored). An
  // animation must keep at least one channel.
  bool drop = false;
  // Write `replacement` (same path and dimension; any interpolation) instead of a
  // subset of the original keys (kept is then ignored): new values, stored in the
  // output's component type.
  bool replace = false;
  Curve replacement;
  // Store the output values as this normalized integer type (or float) instead of
  // the input's: each value becomes storedValue(value, output_component).
  bool set_output_component = false;
  ComponentType output_component = ComponentType::kFloat;
  // The output values go through this filter (encoded, then decoded with
  // meshoptimizer's own functions): what is written, compressed or not, and what
  // editedCurve returns, is what a decoder yields. kQuaternion stores the output as
  // SHORT normalized (output_component is then ignored; not for CUBICSPLINE);
  // kExponential as FLOAT. filter_bits: see MeshoptFilter. kNone: no change.
  MeshoptFilter filter = MeshoptFilter::kNone;
  int filter_bits = 0;
};

// What a value reads back as once stored as `type` (normalized for the integer
// types, per the glTF spec; out-of-range values are clamped).
ANIMOPT_API float storedValue(float value, ComponentType type);
// storedValue of each of `count` values (the same bits; SHORT inline, for long curves).
ANIMOPT_API void storedValues(const float* values, size_t count, ComponentType type, float* out);
// Bytes of one component of `type`.
ANIMOPT_API uint32_t componentBytes(ComponentType type);

struct SaveStats {
  uint64_t file_bytes = 0;       // all files written
  uint64_t animation_bytes = 0;  // bytes of the accessors the animations use
  std::vector<uint64_t> animation_bytes_per_animation;  // the same per animation
  uint64_t json_bytes = 0;
  SizeSplit split;
  bool kept_input = false;  // SaveOptions::never_larger wrote a faithful copy instead
  // SaveOptions::compress: the bufferViews by kind, as stored and as decoded (zeros
  // without compress, or where no view was worth compressing).
  CompressedSplit compressed;
  // Bytes of bufferViews that only replaced animation data read, left in place
  // because an unknown extension holding numbers might name them (or a later view)
  // by index. With kept_input: those of the reduced output that was not written.
  uint64_t dead_animation_bytes = 0;
};

// One output file's contents. files[0] is the .gltf or .glb; others are written
// beside it under their relative names (the .bin of a .gltf).
struct OutputFile {
  std::string name;
  std::vector<uint8_t> bytes;
};

// How saveMemory and saveFile write.
struct SaveOptions {
  // Non-empty: replaces asset.generator; empty keeps the input's.
  std::string generator;
  // Where the result would not be smaller than the input's files
  // (Document::fileBytes) and there are edits or a generator, a faithful copy is
  // written instead (no edit, the input's generator) and SaveStats::kept_input says so.
  bool never_larger = false;
  // Write every bufferView with EXT_meshopt_compression where that makes it smaller
  // (docs/commands.md, "Compressed output"): lossless except where an edit asks for a
  // filter; the file is never larger than the same save without compress (where it
  // would be, that one is written). Deterministic bytes.
  bool compress = false;
  // saveFile only (saveMemory writes no file): write over the input's own files
  // (also through a link) instead of refusing with kOutputFailure.
  bool allow_overwrite_input = false;
};

// Writes doc with edits applied (no edits: a faithful copy) to memory. `name` is
// the output's file name; its stem names the .bin of a .gltf. Stats of the files
// returned go to *out_stats when given (an out-parameter rather than part of the
// result: most callers want only the files).
ANIMOPT_API Result<std::vector<OutputFile>> saveMemory(const Document& doc, const std::vector<SamplerEdit>& edits,
                                                       FileFormat format, const std::string& name,
                                                       const SaveOptions& options = {}, SaveStats* out_stats = nullptr);

// The curve that sampler `sampler` plays once saveMemory has written `edit` for it
// and it is read back: the edit's kept keys of the sampler's curve (or its
// replacement) in the edit's interpolation, each value as stored
// (storedValue in the edit's output component; else floats for a sampler the load
// repaired, else the input's component). A drop gives a curve of no keys (the
// sampler's path and dimension). For an edit saveMemory accepts (the edit must be
// for this sampler).
ANIMOPT_API Curve editedCurve(const Sampler& sampler, const SamplerEdit& edit);

// Writes bytes to path through a temporary file beside it and a rename: path holds
// its old contents or all the new ones, never a part; no temporary file stays.
ANIMOPT_API Status writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes);

// KHR_draco_mesh_compression for triangle primitives without morph targets whose
// accessors nothing else uses (see src/gltf/draco.cpp). Quantization bits per
// attribute kind; speed 0 (smallest) .. 10 (fastest).
struct DracoOptions {
  int position_bits = 14;
  int normal_bits = 10;
  int texcoord_bits = 12;
  int color_bits = 8;
  int generic_bits = 12;  // joints (integers are kept exact) and weights
  int speed = 5;
};

struct DracoStats {
  uint64_t primitives = 0;         // compressed
  uint64_t draco_bytes = 0;        // their Draco streams
  uint64_t mesh_bytes_before = 0;  // bytes of the bufferViews released (their data is in the streams)
};

// Re-encodes the document's qualifying primitives in place (the next save writes
// them); everything else is left as it is.
ANIMOPT_API Status applyDraco(Document& doc, const DracoOptions& options, DracoStats* stats = nullptr);

// The positions a Draco stream decodes to (x, y, z per point) for the attribute of
// unique id position_id. Never throws: malformed streams give kInvalidInput.
ANIMOPT_API Result<std::vector<float>> decodeDracoPositions(const uint8_t* data, size_t size, int position_id);

// Unlinks the temporary files of saveFile calls in progress. Async-signal-safe: for
// a SIGINT/SIGTERM handler, so that an interrupted run leaves no stray files.
ANIMOPT_API void removeTemporaryFiles() noexcept;

// Writes to path atomically: every file to a temporary beside its target, then all
// renamed over their targets, the main file last. Refuses to write over the input
// (also through a link) unless options.allow_overwrite_input; see SaveOptions for
// never_larger and the generator. Image files a .gltf names by relative URI go
// along when the output goes to another folder.
ANIMOPT_API Status saveFile(const Document& doc, const std::vector<SamplerEdit>& edits, const std::string& path,
                            const SaveOptions& options = {}, SaveStats* out_stats = nullptr);

}  // namespace animopt::gltf
