// make_samples: writes the animopt sample assets (see samples/README.md).
//
//   make_samples [OUTPUT_FOLDER]      (default: the current folder)
//
// Writes walker.glb (a skinned 24-joint figure with a dense 120 Hz "Walk" and a 60 Hz "Wave"
// that uses LINEAR, STEP, CUBICSPLINE and a morph-weights channel) and rigid.gltf (a 4-node rigid
// hierarchy, 30 Hz, buffers embedded as a base64 data URI). The output is deterministic: the only
// pseudo-random numbers come from std::mt19937 with a fixed seed, converted by hand (the standard
// distributions are implementation-defined). Byte layout follows glTF 2.0 section 3.6 (buffers,
// bufferViews, accessors: 4-byte alignment) and section 4.4 (GLB: chunks padded to 4 bytes, JSON
// with spaces, BIN with zeros). Units: meters, seconds, radians; quaternions stored x, y, z, w.
// Exit status: 0 on success, 1 when a file cannot be written.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kFloat = 5126;
constexpr int kTriangles = 4;

// ---------------------------------------------------------------------------------------------
// Binary buffer with its bufferViews and accessors.

class BufferBuilder {
public:
    // Appends one bufferView holding `byte_count` bytes, padded with zeros so that the next view
    // starts at a multiple of 4. `target` 0 means no target (animation data, inverse binds).
    int addView(const void* bytes, size_t byte_count, int target) {
        const size_t offset = data_.size();
        const auto* begin = static_cast<const uint8_t*>(bytes);
        data_.insert(data_.end(), begin, begin + byte_count);
        while (data_.size() % 4 != 0) data_.push_back(0);
        Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", byte_count}};
        if (target != 0) view["target"] = target;
        views_.push_back(view);
        return static_cast<int>(views_.size()) - 1;
    }

    // Float accessor of `count` elements with `components` floats each ("SCALAR", "VEC3", ...).
    // min/max, when asked for, are computed on the stored floats, so they match exactly.
    int addFloats(const std::vector<float>& values, int components, const char* type, int target,
                  bool with_bounds) {
        const size_t count = values.size() / static_cast<size_t>(components);
        const int view = addView(values.data(), values.size() * sizeof(float), target);
        Json accessor = {{"bufferView", view}, {"componentType", kFloat}, {"count", count},
                         {"type", type}};
        if (with_bounds) {
            Json lo = Json::array(), hi = Json::array();
            for (int c = 0; c < components; ++c) {
                float mn = values[static_cast<size_t>(c)], mx = mn;
                for (size_t i = 0; i < count; ++i) {
                    const float v = values[i * static_cast<size_t>(components) + static_cast<size_t>(c)];
                    mn = std::min(mn, v);
                    mx = std::max(mx, v);
                }
                lo.push_back(static_cast<double>(mn));
                hi.push_back(static_cast<double>(mx));
            }
            accessor["min"] = lo;
            accessor["max"] = hi;
        }
        return pushAccessor(accessor);
    }

    int addIndices(const std::vector<uint16_t>& indices) {
        const int view = addView(indices.data(), indices.size() * sizeof(uint16_t), kElementArrayBuffer);
        return pushAccessor({{"bufferView", view}, {"componentType", kUnsignedShort},
                             {"count", indices.size()}, {"type", "SCALAR"}});
    }

    int addJoints(const std::vector<std::array<uint8_t, 4>>& joints) {
        const int view = addView(joints.data(), joints.size() * 4, kArrayBuffer);
        return pushAccessor({{"bufferView", view}, {"componentType", kUnsignedByte},
                             {"count", joints.size()}, {"type", "VEC4"}});
    }

    const std::vector<uint8_t>& data() const { return data_; }
    const Json& views() const { return views_; }
    const Json& accessors() const { return accessors_; }

private:
    int pushAccessor(const Json& accessor) {
        accessors_.push_back(accessor);
        return static_cast<int>(accessors_.size()) - 1;
    }

    std::vector<uint8_t> data_;
    Json views_ = Json::array();
    Json accessors_ = Json::array();
};

// ---------------------------------------------------------------------------------------------
// Small math helpers (double precision; converted to float only when stored).

glm::dquat axisAngle(double angle_rad, const glm::dvec3& axis) { return glm::angleAxis(angle_rad, axis); }
glm::dquat rotX(double a) { return axisAngle(a, {1, 0, 0}); }
glm::dquat rotY(double a) { return axisAngle(a, {0, 1, 0}); }
glm::dquat rotZ(double a) { return axisAngle(a, {0, 0, 1}); }

// Yaw (Y), then pitch (X), then roll (Z), in degrees, in the joint's parent frame order Y*X*Z.
glm::dquat euler(double yaw_deg, double pitch_deg, double roll_deg) {
    return rotY(yaw_deg * kDeg) * rotX(pitch_deg * kDeg) * rotZ(roll_deg * kDeg);
}

void pushQuat(std::vector<float>& out, const glm::dquat& q) {
    const glm::dquat n = glm::normalize(q);
    out.push_back(static_cast<float>(n.x));
    out.push_back(static_cast<float>(n.y));
    out.push_back(static_cast<float>(n.z));
    out.push_back(static_cast<float>(n.w));
}

void pushVec3(std::vector<float>& out, const glm::dvec3& v) {
    out.push_back(static_cast<float>(v.x));
    out.push_back(static_cast<float>(v.y));
    out.push_back(static_cast<float>(v.z));
}

Json quatJson(const glm::dquat& q) { return Json::array({q.x, q.y, q.z, q.w}); }
Json vec3Json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Key times i / rate_hz for i = 0..count-1, computed in float as a reader would store them.
std::vector<float> keyTimes(int count, double rate_hz) {
    std::vector<float> times;
    for (int i = 0; i < count; ++i) times.push_back(static_cast<float>(i / rate_hz));
    return times;
}

// Uniform noise in [-amplitude, amplitude] from raw mt19937 output (portable, unlike
// std::uniform_real_distribution).
double noise(std::mt19937& rng, double amplitude) {
    return (static_cast<double>(rng()) / 4294967295.0 * 2.0 - 1.0) * amplitude;
}

// ---------------------------------------------------------------------------------------------
// Mesh data and builders.

struct MeshData {
    std::vector<float> positions;  // xyz per vertex
    std::vector<float> normals;    // xyz per vertex, unit length in float
    std::vector<std::array<uint8_t, 4>> joints;
    std::vector<float> weights;    // 4 per vertex, multiples of 1/256, sum exactly 1
    std::vector<uint16_t> indices;

    size_t vertexCount() const { return positions.size() / 3; }
    void addVertex(const glm::dvec3& p, const glm::dvec3& n) {
        pushVec3(positions, p);
        const glm::vec3 nf = glm::normalize(glm::vec3(n));
        normals.insert(normals.end(), {nf.x, nf.y, nf.z});
    }
    void addTriangle(size_t a, size_t b, size_t c) {
        indices.push_back(static_cast<uint16_t>(a));
        indices.push_back(static_cast<uint16_t>(b));
        indices.push_back(static_cast<uint16_t>(c));
    }
};

// Axis-aligned box with per-face normals (24 vertices, 12 triangles, counter-clockwise outward).
void addBox(MeshData& mesh, const glm::dvec3& center, const glm::dvec3& half) {
    for (int axis = 0; axis < 3; ++axis) {
        for (int sign = -1; sign <= 1; sign += 2) {
            glm::dvec3 n(0.0);
            n[axis] = sign;
            // u x v = n, so the quad (c-u-v, c+u-v, c+u+v, c-u+v) winds counter-clockwise seen from n.
            glm::dvec3 u(0.0), v(0.0);
            u[(axis + 1) % 3] = 1.0;
            v[(axis + 2) % 3] = 1.0;
            if (sign < 0) u = -u;
            const glm::dvec3 c = center + n * half;
            const glm::dvec3 hu = u * half, hv = v * half;
            const size_t base = mesh.vertexCount();
            mesh.addVertex(c - hu - hv, n);
            mesh.addVertex(c + hu - hv, n);
            mesh.addVertex(c + hu + hv, n);
            mesh.addVertex(c - hu + hv, n);
            mesh.addTriangle(base, base + 1, base + 2);
            mesh.addTriangle(base, base + 2, base + 3);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// walker.glb: skeleton.

struct Joint {
    const char* name;
    int parent;                // joint index, -1 for the root
    glm::dvec3 translation;    // rest translation in the parent frame, meters
    glm::dquat rotation;       // rest rotation
    // Mesh: an elliptic prism from bone_start to bone_end (joint frame), radii across the bone.
    glm::dvec3 bone_start;
    glm::dvec3 bone_end;
    double radius_u;
    double radius_v;
    int blend_child;           // joint whose start blends with this bone's end, -1 for none
};

enum JointIndex {
    kHips, kSpine, kSpine1, kSpine2, kNeck, kHead,
    kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand, kLeftHandIndex,
    kRightShoulder, kRightArm, kRightForeArm, kRightHand, kRightHandIndex,
    kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase,
    kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase,
    kJointCount
};

std::vector<Joint> makeSkeleton() {
    const glm::dquat id(1, 0, 0, 0);
    const glm::dvec3 o(0.0);
    std::vector<Joint> j(kJointCount);
    // Figure faces +Z, Y up; the character's left is +X. Height about 1.75 m.
    j[kHips] = {"Hips", -1, {0, 0.97, 0}, id, {0, -0.08, 0}, {0, 0.10, 0}, 0.16, 0.11, kSpine};
    j[kSpine] = {"Spine", kHips, {0, 0.10, 0}, id, o, {0, 0.12, 0}, 0.15, 0.10, kSpine1};
    j[kSpine1] = {"Spine1", kSpine, {0, 0.12, 0}, id, o, {0, 0.12, 0}, 0.16, 0.10, kSpine2};
    j[kSpine2] = {"Spine2", kSpine1, {0, 0.12, 0}, id, o, {0, 0.14, 0}, 0.17, 0.11, kNeck};
    j[kNeck] = {"Neck", kSpine2, {0, 0.14, 0}, id, o, {0, 0.09, 0}, 0.05, 0.05, kHead};
    j[kHead] = {"Head", kNeck, {0, 0.09, 0}, id, o, {0, 0.21, 0}, 0.08, 0.10, -1};
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1.0 : -1.0;  // +X is the character's left
        const int b = side == 0 ? kLeftShoulder : kRightShoulder;
        const bool left = side == 0;
        // The upper arms hang in a slight A-pose: a non-identity rest rotation about Z.
        j[b + 0] = {left ? "LeftShoulder" : "RightShoulder", kSpine2, {s * 0.03, 0.11, 0}, id, o,
                    {s * 0.14, 0, 0}, 0.045, 0.045, b + 1};
        j[b + 1] = {left ? "LeftArm" : "RightArm", b, {s * 0.14, 0, 0}, rotZ(s * 8.0 * kDeg), o,
                    {0, -0.28, 0}, 0.045, 0.045, b + 2};
        j[b + 2] = {left ? "LeftForeArm" : "RightForeArm", b + 1, {0, -0.28, 0}, id, o,
                    {0, -0.25, 0}, 0.038, 0.038, b + 3};
        j[b + 3] = {left ? "LeftHand" : "RightHand", b + 2, {0, -0.25, 0}, id, o, {0, -0.09, 0},
                    0.022, 0.045, b + 4};
        j[b + 4] = {left ? "LeftHandIndex" : "RightHandIndex", b + 3, {0, -0.09, 0}, id, o,
                    {0, -0.07, 0}, 0.018, 0.04, -1};
        const int l = side == 0 ? kLeftUpLeg : kRightUpLeg;
        j[l + 0] = {left ? "LeftUpLeg" : "RightUpLeg", kHips, {s * 0.09, -0.06, 0}, id, o,
                    {0, -0.42, 0}, 0.075, 0.075, l + 1};
        j[l + 1] = {left ? "LeftLeg" : "RightLeg", l, {0, -0.42, 0}, id, o, {0, -0.41, 0}, 0.055,
                    0.055, l + 2};
        j[l + 2] = {left ? "LeftFoot" : "RightFoot", l + 1, {0, -0.41, 0}, id, o, {0, -0.06, 0.13},
                    0.045, 0.04, l + 3};
        j[l + 3] = {left ? "LeftToeBase" : "RightToeBase", l + 2, {0, -0.06, 0.13}, id, o,
                    {0, 0, 0.07}, 0.045, 0.02, -1};
    }
    return j;
}

glm::dmat4 localMatrix(const glm::dvec3& t, const glm::dquat& r) {
    glm::dmat4 m = glm::mat4_cast(r);
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

std::vector<glm::dmat4> restWorld(const std::vector<Joint>& joints) {
    std::vector<glm::dmat4> world(joints.size());
    for (size_t i = 0; i < joints.size(); ++i) {  // parents come before children
        const glm::dmat4 local = localMatrix(joints[i].translation, joints[i].rotation);
        world[i] = joints[i].parent < 0 ? local : world[static_cast<size_t>(joints[i].parent)] * local;
    }
    return world;
}

// Rigid inverse (the rest pose has no scale), with the last row exactly (0, 0, 0, 1) as the
// validator expects of an inverse bind matrix.
glm::dmat4 rigidInverse(const glm::dmat4& m) {
    const glm::dmat3 rt = glm::transpose(glm::dmat3(m));
    glm::dmat4 inv(rt);
    inv[3] = glm::dvec4(-(rt * glm::dvec3(m[3])), 1.0);
    return inv;
}

// Skinned body: one elliptic prism per bone (6 rings of 8 vertices, smooth radial normals, two
// flat caps), in rest world space. Vertices near a joint blend toward the neighbouring bone.
MeshData makeBody(const std::vector<Joint>& joints, const std::vector<glm::dmat4>& world) {
    constexpr int kRings = 6;
    constexpr int kSides = 8;
    constexpr double kBlendZone = 0.35;  // fraction of the bone length that blends at each end
    MeshData mesh;

    // Weight of the other joint at bone parameter s, in 1/256 steps so that sums are exact.
    struct Influence { int other; int weight_256; };
    auto influence = [&](int j, double s) -> Influence {
        const Joint& joint = joints[static_cast<size_t>(j)];
        if (s < kBlendZone && joint.parent >= 0) {
            return {joint.parent, static_cast<int>(std::lround(128.0 * (1.0 - s / kBlendZone)))};
        }
        if (s > 1.0 - kBlendZone && joint.blend_child >= 0) {
            return {joint.blend_child,
                    static_cast<int>(std::lround(128.0 * (s - (1.0 - kBlendZone)) / kBlendZone))};
        }
        return {-1, 0};
    };
    auto addSkin = [&](int j, double s) {
        const Influence inf = influence(j, s);
        if (inf.other < 0 || inf.weight_256 == 0) {
            mesh.joints.push_back({static_cast<uint8_t>(j), 0, 0, 0});
            mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        } else {
            mesh.joints.push_back({static_cast<uint8_t>(j), static_cast<uint8_t>(inf.other), 0, 0});
            mesh.weights.insert(mesh.weights.end(), {static_cast<float>(256 - inf.weight_256) / 256.0f,
                                                     static_cast<float>(inf.weight_256) / 256.0f, 0.0f, 0.0f});
        }
    };

    for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
        const Joint& joint = joints[static_cast<size_t>(j)];
        const glm::dmat4& m = world[static_cast<size_t>(j)];
        const glm::dmat3 r(m);
        const glm::dvec3 axis = joint.bone_end - joint.bone_start;
        const glm::dvec3 dir = glm::normalize(axis);
        const glm::dvec3 ref = std::abs(dir.y) > 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
        // (u, v, dir) is right-handed, so increasing angle runs counter-clockwise around dir.
        const glm::dvec3 u = glm::normalize(glm::cross(dir, ref));
        const glm::dvec3 v = glm::cross(dir, u);
        auto ringPoint = [&](double s, int side) {
            const double a = 2.0 * kPi * side / kSides;
            return joint.bone_start + axis * s + u * (joint.radius_u * std::cos(a)) +
                   v * (joint.radius_v * std::sin(a));
        };
        auto toWorld = [&](const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); };

        const size_t side_base = mesh.vertexCount();
        for (int ring = 0; ring < kRings; ++ring) {
            const double s = static_cast<double>(ring) / (kRings - 1);
            for (int side = 0; side < kSides; ++side) {
                const double a = 2.0 * kPi * side / kSides;
                const glm::dvec3 n = u * (std::cos(a) / joint.radius_u) + v * (std::sin(a) / joint.radius_v);
                mesh.addVertex(toWorld(ringPoint(s, side)), r * n);
                addSkin(j, s);
            }
        }
        for (int ring = 0; ring + 1 < kRings; ++ring) {
            for (int side = 0; side < kSides; ++side) {
                const size_t a = side_base + static_cast<size_t>(ring * kSides + side);
                const size_t b = side_base + static_cast<size_t>(ring * kSides + (side + 1) % kSides);
                const size_t c = b + kSides, d = a + kSides;
                mesh.addTriangle(a, b, c);
                mesh.addTriangle(a, c, d);
            }
        }
        for (int end = 0; end < 2; ++end) {
            const double s = end;
            const glm::dvec3 n = r * (end == 0 ? -dir : dir);
            const size_t center = mesh.vertexCount();
            mesh.addVertex(toWorld(joint.bone_start + axis * s), n);
            addSkin(j, s);
            for (int side = 0; side < kSides; ++side) {
                mesh.addVertex(toWorld(ringPoint(s, side)), n);
                addSkin(j, s);
            }
            for (int side = 0; side < kSides; ++side) {
                const size_t p = center + 1 + static_cast<size_t>(side);
                const size_t q = center + 1 + static_cast<size_t>((side + 1) % kSides);
                if (end == 0) mesh.addTriangle(center, q, p);
                else mesh.addTriangle(center, p, q);
            }
        }
    }
    return mesh;
}

// Face: a 5 x 5 grid, 0.1 m square, facing +Z, with morph targets "Smile" and "Blink".
constexpr int kFaceGrid = 5;

MeshData makeFace() {
    MeshData mesh;
    for (int y = 0; y < kFaceGrid; ++y) {
        for (int x = 0; x < kFaceGrid; ++x) {
            mesh.addVertex({-0.05 + 0.025 * x, -0.05 + 0.025 * y, 0.0}, {0, 0, 1});
        }
    }
    for (int y = 0; y + 1 < kFaceGrid; ++y) {
        for (int x = 0; x + 1 < kFaceGrid; ++x) {
            const size_t a = static_cast<size_t>(y * kFaceGrid + x);
            mesh.addTriangle(a, a + 1, a + 1 + kFaceGrid);
            mesh.addTriangle(a, a + 1 + kFaceGrid, a + kFaceGrid);
        }
    }
    return mesh;
}

// Morph target displacements (POSITION only): Smile lifts the mouth corners, Blink lowers the
// top row.
std::vector<float> faceTarget(int target) {
    std::vector<float> d;
    for (int y = 0; y < kFaceGrid; ++y) {
        for (int x = 0; x < kFaceGrid; ++x) {
            double dy = 0.0;
            if (target == 0 && y == 1) dy = 0.012 * std::abs(x - 2) / 2.0;
            if (target == 1 && y == kFaceGrid - 1) dy = -0.02 * (1.0 - std::abs(x - 2) / 4.0);
            pushVec3(d, {0.0, dy, 0.0});
        }
    }
    return d;
}

// ---------------------------------------------------------------------------------------------
// walker.glb: animations.

constexpr double kWalkRateHz = 120.0;
constexpr int kWalkKeys = 361;          // 3 s
constexpr double kGaitPeriod = 1.0;     // s, one left step and one right step
constexpr double kWalkSpeed = 1.3;      // m/s along +Z
constexpr int kFlippedJoint = kLeftForeArm;  // every 7th key stored as -q
constexpr int kScaledJoint = kHead;          // constant scale channel, equal to the rest scale

// Local rotation of joint j during the walk at time t (seconds): rest * delta.
glm::dquat walkRotation(const std::vector<Joint>& joints, int j, double t) {
    const double phi = 2.0 * kPi * t / kGaitPeriod;
    const double ph_right = phi + kPi;
    auto pow4 = [](double x) { return x * x * x * x; };
    glm::dquat delta(1, 0, 0, 0);
    auto leg = [&](int base, double p) -> glm::dquat {
        switch (j - base) {
            case 0: return euler(2.0 * std::sin(p), -25.0 * std::sin(p), 0.0);  // hip flexion forward is -X
            // Swing runs from p = -pi/2 (leg back) to pi/2 (leg front): the knee bends most in
            // early swing, the ankle extends and the toes bend up at push-off (p near -pi/2).
            case 1: return euler(0.0, 5.0 + 55.0 * pow4(0.5 + 0.5 * std::cos(p + 0.4)), 0.0);  // knee bends back
            case 2: return euler(0.0, 15.0 * pow4(0.5 + 0.5 * std::cos(p + 1.4)) - 4.0, 0.0);
            default: return euler(0.0, -25.0 * pow4(0.5 + 0.5 * std::cos(p + 1.7)), 0.0);
        }
    };
    auto arm = [&](int base, double p, double s) -> glm::dquat {
        switch (j - base) {
            case 0: return euler(2.0 * std::sin(p), 0.0, s * 1.5 * std::cos(2.0 * p));  // shoulder shrug
            case 1: return euler(0.0, 20.0 * std::sin(p), s * 2.0);  // arm swings against the same-side leg
            case 2: return euler(0.0, -15.0 - 12.0 * (0.5 - 0.5 * std::sin(p - 0.3)), 0.0);  // elbow
            case 3: return euler(0.0, -5.0 + 5.0 * std::sin(p), 0.0);
            default: return euler(0.0, -10.0 - 5.0 * std::sin(p), 0.0);
        }
    };
    switch (j) {
        case kHips: delta = euler(6.0 * std::sin(phi), 2.0 + 1.0 * std::cos(2.0 * phi), 4.0 * std::sin(phi)); break;
        case kSpine: delta = euler(-2.5 * std::sin(phi), 2.0 + 0.5 * std::cos(2.0 * phi), 0.0); break;
        case kSpine1: delta = euler(-2.5 * std::sin(phi), 0.0, -1.0 * std::sin(phi)); break;
        case kSpine2: delta = euler(-3.0 * std::sin(phi), 0.0, -1.5 * std::sin(phi)); break;
        case kNeck: delta = euler(1.5 * std::sin(phi), -1.0 - 1.0 * std::cos(2.0 * phi), 0.0); break;
        case kHead: delta = euler(1.0 * std::sin(phi), 2.0 * std::sin(2.0 * phi + 0.5), 0.0); break;
        default:
            if (j >= kLeftUpLeg && j <= kLeftToeBase) delta = leg(kLeftUpLeg, phi);
            else if (j >= kRightUpLeg) delta = leg(kRightUpLeg, ph_right);
            else if (j >= kLeftShoulder && j <= kLeftHandIndex) delta = arm(kLeftShoulder, phi, 1.0);
            else delta = arm(kRightShoulder, ph_right, -1.0);
    }
    return joints[static_cast<size_t>(j)].rotation * delta;
}

glm::dvec3 walkHipsTranslation(double t) {
    const double phi = 2.0 * kPi * t / kGaitPeriod;
    return {0.02 * std::sin(phi), 0.97 + 0.02 * std::cos(2.0 * phi), kWalkSpeed * t};
}

constexpr double kWaveRateHz = 60.0;
constexpr int kWaveKeys = 121;  // 2 s

double waveRaise(double t) { return smoothstep(0.0, 0.5, t) * (1.0 - smoothstep(1.6, 2.0, t)); }

glm::dquat waveArm(const std::vector<Joint>& joints, double t) {
    const double raise = waveRaise(t);
    return joints[kRightArm].rotation *
           euler(0.0, -10.0 * raise, -130.0 * raise + 5.0 * raise * std::sin(2.0 * kPi * t));
}

glm::dquat waveForeArm(double t) {
    const double raise = waveRaise(t);
    return euler(0.0, -15.0 * raise, 25.0 * raise * std::sin(4.0 * kPi * t));
}

// STEP: the wrist flips between +-15 degrees every 0.25 s while the arm is up, else rest.
glm::dquat waveHand(double t) {
    if (t < 0.5 || t >= 1.6) return glm::dquat(1, 0, 0, 0);
    const int half_beat = static_cast<int>(std::floor(t * 4.0));
    return rotZ((half_beat % 2 == 0 ? 15.0 : -15.0) * kDeg);
}

std::array<double, 2> waveWeights(double t) {
    const double smile = 0.5 - 0.5 * std::cos(kPi * t);
    const double blink = std::max(0.0, 1.0 - std::abs(t - 1.2) / 0.1);
    return {smile, blink};
}

// ---------------------------------------------------------------------------------------------
// Writing.

Json makeAsset() {
    return {{"version", "2.0"}, {"generator", "animopt make_samples"},
            {"copyright", "CC0 1.0: generated by animopt samples/make_samples.cpp"}};
}

void finishDocument(Json& doc, const BufferBuilder& buffer, const std::string& uri) {
    Json b = {{"byteLength", buffer.data().size()}};
    if (!uri.empty()) b["uri"] = uri;
    doc["buffers"] = Json::array({b});
    doc["bufferViews"] = buffer.views();
    doc["accessors"] = buffer.accessors();
}

bool writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
        std::fprintf(stderr, "make_samples: cannot write %s\n", path.c_str());
        return false;
    }
    return true;
}

void appendU32(std::vector<uint8_t>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// GLB container (glTF 2.0 section 4.4): header, JSON chunk padded with spaces, BIN chunk padded
// with zeros.
std::vector<uint8_t> makeGlb(const Json& doc, const std::vector<uint8_t>& bin) {
    std::string json = doc.dump();
    while (json.size() % 4 != 0) json.push_back(' ');
    std::vector<uint8_t> padded_bin = bin;
    while (padded_bin.size() % 4 != 0) padded_bin.push_back(0);
    std::vector<uint8_t> out;
    appendU32(out, 0x46546C67u);  // "glTF"
    appendU32(out, 2);
    appendU32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + padded_bin.size()));
    appendU32(out, static_cast<uint32_t>(json.size()));
    appendU32(out, 0x4E4F534Au);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    appendU32(out, static_cast<uint32_t>(padded_bin.size()));
    appendU32(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), padded_bin.begin(), padded_bin.end());
    return out;
}

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
        for (int k = 3; k >= 0; --k) out.push_back(kAlphabet[(v >> (6 * k)) & 63]);
    }
    if (i < bytes.size()) {
        const bool two = i + 1 < bytes.size();
        const uint32_t v = (uint32_t{bytes[i]} << 16) | (two ? uint32_t{bytes[i + 1]} << 8 : 0u);
        out.push_back(kAlphabet[(v >> 18) & 63]);
        out.push_back(kAlphabet[(v >> 12) & 63]);
        out.push_back(two ? kAlphabet[(v >> 6) & 63] : '=');
        out.push_back('=');
    }
    return out;
}

Json primitiveAttributes(BufferBuilder& buffer, const MeshData& mesh) {
    Json attributes = {{"POSITION", buffer.addFloats(mesh.positions, 3, "VEC3", kArrayBuffer, true)},
                       {"NORMAL", buffer.addFloats(mesh.normals, 3, "VEC3", kArrayBuffer, false)}};
    if (!mesh.joints.empty()) {
        attributes["JOINTS_0"] = buffer.addJoints(mesh.joints);
        attributes["WEIGHTS_0"] = buffer.addFloats(mesh.weights, 4, "VEC4", kArrayBuffer, false);
    }
    return attributes;
}

struct Stats {
    size_t vertices = 0;
    size_t triangles = 0;
    size_t channels = 0;
    size_t keys = 0;  // sum over samplers of input counts
};

// Appends a sampler and its channel; returns the sampler's key count for the statistics.
void addChannel(Json& animation, int input, int output, const char* interpolation, int node,
                const char* path) {
    Json& samplers = animation["samplers"];
    samplers.push_back({{"input", input}, {"interpolation", interpolation}, {"output", output}});
    animation["channels"].push_back(
        {{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
}

bool writeWalker(const std::string& folder, Stats& walk_stats, Stats& wave_stats, size_t& out_bytes) {
    const std::vector<Joint> joints = makeSkeleton();
    const std::vector<glm::dmat4> world = restWorld(joints);
    BufferBuilder buffer;
    Json doc;
    doc["asset"] = makeAsset();
    doc["scene"] = 0;

    // Nodes: joints first (node index == joint index), then the skinned body, then the face.
    const int body_node = kJointCount;
    const int face_node = kJointCount + 1;
    Json nodes = Json::array();
    for (int j = 0; j < kJointCount; ++j) {
        const Joint& joint = joints[static_cast<size_t>(j)];
        Json node = {{"name", joint.name}};
        Json children = Json::array();
        for (int c = 0; c < kJointCount; ++c) {
            if (joints[static_cast<size_t>(c)].parent == j) children.push_back(c);
        }
        if (j == kHead) children.push_back(face_node);
        if (!children.empty()) node["children"] = children;
        if (joint.rotation != glm::dquat(1, 0, 0, 0)) node["rotation"] = quatJson(joint.rotation);
        node["translation"] = vec3Json(joint.translation);
        nodes.push_back(node);
    }
    nodes.push_back({{"name", "Body"}, {"mesh", 0}, {"skin", 0}});
    nodes.push_back({{"name", "Face"}, {"mesh", 1}, {"translation", vec3Json({0.0, 0.11, 0.105})}});
    doc["scenes"] = Json::array({{{"name", "Walker"}, {"nodes", Json::array({kHips, body_node})}}});
    doc["nodes"] = nodes;

    doc["materials"] = Json::array(
        {{{"name", "Skin"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.8, 0.6, 0.45, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}},
          {"extras", {{"animopt", {{"purpose", "extras must survive optimization"}, {"id", 7}}}}}},
         {{"name", "Face"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.95, 0.8, 0.7, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.9}}}}});

    const MeshData body = makeBody(joints, world);
    Json body_primitive = {{"attributes", primitiveAttributes(buffer, body)},
                           {"indices", buffer.addIndices(body.indices)},
                           {"material", 0},
                           {"mode", kTriangles}};
    const MeshData face = makeFace();
    Json face_primitive = {{"attributes", primitiveAttributes(buffer, face)},
                           {"indices", buffer.addIndices(face.indices)},
                           {"material", 1},
                           {"mode", kTriangles}};
    Json targets = Json::array();
    for (int t = 0; t < 2; ++t) {
        targets.push_back({{"POSITION", buffer.addFloats(faceTarget(t), 3, "VEC3", kArrayBuffer, true)}});
    }
    face_primitive["targets"] = targets;
    doc["meshes"] = Json::array(
        {{{"name", "Body"}, {"primitives", Json::array({body_primitive})}},
         {{"name", "Face"},
          {"primitives", Json::array({face_primitive})},
          {"weights", {0.0, 0.0}},
          {"extras", {{"targetNames", {"Smile", "Blink"}}}}}});
    walk_stats.vertices = body.vertexCount() + face.vertexCount();
    walk_stats.triangles = (body.indices.size() + face.indices.size()) / 3;

    std::vector<float> ibm;
    for (const glm::dmat4& m : world) {
        const glm::dmat4 inv = rigidInverse(m);
        for (int c = 0; c < 4; ++c) {
            for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(inv[c][r]));  // column-major
        }
    }
    Json skin_joints = Json::array();
    for (int j = 0; j < kJointCount; ++j) skin_joints.push_back(j);
    doc["skins"] = Json::array({{{"name", "WalkerSkeleton"},
                                 {"inverseBindMatrices", buffer.addFloats(ibm, 16, "MAT4", 0, false)},
                                 {"skeleton", kHips},
                                 {"joints", skin_joints}}});

    // Walk: one shared 361-key input; every joint rotation, the hips translation, a constant
    // head scale. Tiny noise on three channels; double-cover flips on one joint.
    std::mt19937 rng(20240601u);
    Json walk = {{"name", "Walk"}, {"channels", Json::array()}, {"samplers", Json::array()}};
    const std::vector<float> walk_times = keyTimes(kWalkKeys, kWalkRateHz);
    const int walk_input = buffer.addFloats(walk_times, 1, "SCALAR", 0, true);
    for (int j = 0; j < kJointCount; ++j) {
        const bool noisy = j == kSpine1 || j == kRightHand;
        std::vector<float> values;
        for (int i = 0; i < kWalkKeys; ++i) {
            glm::dquat q = walkRotation(joints, j, i / kWalkRateHz);
            if (noisy) q = glm::normalize(q + glm::dquat(noise(rng, 1e-6), noise(rng, 1e-6),
                                                          noise(rng, 1e-6), noise(rng, 1e-6)));
            if (j == kFlippedJoint && i % 7 == 0) q = -q;
            pushQuat(values, q);
        }
        addChannel(walk, walk_input, buffer.addFloats(values, 4, "VEC4", 0, false), "LINEAR", j, "rotation");
    }
    {
        std::vector<float> values;
        for (int i = 0; i < kWalkKeys; ++i) {
            glm::dvec3 p = walkHipsTranslation(i / kWalkRateHz);
            p.x += noise(rng, 1e-6);
            pushVec3(values, p);
        }
        addChannel(walk, walk_input, buffer.addFloats(values, 3, "VEC3", 0, false), "LINEAR", kHips,
                   "translation");
    }
    {
        std::vector<float> values;
        for (int i = 0; i < kWalkKeys; ++i) pushVec3(values, {1.0, 1.0, 1.0});
        addChannel(walk, walk_input, buffer.addFloats(values, 3, "VEC3", 0, false), "LINEAR",
                   kScaledJoint, "scale");
    }
    walk_stats.channels = walk["channels"].size();
    walk_stats.keys = walk_stats.channels * kWalkKeys;

    // Wave: the right arm (LINEAR), forearm (CUBICSPLINE), hand (STEP), and the face's weights.
    Json wave = {{"name", "Wave"}, {"channels", Json::array()}, {"samplers", Json::array()}};
    const std::vector<float> wave_times = keyTimes(kWaveKeys, kWaveRateHz);
    const int wave_input = buffer.addFloats(wave_times, 1, "SCALAR", 0, true);
    {
        std::vector<float> values;
        for (int i = 0; i < kWaveKeys; ++i) pushQuat(values, waveArm(joints, i / kWaveRateHz));
        addChannel(wave, wave_input, buffer.addFloats(values, 4, "VEC4", 0, false), "LINEAR", kRightArm,
                   "rotation");
    }
    {
        // Cubic Hermite tangents are time derivatives (per second) of the unnormalized quaternion,
        // here by central difference of the smooth function; the player scales them by the key
        // interval (glTF 2.0 Appendix C).
        constexpr double h = 1e-5;
        std::vector<float> values;
        for (int i = 0; i < kWaveKeys; ++i) {
            const double t = i / kWaveRateHz;
            const glm::dquat q = glm::normalize(waveForeArm(t));
            const glm::dquat d = (glm::normalize(waveForeArm(t + h)) - glm::normalize(waveForeArm(t - h))) *
                                 (1.0 / (2.0 * h));
            for (const glm::dquat* part : {&d, &q, &d}) {
                const glm::dquat& p = *part;
                values.insert(values.end(), {static_cast<float>(p.x), static_cast<float>(p.y),
                                             static_cast<float>(p.z), static_cast<float>(p.w)});
            }
        }
        addChannel(wave, wave_input, buffer.addFloats(values, 4, "VEC4", 0, false), "CUBICSPLINE",
                   kRightForeArm, "rotation");
    }
    {
        std::vector<float> values;
        for (int i = 0; i < kWaveKeys; ++i) pushQuat(values, waveHand(i / kWaveRateHz));
        addChannel(wave, wave_input, buffer.addFloats(values, 4, "VEC4", 0, false), "STEP", kRightHand,
                   "rotation");
    }
    {
        std::vector<float> values;
        for (int i = 0; i < kWaveKeys; ++i) {
            for (double w : waveWeights(i / kWaveRateHz)) values.push_back(static_cast<float>(w));
        }
        addChannel(wave, wave_input, buffer.addFloats(values, 1, "SCALAR", 0, false), "LINEAR", face_node,
                   "weights");
    }
    wave_stats.channels = wave["channels"].size();
    wave_stats.keys = wave_stats.channels * kWaveKeys;
    doc["animations"] = Json::array({walk, wave});

    finishDocument(doc, buffer, "");
    const std::vector<uint8_t> glb = makeGlb(doc, buffer.data());
    out_bytes = glb.size();
    return writeFile(folder + "/walker.glb", glb);
}

// rigid.gltf: Turntable > Arm > Forearm > Gripper, one box mesh each, one 30 Hz animation.
constexpr double kRigidRateHz = 30.0;
constexpr int kRigidKeys = 61;  // 2 s

bool writeRigid(const std::string& folder, Stats& stats, size_t& out_bytes) {
    BufferBuilder buffer;
    Json doc;
    doc["asset"] = makeAsset();
    doc["scene"] = 0;
    doc["scenes"] = Json::array({{{"name", "Rigid"}, {"nodes", {0}}}});
    const glm::dquat arm_rest = rotZ(10.0 * kDeg);
    doc["nodes"] = Json::array(
        {{{"name", "Turntable"}, {"mesh", 0}, {"children", {1}}},
         {{"name", "Arm"}, {"mesh", 1}, {"children", {2}}, {"rotation", quatJson(arm_rest)},
          {"translation", {0.0, 0.1, 0.0}}},
         {{"name", "Forearm"}, {"mesh", 2}, {"children", {3}}, {"translation", {0.0, 0.5, 0.0}}},
         {{"name", "Gripper"}, {"mesh", 3}, {"translation", {0.0, 0.4, 0.0}}}});
    doc["materials"] = Json::array(
        {{{"name", "Metal"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.6, 0.62, 0.65, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.4}}},
          {"extras", {{"animopt", {{"purpose", "extras must survive optimization"}}}}}}});

    struct BoxSpec { const char* name; glm::dvec3 center; glm::dvec3 half; };
    const BoxSpec boxes[] = {{"TurntableBox", {0, 0.05, 0}, {0.3, 0.05, 0.3}},
                             {"ArmBox", {0, 0.25, 0}, {0.05, 0.25, 0.05}},
                             {"ForearmBox", {0, 0.2, 0}, {0.04, 0.2, 0.04}},
                             {"GripperBox", {0, 0.05, 0}, {0.08, 0.05, 0.03}}};
    Json meshes = Json::array();
    for (const BoxSpec& box : boxes) {
        MeshData mesh;
        addBox(mesh, box.center, box.half);
        Json primitive = {{"attributes", primitiveAttributes(buffer, mesh)},
                          {"indices", buffer.addIndices(mesh.indices)},
                          {"material", 0},
                          {"mode", kTriangles}};
        meshes.push_back({{"name", box.name}, {"primitives", Json::array({primitive})}});
        stats.vertices += mesh.vertexCount();
        stats.triangles += mesh.indices.size() / 3;
    }
    doc["meshes"] = meshes;

    Json anim = {{"name", "Operate"}, {"channels", Json::array()}, {"samplers", Json::array()}};
    const int input = buffer.addFloats(keyTimes(kRigidKeys, kRigidRateHz), 1, "SCALAR", 0, true);
    std::vector<float> spin, lift, slide, squeeze;
    for (int i = 0; i < kRigidKeys; ++i) {
        const double t = i / kRigidRateHz;
        // A full turn in 2 s: the last key is -identity, the same rotation as the first.
        pushQuat(spin, rotY(kPi * t));
        pushQuat(lift, arm_rest * rotZ(30.0 * kDeg * std::sin(kPi * t)));
        pushVec3(slide, {0.0, 0.5 + 0.1 * std::sin(kPi * t), 0.0});
        const double s = 1.0 + 0.3 * std::sin(2.0 * kPi * t);
        pushVec3(squeeze, {s, 1.0, s});
    }
    addChannel(anim, input, buffer.addFloats(spin, 4, "VEC4", 0, false), "LINEAR", 0, "rotation");
    addChannel(anim, input, buffer.addFloats(lift, 4, "VEC4", 0, false), "LINEAR", 1, "rotation");
    addChannel(anim, input, buffer.addFloats(slide, 3, "VEC3", 0, false), "LINEAR", 2, "translation");
    addChannel(anim, input, buffer.addFloats(squeeze, 3, "VEC3", 0, false), "LINEAR", 3, "scale");
    stats.channels = anim["channels"].size();
    stats.keys = stats.channels * kRigidKeys;
    doc["animations"] = Json::array({anim});

    finishDocument(doc, buffer, "data:application/octet-stream;base64," + base64(buffer.data()));
    std::string text = doc.dump(1);
    text.push_back('\n');
    out_bytes = text.size();
    return writeFile(folder + "/rigid.gltf", std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace

int main(int argc, char** argv) {
    const std::string folder = argc > 1 ? argv[1] : ".";
    Stats walk, wave, rigid;
    size_t walker_bytes = 0, rigid_bytes = 0;
    if (!writeWalker(folder, walk, wave, walker_bytes)) return 1;
    if (!writeRigid(folder, rigid, rigid_bytes)) return 1;
    std::printf("%s/walker.glb: %zu bytes, %d joints, %zu vertices, %zu triangles\n", folder.c_str(),
                walker_bytes, kJointCount, walk.vertices, walk.triangles);
    std::printf("  Walk: %zu channels x %d keys (%zu keys), 120 Hz, 3 s\n", walk.channels, kWalkKeys, walk.keys);
    std::printf("  Wave: %zu channels x %d keys (%zu keys), 60 Hz, 2 s\n", wave.channels, kWaveKeys, wave.keys);
    std::printf("%s/rigid.gltf: %zu bytes, 4 nodes, %zu vertices, %zu triangles\n", folder.c_str(),
                rigid_bytes, rigid.vertices, rigid.triangles);
    std::printf("  Operate: %zu channels x %d keys (%zu keys), 30 Hz, 2 s\n", rigid.channels, kRigidKeys,
                rigid.keys);
    return 0;
}
