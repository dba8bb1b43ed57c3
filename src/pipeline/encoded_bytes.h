// The bytes of an animation's reduced samplers once written with
// EXT_meshopt_compression (OptimizeOptions::compress): what the planner's storage step
// prices candidates by and compares plans by. Each accessor's data is encoded as the
// writer lays it out, in the ATTRIBUTES mode (meshoptimizer's vertex codec, version
// 0) with its filter, where its element size allows (a multiple of 4 bytes, at most
// 256), else counted as it is. A sampler's share of a bufferView it shares with others
// is its own encoding less the stream's fixed part (gltf::meshoptStreamFixedBytes),
// which the animation pays once a stream kind (gltf/meshopt_encode.h, whose functions
// the writer encodes with). Estimates in bytes, deterministic; the written file's
// sizes are the writer's.
#pragma once

#include "animopt/simplify.h"
#include "pipeline/storage.h"

#include <cstdint>
#include <vector>

namespace animopt::pipeline {

// Encoded bytes of the values sampler `sampler` writes for result r stored as `choice`
// (its kept keys; a replacement curve's values where r holds one, unfiltered), the
// stream's fixed part left out, or the plain bytes where the stream is not smaller.
// `element_size` (optional) receives the byteStride the writer encodes them with.
uint64_t encodedValueBytes(const gltf::Sampler& sampler, const StorageChoice& choice, const SimplifyResult& r,
                           uint32_t* element_size = nullptr);

// Encoded bytes of key times (4-byte floats), the stream's fixed part left out.
uint64_t encodedTimeBytes(const std::vector<float>& times);

// The animation's encoded bytes: each distinct kept key set's times once, each
// simplified sampler's values, the others' data as it is, and the fixed part of each
// stream kind (times, and values of each element size) once. choice: per sampler its
// storage choice, or null (all picked by tolerance).
uint64_t encodedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                               const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results,
                               const std::vector<int>* choice = nullptr);

}  // namespace animopt::pipeline
