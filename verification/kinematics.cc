#include "verification/internal/kinematics.h"

#include <algorithm>
#include <cmath>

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
}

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
  Eigen::Isometry3d X = X_WB_;
  for (int j : chain_) {
    const Joint& joint = robot_.joints[j];
    X = X * joint.X_PJ;
    const double value = robot_.JointValue(j, q);
    if (joint.dof >= 0) {
      origins.col(joint.dof) = X.translation();
      axes.col(joint.dof) = X.linear() * joint.axis;
    }
    if (joint.type == Joint::Type::kPrismatic) {
      X.translate(value * joint.axis);
    } else if (joint.type != Joint::Type::kFixed) {
      X.rotate(Eigen::AngleAxisd(value, joint.axis));
    }
  }
  X_WT = X * X_ET_;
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
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> y = A.ldlt().solve(e);
    Eigen::VectorXd dq = J.transpose() * y;
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > 0.4) dq *= 0.4 / step;
    q += dq;
    if (respect_limits) q = q.cwiseMax(lower_).cwiseMin(upper_);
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

IkVerdict Kinematics::Solve(const Eigen::Isometry3d& X_WT_target, const Eigen::VectorXd& q_from,
                            const std::function<bool(const Eigen::VectorXd&)>& accept,
                            bool* accepted, const IkOptions& options) const {
  const Eigen::Index n = static_cast<Eigen::Index>(dof());
  std::optional<Eigen::VectorXd> best_accepted, best_rejected;
  // Nearest to where the robot comes from, but a solution that keeps every joint away from its
  // limits wins over one that does not.
  constexpr double kComfortableMargin = 5 * M_PI / 180;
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
  // First from where the robot comes from; a solution there is the nearest one in practice.
  Eigen::VectorXd q = q_from.cwiseMax(lower_).cwiseMin(upper_);
  if (Descend(X_WT_target, q, true, options)) consider(q);
  // A comfortable solution from where the robot comes from is the one to take. Otherwise the
  // restarts start near it and widen (a Halton point scaled about `q_from` by a radius that grows
  // to the whole joint range), so the first comfortable solution found is also a near one.
  for (int k = 1; k <= options.restarts && !comfortable(); ++k) {
    // A solution near a limit is kept if a few more restarts find no comfortable one.
    if (best_accepted && k > options.restarts / 12) break;
    const double reach = std::min(1.0, 0.15 + static_cast<double>(k) / (0.5 * options.restarts));
    Eigen::VectorXd seed(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double u = 2 * Halton(k, kPrimes[j % 12]) - 1;  // in [-1, 1)
      const double center = std::clamp(q_from[j], lower_[j], upper_[j]);
      const auto [lo, hi] = SampleRange(j, center);
      seed[j] = std::clamp(center + u * reach * (hi - lo), lower_[j], upper_[j]);
    }
    if (Descend(X_WT_target, seed, true, options)) consider(seed);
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
    if (Descend(X_WT_target, seed, false, options)) {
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
