#pragma once
// Closed-form inverse kinematics for 6R arms with a spherical wrist (Pieper's condition: the last
// three joint axes meet in one point), in the product-of-exponentials form of the chain at
// q = 0, solved with the Paden–Kahan subproblems. docs/decisions.md, "Closed-form IK", says why
// and when it is used; Kinematics::Solve checks every answer by forward kinematics and keeps the
// numerical search for every other chain and as the fallback.

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

namespace lr::verification {

/// A chain of revolute joints at q = 0, in the world frame: joint k turns about the line through
/// `point[k]` along the unit `axis[k]`, and X_WT(q) = exp(ξ1 q1) … exp(ξn qn) · M.
struct ScrewChain {
  std::vector<Eigen::Vector3d> axis, point;
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
};

class SphericalWristIk {
 public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  /// How joints 1–3 place the wrist centre: axes 1 and 2 meet, axes 2 and 3 meet, or axes 2 and
  /// 3 are parallel (the UR-, PUMA-, ABB- and KUKA-style shoulders).
  enum class Arm { kAxes12Meet, kAxes23Meet, kAxes23Parallel };

  /// The solver when `chain` has six joints whose last three axes meet in one point (within
  /// 1e-9 m) and whose first three have one of the Arm structures, without degenerate axes
  /// (wrist axes 4–5 and 5–6 not parallel; the wrist centre off axis 3, which would not move
  /// it; the shoulder's subproblems well posed); else nullopt.
  static std::optional<SphericalWristIk> Detect(const ScrewChain& chain);

  Arm arm() const { return arm_; }
  const Eigen::Vector3d& wrist_centre() const { return wrist_; }

  /// Every solution for the TCP pose `X_WT` (at most 8: two shoulders, two elbows, two wrists),
  /// angles in (-π, π]. Solutions are exact for reachable poses up to rounding; near a boundary
  /// of the workspace the subproblems clamp their cosines, so callers check each by FK.
  int Solve(const Eigen::Isometry3d& X_WT, std::array<Vector6d, 8>& solutions) const;

 private:
  ScrewChain chain_;
  Arm arm_ = Arm::kAxes23Parallel;
  Eigen::Vector3d wrist_ = Eigen::Vector3d::Zero();     // where axes 4, 5 and 6 meet
  Eigen::Vector3d shoulder_ = Eigen::Vector3d::Zero();  // where axes 1 and 2 (or 2 and 3) meet
  Eigen::Isometry3d M_inverse_ = Eigen::Isometry3d::Identity();
};

namespace ik_detail {
/// Paden–Kahan subproblem 1: the angle that turns `p` into `q` about the axis (`w`, `r`); the
/// components along the axis are ignored.
double RotationTaking(const Eigen::Vector3d& w, const Eigen::Vector3d& r, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& q);
/// Subproblem 2: (θ1, θ2) with exp(ξ1 θ1) exp(ξ2 θ2) p = q for two axes meeting at `r`; up to
/// two solutions, returned count.
int TwoRotationsTaking(const Eigen::Vector3d& w1, const Eigen::Vector3d& w2,
                       const Eigen::Vector3d& r, const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                       std::array<std::array<double, 2>, 2>& out);
/// Subproblem 3: θ with |exp(ξ θ) p - q| = delta; up to two solutions, returned count.
int RotationAtDistance(const Eigen::Vector3d& w, const Eigen::Vector3d& r,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& q, double delta,
                       std::array<double, 2>& out);
/// exp(ξ θ) for the revolute axis (`w`, `r`).
Eigen::Isometry3d Twist(const Eigen::Vector3d& w, const Eigen::Vector3d& r, double theta);
}  // namespace ik_detail

}  // namespace lr::verification
