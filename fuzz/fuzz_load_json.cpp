// fuzz_load_json: the input is the text of a .gltf (JSON); loading must never crash,
// hang or leak, whatever the text. No external files (base_dir "").
#include <cstddef>
#include <cstdint>

#include "animopt/gltf/gltf_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace animopt;
  Result<gltf::Document> doc = gltf::loadMemory(data, size, "", "fuzz.gltf", fuzz::fuzzLoadOptions());
  fuzz::verbose(doc);
  if (doc.ok()) {
    // Touch the typed view so that what the loader promises is read under ASan.
    size_t keys = 0;
    for (const gltf::Animation& a : doc->animations())
      for (const gltf::Sampler& s : a.samplers) keys += s.curve.keyCount() + s.curve.values.size();
    (void)doc->referenceSize();
    (void)doc->restWorldMatrices();
    (void)keys;
  }
  return 0;
}
