// Curve names and key selection.
#include "animopt/curve.h"

#include <cstring>

namespace animopt {

const std::vector<float>& KeyTimes::emptyVector() {
  static const std::vector<float> empty;
  return empty;
}

std::vector<float>& KeyTimes::own() {
  if (!times_) times_ = std::make_shared<std::vector<float>>();
  else if (times_.use_count() > 1) times_ = std::make_shared<std::vector<float>>(*times_);
  return *times_;
}

const char* pathName(Path path) {
  switch (path) {
    case Path::kTranslation: return "translation";
    case Path::kRotation: return "rotation";
    case Path::kScale: return "scale";
    case Path::kWeights: return "weights";
  }
  return "unknown";
}

const char* interpolationName(Interpolation interp) {
  switch (interp) {
    case Interpolation::kLinear: return "LINEAR";
    case Interpolation::kStep: return "STEP";
    case Interpolation::kCubicSpline: return "CUBICSPLINE";
  }
  return "unknown";
}

Curve selectKeys(const Curve& curve, const std::vector<uint32_t>& kept, Interpolation interpolation) {
  Curve out;
  out.path = curve.path;
  out.interpolation = interpolation;
  out.dimension = curve.dimension;
  std::vector<float> times;
  times.reserve(kept.size());
  const size_t dim = curve.dimension;
  const size_t out_stride = out.stride();
  // Zero-filled: a LINEAR/STEP source turned CUBICSPLINE gets zero tangents.
  out.values.assign(kept.size() * out_stride, 0.0f);
  const bool copy_whole_key =
      (curve.interpolation == Interpolation::kCubicSpline) == (interpolation == Interpolation::kCubicSpline);
  const size_t value_offset = interpolation == Interpolation::kCubicSpline ? dim : 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    const size_t k = kept[i];
    times.push_back(curve.times[k]);
    float* dst = out.values.data() + i * out_stride;
    if (copy_whole_key) {
      std::memcpy(dst, curve.values.data() + k * curve.stride(), out_stride * sizeof(float));
    } else {
      std::memcpy(dst + value_offset, curve.keyValue(k), dim * sizeof(float));
    }
  }
  out.times = std::move(times);
  return out;
}

}  // namespace animopt
