// The EXT_meshopt_compression encoder's private rules (gltf/meshopt_views.h): the
// strides the writer picks, and streams that give back their bytes or none.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "gltf/meshopt_views.h"

namespace animopt::gltf {
namespace {

std::vector<uint8_t> indexBytes(const std::vector<uint32_t>& indices, size_t size) {
  std::vector<uint8_t> out(indices.size() * size);
  for (size_t i = 0; i < indices.size(); ++i) {
    const uint16_t small = uint16_t(indices[i]);
    std::memcpy(out.data() + i * size, size == 2 ? static_cast<const void*>(&small) : &indices[i], size);
  }
  return out;
}

TEST(MeshoptEncode, AttributeStride) {
  EXPECT_EQ(attributeStride(12, 120), 12u);  // VEC3 float
  EXPECT_EQ(attributeStride(8, 16), 8u);     // VEC4 SHORT
  EXPECT_EQ(attributeStride(2, 8), 4u);      // SCALAR SHORT: two a stride
  EXPECT_EQ(attributeStride(6, 24), 12u);    // VEC3 SHORT: two a stride
  EXPECT_EQ(attributeStride(6, 40), 4u);     // ... where 12 does not divide the length
  EXPECT_EQ(attributeStride(6, 18), 0u);     // no stride fits: stays plain
  EXPECT_EQ(attributeStride(1, 7), 0u);
  EXPECT_EQ(attributeStride(260, 520), 0u);  // above 256
  EXPECT_EQ(attributeStride(0, 8), 4u);      // mixed or unknown elements
}

// The triangle codec keeps the triangles' order but may rotate a triangle's
// vertices (this one: 2 0 1 comes back as 0 1 2): such a stream is refused, so the
// writer stores the view as INDICES, which gives back every index.
TEST(MeshoptEncode, IndexStreamsGiveBackTheirBytes) {
  const std::vector<uint32_t> rotated = {2, 0, 1, 1, 3, 2};
  const std::vector<uint32_t> kept = {0, 1, 2, 2, 1, 3};
  for (size_t size : {size_t(2), size_t(4)}) {
    SCOPED_TRACE(size);
    const std::vector<uint8_t> r = indexBytes(rotated, size), k = indexBytes(kept, size);
    EXPECT_TRUE(encodeMeshoptStream(r.data(), 6, size, MeshoptMode::kTriangles).empty());
    EXPECT_FALSE(encodeMeshoptStream(r.data(), 6, size, MeshoptMode::kIndices).empty());
    EXPECT_FALSE(encodeMeshoptStream(k.data(), 6, size, MeshoptMode::kTriangles).empty());
    EXPECT_TRUE(encodeMeshoptStream(k.data(), 5, size, MeshoptMode::kTriangles).empty());  // not whole triangles
  }
  const std::vector<uint8_t> bytes = indexBytes(kept, 2);
  EXPECT_TRUE(encodeMeshoptStream(bytes.data(), 12, 1, MeshoptMode::kIndices).empty());  // 1-byte indices
}

TEST(MeshoptEncode, AttributeStreams) {
  std::vector<uint8_t> data(16 * 100);
  for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t((i * 2654435761u) >> 13);
  const std::vector<uint8_t> stream = encodeMeshoptStream(data.data(), 100, 16, MeshoptMode::kAttributes);
  ASSERT_FALSE(stream.empty());
  EXPECT_EQ(stream[0], 0xa0);  // the version 0 header
  EXPECT_TRUE(encodeMeshoptStream(data.data(), 100, 6, MeshoptMode::kAttributes).empty());  // not a multiple of 4
  // Regular data shrinks: a counter in one byte of each 4.
  std::vector<uint8_t> counter(4 * 256, 0);
  for (size_t i = 0; i < 256; ++i) counter[4 * i] = uint8_t(i);
  EXPECT_LT(encodeMeshoptStream(counter.data(), 256, 4, MeshoptMode::kAttributes).size(), counter.size() / 4);
}

}  // namespace
}  // namespace animopt::gltf
