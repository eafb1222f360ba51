// Closed-form IK of 6R arms with a spherical wrist: the wrist centre c (where axes 4, 5 and 6
// meet) is fixed by joints 4–6, so joints 1–3 place it (two subproblems, up to four answers) and
// joints 4–6 then turn the tool about it (two more, two answers each). Notation of Murray, Li and
// Sastry, "A Mathematical Introduction to Robotic Manipulation" (1994), §3.3.
#include "verification/internal/ik_closed_form.h"

#include <algorithm>
#include <cmath>

namespace lr::verification {
namespace ik_detail {
namespace {

// A point closer than this (m) to an axis lies on it.
constexpr double kOnAxis = 1e-9;
// A cosine or a squared length that rounding pushed past its bound by this much (relative) is
// clamped to it; beyond, the subproblem has no solution.
constexpr double kSlack = 1e-9;

}  // namespace

double RotationTaking(const Eigen::Vector3d& w, const Eigen::Vector3d& r, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& q) {
  const Eigen::Vector3d u = p - r, v = q - r;
  const Eigen::Vector3d u_perp = u - w * w.dot(u), v_perp = v - w * w.dot(v);
  return std::atan2(w.dot(u_perp.cross(v_perp)), u_perp.dot(v_perp));
}

int TwoRotationsTaking(const Eigen::Vector3d& w1, const Eigen::Vector3d& w2,
                       const Eigen::Vector3d& r, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                       std::array<std::array<double, 2>, 2>& out) {
  const Eigen::Vector3d u = p - r, v = q - r;
  const double c12 = w1.dot(w2);
  const double denominator = c12 * c12 - 1;
  const double alpha = (c12 * w2.dot(u) - w1.dot(v)) / denominator;
  const double beta = (c12 * w1.dot(v) - w2.dot(u)) / denominator;
  const Eigen::Vector3d w12 = w1.cross(w2);
  double gamma2 = (u.squaredNorm() - alpha * alpha - beta * beta - 2 * alpha * beta * c12) /
                  w12.squaredNorm();
  if (gamma2 < 0) {
    if (gamma2 < -kSlack * std::max(1.0, u.squaredNorm())) return 0;
    gamma2 = 0;
  }
  const double gamma = std::sqrt(gamma2);
  int count = 0;
  for (const double sign : {1.0, -1.0}) {
    if (count == 1 && gamma == 0) break;
    const Eigen::Vector3d c = r + alpha * w1 + beta * w2 + sign * gamma * w12;
    out[count][1] = RotationTaking(w2, r, p, c);
    out[count][0] = RotationTaking(w1, r, c, q);
    ++count;
  }
  return count;
}

int RotationAtDistance(const Eigen::Vector3d& w, const Eigen::Vector3d& r,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& q, double delta,
                       std::array<double, 2>& out) {
  const Eigen::Vector3d u = p - r, v = q - r;
  const Eigen::Vector3d u_perp = u - w * w.dot(u), v_perp = v - w * w.dot(v);
  const double along = w.dot(p - q);
  const double delta2 = delta * delta - along * along;
  const double nu = u_perp.norm(), nv = v_perp.norm();
  if (nu < kOnAxis || nv < kOnAxis) return 0;  // p or q on the axis: the distance does not change
  const double theta0 = std::atan2(w.dot(u_perp.cross(v_perp)), u_perp.dot(v_perp));
  double cosine = (nu * nu + nv * nv - delta2) / (2 * nu * nv);
  if (std::abs(cosine) > 1) {
    if (std::abs(cosine) > 1 + kSlack) return 0;
    cosine = std::clamp(cosine, -1.0, 1.0);
  }
  const double phi = std::acos(cosine);
  out[0] = theta0 + phi;
  if (phi == 0) return 1;
  out[1] = theta0 - phi;
  return 2;
}

Eigen::Isometry3d Twist(const Eigen::Vector3d& w, const Eigen::Vector3d& r, double theta) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
  X.translation() = r - X.linear() * r;
  return X;
}

}  // namespace ik_detail

namespace {

using namespace ik_detail;

// Lines closer than this (m) meet; axes whose directions' cross product is below kParallel are
// parallel. URDF origins are written to the micrometre at best, and rounding of rpy of ±90° gives
// about 1e-17, so 1e-9 separates the two without doubt.
constexpr double kMeet = 1e-9;
constexpr double kParallel = 1e-9;
// Axes that must not be parallel for a subproblem to be well posed differ by more than this.
constexpr double kApart = 1e-6;

bool Parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.cross(b).norm() < kParallel;
}

double LineDistance(const Eigen::Vector3d& w, const Eigen::Vector3d& r, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - r;
  return (d - w * w.dot(d)).norm();
}

// Where two non-parallel lines meet, when they do.
std::optional<Eigen::Vector3d> Meet(const Eigen::Vector3d& w1, const Eigen::Vector3d& r1,
                                    const Eigen::Vector3d& w2, const Eigen::Vector3d& r2) {
  if (w1.cross(w2).norm() < kApart) return std::nullopt;
  // Closest points r1 + s w1 and r2 + t w2.
  const Eigen::Vector3d d = r2 - r1;
  const double b = w1.dot(w2), e = w1.dot(d), f = w2.dot(d);
  const double denominator = 1 - b * b;
  const double s = (e - b * f) / denominator, t = (b * e - f) / denominator;
  const Eigen::Vector3d a = r1 + s * w1, c = r2 + t * w2;
  if ((a - c).norm() > kMeet) return std::nullopt;
  return 0.5 * (a + c);
}

double Wrap(double angle) {
  angle = std::remainder(angle, 2 * M_PI);
  return angle <= -M_PI ? angle + 2 * M_PI : angle;
}

}  // namespace

std::optional<SphericalWristIk> SphericalWristIk::Detect(const ScrewChain& chain) {
  if (chain.axis.size() != 6 || chain.point.size() != 6) return std::nullopt;
  const auto& w = chain.axis;
  const auto& r = chain.point;
  for (const Eigen::Vector3d& axis : w) {
    if (std::abs(axis.norm() - 1) > 1e-9) return std::nullopt;
  }
  // The wrist: axes 4 and 5 meet, axis 6 passes through that point, and neither 4–5 nor 5–6 is
  // parallel (the subproblem that turns the tool needs two distinct axes through the centre).
  const std::optional<Eigen::Vector3d> wrist = Meet(w[3], r[3], w[4], r[4]);
  if (!wrist || LineDistance(w[5], r[5], *wrist) > kMeet ||
      w[4].cross(w[5]).norm() < kApart) {
    return std::nullopt;
  }
  SphericalWristIk ik;
  ik.chain_ = chain;
  ik.wrist_ = *wrist;
  ik.M_inverse_ = chain.M.inverse();
  // The shoulder. Each structure also needs the wrist centre off the axis its distance
  // subproblem turns about.
  if (Parallel(w[1], w[2]) && LineDistance(w[1], r[1], r[2]) > kMeet &&
      w[0].cross(w[1]).norm() > kApart && LineDistance(w[2], r[2], *wrist) > kMeet) {
    ik.arm_ = Arm::kAxes23Parallel;
    return ik;
  }
  if (const auto s = Meet(w[0], r[0], w[1], r[1]);
      s && LineDistance(w[2], r[2], *s) > kMeet && LineDistance(w[2], r[2], *wrist) > kMeet) {
    ik.arm_ = Arm::kAxes12Meet;
    ik.shoulder_ = *s;
    return ik;
  }
  if (const auto s = Meet(w[1], r[1], w[2], r[2]);
      s && LineDistance(w[0], r[0], *s) > kMeet && LineDistance(w[2], r[2], *wrist) > kMeet) {
    ik.arm_ = Arm::kAxes23Meet;
    ik.shoulder_ = *s;
    return ik;
  }
  return std::nullopt;
}

int SphericalWristIk::Solve(const Eigen::Isometry3d& X_WT, std::array<Vector6d, 8>& solutions) const {
  const auto& w = chain_.axis;
  const auto& r = chain_.point;
  const Eigen::Isometry3d g = X_WT * M_inverse_;
  const Eigen::Vector3d p_w = g * wrist_;  // where the wrist centre must go
  // Joints 1–3: up to four (θ1, θ2, θ3).
  std::array<std::array<double, 3>, 4> arms;
  int arm_count = 0;
  switch (arm_) {
    case Arm::kAxes23Parallel: {
      // Turning about axes 2 and 3 (parallel) keeps the component of the wrist centre along
      // them, so joint 1 must bring p_w to that component: A cos φ + B sin φ = C, φ = -θ1.
      const Eigen::Vector3d y = p_w - r[0];
      const Eigen::Vector3d y_along = w[0] * w[0].dot(y), y_perp = y - y_along;
      const double A = w[1].dot(y_perp), B = w[1].dot(w[0].cross(y_perp));
      const double C = w[1].dot(wrist_ - r[0]) - w[1].dot(y_along);
      const double rho = std::hypot(A, B);
      if (rho < kMeet) return 0;  // the wrist centre on axis 1: θ1 is free (a singularity)
      double cosine = C / rho;
      if (std::abs(cosine) > 1) {
        if (std::abs(cosine) > 1 + kSlack) return 0;
        cosine = std::clamp(cosine, -1.0, 1.0);
      }
      const double phi0 = std::atan2(B, A), dphi = std::acos(cosine);
      for (const double phi : {phi0 + dphi, phi0 - dphi}) {
        const double theta1 = -phi;
        const Eigen::Vector3d target = Twist(w[0], r[0], phi) * p_w;
        std::array<double, 2> theta3;
        const int n3 = RotationAtDistance(w[2], r[2], wrist_, r[1], (target - r[1]).norm(), theta3);
        for (int k = 0; k < n3; ++k) {
          const Eigen::Vector3d placed = Twist(w[2], r[2], theta3[k]) * wrist_;
          arms[arm_count++] = {theta1, RotationTaking(w[1], r[1], placed, target), theta3[k]};
        }
        if (dphi == 0) break;
      }
      break;
    }
    case Arm::kAxes12Meet: {
      // Joints 1 and 2 keep the shoulder point: joint 3 sets the wrist centre's distance to it.
      std::array<double, 2> theta3;
      const int n3 =
          RotationAtDistance(w[2], r[2], wrist_, shoulder_, (p_w - shoulder_).norm(), theta3);
      for (int k = 0; k < n3; ++k) {
        const Eigen::Vector3d placed = Twist(w[2], r[2], theta3[k]) * wrist_;
        std::array<std::array<double, 2>, 2> theta12;
        const int n12 = TwoRotationsTaking(w[0], w[1], shoulder_, placed, p_w, theta12);
        for (int m = 0; m < n12; ++m) arms[arm_count++] = {theta12[m][0], theta12[m][1], theta3[k]};
      }
      break;
    }
    case Arm::kAxes23Meet: {
      // Joints 2 and 3 keep their meeting point s: joint 1 must put s at the wrist centre's
      // distance from p_w.
      std::array<double, 2> theta1;
      const int n1 =
          RotationAtDistance(w[0], r[0], shoulder_, p_w, (wrist_ - shoulder_).norm(), theta1);
      for (int k = 0; k < n1; ++k) {
        const Eigen::Vector3d target = Twist(w[0], r[0], -theta1[k]) * p_w;
        std::array<std::array<double, 2>, 2> theta23;
        const int n23 = TwoRotationsTaking(w[1], w[2], shoulder_, wrist_, target, theta23);
        for (int m = 0; m < n23; ++m) arms[arm_count++] = {theta1[k], theta23[m][0], theta23[m][1]};
      }
      break;
    }
  }
  // Joints 4–6 turn the tool about the wrist centre: a point on axis 6 fixes θ4 and θ5, a
  // point off it then θ6.
  const Eigen::Vector3d on6 = wrist_ + w[5];
  const Eigen::Vector3d off6 = wrist_ + w[5].unitOrthogonal();
  int count = 0;
  for (int a = 0; a < arm_count; ++a) {
    const auto& [t1, t2, t3] = arms[a];
    const Eigen::Isometry3d G =
        (Twist(w[0], r[0], t1) * Twist(w[1], r[1], t2) * Twist(w[2], r[2], t3)).inverse() * g;
    std::array<std::array<double, 2>, 2> theta45;
    const int n45 = TwoRotationsTaking(w[3], w[4], wrist_, on6, G * on6, theta45);
    for (int m = 0; m < n45; ++m) {
      const Eigen::Isometry3d E45 =
          Twist(w[3], wrist_, theta45[m][0]) * Twist(w[4], wrist_, theta45[m][1]);
      const double t6 = RotationTaking(w[5], wrist_, off6, E45.inverse() * (G * off6));
      Vector6d& q = solutions[count++];
      q << Wrap(t1), Wrap(t2), Wrap(t3), Wrap(theta45[m][0]), Wrap(theta45[m][1]), Wrap(t6);
    }
  }
  return count;
}

}  // namespace lr::verification
