// --draco: KHR_draco_mesh_compression on save. The output loads, the compressed
// primitives decode (Draco's own decoder) to positions within the quantization
// error of the original vertices, the animations are untouched by it, and the
// released mesh bufferViews are gone.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "animopt/gltf/gltf_io.h"
#include "animopt/optimize.h"
#include "gltf/document_impl.h"

using animopt::gltf::Document;
using animopt::gltf::FileFormat;
using animopt::gltf::Json;

namespace {

std::vector<float> floatsOf(const Document& doc, const Json& accessor) {
  const Json& view = doc.impl().json["bufferViews"][accessor["bufferView"].get<size_t>()];
  const auto buffer = animopt::gltf::bufferBytes(doc.impl(), view.value("buffer", size_t(0)));
  const size_t count = accessor["count"].get<size_t>();
  const size_t stride = view.value("byteStride", size_t(12));
  const size_t start = view.value("byteOffset", size_t(0)) + accessor.value("byteOffset", size_t(0));
  std::vector<float> out(count * 3);
  for (size_t i = 0; i < count; ++i) std::memcpy(&out[3 * i], buffer.data() + start + i * stride, 12);
  return out;
}

TEST(Draco, WalkerMeshDecodesWithinTheQuantizationError) {
  const std::string path = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  auto original = animopt::gltf::loadFile(path);
  auto doc = animopt::gltf::loadFile(path);
  ASSERT_TRUE(original.ok() && doc.ok());
  animopt::gltf::DracoOptions options;
  animopt::gltf::DracoStats stats;
  ASSERT_TRUE(animopt::gltf::applyDraco(doc.value(), options, &stats).ok());
  ASSERT_GE(stats.primitives, 1u);
  EXPECT_LT(stats.draco_bytes, stats.mesh_bytes_before / 4);  // at least 4x smaller
  auto files = animopt::gltf::saveMemory(doc.value(), {}, FileFormat::kGlb, "out.glb");
  ASSERT_TRUE(files.ok()) << files.status().message();
  const auto& bytes = files.value()[0].bytes;
  auto out = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_LT(bytes.size(), original->fileBytes());
  // Animations: the same curves, bit for bit.
  ASSERT_EQ(out->animations().size(), original->animations().size());
  for (size_t a = 0; a < out->animations().size(); ++a)
    for (size_t s = 0; s < out->animations()[a].samplers.size(); ++s) {
      EXPECT_EQ(out->animations()[a].samplers[s].curve.values, original->animations()[a].samplers[s].curve.values);
      EXPECT_EQ(out->animations()[a].samplers[s].curve.times, original->animations()[a].samplers[s].curve.times);
    }
  const Json& root = out->impl().json;
  const Json& in_root = original->impl().json;
  bool used = false, required = false;
  for (const Json& e : root["extensionsUsed"]) used = used || e == "KHR_draco_mesh_compression";
  for (const Json& e : root["extensionsRequired"]) required = required || e == "KHR_draco_mesh_compression";
  EXPECT_TRUE(used && required);
  size_t compressed = 0;
  for (size_t m = 0; m < root["meshes"].size(); ++m)
    for (size_t p = 0; p < root["meshes"][m]["primitives"].size(); ++p) {
      const Json& primitive = root["meshes"][m]["primitives"][p];
      if (!primitive.contains("extensions")) continue;
      ++compressed;
      const Json& ext = primitive["extensions"]["KHR_draco_mesh_compression"];
      const Json& view = root["bufferViews"][ext["bufferView"].get<size_t>()];
      const auto buffer = animopt::gltf::bufferBytes(out->impl(), 0);
      const size_t offset = view.value("byteOffset", size_t(0));
      auto decoded = animopt::gltf::decodeDracoPositions(buffer.data() + offset, view["byteLength"].get<size_t>(),
                                                         ext["attributes"]["POSITION"].get<int>());
      ASSERT_TRUE(decoded.ok()) << decoded.status().message();
      // The original positions of this primitive.
      const Json& in_primitive = in_root["meshes"][m]["primitives"][p];
      const Json& in_accessor = in_root["accessors"][in_primitive["attributes"]["POSITION"].get<size_t>()];
      const std::vector<float> before = floatsOf(original.value(), in_accessor);
      ASSERT_EQ(decoded->size(), before.size());  // every point kept (count unchanged)
      EXPECT_EQ(root["accessors"][primitive["attributes"]["POSITION"].get<size_t>()]["count"], in_accessor["count"]);
      EXPECT_FALSE(root["accessors"][primitive["attributes"]["POSITION"].get<size_t>()].contains("bufferView"));
      double extent = 0;
      for (int c = 0; c < 3; ++c)
        extent = std::max(extent, in_accessor["max"][c].get<double>() - in_accessor["min"][c].get<double>());
      const double step = extent / ((1 << options.position_bits) - 1);
      // Draco reorders points: each decoded point is within a step of an original one.
      double worst = 0;
      for (size_t i = 0; i < decoded->size(); i += 3) {
        double nearest = HUGE_VAL;
        for (size_t j = 0; j < before.size(); j += 3) {
          double d2 = 0;
          for (int c = 0; c < 3; ++c) d2 += std::pow(double(decoded.value()[i + c]) - before[j + c], 2);
          nearest = std::min(nearest, d2);
        }
        worst = std::max(worst, std::sqrt(nearest));
      }
      EXPECT_LE(worst, step * std::sqrt(3.0));
      EXPECT_GT(worst, 0.0);  // it was quantized
    }
  EXPECT_EQ(compressed, stats.primitives);
  // The second pass finds nothing to compress.
  animopt::gltf::DracoStats again;
  ASSERT_TRUE(animopt::gltf::applyDraco(out.value(), options, &again).ok());
  EXPECT_EQ(again.primitives, 0u);
}

TEST(Draco, MalformedStreamsAreErrorsNotCrashes) {
  std::vector<uint8_t> garbage(61);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = uint8_t(i * 37 + 11);
  EXPECT_FALSE(animopt::gltf::decodeDracoPositions(garbage.data(), garbage.size(), 0).ok());
  const char header[] = "DRACO\x02\x02\x01\x01\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff";
  EXPECT_FALSE(animopt::gltf::decodeDracoPositions(reinterpret_cast<const uint8_t*>(header), sizeof(header), 0).ok());
}

}  // namespace
