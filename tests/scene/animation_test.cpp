// Keyframe animation (aff-format.md §3.10, §5): segment selection, Kochanek–Bartels position
// splines, the quaternion spline with squad, visibility and the T·R·S matrix.

#include "lvbrt/scene/animation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace lvbrt {
namespace {

constexpr double kPi = std::numbers::pi;

// Builds a 1-D (x only) position key list; y and z are kept at fixed offsets so all three
// components are exercised.
std::vector<PositionKey> keys_x(const std::vector<double>& times, const std::vector<double>& xs,
                                const std::vector<Tcb>& tcbs = {}) {
  std::vector<PositionKey> keys;
  for (std::size_t k = 0; k < times.size(); ++k)
    keys.push_back({times[k], {xs[k], 2 * xs[k] - 1, -xs[k]}, tcbs.empty() ? Tcb{} : tcbs[k]});
  return keys;
}

std::vector<RotationKey> rot_keys(const std::vector<double>& times, const std::vector<Vec3d>& axes,
                                  const std::vector<double>& angles,
                                  const std::vector<Tcb>& tcbs = {}) {
  std::vector<RotationKey> keys;
  for (std::size_t k = 0; k < times.size(); ++k)
    keys.push_back({times[k], axes[k], angles[k], tcbs.empty() ? Tcb{} : tcbs[k]});
  return keys;
}

// Straight transcription of the §5.2 formulas for one scalar channel and an explicit segment.
double kb_reference(const std::vector<double>& t, const std::vector<double>& p,
                    const std::vector<Tcb>& c, std::size_t i, double u) {
  auto factor = [](double num, double den) { return den == 0 ? 1.0 : 2 * num / den; };
  double a = factor(t[i + 1] - t[i], t[i + 1] - t[i - 1]);
  double b = factor(t[i + 1] - t[i], t[i + 2] - t[i]);
  double d = p[i + 1] - p[i];
  const Tcb& s = c[i];
  const Tcb& e = c[i + 1];
  double ts = a * (0.5 * (1 - s.tension) * (1 + s.continuity) * (1 + s.bias) * (p[i] - p[i - 1]) +
                   0.5 * (1 - s.tension) * (1 - s.continuity) * (1 - s.bias) * d);
  double td =
      b * (0.5 * (1 - e.tension) * (1 - e.continuity) * (1 + e.bias) * d +
           0.5 * (1 - e.tension) * (1 + e.continuity) * (1 - e.bias) * (p[i + 2] - p[i + 1]));
  return p[i] + ts * u + (3 * d - 2 * ts - td) * u * u + (-2 * d + ts + td) * u * u * u;
}

void expect_x_channel(const Vec3d& v, double x, double tol) {
  EXPECT_NEAR(v.x, x, tol);
  EXPECT_NEAR(v.y, 2 * x - 1, tol);
  EXPECT_NEAR(v.z, -x, tol);
}

// Angle of the rotation taking p to q (sign-independent).
double rotation_angle_between(const Quat& p, const Quat& q) {
  return 2 * std::acos(std::min(1.0, std::abs(dot(p, q))));
}

void expect_same_rotation(const Quat& p, const Quat& q, double tol) {
  double s = dot(p, q) < 0 ? -1.0 : 1.0;
  EXPECT_NEAR(p.w, s * q.w, tol);
  EXPECT_NEAR(p.x, s * q.x, tol);
  EXPECT_NEAR(p.y, s * q.y, tol);
  EXPECT_NEAR(p.z, s * q.z, tol);
}

// Uneven times with non-zero TCB, shared by the Kochanek–Bartels tests.
const std::vector<double> kTimes{0, 1, 3, 4, 7};
const std::vector<double> kXs{0, 2, 1, 5, 3};
const std::vector<Tcb> kTcbs{
    {0, 0, 0}, {0.3, -0.2, 0.5}, {-0.4, 1.5, -0.3}, {0.2, 0.1, -0.6}, {0, 0, 0}};

// --- §5.1 segment selection --------------------------------------------------------------

TEST(SegmentSelection, InteriorUsesFirstSegmentEndingAfterT) {
  std::vector<double> t{0, 1, 3, 4, 7};
  auto s = find_segment(t, 2.0);
  EXPECT_EQ(s.segment, 1u);
  EXPECT_DOUBLE_EQ(s.u, 0.5);
  s = find_segment(t, 3.0);  // a key time starts the next segment at u = 0
  EXPECT_EQ(s.segment, 2u);
  EXPECT_EQ(s.u, 0.0);
  s = find_segment(t, 3.25);
  EXPECT_EQ(s.segment, 2u);
  EXPECT_DOUBLE_EQ(s.u, 0.25);
}

TEST(SegmentSelection, ClampsOutsideInnerKeys) {
  std::vector<double> t{0, 1, 3, 4, 7};
  for (double x : {-5.0, 0.0, 0.5, 1.0}) {
    auto s = find_segment(t, x);
    EXPECT_EQ(s.segment, 1u) << x;
    EXPECT_EQ(s.u, 0.0) << x;
  }
  for (double x : {4.0, 5.0, 100.0}) {
    auto s = find_segment(t, x);
    EXPECT_EQ(s.segment, 2u) << x;
    EXPECT_EQ(s.u, 1.0) << x;
  }
}

TEST(SegmentSelection, RepeatedTimesAreNeverSelected) {
  // BART robots duplicate the first and last keys; here an inner time repeats as well.
  std::vector<double> t{0, 0, 10, 10, 20, 30, 30};
  auto s = find_segment(t, 5);
  EXPECT_EQ(s.segment, 1u);
  EXPECT_DOUBLE_EQ(s.u, 0.5);
  s = find_segment(t, 10);  // segment 2 (10 -> 10) is skipped
  EXPECT_EQ(s.segment, 3u);
  EXPECT_EQ(s.u, 0.0);
  s = find_segment(t, 15);
  EXPECT_EQ(s.segment, 3u);
  EXPECT_DOUBLE_EQ(s.u, 0.5);
  s = find_segment(t, 30);
  EXPECT_EQ(s.segment, 4u);
  EXPECT_EQ(s.u, 1.0);
}

TEST(SegmentSelection, DecreasingTimesFollowFirstSegmentRule) {
  // Robot1.aff gun_rot1 goes 48 -> 42.
  std::vector<double> t{0, 10, 48, 42, 60, 70};
  auto s = find_segment(t, 45);  // 45 < 48: segment 1
  EXPECT_EQ(s.segment, 1u);
  EXPECT_DOUBLE_EQ(s.u, 35.0 / 38.0);
  s = find_segment(t, 48);  // not < 48, not < 42, < 60: segment 3
  EXPECT_EQ(s.segment, 3u);
  EXPECT_DOUBLE_EQ(s.u, 6.0 / 18.0);
  s = find_segment(t, 50);
  EXPECT_EQ(s.segment, 3u);
  EXPECT_DOUBLE_EQ(s.u, 8.0 / 18.0);
  for (double x = 10; x <= 60; x += 0.25) {
    s = find_segment(t, x);
    EXPECT_NE(s.segment, 2u) << x;  // the backwards segment is never used
    EXPECT_GE(s.u, 0.0);
    EXPECT_LE(s.u, 1.0);
  }
  // Clamping comes before the first-segment rule: 65 >= t_{N-2} = 60 although 65 < 80.
  std::vector<double> back{0, 10, 80, 42, 60, 70};
  s = find_segment(back, 65);
  EXPECT_EQ(s.segment, 3u);
  EXPECT_EQ(s.u, 1.0);
}

// --- §5.2 Kochanek–Bartels positions -------------------------------------------------------

TEST(SplineKb, InnerKeysAreInterpolatedExactly) {
  PositionSpline spline(keys_x(kTimes, kXs, kTcbs));
  for (std::size_t k = 1; k + 1 < kTimes.size(); ++k)
    expect_x_channel(spline.evaluate(kTimes[k]), kXs[k], 1e-12);
  // u = 0 keys are exact to the bit.
  EXPECT_EQ(spline.evaluate(kTimes[1]).x, kXs[1]);
  EXPECT_EQ(spline.evaluate(kTimes[2]).x, kXs[2]);
}

TEST(SplineKb, MatchesFormulaWithTcbAndUnevenTimes) {
  PositionSpline spline(keys_x(kTimes, kXs, kTcbs));
  for (double t = 1.0; t <= 4.0; t += 0.125) {
    auto [seg, u] = find_segment(kTimes, t);
    expect_x_channel(spline.evaluate(t), kb_reference(kTimes, kXs, kTcbs, seg, u), 1e-12);
  }
}

TEST(SplineKb, MatchesHandComputedLiterals) {
  // Computed with a separate plain-Python transcription of §5.1/§5.2 (same keys):
  // t = 2: segment 1, u = 0.5, a1 = b2 = 4/3, TS1 = 4/3·(0.42·2 − 0.21) = 0.84,
  // TD2 = 4/3·(0.245 + 2.275·4) = 12.46, x = 2 + 0.42 − 4.285 + 1.9125 = 0.0475.
  // t = 3.5: segment 2, u = 0.5, x = 2.79825.
  PositionSpline spline(keys_x(kTimes, kXs, kTcbs));
  EXPECT_NEAR(spline.evaluate(2.0).x, 0.0475, 1e-12);
  EXPECT_NEAR(spline.evaluate(3.5).x, 2.79825, 1e-12);
}

TEST(SplineKb, ZeroTcbUniformTimesIsCatmullRom) {
  std::vector<double> t{0, 1, 2, 3, 4, 5};
  std::vector<double> x{1, -2, 0.5, 3, 2, -1};
  PositionSpline spline(keys_x(t, x));
  for (std::size_t i = 1; i <= 3; ++i)
    for (double u = 0; u <= 1.0; u += 0.1) {
      const double p0 = x[i - 1], p1 = x[i], p2 = x[i + 1], p3 = x[i + 2];
      double cr = 0.5 * (2 * p1 + (-p0 + p2) * u + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u * u +
                         (-p0 + 3 * p1 - 3 * p2 + p3) * u * u * u);
      expect_x_channel(spline.evaluate(t[i] + u), cr, 1e-12);
    }
}

TEST(SplineKb, ClampsBeforeSecondAndAfterSecondToLastKey) {
  PositionSpline spline(keys_x(kTimes, kXs, kTcbs));
  for (double t : {-100.0, 0.0, 0.5}) expect_x_channel(spline.evaluate(t), kXs[1], 0);
  for (double t : {5.0, 7.0, 1e6}) expect_x_channel(spline.evaluate(t), kXs[3], 1e-12);
}

TEST(SplineKb, DuplicatedEndKeysAreFinite) {
  // Robots style: first and last keys repeated.
  std::vector<double> t{0, 0, 10, 20, 30, 30};
  std::vector<double> x{1, 1, 4, 2, 6, 6};
  std::vector<Tcb> c(6, Tcb{0.1, 1.5, -0.2});
  PositionSpline spline(keys_x(t, x, c));
  for (double tt = -5; tt <= 35; tt += 0.5) {
    Vec3d v = spline.evaluate(tt);
    ASSERT_TRUE(is_finite(v)) << tt;
    auto [seg, u] = find_segment(t, tt);
    expect_x_channel(v, kb_reference(t, x, c, seg, u), 1e-12);
  }
  expect_x_channel(spline.evaluate(10), 4, 0);
}

TEST(SplineKb, ThreeEqualTimesUseFactorOne) {
  // a1 = 2·0/0 and b3 = 2·0/0 at the clamped ends; without factor 1 these would be NaN.
  std::vector<double> t0{0, 0, 0, 10, 20};
  PositionSpline front(keys_x(t0, {1, 2, 3, 4, 5}));
  expect_x_channel(front.evaluate(-1), 2, 0);
  EXPECT_TRUE(is_finite(front.evaluate(5)));
  std::vector<double> t1{0, 10, 20, 20, 20};
  PositionSpline back(keys_x(t1, {1, 2, 3, 4, 5}));
  expect_x_channel(back.evaluate(30), 4, 1e-12);
  EXPECT_TRUE(is_finite(back.evaluate(15)));
}

TEST(SplineKb, DecreasingTimesAreFiniteAndUseSelectedSegment) {
  std::vector<double> t{0, 10, 48, 42, 60, 70};
  std::vector<double> x{0, 1, 3, 2, 5, 4};
  std::vector<Tcb> c(6);
  PositionSpline spline(keys_x(t, x));
  for (double tt = 0; tt <= 70; tt += 0.5) {
    Vec3d v = spline.evaluate(tt);
    ASSERT_TRUE(is_finite(v)) << tt;
    auto [seg, u] = find_segment(t, tt);
    expect_x_channel(v, kb_reference(t, x, c, seg, u), 1e-12);
  }
  // t = 48 lies in segment 3 at u = 1/3, not at key 2.
  expect_x_channel(spline.evaluate(48), kb_reference(t, x, c, 3, 1.0 / 3.0), 1e-12);
}

// --- §5.3 rotations ----------------------------------------------------------------------

TEST(RotationSquad, InnerKeysAreInterpolated) {
  std::vector<Vec3d> axes{{0, 0, 1}, {1, 0, 0}, {0, 1, 1}, {1, 1, 0}, {0, 0, 1}};
  std::vector<double> angles{0, 30, 80, 150, 200};
  RotationSpline spline(rot_keys(kTimes, axes, angles, kTcbs));
  for (std::size_t k = 1; k + 1 < kTimes.size(); ++k) {
    Quat expected = quat_from_axis_angle(normalize(axes[k]), angles[k] * kPi / 180);
    expect_same_rotation(spline.evaluate(kTimes[k]), expected, 1e-12);
    expect_same_rotation(spline.evaluate(kTimes[k]), spline.key_quaternions()[k], 1e-12);
  }
}

TEST(RotationSquad, MatchesHandComputedLiterals) {
  // Computed with a separate plain-Python transcription of §5.1–§5.3 (quaternion product,
  // log/exp, slerp with the 1e-3 nlerp fallback, hemisphere alignment) for these keys.
  std::vector<Vec3d> axes{{0, 0, 1}, {1, 0, 0}, {0, 1, 1}, {1, 1, 0}, {0, 0, 1}};
  std::vector<double> angles{0, 30, 80, 150, 200};
  RotationSpline spline(rot_keys(kTimes, axes, angles, kTcbs));
  expect_same_rotation(
      spline.evaluate(2.0),
      {0.945258673939182, -0.16378129934952718, -0.16695326162904114, 0.22757050282834307}, 1e-12);
  expect_same_rotation(
      spline.evaluate(3.5),
      {0.4696687783402997, 0.3122335218315875, 0.6903021424880847, 0.4532156424632032}, 1e-12);
}

TEST(RotationSquad, SingleAxisMatchesScalarSquad) {
  // About one axis all quaternions commute, log/exp act on half-angles and slerp is linear in
  // the half-angle, so the spline reduces to scalar arithmetic on φ = θ/2.
  std::vector<double> t{0, 1, 2.5, 3, 5};
  std::vector<double> deg{0, 40, 100, 130, 250};
  std::vector<Tcb> c{{0, 0, 0}, {0.2, 0.4, -0.3}, {-0.3, -0.5, 0.6}, {0.5, 0.2, 0.1}, {0, 0, 0}};
  std::vector<Vec3d> axes(5, Vec3d{0, 0, 1});
  RotationSpline spline(rot_keys(t, axes, deg, c));
  std::vector<double> phi;
  for (double d : deg) phi.push_back(d * kPi / 360);
  for (double tt = 1; tt <= 3; tt += 0.05) {
    auto [i, u] = find_segment(t, tt);
    double a = 2 * (t[i + 1] - t[i]) / (t[i + 1] - t[i - 1]);
    double b = 2 * (t[i + 1] - t[i]) / (t[i + 2] - t[i]);
    double l = phi[i + 1] - phi[i];
    const Tcb& s = c[i];
    const Tcb& e = c[i + 1];
    double ts =
        a * (0.5 * (1 - s.tension) * (1 + s.continuity) * (1 + s.bias) * (phi[i] - phi[i - 1]) +
             0.5 * (1 - s.tension) * (1 - s.continuity) * (1 - s.bias) * l);
    double td =
        b * (0.5 * (1 - e.tension) * (1 - e.continuity) * (1 + e.bias) * l +
             0.5 * (1 - e.tension) * (1 + e.continuity) * (1 - e.bias) * (phi[i + 2] - phi[i + 1]));
    double pa = phi[i] + 0.5 * (ts - l);
    double pb = phi[i + 1] + 0.5 * (l - td);
    double outer = phi[i] + u * l;
    double inner = pa + u * (pb - pa);
    double f = outer + 2 * u * (1 - u) * (inner - outer);
    // nlerp replaces slerp below sin Ω = 1e-3; its angle error there is far below 1e-9.
    expect_same_rotation(spline.evaluate(tt), {std::cos(f), 0, 0, std::sin(f)}, 1e-9);
  }
}

TEST(RotationSquad, HemisphereAlignmentTakesShortWay) {
  // Key 2 is 20° about z written as 380°: its raw quaternion is the negation of 20°'s.
  std::vector<double> t{0, 1, 2, 3, 4};
  std::vector<Vec3d> z(5, Vec3d{0, 0, 1});
  RotationSpline raw(rot_keys(t, z, {0, 10, 380, 30, 40}));
  RotationSpline plain(rot_keys(t, z, {0, 10, 20, 30, 40}));
  EXPECT_GE(dot(raw.key_quaternions()[1], raw.key_quaternions()[2]), 0);
  Quat prev = raw.evaluate(1);
  for (double tt = 1.02; tt <= 3.0; tt += 0.02) {
    Quat q = raw.evaluate(tt);
    EXPECT_LT(rotation_angle_between(prev, q), 1.0 * kPi / 180) << tt;  // ~0.2° per step
    expect_same_rotation(q, plain.evaluate(tt), 1e-12);
    prev = q;
  }
}

TEST(RotationSquad, ResultsAreUnitQuaternions) {
  std::vector<double> t{0, 0.5, 2, 2.2, 4, 4};
  std::vector<Vec3d> axes{{1, 2, 3}, {-1, 0.5, 0}, {0.3, 0.3, -1},
                          {0, 1, 0}, {2, -1, 1},   {1, 0, 0}};
  std::vector<double> deg{10, 170, -60, 300, 45, 720};
  std::vector<Tcb> c(6, Tcb{-0.5, 1.5, 0.7});
  RotationSpline spline(rot_keys(t, axes, deg, c));
  for (double tt = -1; tt <= 5; tt += 0.01) {
    Quat q = spline.evaluate(tt);
    EXPECT_NEAR(dot(q, q), 1.0, 1e-12) << tt;
  }
}

TEST(RotationSquad, NonUnitAxisIsNormalized) {
  // Robots has axes with |a| between 0.971 and 1.077.
  std::vector<double> t{0, 1, 2, 3, 4};
  std::vector<Vec3d> raw{{0, 0, 1.077}, {0.971, 0, 0}, {0.6, 0.6, 0.2}, {0, 2, 0}, {0, 0, 0.5}};
  std::vector<Vec3d> unit;
  for (const Vec3d& a : raw) unit.push_back(normalize(a));
  std::vector<double> deg{0, 30, 60, 90, 120};
  RotationSpline scaled(rot_keys(t, raw, deg));
  RotationSpline normal(rot_keys(t, unit, deg));
  for (double tt = 0.5; tt <= 3.5; tt += 0.25) {
    Transform m = Transform::rotate(scaled.evaluate(tt));
    EXPECT_NEAR(m.determinant(), 1.0, 1e-12) << tt;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) {
        double g = 0;  // (MᵀM)_{rs}
        for (int k = 0; k < 3; ++k) g += m(k, r) * m(k, s);
        EXPECT_NEAR(g, r == s ? 1.0 : 0.0, 1e-12);
      }
    expect_same_rotation(scaled.evaluate(tt), normal.evaluate(tt), 1e-12);
  }
}

TEST(RotationSquad, ZeroAxisNeedsZeroAngle) {
  std::vector<double> t{0, 1, 2, 3};
  std::vector<Vec3d> axes{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  RotationSpline ok(rot_keys(t, axes, {0, 10, 20, 30}));
  EXPECT_EQ(ok.key_quaternions()[0], Quat{});
  EXPECT_THROW(RotationSpline(rot_keys(t, axes, {5, 10, 20, 30})), InputError);
}

TEST(RotationSquad, ConstantKeysGiveConstantRotation) {
  std::vector<double> t{0, 0, 3, 7, 7};
  std::vector<Vec3d> axes(5, Vec3d{1, -2, 0.5});
  std::vector<Tcb> c(5, Tcb{0.4, -0.7, 0.9});
  RotationSpline spline(rot_keys(t, axes, std::vector<double>(5, 73), c));
  Quat expected = quat_from_axis_angle(normalize(Vec3d{1, -2, 0.5}), 73 * kPi / 180);
  for (double tt = -2; tt <= 9; tt += 0.1)
    expect_same_rotation(spline.evaluate(tt), expected, 1e-12);
}

TEST(RotationSquad, ClampsAndSurvivesRepeatedAndDecreasingTimes) {
  std::vector<double> t{0, 10, 48, 42, 60, 60};
  std::vector<Vec3d> axes{{0, 1, 0}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 1}, {1, 1, 1}};
  std::vector<double> deg{0, 20, 70, 100, 160, 160};
  RotationSpline spline(rot_keys(t, axes, deg));
  expect_same_rotation(spline.evaluate(-3), spline.key_quaternions()[1], 1e-12);
  expect_same_rotation(spline.evaluate(80), spline.key_quaternions()[4], 1e-12);
  for (double tt = 0; tt <= 70; tt += 0.25) {
    Quat q = spline.evaluate(tt);
    ASSERT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) &&
                std::isfinite(q.z));
    EXPECT_NEAR(dot(q, q), 1.0, 1e-12);
  }
}

// --- §5.5 visibility ---------------------------------------------------------------------

TEST(VisibilityStep, VisibleBeforeFirstKeyThenStepsAtKeyTimes) {
  std::vector<VisibilityKey> keys{{2, false}, {5, true}, {8, false}};
  EXPECT_TRUE(evaluate_visibility(keys, -1e9));
  EXPECT_TRUE(evaluate_visibility(keys, 1.999));
  EXPECT_FALSE(evaluate_visibility(keys, 2));
  EXPECT_FALSE(evaluate_visibility(keys, 4.999));
  EXPECT_TRUE(evaluate_visibility(keys, 5));
  EXPECT_TRUE(evaluate_visibility(keys, 7.999));
  EXPECT_FALSE(evaluate_visibility(keys, 8));
  EXPECT_FALSE(evaluate_visibility(keys, 1e9));
  EXPECT_TRUE(evaluate_visibility({}, 3));
  Animation anim;
  anim.visibility = keys;
  EXPECT_FALSE(anim.visible(3));
  EXPECT_TRUE(anim.visible(6));
}

// --- Animation::matrix -------------------------------------------------------------------

std::vector<PositionKey> constant_keys(const Vec3d& v) {
  std::vector<PositionKey> keys;
  for (double t : {0.0, 1.0, 2.0, 3.0}) keys.push_back({t, v, {}});
  return keys;
}
RotationSpline constant_rotation(const Vec3d& axis, double deg) {
  std::vector<double> t{0, 1, 2, 3};
  return RotationSpline(rot_keys(t, std::vector<Vec3d>(4, axis), std::vector<double>(4, deg)));
}

TEST(AnimationMatrix, RotationAboutZBy90MapsXToY) {
  Animation anim;
  anim.rotation = constant_rotation({0, 0, 1}, 90);
  for (double t : {-1.0, 0.5, 1.5, 10.0}) {
    Vec3d p = anim.matrix(t).apply_point({1, 0, 0});
    EXPECT_NEAR(p.x, 0, 1e-12);
    EXPECT_NEAR(p.y, 1, 1e-12);
    EXPECT_NEAR(p.z, 0, 1e-12);
  }
}

TEST(AnimationMatrix, OrderIsTranslateRotateScale) {
  Animation anim;
  anim.translation = PositionSpline(constant_keys({1, 2, 3}));
  anim.rotation = constant_rotation({0, 0, 1}, 90);
  anim.scale = PositionSpline(constant_keys({2, 3, 4}));
  // S: (1,1,1) -> (2,3,4); R (90° about z): -> (-3,2,4); T: -> (-2,4,7).
  Vec3d p = anim.matrix(1.5).apply_point({1, 1, 1});
  EXPECT_NEAR(p.x, -2, 1e-12);
  EXPECT_NEAR(p.y, 4, 1e-12);
  EXPECT_NEAR(p.z, 7, 1e-12);
}

TEST(AnimationMatrix, MissingChannelsAreIdentity) {
  Animation anim;
  EXPECT_TRUE(anim.matrix(1).is_identity());
  anim.translation = PositionSpline(keys_x(kTimes, kXs, kTcbs));
  Vec3d p = anim.matrix(2).apply_point({0, 0, 0});
  Vec3d expected = anim.translation->evaluate(2);
  EXPECT_NEAR(p.x, expected.x, 1e-15);
  EXPECT_NEAR(p.y, expected.y, 1e-15);
  EXPECT_NEAR(p.z, expected.z, 1e-15);
  EXPECT_NEAR(anim.matrix(2).apply_vector({1, 2, 3}).y, 2, 0);  // no rotation or scale
}

}  // namespace
}  // namespace lvbrt
