// Values as stored: glTF component types (glTF 2.0 section 3.11: normalized integers),
// the bytes of a key, and the curve an edit makes (the writer's rule, shared with
// editedCurve).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "animopt/gltf/meshopt_encode.h"
#include "gltf/accessor.h"
#include "gltf/save_steps.h"

namespace animopt::gltf {

int componentCode(ComponentType type) {
  switch (type) {
    case ComponentType::kByte: return 5120;
    case ComponentType::kUnsignedByte: return 5121;
    case ComponentType::kShort: return 5122;
    case ComponentType::kUnsignedShort: return 5123;
    case ComponentType::kFloat: return kFloatCode;
  }
  return kFloatCode;
}

namespace {

// Inverse of the spec's dequantization: exact for values that came from the same type.
// Writes componentBytes(type) bytes at `out`.
void encodeComponentTo(float value, ComponentType type, uint8_t* out) {
  switch (type) {
    case ComponentType::kFloat: std::memcpy(out, &value, 4); break;
    case ComponentType::kByte: { int8_t v = int8_t(std::lround(std::clamp(value, -1.0f, 1.0f) * 127.0f)); std::memcpy(out, &v, 1); break; }
    case ComponentType::kUnsignedByte: { uint8_t v = uint8_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f)); std::memcpy(out, &v, 1); break; }
    case ComponentType::kShort: { int16_t v = int16_t(std::lround(std::clamp(value, -1.0f, 1.0f) * 32767.0f)); std::memcpy(out, &v, 2); break; }
    case ComponentType::kUnsignedShort: { uint16_t v = uint16_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 65535.0f)); std::memcpy(out, &v, 2); break; }
  }
}

}  // namespace

void encodeComponent(float value, ComponentType type, std::vector<uint8_t>* out) {
  uint8_t bytes[4];
  encodeComponentTo(value, type, bytes);
  out->insert(out->end(), bytes, bytes + componentBytes(type));
}

// No allocation: the quantizers call it for every value of long channels.
float storedValue(float value, ComponentType type) {
  if (type == ComponentType::kFloat) return value;
  uint8_t bytes[4];
  encodeComponentTo(value, type, bytes);
  return decodeComponent(bytes, componentCode(type));
}

void storedValues(const float* values, size_t count, ComponentType type, float* out) {
  if (type != ComponentType::kShort) {
    for (size_t i = 0; i < count; ++i) out[i] = storedValue(values[i], type);
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    const float x = std::min(std::max(values[i], -1.0f), 1.0f) * 32767.0f;
    if (!(x == x)) {
      out[i] = storedValue(values[i], type);  // NaN
      continue;
    }
    // std::lround(x), halfway cases away from zero: in double, x + 0.5 (or - 0.5) is
    // exact for |x| >= 2^-30 (24 bits of x, from 2^14 down), and below that rounds
    // to within 2^-52 of 0.5, which still truncates to 0. (5 times quicker than the
    // clamp, lround and decode of storedValue.)
    const double rounded = double(x) + std::copysign(0.5, double(x));
    out[i] = std::max(float(int32_t(rounded)) / 32767.0f, -1.0f);
  }
}

uint32_t componentBytes(ComponentType type) { return componentSize(componentCode(type)); }

uint64_t storedKeyBytes(const Sampler& sampler, uint64_t keys, Interpolation interpolation) {
  const uint64_t values = uint64_t(sampler.curve.dimension) * (interpolation == Interpolation::kCubicSpline ? 3 : 1);
  return keys * (4 + values * componentSize(componentCode(sampler.output_component)));
}

EditedKeys editedKeys(const Sampler& sampler, const SamplerEdit* edit) {
  EditedKeys keys;
  const bool replace = edit && edit->replace;
  keys.source = replace ? &edit->replacement : &sampler.curve;
  if (edit && !replace) {
    keys.kept = edit->kept;
    keys.interpolation = edit->interpolation;
  } else {
    keys.kept.resize(keys.source->keyCount());
    for (size_t k = 0; k < keys.kept.size(); ++k) keys.kept[k] = uint32_t(k);
    keys.interpolation = keys.source->interpolation;
  }
  // Repaired (renormalized) rotations are written as floats: quantizing them again
  // would move them by up to half a step, outside what was verified.
  keys.stored = edit && edit->set_output_component ? edit->output_component
                : sampler.repaired                  ? ComponentType::kFloat
                                                    : sampler.output_component;
  if (edit && edit->filter != MeshoptFilter::kNone) {
    keys.filter = edit->filter;
    keys.filter_bits = edit->filter_bits;
    keys.stored = edit->filter == MeshoptFilter::kQuaternion ? ComponentType::kShort : ComponentType::kFloat;
  }
  return keys;
}

Curve editedCurve(const Sampler& sampler, const SamplerEdit& edit) {
  if (edit.drop) {
    Curve none;
    none.path = sampler.curve.path;
    none.dimension = sampler.curve.dimension;
    none.interpolation = edit.interpolation;
    return none;
  }
  const EditedKeys keys = editedKeys(sampler, &edit);
  Curve out = selectKeys(*keys.source, keys.kept, keys.interpolation);
  if (keys.filter != MeshoptFilter::kNone)  // the filter's round trip is the stored value
    meshoptFilterValues(out.values.data(), out.values.size(), meshoptComponents(out.path), keys.filter,
                        keys.filter_bits, out.values.data());
  else
    storedValues(out.values.data(), out.values.size(), keys.stored, out.values.data());
  return out;
}

}  // namespace animopt::gltf
