// EXT_meshopt_compression for the planner: what a filter does to a sampler's output
// values, and what an array costs once encoded, without writing a file. The writer
// (SaveOptions::compress) uses the same functions, so a price here is the codec's
// own byte count and a filtered value here is, to the bit, what a decoder yields.
//
// Units: times in seconds, values in the sampler's units (radians are not involved:
// rotations are x, y, z, w unit quaternions); sizes in bytes. meshoptimizer 0.18,
// vertex codec version 0, index codec version 1 (the extension's bitstreams).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "animopt/curve.h"
#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/status.h"

namespace animopt::gltf {

// Floats in one element of a sampler output of `path`: 4 (rotation), 1 (weights: the
// accessor is SCALAR), else 3.
ANIMOPT_API uint32_t meshoptComponents(Path path);

// Whether `filter` with `bits` may be written for a sampler of `path` played with
// `interpolation`: kNone always; kQuaternion for rotations that are not CUBICSPLINE
// (tangents are not unit quaternions), bits 4..16; kExponential for any path, bits
// (mantissa) 1..24. kUsage naming the rule otherwise.
ANIMOPT_API Status checkMeshoptFilter(MeshoptFilter filter, int bits, Path path, Interpolation interpolation);

// The values a decoder yields for `value_count` floats stored with `filter` at
// `bits`, in elements of `components` floats (4 for rotations, 3 for translations
// and scales, 1 for weights: their accessor is SCALAR), written to `out` (may be
// `values`). kQuaternion: meshopt_encodeFilterQuat then meshopt_decodeFilterQuat,
// then SHORT dequantization (max(c / 32767, -1)); inputs should be unit
// quaternions (each is normalized by the encoder). kExponential:
// meshopt_encodeFilterExp with one exponent per element, then
// meshopt_decodeFilterExp. kNone: a copy. Lossy (except kNone); exact, not an
// estimate. The arguments must pass checkMeshoptFilter and value_count must be a
// multiple of components.
ANIMOPT_API void meshoptFilterValues(const float* values, size_t value_count, uint32_t components, MeshoptFilter filter,
                                     int bits, float* out);

// Encoded bytes of a times accessor (`count` floats, mode ATTRIBUTES, byteStride 4,
// no filter), as the writer would store them in a bufferView of their own: the
// attribute stream (1 header byte, blocks, a 32-byte tail), or count * 4 where that
// is not smaller (the writer keeps such a view plain). In a view shared with other
// accessors (the writer puts all times in one) the share differs by the stream's
// fixed bytes and block edges: a few bytes, not a bound.
// share: the accessor's share of a view it shares with others (the writer puts all
// times in one, and all values of one element size and filter in one): the stream's
// bytes less its fixed part (meshoptStreamFixedBytes), which the view pays once.
ANIMOPT_API uint64_t meshoptTimesBytes(const float* times, size_t count, bool share = false);

// Encoded bytes of an output accessor of `value_count` floats in elements of
// `components` floats, stored as `stored` (ignored with a filter: kQuaternion is
// SHORT, kExponential FLOAT) through `filter` at `bits`, in mode ATTRIBUTES with the
// writer's byteStride (the element's bytes where a multiple of 4, else 4: 1- and
// 2-byte elements are packed 4 bytes a stride, the values padded to a multiple of
// 4 bytes); like meshoptTimesBytes, the plain bytes where the stream is not smaller.
ANIMOPT_API uint64_t meshoptValuesBytes(const float* values, size_t value_count, uint32_t components,
                                        ComponentType stored, MeshoptFilter filter, int bits, bool share = false);

// The byteStride the writer encodes such values with (see meshoptValuesBytes), and
// the fixed part of one ATTRIBUTES stream of that stride: its header byte and its
// tail (the last element, padded to at least 32 bytes).
ANIMOPT_API uint32_t meshoptValuesStride(uint32_t components, ComponentType stored, MeshoptFilter filter);
ANIMOPT_API uint64_t meshoptStreamFixedBytes(uint64_t stride);

}  // namespace animopt::gltf
