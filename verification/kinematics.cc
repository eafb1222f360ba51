#include "verification/internal/kinematics.h"

#include <algorithm>
#include <cmath>

#include "verification/internal/ik_closed_form.h"

namespace lr::verification {
namespace {

// Orientation error as a rotation vector (axis * angle) taking R_actual to R_target.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_actual) {
  // Through the quaternion: axis * angle with angle = 2 atan2(|v|, w), without AngleAxis's
  // trigonometry on the matrix.
  Eigen::Quaterniond error(R_target * R_actual.transpose());
  if (error.w() < 0) error.coeffs() = -error.coeffs();
  const double norm = error.vec().norm();
  if (norm < 1e-12) return 2.0 * error.vec();
  return error.vec() * (2.0 * std::atan2(norm, error.w()) / norm);
}

// Radical inverse in base `b`: the deterministic, well-spread Halton sequence used for restarts.
double Halton(int index, int base) {
  double f = 1, r = 0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37};

// Solve prefers solutions that keep every joint this far from its limits.
constexpr double kComfortableMargin = 5 * M_PI / 180;

// A x = b for the damped J Jᵀ + λ² I: Cholesky, which is positive definite unless the damping
// is lost in rounding; then the pivoted LDLT.
Eigen::Matrix<double, 6, 1> SolveSymmetric(const Eigen::Matrix<double, 6, 6>& A,
                                           const Eigen::Matrix<double, 6, 1>& b) {
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(A);
  if (llt.info() == Eigen::Success) return llt.solve(b);
  return A.ldlt().solve(b);
}

}  // namespace

Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Kinematics::Kinematics(const RobotModel& robot, const Eigen::Isometry3d& X_WB,
                       const Eigen::Isometry3d& X_ET, int tcp_link)
    : robot_(robot), X_WB_(X_WB), X_ET_(X_ET) {
  if (tcp_link < 0) tcp_link = robot.tip_link;
  lower_.resize(static_cast<Eigen::Index>(robot.dof()));
  upper_.resize(static_cast<Eigen::Index>(robot.dof()));
  for (std::size_t k = 0; k < robot.dof(); ++k) {
    lower_[k] = robot.joints[robot.dof_joints[k]].lower;
    upper_[k] = robot.joints[robot.dof_joints[k]].upper;
  }
  for (int j = robot.links[tcp_link].parent_joint; j >= 0;
       j = robot.links[robot.joints[j].parent_link].parent_joint) {
    chain_.push_back(j);
  }
  std::reverse(chain_.begin(), chain_.end());

  // The inner loop's chain: fixed transforms folded into the next moving joint's.
  Eigen::Isometry3d pending = X_WB_;
  for (int j : chain_) {
    const Joint& joint = robot_.joints[j];
    pending = pending * joint.X_PJ;
    if (!joint.moving()) continue;
    Step step;
    step.R = pending.linear();
    step.p = pending.translation();
    step.axis = joint.axis;
    step.joint = j;
    step.dof = joint.dof;
    step.prismatic = joint.type == Joint::Type::kPrismatic;
    step.unit_axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (joint.axis == Eigen::Vector3d::Unit(k)) step.unit_axis = k;
      if (joint.axis == -Eigen::Vector3d::Unit(k)) step.unit_axis = 3 + k;
    }
    steps_.push_back(step);
    pending = Eigen::Isometry3d::Identity();
  }
  pending = pending * X_ET_;
  R_tail_ = pending.linear();
  p_tail_ = pending.translation();

  // The screw axes at q = 0 for the closed form: only chains of revolute degrees of freedom
  // (a mimic joint on the chain, a prismatic joint or a degree of freedom off the chain rule it
  // out).
  ScrewChain screws;
  bool revolute = true;
  Eigen::Isometry3d X = X_WB_;
  for (int j : chain_) {
    const Joint& joint = robot_.joints[j];
    X = X * joint.X_PJ;
    if (!joint.moving()) continue;
    if (joint.dof < 0 || joint.type == Joint::Type::kPrismatic ||
        joint.dof != static_cast<int>(screws.axis.size())) {
      revolute = false;
      break;
    }
    screws.axis.push_back((X.linear() * joint.axis).normalized());
    screws.point.push_back(X.translation());
  }
  screws.M = X * X_ET_;
  if (revolute && screws.axis.size() == dof()) {
    if (auto ik = SphericalWristIk::Detect(screws)) {
      closed_form_ = std::make_unique<SphericalWristIk>(*ik);
    }
  }
}

Kinematics::~Kinematics() = default;

std::pair<double, double> Kinematics::SampleRange(Eigen::Index j, double center) const {
  if (std::isfinite(lower_[j]) && std::isfinite(upper_[j])) return {lower_[j], upper_[j]};
  return {center - M_PI, center + M_PI};
}

double Kinematics::Margin(Eigen::Index j, double value) const {
  return std::min(value - lower_[j], upper_[j] - value);
}

std::vector<Eigen::Isometry3d> Kinematics::X_WL(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> poses = robot_.LinkPoses(q);
  for (Eigen::Isometry3d& X : poses) X = X_WB_ * X;
  return poses;
}

Eigen::Isometry3d Kinematics::X_WT(const Eigen::VectorXd& q) const {
  // Only the chain matters: walk it instead of the whole tree.
  Eigen::Isometry3d X = X_WB_;
  for (int j : chain_) {
    const Joint& joint = robot_.joints[j];
    X = X * joint.X_PJ;
    const double value = robot_.JointValue(j, q);
    if (joint.type == Joint::Type::kPrismatic) {
      X.translate(value * joint.axis);
    } else if (joint.type != Joint::Type::kFixed) {
      X.rotate(Eigen::AngleAxisd(value, joint.axis));
    }
  }
  return X * X_ET_;
}

Eigen::MatrixXd Kinematics::Jacobian(const Eigen::VectorXd& q) const {
  // One walk along the chain: joint axes and origins in the world, then the TCP.
  std::vector<Eigen::Vector3d> origins, axes;
  origins.reserve(dof());
  axes.reserve(dof());
  Eigen::Isometry3d X = X_WB_;
  for (int j : chain_) {
    const Joint& joint = robot_.joints[j];
    X = X * joint.X_PJ;
    if (joint.dof >= 0) {
      origins.resize(std::max<std::size_t>(origins.size(), joint.dof + 1), Eigen::Vector3d::Zero());
      axes.resize(std::max<std::size_t>(axes.size(), joint.dof + 1), Eigen::Vector3d::Zero());
      origins[joint.dof] = X.translation();
      axes[joint.dof] = X.linear() * joint.axis;
    }
    const double value = robot_.JointValue(j, q);
    if (joint.type == Joint::Type::kPrismatic) {
      X.translate(value * joint.axis);
    } else if (joint.type != Joint::Type::kFixed) {
      X.rotate(Eigen::AngleAxisd(value, joint.axis));
    }
  }
  const Eigen::Vector3d p_WT = (X * X_ET_).translation();
  // Degrees of freedom that do not lie between the root and the TCP do not move it.
  origins.resize(dof(), Eigen::Vector3d::Zero());
  axes.resize(dof(), Eigen::Vector3d::Zero());
  Eigen::MatrixXd J(6, static_cast<Eigen::Index>(dof()));
  for (std::size_t k = 0; k < dof(); ++k) {
    const Joint& joint = robot_.joints[robot_.dof_joints[k]];
    const Eigen::Vector3d& axis_W = axes[k];
    if (joint.type == Joint::Type::kPrismatic) {
      J.block<3, 1>(0, k) = axis_W;
      J.block<3, 1>(3, k).setZero();
    } else {
      J.block<3, 1>(0, k) = axis_W.cross(p_WT - origins[k]);
      J.block<3, 1>(3, k) = axis_W;
    }
  }
  return J;
}

void Kinematics::ForwardWithJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& X_WT,
                                     JacobianMatrix& J) const {
  const auto n = static_cast<Eigen::Index>(dof());
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDof> origins(3, n), axes(3, n);
  origins.setZero();
  axes.setZero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const Step& step : steps_) {
    p += R * step.p;
    R = R * step.R;
    const double value = step.dof >= 0 ? q[step.dof] : robot_.JointValue(step.joint, q);
    if (step.dof >= 0) {
      origins.col(step.dof) = p;
      axes.col(step.dof) = R * step.axis;
    }
    if (step.prismatic) {
      p += value * (R * step.axis);
      continue;
    }
    if (step.unit_axis < 0) {
      R = R * Eigen::AngleAxisd(value, step.axis).toRotationMatrix();
      continue;
    }
    // About a coordinate axis: two columns turn.
    const int k = step.unit_axis % 3;
    const double angle = step.unit_axis < 3 ? value : -value;
    const double c = std::cos(angle), s = std::sin(angle);
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const Eigen::Vector3d ca = R.col(a), cb = R.col(b);
    R.col(a) = c * ca + s * cb;
    R.col(b) = c * cb - s * ca;
  }
  X_WT.linear() = R * R_tail_;
  X_WT.translation() = p + R * p_tail_;
  X_WT.makeAffine();
  const Eigen::Vector3d p_WT = X_WT.translation();
  J.resize(6, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Joint& joint = robot_.joints[robot_.dof_joints[static_cast<std::size_t>(k)]];
    if (joint.type == Joint::Type::kPrismatic) {
      J.block<3, 1>(0, k) = axes.col(k);
      J.block<3, 1>(3, k).setZero();
    } else {
      J.block<3, 1>(0, k) = axes.col(k).cross(p_WT - origins.col(k));
      J.block<3, 1>(3, k) = axes.col(k);
    }
  }
}

bool Kinematics::Descend(const Eigen::Isometry3d& X_WT_target, Eigen::VectorXd& q,
                         bool respect_limits, const IkOptions& options) const {
  return Descent(X_WT_target, q, respect_limits ? Limits::kClamp : Limits::kIgnore, options);
}

bool Kinematics::WithinTolerance(const Eigen::Isometry3d& X_WT_target, const Eigen::VectorXd& q,
                                 const IkOptions& options) const {
  const Eigen::Isometry3d X = X_WT(q);
  return (X_WT_target.translation() - X.translation()).norm() <= options.position_tolerance &&
         RotationError(X_WT_target.linear(), X.linear()).norm() <= options.orientation_tolerance;
}

bool Kinematics::Descent(const Eigen::Isometry3d& X_WT_target, Eigen::VectorXd& q, Limits limits,
                         const IkOptions& options) const {
  double lambda = 1e-3;
  double previous_error = std::numeric_limits<double>::infinity();
  double best_error = std::numeric_limits<double>::infinity();
  int since_progress = 0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Eigen::Isometry3d X;
    JacobianMatrix J;
    if (dof() <= static_cast<std::size_t>(kMaxDof)) {
      ForwardWithJacobian(q, X, J);
    } else {
      X = X_WT(q);
      J = Jacobian(q);
    }
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = X_WT_target.translation() - X.translation();
    e.tail<3>() = RotationError(X_WT_target.linear(), X.linear());
    if (e.head<3>().norm() <= options.position_tolerance &&
        e.tail<3>().norm() <= options.orientation_tolerance) {
      return true;
    }
    const double error = e.head<3>().norm() + 0.1 * e.tail<3>().norm();
    // A descent that stopped improving (stuck at a joint limit or in a local minimum) is
    // abandoned early; the next restart is cheaper than more iterations here.
    if (error < 0.99 * best_error) {
      best_error = error;
      since_progress = 0;
    } else if (++since_progress > 8) {
      return false;
    }
    // Levenberg–Marquardt style damping: less when the error falls, more when it grows.
    lambda = error < previous_error ? std::max(lambda * 0.5, 1e-6) : std::min(lambda * 4, 1.0);
    previous_error = error;
    // kHold: joint limits as an active set. A joint whose step would take it past a limit is
    // held where it is and the step is solved again without it, so that the other joints make
    // up for it (clamping alone throws away the part of the step the held joint was to make;
    // 4 of 10,000 random iiwa poses near a limit were reported unreachable that way).
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1> dq, to_limit;
    dq.setZero(J.cols());
    to_limit.setZero(J.cols());
    for (int pass = 0;; ++pass) {
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
      dq = J.transpose() * SolveSymmetric(A, e) + to_limit;
      const double step = dq.cwiseAbs().maxCoeff();
      if (step > 0.4) dq *= 0.4 / step;
      if (limits != Limits::kHold || pass == 3) break;
      bool held = false;
      for (Eigen::Index k = 0; k < dq.size(); ++k) {
        if (J.col(k).isZero(0)) continue;
        const double limit = dq[k] < 0 ? lower_[k] : upper_[k];
        if ((dq[k] < 0 && q[k] + dq[k] < limit) || (dq[k] > 0 && q[k] + dq[k] > limit)) {
          // The joint goes to its limit; the others make up the rest of the step.
          to_limit[k] = limit - q[k];
          e -= J.col(k) * to_limit[k];
          J.col(k).setZero();
          held = true;
        }
      }
      if (!held) break;
    }
    q += dq;
    if (limits != Limits::kIgnore) q = q.cwiseMax(lower_).cwiseMin(upper_);
  }
  return false;
}

Eigen::Vector3d Kinematics::ShoulderPoint() const {
  if (dof() == 0) return X_WB_.translation();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof()));
  const std::vector<Eigen::Isometry3d> X = X_WL(zero);
  // The shoulder is the first moving joint, or the second when it lies on the first one's axis
  // (anthropomorphic arms such as the iiwa, whose J1 and J2 axes meet).
  std::size_t shoulder_index = 0;
  if (dof() > 1) {
    const Joint& first = robot_.joints[robot_.dof_joints[0]];
    const Joint& second = robot_.joints[robot_.dof_joints[1]];
    const Eigen::Isometry3d X_W1 = X[first.parent_link] * first.X_PJ;
    const Eigen::Vector3d axis = X_W1.linear() * first.axis;
    const Eigen::Vector3d offset = (X[second.parent_link] * second.X_PJ).translation() - X_W1.translation();
    if ((offset - offset.dot(axis) * axis).norm() < 1e-9) shoulder_index = 1;
  }
  const Joint& shoulder = robot_.joints[robot_.dof_joints[shoulder_index]];
  return (X[shoulder.parent_link] * shoulder.X_PJ).translation();
}

double Kinematics::Reach() const {
  // The farthest the TCP gets from the shoulder within the joint limits: the largest of seeded
  // Halton samples, then a coordinate ascent from the best few (a sum of link lengths overstates
  // the reach of arms with offsets, such as the UR5, by a third).
  std::call_once(reach_once_, [this] {
    const Eigen::Vector3d p_WS = ShoulderPoint();
    const auto n = static_cast<Eigen::Index>(dof());
    auto distance = [&](const Eigen::VectorXd& q) { return (X_WT(q).translation() - p_WS).norm(); };
    if (n == 0) {
      reach_ = distance(Eigen::VectorXd());
      return;
    }
    constexpr int kSamples = 4096;
    constexpr std::size_t kAscents = 8;
    std::vector<std::pair<double, Eigen::VectorXd>> best;
    for (int k = 1; k <= kSamples; ++k) {
      Eigen::VectorXd q(n);
      for (Eigen::Index j = 0; j < n; ++j) {
        const auto [lo, hi] = SampleRange(j);
        q[j] = lo + Halton(k, kPrimes[j % 12]) * (hi - lo);
      }
      best.push_back({distance(q), q});
      std::push_heap(best.begin(), best.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
      if (best.size() > kAscents) {
        std::pop_heap(best.begin(), best.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
        best.pop_back();
      }
    }
    double reach = 0;
    for (auto& [value, q] : best) {
      for (double step = 0.1; step > 1e-5; step *= 0.5) {
        bool improved = true;
        while (improved) {
          improved = false;
          for (Eigen::Index j = 0; j < n; ++j) {
            const auto [lo, hi] = SampleRange(j, q[j]);
            for (double sign : {1.0, -1.0}) {
              Eigen::VectorXd trial = q;
              trial[j] = std::clamp(q[j] + sign * step * (hi - lo), std::max(lo, lower_[j]),
                                    std::min(hi, upper_[j]));
              const double d = distance(trial);
              if (d > value + 1e-12) {
                value = d;
                q = trial;
                improved = true;
              }
            }
          }
        }
      }
      reach = std::max(reach, value);
    }
    reach_ = reach;
  });
  return reach_;
}

std::pair<double, double> Kinematics::ShoulderDistanceAndReach(const Eigen::Vector3d& p_W) const {
  return {(p_W - ShoulderPoint()).norm(), Reach()};
}

std::vector<Eigen::VectorXd> Kinematics::ClosedFormSolutions(const Eigen::Isometry3d& X_WT_target,
                                                             const Eigen::VectorXd& q_from,
                                                             const IkOptions& options) const {
  std::vector<Eigen::VectorXd> found;
  if (!closed_form_) return found;
  std::array<SphericalWristIk::Vector6d, 8> branches;
  const int count = closed_form_->Solve(X_WT_target, branches);
  constexpr int kJoints = 6;
  for (int b = 0; b < count; ++b) {
    // Each angle's turn within the limits nearest `q_from`, and the nearest of those that keep
    // the joint kComfortableMargin from its limits (Solve's rule prefers those, and the distance
    // to `q_from` adds up joint by joint, so these two are the only candidates of a branch). A
    // value that rounding put just past a limit is taken at the limit.
    Eigen::VectorXd nearest(kJoints), comfortable(kJoints);
    bool inside = true, all_comfortable = true;
    for (int j = 0; j < kJoints && inside; ++j) {
      const double angle = branches[b][j];
      if (!std::isfinite(lower_[j]) && !std::isfinite(upper_[j])) {
        nearest[j] = comfortable[j] = q_from[j] + std::remainder(angle - q_from[j], 2 * M_PI);
        continue;
      }
      constexpr double kRounding = 1e-12;
      double best = std::numeric_limits<double>::infinity();
      double best_comfortable = std::numeric_limits<double>::infinity();
      const double first =
          angle + 2 * M_PI * std::ceil((lower_[j] - kRounding - angle) / (2 * M_PI));
      for (double value = first; value <= upper_[j] + kRounding; value += 2 * M_PI) {
        const double v = std::clamp(value, lower_[j], upper_[j]);
        const double distance = std::abs(v - q_from[j]);
        if (distance < best) {
          best = distance;
          nearest[j] = v;
        }
        if (Margin(j, v) >= kComfortableMargin && distance < best_comfortable) {
          best_comfortable = distance;
          comfortable[j] = v;
        }
      }
      inside = std::isfinite(best);
      all_comfortable = all_comfortable && std::isfinite(best_comfortable);
    }
    if (!inside) continue;
    // Every answer is checked by forward kinematics. One that misses the tolerance (the
    // subproblems clamp their cosines at the edge of the workspace) is polished numerically.
    if (!WithinTolerance(X_WT_target, nearest, options)) {
      if (Descent(X_WT_target, nearest, Limits::kHold, options) &&
          WithinTolerance(X_WT_target, nearest, options)) {
        found.push_back(nearest);
      }
      continue;
    }
    found.push_back(nearest);
    if (all_comfortable && comfortable != nearest) {
      // The same angles but for whole turns: checked as well, as every answer is.
      if (WithinTolerance(X_WT_target, comfortable, options)) found.push_back(comfortable);
    }
  }
  return found;
}

IkVerdict Kinematics::Solve(const Eigen::Isometry3d& X_WT_target, const Eigen::VectorXd& q_from,
                            const std::function<bool(const Eigen::VectorXd&)>& accept,
                            bool* accepted, const IkOptions& options) const {
  const Eigen::Index n = static_cast<Eigen::Index>(dof());
  std::optional<Eigen::VectorXd> best_accepted, best_rejected;
  // Nearest to where the robot comes from, but a solution that keeps every joint away from its
  // limits (kComfortableMargin) wins over one that does not.
  auto key = [&](const Eigen::VectorXd& q) {
    const double margin = std::min((q - lower_).minCoeff(), (upper_ - q).minCoeff());
    return std::make_pair(margin < kComfortableMargin, (q - q_from).norm());
  };
  auto consider = [&](Eigen::VectorXd q) {
    // An unbounded joint takes the turn nearest to where it comes from.
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!std::isfinite(lower_[j]) && !std::isfinite(upper_[j])) {
        q[j] = q_from[j] + std::remainder(q[j] - q_from[j], 2 * M_PI);
      }
    }
    const bool ok = !accept || accept(q);
    auto& slot = ok ? best_accepted : best_rejected;
    if (!slot || key(q) < key(*slot)) slot = q;
  };
  auto comfortable = [&]() { return best_accepted && !key(*best_accepted).first; };
  if (closed_form_ && options.closed_form) {
    // Every branch, each checked by FK; the first accepted in the order of `key`.
    std::vector<Eigen::VectorXd> found = ClosedFormSolutions(X_WT_target, q_from, options);
    std::stable_sort(found.begin(), found.end(), [&](const Eigen::VectorXd& a,
                                                     const Eigen::VectorXd& b) {
      return key(a) < key(b);
    });
    for (const Eigen::VectorXd& solution : found) {
      if (!accept || accept(solution)) {
        if (accepted) *accepted = true;
        return Reachable{solution};
      }
      if (!best_rejected) best_rejected = solution;
    }
    // None, or none accepted: the numerical search below (a singular pose has a continuum of
    // solutions, of which the closed form gives one per branch).
  }
  // First from where the robot comes from; a solution there is the nearest one in practice.
  const Eigen::VectorXd start = q_from.cwiseMax(lower_).cwiseMin(upper_);
  // The restarts start near it and widen (a Halton point scaled about `q_from` by a radius that
  // grows to the whole joint range), so the first comfortable solution found is also a near one.
  auto restart = [&](int k) {
    const double reach = std::min(1.0, 0.15 + static_cast<double>(k) / (0.5 * options.restarts));
    Eigen::VectorXd seed(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double u = 2 * Halton(k, kPrimes[j % 12]) - 1;  // in [-1, 1)
      const double center = std::clamp(q_from[j], lower_[j], upper_[j]);
      const auto [lo, hi] = SampleRange(j, center);
      seed[j] = std::clamp(center + u * reach * (hi - lo), lower_[j], upper_[j]);
    }
    return seed;
  };
  // The search as it always was: steps clamped into the limits (every cell's findings were
  // made with its answers, so they stay bit for bit).
  Eigen::VectorXd q = start;
  if (Descent(X_WT_target, q, Limits::kClamp, options)) consider(q);
  // A comfortable solution from where the robot comes from is the one to take.
  for (int k = 1; k <= options.restarts && !comfortable(); ++k) {
    // A solution near a limit is kept if a few more restarts find no comfortable one.
    if (best_accepted && k > options.restarts / 12) break;
    Eigen::VectorXd seed = restart(k);
    if (Descent(X_WT_target, seed, Limits::kClamp, options)) consider(seed);
  }
  // No solution at all: the same seeds with the limits held (Limits::kHold), which reaches the
  // solutions next to a limit that clamping stalls before (4 of 10,000 random iiwa poses were
  // reported unreachable); then seeds spread over the whole joint ranges (the Panda's folded
  // poses, joints 4 and 6 near their limits, are far from every seed above). All stop at the
  // first solution, accepted or not: they look for reachability, so a pose that had a solution
  // keeps the one it had.
  for (int k = 0; k <= options.restarts && !best_accepted && !best_rejected; ++k) {
    Eigen::VectorXd seed = k == 0 ? start : restart(k);
    if (Descent(X_WT_target, seed, Limits::kHold, options)) consider(seed);
  }
  for (int k = 1; k <= options.search_restarts && !best_accepted && !best_rejected; ++k) {
    Eigen::VectorXd seed(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto [lo, hi] = SampleRange(j, std::clamp(q_from[j], lower_[j], upper_[j]));
      seed[j] = lo + Halton(options.restarts + k, kPrimes[j % 12]) * (hi - lo);
    }
    if (Descent(X_WT_target, seed, Limits::kHold, options)) consider(seed);
  }
  if (accepted) *accepted = best_accepted.has_value();
  if (best_accepted) return Reachable{*best_accepted};
  if (best_rejected) return Reachable{*best_rejected};

  // Why not: too far, only outside the joint limits, or the orientation.
  const auto [distance_from_shoulder, reach] =
      ShoulderDistanceAndReach(X_WT_target.translation());
  char buffer[160];
  if (distance_from_shoulder > reach) {
    std::snprintf(buffer, sizeof buffer, "%.3f m from the shoulder; the arm reaches %.3f m",
                  distance_from_shoulder, reach);
    return Unreachable{Unreachable::Reason::kBeyondReach, buffer};
  }
  for (int k = 0; k <= options.restarts / 2; ++k) {
    Eigen::VectorXd seed(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto [lo, hi] = SampleRange(j, q_from[j]);
      seed[j] = k == 0 ? q_from[j] : lo + Halton(k, kPrimes[j % 12]) * (hi - lo);
    }
    if (Descent(X_WT_target, seed, Limits::kIgnore, options)) {
      if ((seed.array() >= lower_.array()).all() && (seed.array() <= upper_.array()).all()) {
        // Within the limits after all (the search above missed it): a solution.
        consider(seed);
        if (accepted) *accepted = best_accepted.has_value();
        return Reachable{best_accepted ? *best_accepted : *best_rejected};
      }
      std::string joints;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (seed[j] < lower_[j] - 1e-9 || seed[j] > upper_[j] + 1e-9) {
          std::snprintf(buffer, sizeof buffer, "%s`%s` would need %.1f° (limits %.0f° to %.0f°)",
                        joints.empty() ? "" : ", ", robot_.joints[robot_.dof_joints[j]].name.c_str(),
                        seed[j] * 180 / M_PI, lower_[j] * 180 / M_PI, upper_[j] * 180 / M_PI);
          joints += buffer;
        }
      }
      return Unreachable{Unreachable::Reason::kJointLimits,
                         "solutions exist only outside the joint limits: " + joints};
    }
  }
  return Unreachable{Unreachable::Reason::kOrientation,
                     "the position is within reach, but no configuration attains the orientation"};
}

}  // namespace lr::verification
