#include "lvbrt/scene/animation.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lvbrt {

namespace {

// The splines need keys i-1..i+2 around every segment i in [1, N-3].
void require_four(std::size_t n, const char* what) {
  if (n < 4) throw std::invalid_argument(std::string(what) + " needs at least 4 keys");
}

template <class Key>
std::vector<double> key_times(const std::vector<Key>& keys) {
  std::vector<double> times;
  times.reserve(keys.size());
  for (const Key& k : keys) times.push_back(k.time);
  return times;
}

// 2·num/den, or 1 when den is 0 (three equal times, §5.1 [rec]) so the tangent stays finite.
double time_factor(double num, double den) { return den == 0 ? 1.0 : 2.0 * num / den; }

// Time adjustments of §5.2 for the segment from key i to key i+1.
struct TimeAdjust {
  double a, b;
};
TimeAdjust time_adjust(std::span<const double> t, std::size_t i) {
  double span = t[i + 1] - t[i];
  return {time_factor(span, t[i + 1] - t[i - 1]), time_factor(span, t[i + 2] - t[i])};
}

// Weights of the incoming and outgoing chord in the tangent leaving a key (TS) and arriving at
// a key (TD), from that key's tension, continuity and bias.
struct ChordWeights {
  double in, out;
};
ChordWeights source_weights(const Tcb& c) {
  return {0.5 * (1 - c.tension) * (1 + c.continuity) * (1 + c.bias),
          0.5 * (1 - c.tension) * (1 - c.continuity) * (1 - c.bias)};
}
ChordWeights dest_weights(const Tcb& c) {
  return {0.5 * (1 - c.tension) * (1 - c.continuity) * (1 + c.bias),
          0.5 * (1 - c.tension) * (1 + c.continuity) * (1 - c.bias)};
}

Quat key_quaternion(const RotationKey& k) {
  double len = length(k.axis);
  if (!(len > 0)) {
    // A zero axis only makes sense for a zero angle (§5.3 step 1).
    if (k.angle_deg == 0) return Quat{};
    throw InputError("rotation key at time " + std::to_string(k.time) +
                     " has a zero axis and a non-zero angle");
  }
  return quat_from_axis_angle(k.axis / len, k.angle_deg * std::numbers::pi / 180.0);
}

}  // namespace

SegmentParam find_segment(std::span<const double> times, double t) {
  const std::size_t n = times.size();
  require_four(n, "a spline");
  if (t <= times[1]) return {1, 0.0};
  if (t >= times[n - 2]) return {n - 3, 1.0};
  // The first segment with t < t_{j+1}: all earlier ones end at or before t, so t_j <= t and
  // t_{j+1} > t_j; zero-length and backwards segments are skipped without dividing by 0.
  for (std::size_t j = 1; j + 2 < n; ++j)
    if (t < times[j + 1]) return {j, (t - times[j]) / (times[j + 1] - times[j])};
  return {n - 3, 1.0};  // only reached for NaN t
}

PositionSpline::PositionSpline(std::vector<PositionKey> keys)
    : keys_(std::move(keys)), times_(key_times(keys_)) {
  require_four(keys_.size(), "a position spline");
}

Vec3d PositionSpline::evaluate(double t) const {
  const auto [i, u] = find_segment(times_, t);
  const Vec3d& p0 = keys_[i - 1].value;
  const Vec3d& p1 = keys_[i].value;
  const Vec3d& p2 = keys_[i + 1].value;
  const Vec3d& p3 = keys_[i + 2].value;
  const Vec3d delta = p2 - p1;
  const TimeAdjust adj = time_adjust(times_, i);
  const ChordWeights ws = source_weights(keys_[i].tcb);
  const ChordWeights wd = dest_weights(keys_[i + 1].tcb);
  const Vec3d ts = adj.a * (ws.in * (p1 - p0) + ws.out * delta);
  const Vec3d td = adj.b * (wd.in * delta + wd.out * (p3 - p2));
  // Hermite form of §5.2 in powers of u.
  const Vec3d c2 = 3.0 * delta - 2.0 * ts - td;
  const Vec3d c3 = -2.0 * delta + ts + td;
  return p1 + u * (ts + u * (c2 + u * c3));
}

RotationSpline::RotationSpline(std::vector<RotationKey> keys)
    : keys_(std::move(keys)), times_(key_times(keys_)) {
  require_four(keys_.size(), "a rotation spline");
  quats_.reserve(keys_.size());
  for (const RotationKey& k : keys_) quats_.push_back(key_quaternion(k));
  // Align the whole list once (§5.3 step 2 [rec]) so every segment takes the short way.
  for (std::size_t k = 1; k < quats_.size(); ++k)
    if (dot(quats_[k - 1], quats_[k]) < 0) quats_[k] = -quats_[k];
}

Quat RotationSpline::evaluate(double t) const {
  const auto [i, u] = find_segment(times_, t);
  const Quat& q0 = quats_[i - 1];
  const Quat& q1 = quats_[i];
  const Quat& q2 = quats_[i + 1];
  const Quat& q3 = quats_[i + 2];
  // Relative rotations as log vectors; the inverse of a unit quaternion is its conjugate.
  const Vec3d l_prev = quat_log(conjugate(q0) * q1);
  const Vec3d l = quat_log(conjugate(q1) * q2);
  const Vec3d l_next = quat_log(conjugate(q2) * q3);
  const TimeAdjust adj = time_adjust(times_, i);
  const ChordWeights ws = source_weights(keys_[i].tcb);
  const ChordWeights wd = dest_weights(keys_[i + 1].tcb);
  const Vec3d ts = adj.a * (ws.in * l_prev + ws.out * l);
  const Vec3d td = adj.b * (wd.in * l + wd.out * l_next);
  const Quat a = q1 * quat_exp(0.5 * (ts - l));
  const Quat b = q2 * quat_exp(0.5 * (l - td));
  const Quat q = slerp(slerp(q1, q2, u), slerp(a, b, u), 2.0 * u * (1.0 - u));
  return normalize(q);  // removes rounding drift; slerp of unit quaternions is unit
}

bool evaluate_visibility(std::span<const VisibilityKey> keys, double t) {
  bool visible = true;  // visible before the first key
  for (const VisibilityKey& k : keys)
    if (k.time <= t) visible = k.visible;
  return visible;
}

Transform Animation::matrix(double t) const {
  Transform m;
  if (translation) m = Transform::translate(translation->evaluate(t));
  if (rotation) m = m * Transform::rotate(rotation->evaluate(t));
  if (scale) m = m * Transform::scale(scale->evaluate(t));
  return m;
}

}  // namespace lvbrt
