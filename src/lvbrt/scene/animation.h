#pragma once
// Keyframe animation of the AFF format (aff-format.md §3.10, §5): Kochanek–Bartels splines
// for translation and scale, a quaternion KB spline with squad for rotation, and step
// visibility. Callers (the AFF reader) validate key counts; the splines assume >= 4 keys.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lvbrt/base/error.h"
#include "lvbrt/geometry/quaternion.h"
#include "lvbrt/geometry/transform.h"
#include "lvbrt/geometry/vec.h"

namespace lvbrt {

/// Tension, continuity and bias of one key.
struct Tcb {
  double tension = 0, continuity = 0, bias = 0;
  friend bool operator==(const Tcb&, const Tcb&) = default;
};

struct PositionKey {
  double time = 0;
  Vec3d value;
  Tcb tcb;
};

struct RotationKey {
  double time = 0;
  Vec3d axis{0, 0, 1};  ///< need not be unit; normalized when the spline is built
  double angle_deg = 0;
  Tcb tcb;
};

struct VisibilityKey {
  double time = 0;
  bool visible = true;
};

/// Segment selection shared by all spline channels (§5.1). For keys t0..t_{N-1} (N >= 4),
/// returns the segment index j in [1, N-3] and the local parameter u in [0, 1].
struct SegmentParam {
  std::size_t segment = 1;
  double u = 0;
};
SegmentParam find_segment(std::span<const double> times, double t);

/// Kochanek–Bartels spline through 3-D values (translation or scale), §5.2.
class PositionSpline {
 public:
  explicit PositionSpline(std::vector<PositionKey> keys);  // keys.size() >= 4
  Vec3d evaluate(double t) const;
  const std::vector<PositionKey>& keys() const { return keys_; }

 private:
  std::vector<PositionKey> keys_;
  std::vector<double> times_;
};

/// Quaternion Kochanek–Bartels spline with squad, §5.3. Axes are normalized and the key
/// quaternions hemisphere-aligned once at construction.
class RotationSpline {
 public:
  explicit RotationSpline(std::vector<RotationKey> keys);  // keys.size() >= 4
  /// Unit quaternion at time t.
  Quat evaluate(double t) const;
  const std::vector<Quat>& key_quaternions() const { return quats_; }

 private:
  std::vector<RotationKey> keys_;
  std::vector<double> times_;
  std::vector<Quat> quats_;  // aligned: dot(q[k-1], q[k]) >= 0
};

/// Visible from -inf until the first key, then the flag of the last key with time <= t (§5.5).
bool evaluate_visibility(std::span<const VisibilityKey> keys, double t);

/// One `k name { ... }` block: any subset of the four channels.
struct Animation {
  std::string name;
  FileLoc loc;
  std::optional<PositionSpline> translation;
  std::optional<RotationSpline> rotation;
  std::optional<PositionSpline> scale;
  std::vector<VisibilityKey> visibility;

  /// T(t)·R(t)·S(t); a missing channel is the identity.
  Transform matrix(double t) const;
  bool visible(double t) const { return evaluate_visibility(visibility, t); }
};

}  // namespace lvbrt
