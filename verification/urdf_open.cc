// Moving joints that are not degrees of freedom (a tool's fingers, the hand of an arm whose
// chain ends at its flange) sit still during verification: at the workcell's `open (…)`, or at
// the limits that open the tool widest, measured on its collision geometry.
//
// The measure: the links whose nearest moving joint above them is such a joint form one group
// per joint (a finger); each group's centre is the centre of the bounding box of its collision
// geometry in the root frame. The score of a placement is the sum of the distances between the
// group centres (with the rest of the robot as one more group when fewer than two fingers have
// geometry). Every combination of lower and upper limits of the k bounded joints is scored when
// k <= 8, starting with all at the upper limit, then counting down in binary (bit i: joint i,
// in URDF order, at its upper limit); the first best wins. With more joints, each in turn, twice
// over, takes the limit that scores better. Mimic joints follow their leaders; continuous joints
// sit at 0.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

constexpr std::size_t kMaxEnumerated = 8;
constexpr double kTie = 1e-12;  // m: a better placement must open the tool by more than this

Eigen::AlignedBox3d LocalBox(const CollisionShape& shape) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (shape.kind) {
    case CollisionShape::Kind::kBox:
      half = 0.5 * shape.size;
      break;
    case CollisionShape::Kind::kCylinder:
      half = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length);
      break;
    case CollisionShape::Kind::kSphere:
      half = Eigen::Vector3d::Constant(shape.radius);
      break;
    case CollisionShape::Kind::kMesh:
      if (shape.mesh) return shape.mesh->bounds;
      break;
  }
  return Eigen::AlignedBox3d(-half, half);
}

class Opening {
 public:
  Opening(RobotModel& model, std::vector<int> joints) : model_(model), joints_(std::move(joints)) {
    // Each link's finger: the nearest moving joint above it, when that joint is not a degree
    // of freedom; -1 for the rest of the robot.
    group_of_.assign(model.links.size(), -1);
    for (const Joint& joint : model.joints) {  // parents first
      const int index = static_cast<int>(&joint - model.joints.data());
      group_of_[joint.child_link] =
          joint.moving() ? (joint.dof < 0 ? index : -1) : group_of_[joint.parent_link];
    }
  }

  double Score() const {
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model_.dof()));
    const std::vector<Eigen::Isometry3d> X_RL = model_.LinkPoses(q);
    std::map<int, Eigen::AlignedBox3d> boxes;
    for (std::size_t l = 0; l < model_.links.size(); ++l) {
      for (const CollisionShape& shape : model_.links[l].shapes) {
        const Eigen::AlignedBox3d local = LocalBox(shape);
        Eigen::AlignedBox3d& box = boxes[group_of_[l]];
        const Eigen::Isometry3d X_RG = X_RL[l] * shape.X_LG;
        for (int corner = 0; corner < 8; ++corner) {
          box.extend(X_RG * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
        }
      }
    }
    if (boxes.size() > 2 || (boxes.size() == 2 && !boxes.contains(-1))) boxes.erase(-1);
    double score = 0;
    for (auto a = boxes.begin(); a != boxes.end(); ++a) {
      for (auto b = std::next(a); b != boxes.end(); ++b) {
        score += (a->second.center() - b->second.center()).norm();
      }
    }
    return score;
  }

  void Place(std::uint32_t mask) {
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      Joint& joint = model_.joints[joints_[i]];
      joint.fixed_value = (mask >> i) & 1 ? joint.upper : joint.lower;
    }
  }

  void Widest() {
    const std::size_t k = joints_.size();
    if (k <= kMaxEnumerated) {
      const std::uint32_t all = (std::uint32_t{1} << k) - 1;
      std::uint32_t best_mask = all;
      double best = -1;
      for (std::uint32_t mask = all + 1; mask-- > 0;) {
        Place(mask);
        const double score = Score();
        if (score > best + kTie) {
          best = score;
          best_mask = mask;
        }
      }
      Place(best_mask);
      return;
    }
    for (int i : joints_) model_.joints[i].fixed_value = model_.joints[i].upper;
    double best = Score();
    for (int pass = 0; pass < 2; ++pass) {
      for (int i : joints_) {
        Joint& joint = model_.joints[i];
        const double kept = joint.fixed_value;
        joint.fixed_value = kept == joint.upper ? joint.lower : joint.upper;
        const double score = Score();
        if (score > best + kTie) {
          best = score;
        } else {
          joint.fixed_value = kept;
        }
      }
    }
  }

 private:
  RobotModel& model_;
  std::vector<int> joints_;  // bounded joints to place, URDF order
  std::vector<int> group_of_;
};

std::string WithUnit(double value, Joint::Type type) {
  char text[64];
  if (type == Joint::Type::kPrismatic) {
    std::snprintf(text, sizeof text, "%.6g mm", value * 1000);
  } else {
    std::snprintf(text, sizeof text, "%.6g deg", value * 180 / M_PI);
  }
  return text;
}

// The workcell's `open (…)`; false (reported) when it does not fit the joints.
bool ApplyOpen(XmlFile& file, Span at, const UrdfOptions& options, RobotModel& model,
               const std::vector<int>& free) {
  std::vector<std::string> names;
  for (int j : free) names.push_back(model.joints[j].name);
  if (options.open.size() != free.size()) {
    file.sink().Report(Code::LR610, at,
                       "`open` gives " + std::to_string(options.open.size()) + " value" +
                           (options.open.size() == 1 ? "" : "s") + "; `" + model.name + "` has " +
                           std::to_string(free.size()) + " moving joint" +
                           (free.size() == 1 ? "" : "s") + " to place" +
                           (free.empty() ? "" : ", in URDF order " + ListNames(names)));
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const Joint& joint = model.joints[free[i]];
    const double value = options.open[i];
    if (!std::isfinite(value) ||
        (joint.bounded() && (value < joint.lower - 1e-9 || value > joint.upper + 1e-9))) {
      file.sink().Report(Code::LR610, at,
                         "`open` puts joint `" + joint.name + "` at " +
                             WithUnit(value, joint.type) + "; its limits are " +
                             WithUnit(joint.lower, joint.type) + " to " +
                             WithUnit(joint.upper, joint.type));
      ok = false;
    }
  }
  if (!ok) return false;
  for (std::size_t i = 0; i < free.size(); ++i) model.joints[free[i]].fixed_value = options.open[i];
  return true;
}

}  // namespace

void PlaceOffChainJoints(XmlFile& file, const pugi::xml_node& robot, const UrdfOptions& options,
                         RobotModel& model) {
  std::vector<int> free;  // moving, not mimic, not a degree of freedom; URDF order
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    if (joint.moving() && joint.mimic < 0 && joint.dof < 0) free.push_back(static_cast<int>(j));
  }
  std::sort(free.begin(), free.end(),
            [&](int a, int b) { return model.joints[a].offset < model.joints[b].offset; });
  const bool given = !options.open.empty() || options.open_span.valid();
  const Span at = options.open_span.valid() ? options.open_span
                  : file.named_at().valid() ? file.named_at()
                                            : file.SpanOf(robot);
  if (!given || !ApplyOpen(file, at, options, model, free)) {
    std::vector<int> bounded;
    for (int j : free) {
      model.joints[j].fixed_value = 0;  // continuous joints stay at 0
      if (model.joints[j].bounded()) bounded.push_back(j);
    }
    Opening(model, bounded).Widest();
  }
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    Joint& joint = model.joints[j];
    if (joint.mimic >= 0 && joint.dof < 0)
      joint.fixed_value = model.JointValue(static_cast<int>(j), q);
  }
}

}  // namespace lr::verification::detail
