// make_mocap: writes a long, dense motion-capture-like GLB, the reference input of the
// performance benchmarks (issue 7).
//
//   make_mocap OUT.glb [--joints N] [--rate HZ] [--seconds S] [--seed K]
//   make_mocap OUT.glb --clips C [--keys K] [--joints N] [--moved M] [--variants V] [--seed K]
//
// Defaults: 65 joints, 120 Hz, 600 s (10 minutes), seed 1: every joint has a rotation
// channel keyed at every frame and the root a translation channel too, 66 channels of
// 72,001 keys (4.75 million keys) sharing one times accessor, about 76 MB. What the
// motion and the hierarchy are: bench/mocap.h (makeMocapGlb, which the benchmarks in
// animopt_bench call too). Exit status 0, 1 on bad arguments or when the file cannot
// be written.
//
// With --clips: the many-animations input of issue 24 instead (makeClipsGlb): C short
// animations of K keys (default 30) at 30 Hz on a humanoid of N joints (default 24),
// each moving the root and M other joints (default 6), their values from a pool of V
// motions a joint (default 40) that the clips share, one times accessor for all.
// `--clips 2000` is the benchmark's file (scripts/bench-clips).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "mocap.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: make_mocap OUT.glb [--joints N] [--rate HZ] [--seconds S] [--seed K]\n"
               "       make_mocap OUT.glb --clips C [--keys K] [--joints N] [--moved M] [--variants V] [--seed K]\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string out_path = argv[1];
  int joint_count = 0;  // 0: the default of the kind (65 for a take, 24 for clips)
  int clips = 0, clip_keys = 30, moved = 6, variants = 40;
  double rate = 120.0, seconds = 600.0;
  uint32_t seed = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    char* end = nullptr;
    const double value = std::strtod(argv[++i], &end);
    if (end == argv[i] || *end != '\0' || !std::isfinite(value) || value <= 0) return usage();
    if (arg == "--joints" && value >= 1 && value <= 100000) joint_count = int(value);
    else if (arg == "--rate" && value <= 10000) rate = value;
    else if (arg == "--seconds" && value <= 36000) seconds = value;
    else if (arg == "--seed") seed = uint32_t(value);
    else if (arg == "--clips" && value >= 1 && value <= 1000000) clips = int(value);
    else if (arg == "--keys" && value >= 2 && value <= 100000) clip_keys = int(value);
    else if (arg == "--moved" && value >= 1 && value <= 100000) moved = int(value);
    else if (arg == "--variants" && value >= 1 && value <= 100000) variants = int(value);
    else return usage();
  }
  if (clips > 0) {
    if (joint_count == 0) joint_count = 24;
    if (joint_count < 2) return usage();
    size_t keys = 0;
    const std::string glb = makeClipsGlb(clips, clip_keys, joint_count, moved, variants, seed, &keys);
    std::ofstream out(out_path, std::ios::binary);
    out.write(glb.data(), std::streamsize(glb.size()));
    if (!out) {
      std::fprintf(stderr, "make_mocap: cannot write %s\n", out_path.c_str());
      return 1;
    }
    std::printf("%s: %d animations of %d keys on %d joints, %zu keys, %zu bytes\n", out_path.c_str(), clips, clip_keys,
                joint_count, keys, glb.size());
    return 0;
  }
  if (joint_count == 0) joint_count = 65;
  size_t keys = 0;
  const std::string glb = makeMocapGlb(joint_count, rate, seconds, seed, &keys);
  const size_t frames = mocapFrames(rate, seconds);
  const double duration = double(frames - 1) / rate;
  std::ofstream out(out_path, std::ios::binary);
  out.write(glb.data(), std::streamsize(glb.size()));
  if (!out) {
    std::fprintf(stderr, "make_mocap: cannot write %s\n", out_path.c_str());
    return 1;
  }
  std::printf("%s: %d joints, %zu frames at %g Hz (%g s), %zu keys, %zu bytes\n", out_path.c_str(), joint_count,
              frames, rate, duration, keys, glb.size());
  return 0;
}
