// Key postures: the whole pose at each frame as one point, simplified by the same
// recursive split (Lim & Thalmann, EMBS 2001, section III). The kept frames are an
// adaptive summary of a motion; nested levels come from one split order. A single
// level of a fixed count is instead the count's postures of least error (the min-e
// problem: bisection on the error, each step an exact feasibility test over the
// frames), which no other choice of as many frames beats, uniform ones included.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"

namespace animopt {

enum class PoseDistance : uint8_t {
  // World space (default, chosen by measurement): the deviation of a frame from a
  // segment is the largest displacement of any moved node or shell point between
  // the frame's pose and the pose interpolated between the segment's postures
  // (every channel: slerp / lerp), i.e. exactly the error of the rebuilt motion.
  kWorld,
  // The paper's pose curve: every rotation channel's 4 axis-angle numbers side by
  // side, plus time scaled so that the clip length counts as pi radians; the
  // deviation is the perpendicular distance from the segment's chord.
  kAxisAngle,
};

// How the postures of a result were chosen.
enum class KeyposeSelection : uint8_t {
  // Prefixes of one recursive-split order: the levels nest (the paper's).
  kSplit,
  // by_count with one level: the `count` frames (first and last included) whose
  // rebuilt motion has the least world error (kWorld only).
  kMinError,
};

struct KeyposeOptions {
  uint32_t animation = 0;
  bool by_count = false;        // true: `count` postures; false: `max_error`
  uint32_t count = 0;           // >= 2 (first and last frame included)
  Tolerance max_error{0.1, true};
  int levels = 4;               // 1..16; level i (coarsest first) uses max_error * 2^(levels-1-i),
                                // or count / 2^(levels-1-i) (at least 2). by_count with 1 level
                                // and kWorld: the postures of least error (KeyposeSelection)
  Tolerance shell_distance{1.0, true};
  PoseDistance distance = PoseDistance::kWorld;
};

struct KeyposeLevel {
  double tolerance = 0.0;          // model units; 0 for a count level
  std::vector<uint32_t> frames;    // ascending frame indices
  double error = 0.0;              // world error of the motion rebuilt from these postures, model units
  std::vector<uint32_t> uniform_frames;  // the same count, evenly spaced in time
  double uniform_error = 0.0;
  // kMinError: the error of the recursive split's postures of the same count (what
  // the selection improves on); equal to `error` for kSplit.
  double split_error = 0.0;
  // kMinError: whether `error` is the least any frames of this count reach (the
  // search ran to its end), and an error below which no such frames exist (`error`
  // itself where exact). Long clips (some 700 frames and more) can reach the
  // search's budget first: then `error` is still no worse than the split's and the
  // uniform postures', and least_error_bound says how far from the least it may be.
  bool exact = true;
  double least_error_bound = 0.0;
};

struct KeyposeResult {
  std::string file;
  uint32_t animation = 0;
  std::string animation_name;
  double reference_size = 1.0;
  double shell_distance = 0.0;     // model units
  PoseDistance distance = PoseDistance::kWorld;
  KeyposeSelection selection = KeyposeSelection::kSplit;
  std::vector<double> frame_times; // every frame of the animation (union of its key times)
  std::vector<uint32_t> split_order;
  std::vector<KeyposeLevel> levels;  // coarsest first; each contains the previous
};

// Extracts the key postures of one animation. kUsage for a bad animation index or
// options; kInvalidInput for an animation without frames. kMinError: never a larger
// error than the split's or the uniform postures of the same count; exact (the least
// error of any `count` frames including the first and last). Time: a bisection of
// about 40 steps, each a search over paths of `count` frames through the pairs of
// frames (O(count n^2) steps for n frames; segment errors are cached, 8 bytes a pair
// up to 4096 frames), each segment's error checked frame by frame until it exceeds
// the step's bound: well under a second for a few hundred frames.
ANIMOPT_API Result<KeyposeResult> extractKeyposes(const gltf::Document& doc, const KeyposeOptions& options);

// The world error (model units) of animation `animation` rebuilt from the postures
// at `frames` (ascending indices into the animation's frames), measured at every
// frame: the measure reported for each level.
ANIMOPT_API double rebuildError(const gltf::Document& doc, uint32_t animation, const std::vector<uint32_t>& frames,
                                double shell_distance);

// Edits that turn each animation into its postures at `frames_per_animation[a]`
// (every animated channel keyed at those frames' times, LINEAR), for saveFile.
ANIMOPT_API std::vector<gltf::SamplerEdit> keyposeEdits(const gltf::Document& doc,
                                                        const std::vector<std::vector<uint32_t>>& frames_per_animation);

// The frame times of an animation: the sorted union of its channels' key times.
ANIMOPT_API std::vector<double> animationFrames(const gltf::Document& doc, uint32_t animation);

// "split" or "min-error".
ANIMOPT_API const char* selectionName(KeyposeSelection selection);

ANIMOPT_API std::string keyposesText(const KeyposeResult& result);
// The visual summary: per level a row of stick figures (joint world positions on the
// plane of the two principal axes of the motion, bones as lines), each above a bar
// for the time span it is shown in playback, on a shared time axis, the uniform
// samples of the finest count below; self-contained SVG, and an HTML page with it.
ANIMOPT_API std::string keyposesSvg(const gltf::Document& doc, const KeyposeResult& result);
ANIMOPT_API std::string keyposesHtml(const gltf::Document& doc, const KeyposeResult& result);
ANIMOPT_API std::string keyposesJson(const KeyposeResult& result);

}  // namespace animopt
