// The reference input of the performance benchmarks (issue 7), as a function: written
// to a file by make_mocap, generated in memory by the benchmarks in animopt_bench.
//
// A long, dense motion-capture-like GLB: every joint has a rotation channel keyed at
// every frame and the root a translation channel too, all sharing one times accessor
// (frames = mocapFrames(rate, seconds), joints + 1 channels). The motion of each joint
// is a sum of three sines (0.05 to 2 Hz, a few to 40 degrees) about slowly turning
// axes, plus sensor noise (about 0.2 degrees) and a few sharp events (a turn of 20 to
// 60 degrees within 3 frames, 2 a minute, at random joints). The hierarchy is a
// humanoid: root, spine and head chain, two legs, two arms with five three-joint
// fingers, then extra joints on the head (face) up to the joint count; it stands about
// 2.45 m along the diagonal of its rest-pose box. Deterministic: std::mt19937 with the
// given seed, its raw output converted by hand (the standard distributions are
// implementation-defined). Units: meters, seconds; quaternions x, y, z, w.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

// Frames (keys per channel) of a take of `seconds` at `rate` Hz: both ends included.
size_t mocapFrames(double rate, double seconds);

// The GLB bytes of `joints` joints (>= 1) keyed at `rate` Hz (> 0) for `seconds` (> 0),
// seeded with `seed`. keys (optional) receives the keys over all channels,
// mocapFrames(rate, seconds) * (joints + 1). The callers check the ranges.
std::string makeMocapGlb(int joints, double rate, double seconds, uint32_t seed, size_t* keys = nullptr);

// The many-animations input of issue 24: one GLB with `clips` short animations (>= 1)
// of `keys` keys each (>= 2) at 30 Hz on the humanoid of `joints` joints (>= 2), all
// sharing one times accessor. Each clip moves the root (a translation channel) and
// `moved` (>= 1, at most joints - 1) other joints chosen at random (rotation
// channels, LINEAR), each channel's values read from a pool of accessors shared by
// the clips: `variants` motions per joint (a smooth sum of two sines about fixed
// axes, 5 to 30 degrees, 0.3 to 1.5 Hz, with 0.05 degrees of noise), and as many
// root paths. Only the accessors some clip uses are written. keys_out (optional):
// the keys over all channels. Deterministic (std::mt19937 with `seed`, raw output).
std::string makeClipsGlb(int clips, int keys, int joints, int moved, int variants, uint32_t seed,
                         size_t* keys_out = nullptr);
