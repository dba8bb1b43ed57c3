// Storage of one sampler's values: which component types (FLOAT, normalized SHORT,
// BYTE, UNSIGNED_SHORT, UNSIGNED_BYTE) may hold them, each with the curve as it reads
// back and the largest error the rounding adds, in the path's error units (radians
// for rotations, the weight for weights). Lossy: a type other than the input's own
// rounds every value; storageOf only offers one whose error fits its share of the
// channel's tolerance (SamplerStorage::pick), the simplifier gets the rest.
#pragma once

#include "animopt/curve.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/simplify.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace animopt::pipeline {

// How a sampler's output may be stored: normalized integer types (rotations: SHORT;
// weights: UNSIGNED_BYTE/SHORT within [0, 1], BYTE/SHORT within [-1, 1]) smaller than
// the input's, each with the curve as it reads back and the largest error storing
// adds (path's units); the input's own type last (error 0). A type is used where
// its error is at most kStorageShare of the channel's tolerance; the simplifier then
// gets what is left (the error metric is a metric: the two add up at most).
constexpr double kStorageShare = 0.25;
// BYTE LINEAR/STEP rotations take a smaller share: the simplifier's tolerance lost
// to their rounding would otherwise cost more keys than the halved values save
// (pab_jog). A CUBICSPLINE input keeps every key where it stays CUBICSPLINE.
constexpr double kByteStorageShare = 0.1;

// The share of a channel's tolerance the rounding to `type` may take (cubic: a
// CUBICSPLINE input).
double storageShare(gltf::ComponentType type, bool cubic);

// Points between consecutive keys at which a CUBICSPLINE curve as stored is measured
// against the input (storageOf, measureResult): the count simplifyCurve bounds a
// CUBICSPLINE original at (animopt/simplify.h).
constexpr int kCubicCheckSubsamples = kCubicSubsamples;

// One way a sampler's values may be stored. The curve as stored is held in full
// (`curve`), or, where it is the input's values each rounded to `type`
// (gltf::storedValue) at nearly every key, as the keys where it is not (`compact`):
// those keys' indices and stored values, stride() floats each. A long channel's
// rounded copy would take as much memory as the input's values; its keys are made
// again where a step needs them (storedKeys, storedCurveInto).
struct StorageChoice {
  gltf::ComponentType type = gltf::ComponentType::kFloat;
  Curve curve;         // as stored, where not compact; unused for the input's own type
  bool compact = false;
  std::vector<uint32_t> exception_keys;   // ascending
  std::vector<float> exception_values;    // stride() floats a key
  double error = 0.0;  // largest over the keys
  bool original = false;
  // EXT_meshopt_compression (OptimizeOptions::compress): the values go through this
  // filter of `filter_bits` bits (gltf/meshopt_encode.h) and `curve` holds them as a
  // decoder yields them (QUATERNION: type SHORT; EXPONENTIAL: FLOAT). Chosen only by
  // the planner's storage step, never by pick.
  gltf::MeshoptFilter filter = gltf::MeshoptFilter::kNone;
  int filter_bits = 0;
};

// Keys [first, first + count) of `input` as `choice` stores them, stride() floats
// each, into out.
void storedKeys(const Curve& input, const StorageChoice& choice, size_t first, size_t count, float* out);

// Holds `choice`'s stored keys compactly where few differ from the plain rounding.
void makeCompact(const Curve& input, StorageChoice* choice);

// Every way one sampler may be stored; pick(tolerance) is the index of the smallest
// type whose rounding error fits storageShare of `tolerance` (path's units), else the
// input's own type (the last).
struct SamplerStorage {
  std::vector<StorageChoice> choices;  // smallest first; the input's type last
  bool cubic = false;                  // a CUBICSPLINE input

  size_t pick(double tolerance) const {
    for (size_t i = 0; i < choices.size(); ++i)
      if (choices[i].original || (choices[i].filter == gltf::MeshoptFilter::kNone &&
                                  choices[i].error <= storageShare(choices[i].type, cubic) * tolerance))
        return i;
    return choices.size() - 1;
  }

  // The choice a plan holds for a sampler: `choice` where it is one (>= 0: chosen by
  // the storage step of the planner), else pick(tolerance).
  size_t index(double tolerance, int choice) const { return choice >= 0 ? size_t(choice) : pick(tolerance); }
};

// The nearest of the 16 floor/ceil roundings of quaternion `original` to steps of
// 1/scale: by rotationAngle, plus length_weight * |1 - |c|^2|, among those whose
// length is within max_length_error of 1 and that lie on the given side of `previous`
// (its dot product negative or not; null: either side). False where none does.
bool nearestRounding(const float* original, double scale, const float* previous, bool negative, double length_weight,
                     double max_length_error, float* out, double* out_error);

// Slerp takes the short way: it negates the second key where the two keys' dot
// product is negative. Two keys half a turn apart (dot near 0) may change sides when
// rounded, and the rotation then turns the other way round. Where rounding flips the
// sign of a pair of consecutive keys, the second key is rounded the other way in
// some components instead: of the 16 floor/ceil choices, the nearest one on the
// input's side.
void keepSlerpDirections(const Curve& curve, gltf::ComponentType type, Curve* stored);

// Rotations of at most this many keys may be stored as normalized BYTE, where they
// turn by more than kByteMotion times its rounding error.
constexpr size_t kByteRotationKeys = 4096;
constexpr double kByteMotion = 10.0;
// A BYTE key's length stays this close to 1: the loader renormalizes (and warns about)
// rotations more than 0.005 off, and would do so with animopt's own outputs.
constexpr double kByteUnitSlack = 0.004;

// The nearest BYTE rounding of a rotation key. At 1/127 a step a rounded key is no
// longer of unit length, and players that compose the matrix from the quaternion as
// it is (three.js, at and between LINEAR keys) then scale the node by |q|^2:
// 1 - |q|^2 moves a point at distance r from the node by up to 2 |1 - |q|^2| r, so
// the error of a rounding counts that as an angle next to the rotation's own (the
// world error normalizes and cannot see it); its length stays within kByteUnitSlack
// of 1. False where no rounding does (or none is on the given side of `previous`).
bool nearestByteRotation(const float* original, const float* previous, bool negative, float* out, double* out_error);

// Normalized BYTE rotations (LINEAR or STEP): each key the nearest BYTE rounding on
// the input's side of its neighbour (as in keepSlerpDirections). Fills stored's
// values; returns the largest error, HUGE_VAL where a key has no such rounding.
double byteRotations(const Curve& curve, Curve* stored);

// The key values of a CUBICSPLINE rotation as BYTE, each the nearest BYTE rounding
// (the tangents stay as rounded); returns the largest length term, 2 |1 - |q|^2|, or
// HUGE_VAL where a key has no rounding near unit length.
double byteCubicValues(const Curve& curve, Curve* stored);

// The QUATERNION filter's bit counts offered for a LINEAR or STEP rotation, and the
// EXPONENTIAL filter's mantissa bits for a LINEAR or STEP translation or scale, where
// the output is compressed; on channels of at most kFilterKeys keys (each choice holds
// a copy of the curve).
constexpr int kQuaternionFilterBits[] = {16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4};
constexpr int kExponentialFilterBits[] = {20, 16, 14, 12, 10, 8};
constexpr size_t kFilterKeys = 4096;
// The storage choices of one sampler (quantize false: the input's own type only).
// filters: also the meshopt filter choices (after the types, before the input's own).
SamplerStorage storageOf(const gltf::Sampler& sampler, bool quantize, bool filters = false);

// The curve a sampler is simplified from and rebuilt with for a tolerance: the
// input's own, the choice's full copy, or (compact) made in *scratch.
const Curve& storedCurveInto(const gltf::Sampler& sampler, const StorageChoice& choice, Curve* scratch);

// KeyView::values of a compact stored curve: each key's values as stored.
struct StoredKeyValues {
  const Curve* input = nullptr;
  const StorageChoice* choice = nullptr;
};

// KeyView::values callback: key `key`'s values (the value alone for CUBICSPLINE),
// dimension floats, into out; context is a StoredKeyValues.
void storedKeyValues(const void* context, size_t key, float* out);

// One stored curve a thread (see reduceSampler).
Curve& threadStoredCurve();

}  // namespace animopt::pipeline
