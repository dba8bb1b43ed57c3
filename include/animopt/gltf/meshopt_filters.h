// EXT_meshopt_compression as the planner prices it: the filters a value goes through
// and the bytes meshoptimizer's vertex codec writes for a stream (libmeshoptimizer
// 0.18, vertex codec version 0, the one the extension specifies). The values a
// filter yields here are, to the bit, those a decoder of the written file yields:
// the same meshopt functions encode and decode them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace animopt::gltf {

// The filter of a bufferView's data (EXT_meshopt_compression `filter`).
enum class MeshoptFilter : uint8_t { kNone, kQuaternion, kExponential };

// The QUATERNION filter's bit counts (meshopt_encodeFilterQuat: 4..16).
constexpr int kQuaternionFilterMinBits = 4, kQuaternionFilterMaxBits = 16;
// The EXPONENTIAL filter's mantissa bits (meshopt_encodeFilterExp: 1..24).
constexpr int kExponentialFilterMinBits = 1, kExponentialFilterMaxBits = 24;

// `count` unit quaternions (x, y, z, w: 4 floats each) through the QUATERNION filter
// of `bits` (4..16) bits: encoded receives what the file stores before the vertex
// codec (4 int16 a key, stride 8), decoded what a decoder yields, as floats (each
// int16 normalized: max(c / 32767, -1), as a SHORT rotation reads); either may be null.
// A decoded key may be the input's negation (the filter rebuilds the largest
// component as positive): the same rotation.
void quaternionFilter(const float* quaternions, size_t count, int bits, int16_t* encoded, float* decoded);

// `count` vectors of `dimension` floats (1..64) through the EXPONENTIAL filter with
// `bits` (1..24) mantissa bits and one exponent a vector: encoded receives the
// 32-bit words the file stores before the vertex codec (dimension a vector),
// decoded the floats a decoder yields; either may be null. Finite input only.
void exponentialFilter(const float* values, size_t count, size_t dimension, int bits, uint32_t* encoded,
                       float* decoded);

// Bytes meshopt_encodeVertexBuffer writes (version 0) for `count` elements of `size`
// bytes each (size a multiple of 4, at most 256): the ATTRIBUTES mode of the
// extension. Includes the stream's fixed part (kAttributeStreamOverhead(size)).
size_t encodedAttributeBytes(const void* data, size_t count, size_t size);

// The fixed part of one encoded stream of `size`-byte elements: its header byte and
// its tail (the first element, padded to at least 32 bytes). Paid once a bufferView;
// a sampler's share of a bufferView it shares with others is its encoded bytes less
// this.
size_t attributeStreamOverhead(size_t size);

}  // namespace animopt::gltf
