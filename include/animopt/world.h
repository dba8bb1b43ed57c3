// World-space error of animations: forward kinematics over a node hierarchy.
//
// The measure behind `optimize --max-error` and `animopt compare`: for every sample
// time, the world position of every node an animation moves, and of its shell
// points, in the first and the second version of the animation. A node's shell
// points are fixed points of its local space (virtual vertices) at the shell
// distance along its local X, Y and Z axes in the rest pose: they move with the
// node's scale as its mesh does (shellOffsets). Units: model units and seconds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/curve.h"
#include "animopt/export.h"

namespace animopt {

// A node hierarchy with its rest pose. Nodes are listed parents first is NOT
// required; `order` gives such an order.
struct Skeleton {
  std::vector<int> parent;               // per node; -1 for a root
  std::vector<int> order;                // every node once, parents before children
  std::vector<float> rest_translation;   // 3 per node
  std::vector<float> rest_rotation;      // 4 per node, x y z w
  std::vector<float> rest_scale;         // 3 per node
  std::vector<double> rest_matrix;       // 16 per node (column-major): used where has_matrix
  std::vector<uint8_t> has_matrix;       // per node
  // Per node: the largest vertex displacement of each morph target (model units,
  // in the node's local space); empty for nodes without morph targets.
  std::vector<std::vector<double>> morph_displacement;

  size_t nodeCount() const { return parent.size(); }
};

// Some keys of a curve, read in place: keys `kept` (ascending indices into the
// curve) played with `interpolation` (LINEAR or STEP), each key's `dimension` values
// written by values(context, key, out) (null: the curve's own key values). Measured
// as the curve selectKeys(curve, kept, interpolation) with those values would be,
// without making it (a reduction of a long take is as large as its keys).
struct KeyView {
  const std::vector<uint32_t>* kept = nullptr;  // null: no view, the curve itself
  Interpolation interpolation = Interpolation::kLinear;
  void (*values)(const void* context, size_t key, float* out) = nullptr;
  const void* context = nullptr;
};

// One animated property of one node.
struct ChannelRef {
  int node = -1;
  Path path = Path::kTranslation;
  const Curve* curve = nullptr;  // not owned
  KeyView view;                  // where kept is set: those keys of *curve
};

struct WorldErrorOptions {
  double shell_distance = 0.0;  // model units (world space), >= 0; 0: joint positions only
  int subsamples = 3;           // evaluated points strictly between consecutive sample keys
  int threads = 1;              // 0: one per core; the result is the same for every count
  bool by_time = false;         // also fill WorldError's per-time arrays
  // Per node of the first skeleton, or null (all): only these nodes' points are
  // measured (and only they and their ancestors posed). node_max_error of the others is
  // 0 and max, rms, p99 and worst cover the measured points only; each measured node's
  // node_max_error is the one without it, bit for bit. sample_count and point_count
  // stay those of the whole measure.
  const std::vector<uint8_t>* only_nodes = nullptr;
};

// Where the error is measured: a node's origin (axis -1) or its shell point along
// local axis 0, 1 or 2 (X, Y, Z), or its morph weights (axis 3).
struct ErrorSite {
  int node = -1;
  int axis = -1;
  double time = 0.0;
  double error = 0.0;  // model units
};

struct WorldError {
  double max_error = 0.0;   // model units
  double rms_error = 0.0;   // over every measured point and time
  double p99_error = 0.0;   // 99th percentile over every measured point and time (above 262,144
                            // values: over every k-th, by time then point, for bounded memory)
  ErrorSite worst;
  std::vector<double> node_max_error;  // per node of the first skeleton: largest error of its points
  size_t sample_count = 0;             // times
  size_t point_count = 0;              // points per time
  double cpu_seconds = 0.0;            // the measure's processor time, summed over its threads
  bool partial = false;                // measured on WorldErrorOptions::only_nodes (see there)
  // With options.by_time: every sample time, the largest error there and the node
  // it is at (-1: none measured).
  std::vector<double> times;
  std::vector<float> time_max_error;
  std::vector<int> time_worst_node;
};

// Compares animation `a` on skeleton `sa` with animation `b` on skeleton `sb`.
// node_map[n] is the node of `sb` that matches node n of `sa` (-1: none; such a
// node is measured against its position in `a` itself, i.e. not at all).
// The points measured: every node of `sa` that `a` moves, with its descendants.
// Sample times: every key time of every channel of `a` and `b`, plus
// options.subsamples points between consecutive ones. A node whose channel a
// version lacks stays at its rest value there. Lossless for identical inputs (0).
// Each point's error is the larger of two distances: with every rotation normalized
// (a player that normalizes), and with each quaternion as the file stores it (a
// player that does not: three.js, glm::mat4_cast; a rotation of squared length l2
// becomes I + l2 (R - I), so normalized SHORT and BYTE keys, |q|^2 - 1 up to about
// 6e-5 and 1.6e-2, scale each node a little around its axis). As stored: keys as
// they are, three.js's Quaternion.slerpFlat between LINEAR keys, CUBICSPLINE values
// normalized from the first key to before the last (three.js's interpolants).
ANIMOPT_API WorldError measureWorldError(const Skeleton& sa, const std::vector<ChannelRef>& a, const Skeleton& sb,
                                         const std::vector<ChannelRef>& b, const std::vector<int>& node_map,
                                         const WorldErrorOptions& options);

// The first version's side of measureWorldError made once, for measuring one
// animation against many versions of it (the planner's verifications): its key
// times, sample times, measured nodes, shell offsets and the world position of
// every measured point at every sample time. Made by makeWorldReference; `usable`
// is false where it would take more than its byte limit, or the animation has
// weights channels (measured without it then).
struct WorldReference {
  bool usable = false;
  int subsamples = 0;           // the options it was made with
  double shell_distance = 0.0;
  std::vector<double> keys;     // the first version's key times, ascending, unique
  std::vector<double> times;    // the sample times
  std::vector<size_t> measured; // the measured nodes
  std::vector<double> offsets;  // shellOffsets, 3 a node
  std::vector<double> points;   // per sample time, per measured node, per point (origin, then X, Y, Z): 3
                                // doubles with rotations normalized, 3 as stored (see measureWorldError)
};

// The reference of animation `a` on `sa` (node_map and options as measureWorldError
// will get them), holding at most max_bytes of points (else not usable).
ANIMOPT_API WorldReference makeWorldReference(const Skeleton& sa, const std::vector<ChannelRef>& a,
                                              const std::vector<int>& node_map, const WorldErrorOptions& options,
                                              size_t max_bytes);

// measureWorldError, with the first version's side read from `reference` (made by
// makeWorldReference from the same sa, a and node_map) where it is usable, matches
// options, and every key time of `b` is a key time of `a` (the sample times are
// then the same); else measured as without it. The same result either way, bit for
// bit.
ANIMOPT_API WorldError measureWorldError(const Skeleton& sa, const std::vector<ChannelRef>& a, const Skeleton& sb,
                                         const std::vector<ChannelRef>& b, const std::vector<int>& node_map,
                                         const WorldErrorOptions& options, const WorldReference* reference);

// Forward kinematics building blocks. A pose is 10 doubles a node: translation (3),
// rotation x y z w (4), scale (3), local to the parent.
ANIMOPT_API std::vector<double> restPose(const Skeleton& skeleton);
// World matrices (16 doubles a node, column-major) of `pose`; nodes with a rest
// matrix and animated == nullptr or animated[i] == 0 use that matrix.
ANIMOPT_API void poseToWorld(const Skeleton& skeleton, const double* pose, const uint8_t* animated, double* world);
// Point `axis` of a node with world matrix m: its origin (-1), or its shell point
// along local X, Y or Z (0, 1, 2): the local point `offset` (units of that local
// axis, from shellOffsets) along the axis, through m. It moves as a vertex of the
// node's mesh would: with the node's rotation and translation, and its scale and its
// ancestors' scale.
ANIMOPT_API void worldPoint(const double* m, int axis, double offset, double* out);

// Per node, 3 local offsets (X, Y, Z; in units of the node's local axes) that put
// its shell points at `shell_distance` (model units) from its origin in the rest
// pose: shell_distance / |axis of the rest world matrix|. A pose that scales the
// node (or an ancestor) by k moves them to k times that distance, as it moves the
// node's vertices. Where the rest axis has length 0 (a rest scale of 0 on the node:
// a pop-in), the length with the node's own scale 1 is used instead, and where that
// is 0 too (an ancestor scaled to 0), 1 (the offset is the distance in the node's
// units). Nodes with no scale and no matrix on them or above: exactly shell_distance.
ANIMOPT_API std::vector<double> shellOffsets(const Skeleton& skeleton, double shell_distance);

// Rest-pose lever arms: per node, the largest distance from its world origin to
// the world origin of itself or any descendant, plus `shell_distance` (model units).
ANIMOPT_API std::vector<double> restLeverArms(const Skeleton& skeleton, double shell_distance);

// Per node, the largest column norm of its parent's rest world matrix (1 for roots):
// how much a local translation error of the node is magnified in world space.
ANIMOPT_API std::vector<double> parentWorldScales(const Skeleton& skeleton);

}  // namespace animopt
