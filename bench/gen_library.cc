// lr_gen_library: writes a synthetic, checking-clean LightRocks model library for benchmarks.
//
//   lr_gen_library OUT_DIR NUM_MODELS [--seed N] [--net-size N]
//
// Library mode writes the robot API (`robot/Robot.cd`), a domain class diagram
// (`domain/Domain.cd`) and NUM_MODELS actions, skills, tasks and processes spread over packages
// `lib.p000`, `lib.p001`, ... (about 50 models each). Net-size mode writes one skill with N action
// nodes (plus its actions and the robot API) for scaling the net analyses. See bench/README.md.
//
// Everything is a function of the seed: the only randomness is std::mt19937_64, whose output the
// standard fixes bit for bit, mapped to ranges by our own rejection sampling (the standard
// distributions differ between library implementations). No hash-ordered containers are iterated.
//
// Standard library only, so it builds anywhere the toolkit builds.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kModelsPerPackage = 50;
constexpr int kMaxActionQuantityParams = 4;
constexpr int kMaxNetParams = 3;
constexpr int kTaughtPoses = 100;
constexpr std::string_view kMarkerFile = ".lr_gen_library";

// ---------------------------------------------------------------------------------------------
// Randomness

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, n) for n > 0. Rejecting raw values below 2^64 mod n leaves a range whose size
  // is a multiple of n, so `x % n` is exactly uniform.
  std::uint64_t Uniform(std::uint64_t n) {
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
      const std::uint64_t x = engine_();
      if (x >= threshold) return x % n;
    }
  }
  int Below(int n) { return static_cast<int>(Uniform(static_cast<std::uint64_t>(n))); }
  int Below(std::size_t n) { return static_cast<int>(Uniform(static_cast<std::uint64_t>(n))); }

  // Uniform in [lo, hi], lo <= hi.
  int Range(int lo, int hi) { return lo + Below(hi - lo + 1); }

  bool Chance(int percent) { return Below(100) < percent; }

  template <typename T>
  const T& Pick(const std::vector<T>& items) {
    return items[static_cast<std::size_t>(Uniform(items.size()))];
  }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------------
// Literals

// `value / 10^decimals` in plain decimal notation, trailing zeros dropped: Fixed(25, 1) == "2.5".
std::string Fixed(long value, int decimals) {
  long scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const bool negative = value < 0;
  const long magnitude = negative ? -value : value;
  std::string text = std::to_string(magnitude / scale);
  std::string fraction = std::to_string(magnitude % scale);
  fraction.insert(0, static_cast<std::size_t>(decimals) - fraction.size(), '0');
  while (!fraction.empty() && fraction.back() == '0') fraction.pop_back();
  if (!fraction.empty()) text += "." + fraction;
  return negative ? "-" + text : text;
}

std::string Padded(int value, int width) {
  std::string text = std::to_string(value);
  if (static_cast<int>(text.size()) < width) {
    text.insert(0, static_cast<std::size_t>(width) - text.size(), '0');
  }
  return text;
}

int Digits(int value) {
  int digits = 1;
  while (value >= 10) {
    value /= 10;
    ++digits;
  }
  return digits;
}

std::string WithUnit(Rng& rng, const std::string& number, std::string_view unit) {
  // The spec allows the unit to follow the number without white space; exercise that rarely.
  return number + (rng.Chance(3) ? "" : " ") + std::string(unit);
}

std::string TaughtPose(Rng& rng) { return "@pose" + std::to_string(rng.Below(kTaughtPoses)); }

// A literal of a quantity type (or a taught pose for `Pose`), in one of the accepted units.
std::string Literal(Rng& rng, std::string_view type) {
  if (type == "Pose") return TaughtPose(rng);
  if (type == "Velocity") {
    if (rng.Chance(85)) return WithUnit(rng, std::to_string(rng.Range(5, 50) * 10), "mm/s");
    return WithUnit(rng, Fixed(rng.Range(1, 5), 1), "m/s");
  }
  if (type == "Angle") {
    if (rng.Chance(85)) return WithUnit(rng, std::to_string(rng.Range(2, 48) * 15), "deg");
    return WithUnit(rng, Fixed(rng.Range(5, 60), 1), "rad");
  }
  if (type == "Torque") return WithUnit(rng, Fixed(rng.Range(5, 100), 1), "Nm");
  if (type == "RotationalStiffness") {
    return WithUnit(rng, std::to_string(rng.Range(2, 20) * 50), "Nm/rad");
  }
  if (type == "Length") {
    const int form = rng.Below(10);
    if (form < 7) return WithUnit(rng, std::to_string(rng.Range(2, 200)), "mm");
    if (form < 9) return WithUnit(rng, std::to_string(rng.Range(1, 20)), "cm");
    return WithUnit(rng, Fixed(rng.Range(1, 30), 2), "m");
  }
  if (type == "Force") return WithUnit(rng, std::to_string(rng.Range(2, 80)), "N");
  if (type == "Stiffness") return WithUnit(rng, std::to_string(rng.Range(5, 50) * 100), "N/m");
  if (type == "AngularVelocity") {
    if (rng.Chance(80)) return WithUnit(rng, std::to_string(rng.Range(1, 18) * 10), "deg/s");
    return WithUnit(rng, Fixed(rng.Range(2, 30), 1), "rad/s");
  }
  if (type == "Duration") {
    if (rng.Chance(80)) return WithUnit(rng, std::to_string(rng.Range(1, 18) * 50), "ms");
    return WithUnit(rng, Fixed(rng.Range(5, 30), 1), "s");
  }
  throw std::logic_error("Literal: no literal for type " + std::string(type));
}

// ---------------------------------------------------------------------------------------------
// Parameter names. A name always has the same type, so propagation (same name) never mismatches.

struct QuantityName {
  std::string_view name;
  std::string_view type;
  std::string_view alias;  // name of a net parameter that feeds it by assignment
  std::string_view doc;
};

constexpr std::array kQuantityNames = {
    QuantityName{"target", "Pose", "", "taught pose to move to"},
    QuantityName{"speed", "Velocity", "approachSpeed", "speed along the path"},
    QuantityName{"angle", "Angle", "turnAngle", "rotation to perform"},
    QuantityName{"maxTorque", "Torque", "nominalTorque", "torque at which the rotation stops"},
    QuantityName{"stiffness", "RotationalStiffness", "springRate",
                 "rotational stiffness of the compliance controller"},
    QuantityName{"distance", "Length", "stroke", "distance to push along the tool axis"},
    QuantityName{"maxForce", "Force", "pushForce", "contact force at which the motion stops"},
    QuantityName{"contactStiffness", "Stiffness", "compliance",
                 "translational stiffness during contact"},
    QuantityName{"depth", "Length", "insertDepth", "insertion depth"},
    QuantityName{"force", "Force", "gripForce", "gripping force"},
    QuantityName{"minWidth", "Length", "partWidth", "smallest jaw opening of a correct grasp"},
    QuantityName{"forceLimit", "Force", "contactLimit", "external force that counts as contact"},
    QuantityName{"torqueLimit", "Torque", "torqueBudget", "joint torque that counts as overload"},
    QuantityName{"tolerance", "Length", "slack", "allowed deviation of the travelled distance"},
};

const QuantityName& LookUpQuantity(std::string_view name) {
  for (const QuantityName& q : kQuantityNames) {
    if (q.name == name) return q;
  }
  throw std::logic_error("LookUpQuantity: unknown parameter name " + std::string(name));
}

// ---------------------------------------------------------------------------------------------
// Models

enum class Kind { kAction = 0, kSkill = 1, kTask = 2, kProcess = 3 };

struct Param {
  std::string type;
  std::string name;
  std::string default_value;  // empty: no default
  bool robot = false;         // robot API parameter: bound by the workcell, never assigned
  bool HasDefault() const { return !default_value.empty(); }
};

struct Model {
  Kind kind = Kind::kAction;
  std::string name;
  std::string package;  // dotted
  std::vector<Param> params;
  std::vector<std::string> outcomes;
};

// ---------------------------------------------------------------------------------------------
// Output

class Writer {
 public:
  explicit Writer(fs::path root) : root_(std::move(root)) {}

  void Write(const std::string& relative, const std::string& text) {
    const fs::path path = root_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path.string());
    ++files_;
    lines_ += std::count(text.begin(), text.end(), '\n');
    bytes_ += static_cast<long>(text.size());
  }

  long files() const { return files_; }
  long lines() const { return lines_; }
  long bytes() const { return bytes_; }

 private:
  fs::path root_;
  long files_ = 0;
  long lines_ = 0;
  long bytes_ = 0;
};

std::string PackageFolder(const std::string& package) {
  std::string folder = package;
  std::replace(folder.begin(), folder.end(), '.', '/');
  return folder;
}

std::string Extension(Kind kind) {
  switch (kind) {
    case Kind::kAction:
      return ".action";
    case Kind::kSkill:
      return ".skill";
    case Kind::kTask:
      return ".task";
    case Kind::kProcess:
      return ".process";
  }
  return "";
}

std::string Keyword(Kind kind) {
  switch (kind) {
    case Kind::kAction:
      return "action";
    case Kind::kSkill:
      return "skill";
    case Kind::kTask:
      return "task";
    case Kind::kProcess:
      return "process";
  }
  return "";
}

std::string ModelHeader(const std::string& name, Kind kind, std::string_view doc,
                        std::uint64_t seed) {
  return "// Synthetic LightRocks benchmark library. Not a real cell: do not deploy.\n"
         "// SPDX-License-Identifier: CC0-1.0\n"
         "//\n"
         "// " +
         name + Extension(kind) + ": " + std::string(doc) + ".\n" +
         "// Written by lr_gen_library (seed " + std::to_string(seed) + ").\n";
}

// ---------------------------------------------------------------------------------------------
// Class diagrams

struct Method {
  std::string_view interface_name;
  std::string_view stereotype;
  std::string_view name;
  std::vector<std::pair<std::string_view, std::string_view>> args;  // type, parameter name
  std::string_view doc;
  std::vector<std::string_view> verbs;  // action name stems
  int weight;                           // relative frequency among actions
};

const std::vector<Method>& Methods() {
  static const std::vector<Method> methods = {
      {"Arm",
       "ptp",
       "ptp",
       {{"Pose", "target"}, {"Velocity", "speed"}},
       "moves the arm to a taught pose in joint space",
       {"MoveTo", "Approach", "Retract", "Transfer", "GoHome"},
       25},
      {"Arm",
       "lin",
       "lin",
       {{"Pose", "target"}, {"Velocity", "speed"}},
       "moves the tool centre point on a straight line to a taught pose",
       {"MoveLinear", "Descend", "Lift", "Slide"},
       20},
      {"Arm",
       "compliant",
       "spin",
       {{"Angle", "angle"}, {"Torque", "maxTorque"}, {"RotationalStiffness", "stiffness"}},
       "turns the tool under compliance control until a torque limit",
       {"Spin", "Tighten", "Loosen", "Turn"},
       12},
      {"Arm",
       "compliant",
       "push",
       {{"Length", "distance"}, {"Force", "maxForce"}, {"Stiffness", "contactStiffness"}},
       "pushes along the tool axis until it feels contact",
       {"Push", "Press", "Probe"},
       10},
      {"Arm",
       "compliant",
       "insert",
       {{"Length", "depth"}, {"Force", "maxForce"}, {"Velocity", "speed"}},
       "inserts the held part under force control",
       {"Insert", "PegIn", "Seat"},
       10},
      {"Gripper",
       "grasp",
       "close",
       {{"Force", "force"}},
       "closes the gripper on a part",
       {"Grasp", "CloseGripper", "Pick"},
       13},
      {"Gripper",
       "release",
       "open",
       {},
       "opens the gripper and lets the part go",
       {"Release", "OpenGripper", "Drop"},
       10},
  };
  return methods;
}

std::string RobotDiagram() {
  std::string text;
  text += "// Robot API of the synthetic benchmark platform: one arm with force/torque sensing\n";
  text += "// and a parallel gripper. Written by lr_gen_library.\n";
  text += "package robot;\n\n";
  text += "<<robot>> classdiagram Robot {\n";
  for (std::string_view iface : {std::string_view("Arm"), std::string_view("Gripper")}) {
    text += "  interface " + std::string(iface) + " {\n";
    for (const Method& m : Methods()) {
      if (m.interface_name != iface) continue;
      text += "    // " + std::string(m.doc) + "\n";
      text += "    <<" + std::string(m.stereotype) + ">> void " + std::string(m.name) + "(";
      for (std::size_t i = 0; i < m.args.size(); ++i) {
        if (i > 0) text += ", ";
        text += std::string(m.args[i].first) + " " + std::string(m.args[i].second);
      }
      text += ");\n";
    }
    if (iface == "Arm") {
      text +=
          "    <<sensor>> Torque torque();\n"
          "    <<sensor>> Force externalForce();\n"
          "    <<sensor>> Angle rotated();\n"
          "    <<sensor>> Length travelled();\n"
          "    <<sensor>> boolean inContact();\n"
          "    <<sensor>> boolean targetReached();\n";
    } else {
      text +=
          "    <<sensor>> boolean holding();\n"
          "    <<sensor>> Length width();\n";
    }
    text += "  }\n";
  }
  text += "}\n";
  return text;
}

std::string DomainDiagram() {
  return "// Domain types of the synthetic benchmark library. Written by lr_gen_library.\n"
         "package domain;\n"
         "\n"
         "classdiagram Domain {\n"
         "  interface Workpiece {\n"
         "    Mass mass();\n"
         "    Length height();\n"
         "  }\n"
         "  interface Screw extends Workpiece {\n"
         "    Length shaftLength();\n"
         "    Torque nominalTorque();\n"
         "  }\n"
         "  interface Fixture {\n"
         "    boolean occupied();\n"
         "    Pose slot(int index);\n"
         "  }\n"
         "  interface Conveyor {\n"
         "    Velocity beltSpeed();\n"
         "    void advance(Length distance);\n"
         "  }\n"
         "  interface Marker;\n"
         "}\n";
}

// ---------------------------------------------------------------------------------------------
// Actions

struct RuleTemplate {
  std::string_view name;  // exit name (unused for entries)
  std::string_view doc;
  std::function<std::string()> condition;
};

// Collects the parameters of one action as its execution and rules refer to them, so that every
// declared parameter is used.
class ActionBuilder {
 public:
  ActionBuilder(Rng& rng, int quantity_budget) : rng_(rng), budget_(quantity_budget) {}

  // `name` as a parameter if it is declared or may still be declared (when `prefer_param`),
  // else a literal of its type.
  std::string Ref(std::string_view name, bool prefer_param) {
    for (const Param& p : params_) {
      if (p.name == name) return p.name;
    }
    const QuantityName& q = LookUpQuantity(name);
    if (prefer_param && static_cast<int>(params_.size()) < budget_) {
      Param p{std::string(q.type), std::string(name), "", false};
      if (q.type != "Pose") p.default_value = Literal(rng_, q.type);
      params_.push_back(p);
      return p.name;
    }
    return Literal(rng_, q.type);
  }
  // A parameter the method works with: declared whenever the budget allows.
  std::string Arg(std::string_view name) { return Ref(name, true); }
  // A threshold that is a parameter about half of the time.
  std::string Threshold(std::string_view name) { return Ref(name, rng_.Chance(45)); }
  std::string Lit(std::string_view type) { return Literal(rng_, type); }

  bool empty() const { return params_.empty(); }
  const std::vector<Param>& params() const { return params_; }

 private:
  Rng& rng_;
  int budget_;
  std::vector<Param> params_;
};

std::vector<RuleTemplate> ExitPool(const Method& m, ActionBuilder& b, Rng& rng) {
  auto force = [&b] { return b.Threshold("forceLimit"); };
  auto torque = [&b] { return b.Threshold("torqueLimit"); };
  auto tol = [&b] { return b.Threshold("tolerance"); };
  if (m.name == "ptp" || m.name == "lin") {
    return {
        {"reached", "the motion arrived at its target",
         [&rng, force] {
           if (rng.Chance(50)) return std::string("arm.targetReached()");
           return "arm.targetReached() && arm.externalForce() < " + force();
         }},
        {"collided", "an unexpected contact force stopped the motion",
         [force] { return "arm.externalForce() >= " + force(); }},
        {"blocked", "the arm touches something and stopped short",
         [] { return std::string("!arm.targetReached() && arm.inContact()"); }},
        {"overloaded", "a joint torque exceeded its limit",
         [torque] { return "arm.torque() > " + torque(); }},
        {"stopped", "the motion ended before the target",
         [] { return std::string("!arm.targetReached()"); }},
        {"touched", "contact was felt on the way",
         [force] { return "arm.inContact() || arm.externalForce() > " + force(); }},
    };
  }
  if (m.name == "spin") {
    return {
        {"tightened", "the torque limit was reached",
         [&b] { return "arm.torque() >= " + b.Arg("maxTorque"); }},
        {"notTightened", "the full rotation passed without reaching the torque",
         [&b] {
           return "arm.rotated() >= " + b.Arg("angle") + " && arm.torque() < " + b.Arg("maxTorque");
         }},
        {"pushed", "the tool was pushed away from the part",
         [force] { return "arm.externalForce() >= " + force(); }},
        {"pulled", "the tool was pulled towards the part",
         [force] { return "arm.externalForce() <= -" + force(); }},
        {"slipped", "the tool lost contact early",
         [&b] { return "arm.rotated() < " + b.Arg("angle") + " / 2 && !arm.inContact()"; }},
        {"overturned", "the rotation overshot",
         [&b] { return "arm.rotated() > " + b.Arg("angle") + " + " + b.Lit("Angle"); }},
    };
  }
  if (m.name == "push") {
    return {
        {"contact", "the expected contact force built up",
         [&b] { return "arm.externalForce() >= " + b.Arg("maxForce"); }},
        {"noContact", "the full distance passed without contact",
         [&b] { return "arm.travelled() >= " + b.Arg("distance") + " && !arm.inContact()"; }},
        {"stuck", "contact came too early",
         [&b, tol] {
           return "arm.travelled() < " + b.Arg("distance") + " - " + tol() + " && arm.inContact()";
         }},
        {"slipped", "contact without force: the tool slid off",
         [&b] { return "arm.inContact() && arm.externalForce() < " + b.Lit("Force"); }},
        {"overloaded", "a joint torque exceeded its limit",
         [torque] { return "arm.torque() > " + torque(); }},
    };
  }
  if (m.name == "insert") {
    return {
        {"inserted", "the part reached its depth",
         [&b] { return "arm.travelled() >= " + b.Arg("depth"); }},
        {"jammed", "the part got stuck on the way",
         [&b] {
           return "arm.externalForce() >= " + b.Arg("maxForce") + " && arm.travelled() < " +
                  b.Arg("depth");
         }},
        {"tilted", "the part tilted in the hole",
         [torque] { return "arm.torque() > " + torque(); }},
        {"missed", "the part passed the hole without contact",
         [&b, tol] {
           return "!arm.inContact() && arm.travelled() >= " + b.Arg("depth") + " + " + tol();
         }},
        {"shallow", "the part stopped short of its depth",
         [&b, tol] { return "arm.travelled() < " + b.Arg("depth") + " - " + tol(); }},
    };
  }
  if (m.name == "close") {
    return {
        {"closed", "a part is held",
         [&b, &rng] {
           if (rng.Chance(60)) return std::string("gripper.holding()");
           return "gripper.holding() && gripper.width() >= " + b.Arg("minWidth");
         }},
        {"empty", "the jaws closed on nothing", [] { return std::string("!gripper.holding()"); }},
        {"wrongPart", "the held part is too small",
         [&b] { return "gripper.holding() && gripper.width() < " + b.Arg("minWidth"); }},
        {"tooWide", "the held part is too large",
         [&b] { return "gripper.holding() && gripper.width() > " + b.Lit("Length"); }},
        {"fumbled", "the jaws stopped without a grip",
         [] { return std::string("!gripper.holding() && gripper.width() > 0"); }},
    };
  }
  // open
  return {
      {"opened", "the jaws are open and nothing is held",
       [&b] { return "!gripper.holding() && gripper.width() >= " + b.Arg("minWidth"); }},
      {"stuck", "the part is still held", [] { return std::string("gripper.holding()"); }},
      {"partlyOpen", "the jaws did not open fully",
       [&b] { return "gripper.width() < " + b.Arg("minWidth"); }},
      {"dropped", "the part fell while the jaws were opening",
       [&b] { return "!gripper.holding() && gripper.width() < " + b.Lit("Length"); }},
      {"jammed", "the jaws jammed on the part",
       [&b] { return "gripper.holding() && gripper.width() > " + b.Lit("Length"); }},
  };
}

std::vector<RuleTemplate> EntryPool(const Method& m, ActionBuilder& b) {
  if (m.interface_name == "Arm") {
    return {
        {"", "no contact force before the motion",
         [&b] { return "arm.externalForce() < " + b.Threshold("forceLimit"); }},
        {"", "the tool is free", [] { return std::string("!arm.inContact()"); }},
        {"", "the joints are not loaded",
         [&b] { return "arm.torque() < " + b.Threshold("torqueLimit"); }},
    };
  }
  if (m.name == "close") {
    return {
        {"", "nothing is held yet", [] { return std::string("!gripper.holding()"); }},
        {"", "the jaws are open wide enough",
         [&b] { return "gripper.width() >= " + b.Threshold("minWidth"); }},
    };
  }
  return {
      {"", "something is held or the jaws are nearly closed",
       [&b] { return "gripper.holding() || gripper.width() < " + b.Threshold("minWidth"); }},
  };
}

// Extra exits for the scaling benchmark, where actions have up to 10 outcomes: bands of a sensor.
std::string BandCondition(const Method& m, ActionBuilder& b, Rng& rng) {
  if (m.interface_name == "Gripper") {
    return "gripper.width() >= " + b.Lit("Length") + " && gripper.width() < " + b.Lit("Length");
  }
  switch (rng.Below(4)) {
    case 0:
      return "arm.torque() > " + b.Lit("Torque") + " && !arm.inContact()";
    case 1:
      return "arm.externalForce() >= " + b.Lit("Force") + " || arm.torque() >= " + b.Lit("Torque");
    case 2:
      return "arm.travelled() < " + b.Lit("Length") + " && arm.inContact()";
    default:
      return "arm.rotated() >= " + b.Lit("Angle") + " && arm.externalForce() < " + b.Lit("Force");
  }
}

const Method& PickMethod(Rng& rng) {
  int total = 0;
  for (const Method& m : Methods()) total += m.weight;
  int roll = rng.Below(total);
  for (const Method& m : Methods()) {
    if (roll < m.weight) return m;
    roll -= m.weight;
  }
  return Methods().front();
}

// Splits `units` among `count` outcomes, each at least one unit, the first the most likely.
std::vector<int> SplitUnits(Rng& rng, int count, int units) {
  std::vector<int> share(static_cast<std::size_t>(count), 1);
  for (int u = count; u < units; ++u) {
    ++share[static_cast<std::size_t>(rng.Chance(55) ? 0 : rng.Below(count))];
  }
  return share;
}

std::string Probability(int share, int units) { return Fixed(share * (10000 / units), 4); }

std::string ParamDoc(const Param& p) {
  if (p.robot) return p.type == "Arm" ? "the manipulator" : "the gripper";
  for (const QuantityName& q : kQuantityNames) {
    if (q.name == p.name) return std::string(q.doc);
    if (q.alias == p.name) return "supplies `" + std::string(q.name) + "`: " + std::string(q.doc);
  }
  return p.name;
}

void AppendParameters(std::string& text, const std::vector<Param>& params, Rng& rng,
                      int doc_percent) {
  if (params.empty()) return;
  text += "  parameters {\n";
  for (const Param& p : params) {
    if (rng.Chance(doc_percent)) text += "    // " + ParamDoc(p) + "\n";
    text += "    " + p.type + " " + p.name;
    if (p.HasDefault()) text += " = " + p.default_value;
    text += ";\n";
  }
  text += "  }\n";
}

// Writes the rule, broken after `&&` / `||` when it is long.
void AppendRule(std::string& text, const std::string& head, const std::string& condition,
                Rng& rng) {
  const std::size_t split =
      condition.find(" && ") != std::string::npos ? condition.find(" && ") : condition.find(" || ");
  if (split != std::string::npos && head.size() + condition.size() > 60 && rng.Chance(60)) {
    text += "  " + head + "\n      " + condition.substr(0, split) + "\n      " +
            condition.substr(split + 1) + ";\n";
  } else {
    text += "  " + head + " " + condition + ";\n";
  }
}

struct ActionOptions {
  int min_exits = 1;
  int max_exits = 5;
};

Model MakeAction(Rng& rng, const Method& method, const std::string& name,
                 const std::string& package, const ActionOptions& options, std::uint64_t seed,
                 std::string& text) {
  const bool arm = method.interface_name == "Arm";
  const std::string robot_var = arm ? "arm" : "gripper";
  ActionBuilder b(rng, kMaxActionQuantityParams);

  // Execution: the single robot API call.
  std::string call = robot_var + "." + std::string(method.name) + "(";
  for (std::size_t i = 0; i < method.args.size(); ++i) {
    if (i > 0) call += ", ";
    const auto& [type, arg_name] = method.args[i];
    if (type == "Pose") {
      call += rng.Chance(90) ? b.Arg(arg_name) : TaughtPose(rng);
    } else {
      call += b.Ref(arg_name, b.empty() || rng.Chance(80));
    }
  }
  call += ")";

  // Entry rules.
  std::vector<std::pair<std::string, std::string>> entries;  // doc, condition
  {
    std::vector<RuleTemplate> pool = EntryPool(method, b);
    const int roll = rng.Below(100);
    int count = roll < 40 ? 0 : roll < 85 ? 1 : 2;
    count = std::min(count, static_cast<int>(pool.size()));
    std::vector<int> chosen;
    while (static_cast<int>(chosen.size()) < count) {
      const int k = rng.Below(pool.size());
      if (std::find(chosen.begin(), chosen.end(), k) == chosen.end()) chosen.push_back(k);
    }
    std::sort(chosen.begin(), chosen.end());
    for (int k : chosen) {
      const RuleTemplate& t = pool[static_cast<std::size_t>(k)];
      entries.emplace_back(std::string(t.doc), t.condition());
    }
  }

  // Exit rules: the primary outcome first, then a few of the others in pool order.
  struct Exit {
    std::string name, doc, condition;
  };
  std::vector<Exit> exits;
  {
    std::vector<RuleTemplate> pool = ExitPool(method, b, rng);
    // Slightly more exits than uniform: real actions rarely have only one outcome.
    int count = rng.Range(options.min_exits, options.max_exits);
    if (rng.Chance(50)) count = std::max(count, rng.Range(options.min_exits, options.max_exits));
    std::vector<bool> take(pool.size(), false);
    take[0] = true;
    int taken = 1;
    const int from_pool = std::min(count, static_cast<int>(pool.size()));
    while (taken < from_pool) {
      const int k = rng.Range(1, static_cast<int>(pool.size()) - 1);
      if (!take[static_cast<std::size_t>(k)]) {
        take[static_cast<std::size_t>(k)] = true;
        ++taken;
      }
    }
    for (std::size_t k = 0; k < pool.size(); ++k) {
      if (take[k])
        exits.push_back({std::string(pool[k].name), std::string(pool[k].doc), pool[k].condition()});
    }
    for (int band = 1; static_cast<int>(exits.size()) < count; ++band) {
      exits.push_back({"band" + std::to_string(band), "sensor band " + std::to_string(band),
                       BandCondition(method, b, rng)});
    }
  }

  Model model;
  model.kind = Kind::kAction;
  model.name = name;
  model.package = package;
  model.params.push_back(Param{std::string(method.interface_name), robot_var, "", true});
  for (const Param& p : b.params()) model.params.push_back(p);
  for (const Exit& e : exits) model.outcomes.push_back(e.name);

  const bool likelihoods = rng.Chance(50);
  const int units = exits.size() <= 8 ? 8 : 16;
  const std::vector<int> shares = SplitUnits(rng, static_cast<int>(exits.size()), units);

  text = ModelHeader(name, Kind::kAction, method.doc, seed);
  text += "package " + package + ";\n\n";
  text += "import robot.Robot;\n\n";
  if (rng.Chance(70)) {
    std::size_t width = 0;
    for (const Exit& e : exits) width = std::max(width, e.name.size());
    for (const Param& p : model.params) width = std::max(width, p.name.size());
    text += "/**\n * " + name + " " + std::string(method.doc) + ".\n *\n * Parameters:\n";
    for (const Param& p : model.params) {
      text += " *   " + p.name + std::string(width + 2 - p.name.size(), ' ') + ParamDoc(p) + "\n";
    }
    text += " *\n * Outcomes, checked in order:\n";
    for (const Exit& e : exits) {
      text += " *   " + e.name + std::string(width + 2 - e.name.size(), ' ') + e.doc + "\n";
    }
    text += " */\n";
  } else if (rng.Chance(50)) {
    text += "/* Outcomes:";
    for (const Exit& e : exits) text += " " + e.name;
    text += ".\n   Exits are checked in order; the first that holds is the outcome. */\n";
  }
  text += "action " + name + " {\n";
  AppendParameters(text, model.params, rng, 70);
  text += "\n  execution {\n    " + call + ";\n  }\n\n";
  const bool spacious = rng.Chance(50);  // a blank line between documented rules
  for (const auto& [doc, condition] : entries) {
    if (rng.Chance(60)) text += "  // precondition: " + doc + "\n";
    AppendRule(text, "entry:", condition, rng);
  }
  if (!entries.empty()) text += "\n";
  for (std::size_t i = 0; i < exits.size(); ++i) {
    if (rng.Chance(65)) {
      if (spacious && i > 0) text += "\n";
      text += "  // " + exits[i].doc + "\n";
    }
    std::string head = "exit " + exits[i].name;
    if (likelihoods) head += " (p = " + Probability(shares[i], units) + ")";
    AppendRule(text, head + ":", exits[i].condition, rng);
  }
  if (!arm && rng.Chance(50)) text += "\n  duration " + Literal(rng, "Duration") + ";\n";
  text += "}\n";
  return model;
}

// ---------------------------------------------------------------------------------------------
// Nets (skills, tasks, processes)

constexpr int kUnset = -1000000000;
int OutcomeTarget(int outcome) { return -outcome - 1; }
bool IsOutcomeTarget(int target) { return target < 0 && target != kUnset; }
int OutcomeIndex(int target) { return -target - 1; }

struct Assign {
  std::string param;
  std::string value;
};

struct Transition {
  int source = -1;  // node index, -1 for start
  int outcome = -1;
  int target = kUnset;  // node index >= 0, or OutcomeTarget(k)
  std::vector<Assign> assigns;
};

struct NetParam {
  Param param;
  std::string feeds;   // name of the node parameter it supplies
  bool alias = false;  // supplies it by assignment instead of by propagation
  bool used = false;
};

struct NetShape {
  int chain_percent = 70;         // tree parent is the previous node
  int window = 12;                // how far edges reach
  int back_percent = 2;           // a spare outcome loops back (retry)
  int forward_node_percent = 35;  // a spare outcome continues at a later node
  bool with_params = true;
};

struct NetPlan {
  std::vector<int> nodes;  // model indices
  std::vector<std::string> outcomes;
  std::vector<NetParam> params;
  std::vector<Transition> transitions;  // start first, then by node and outcome
};

int FailureOutcome(Rng& rng, int outcome_count) {
  if (outcome_count >= 2 && rng.Chance(80)) return rng.Range(1, outcome_count - 1);
  return rng.Below(outcome_count);
}

// Plans a well-formed net: every node reachable from start, every outcome of every node handled
// by exactly one transition, every declared outcome reachable, an outcome reachable from every
// node, every parameter without default assigned or propagated, every net parameter used.
NetPlan PlanNet(Rng& rng, const std::vector<Model>& models, std::vector<int> nodes,
                const std::vector<std::string>& outcome_names, const NetShape& shape) {
  NetPlan plan;
  plan.nodes = std::move(nodes);
  const int n = static_cast<int>(plan.nodes.size());
  auto outcomes_of = [&](int node) -> const std::vector<std::string>& {
    return models[static_cast<std::size_t>(plan.nodes[static_cast<std::size_t>(node)])].outcomes;
  };
  std::vector<std::vector<int>> target(static_cast<std::size_t>(n));
  long total_slots = 0;
  for (int i = 0; i < n; ++i) {
    target[static_cast<std::size_t>(i)].assign(outcomes_of(i).size(), kUnset);
    total_slots += static_cast<long>(outcomes_of(i).size());
  }
  auto slots = [&](int i) -> std::vector<int>& { return target[static_cast<std::size_t>(i)]; };
  auto has_free = [&](int i) {
    return std::find(slots(i).begin(), slots(i).end(), kUnset) != slots(i).end();
  };

  // A spanning tree of forward edges makes every node reachable. The previous node never has a
  // child yet when node j is attached, so it always has a free outcome.
  for (int j = 1; j < n; ++j) {
    int parent = j - 1;
    if (!rng.Chance(shape.chain_percent)) {
      const int candidate = rng.Range(std::max(0, j - shape.window), j - 1);
      if (has_free(candidate)) parent = candidate;
    }
    std::vector<int> free;
    for (std::size_t s = 0; s < slots(parent).size(); ++s) {
      if (slots(parent)[s] == kUnset) free.push_back(static_cast<int>(s));
    }
    const int s = rng.Chance(70) ? free.front() : rng.Pick(free);
    slots(parent)[static_cast<std::size_t>(s)] = j;
  }

  // Declared outcomes: as many as there are spare node outcomes to reach them.
  const long spare = total_slots - (n - 1);
  const int k = static_cast<int>(std::min<long>(static_cast<long>(outcome_names.size()), spare));
  plan.outcomes.assign(outcome_names.begin(), outcome_names.begin() + k);
  slots(n - 1)[0] = OutcomeTarget(0);  // the last node has no child: its primary outcome ends
  {
    std::vector<std::pair<int, int>> free;
    for (int i = 0; i < n; ++i) {
      for (std::size_t s = 0; s < slots(i).size(); ++s) {
        if (slots(i)[s] == kUnset) free.emplace_back(i, static_cast<int>(s));
      }
    }
    for (int q = 1; q < k; ++q) {
      const int pick = rng.Below(free.size());
      const auto [i, s] = free[static_cast<std::size_t>(pick)];
      slots(i)[static_cast<std::size_t>(s)] = OutcomeTarget(q);
      free[static_cast<std::size_t>(pick)] = free.back();
      free.pop_back();
    }
  }

  // A node without a forward edge has no outcome assigned at all: give it one, so that a net
  // outcome is reachable from every node (by induction from the last node backwards).
  auto forward_target = [&](int i) {
    if (i < n - 1 && rng.Chance(shape.forward_node_percent)) {
      return rng.Range(i + 1, std::min(n - 1, i + shape.window));
    }
    return OutcomeTarget(FailureOutcome(rng, k));
  };
  for (int i = 0; i < n; ++i) {
    bool forward = false;
    for (int t : slots(i)) forward = forward || IsOutcomeTarget(t) || t > i;
    if (!forward) slots(i)[0] = forward_target(i);
  }
  // The remaining outcomes: mostly to a failure outcome, sometimes on, rarely back (retry).
  for (int i = 0; i < n; ++i) {
    for (int& t : slots(i)) {
      if (t != kUnset) continue;
      if (rng.Chance(shape.back_percent)) {
        t = rng.Range(std::max(0, i - shape.window), i);
      } else {
        t = forward_target(i);
      }
    }
  }

  plan.transitions.push_back(Transition{-1, -1, 0, {}});
  for (int i = 0; i < n; ++i) {
    for (std::size_t s = 0; s < slots(i).size(); ++s) {
      plan.transitions.push_back(Transition{i, static_cast<int>(s), slots(i)[s], {}});
    }
  }

  // Net parameters: drawn from the parameters of the nodes, by same name (propagated) or as an
  // alias that a transition assigns.
  if (shape.with_params) {
    std::vector<Param> node_params;
    for (int model_index : plan.nodes) {
      for (const Param& p : models[static_cast<std::size_t>(model_index)].params) {
        if (p.robot) continue;
        const bool seen = std::any_of(node_params.begin(), node_params.end(),
                                      [&](const Param& q) { return q.name == p.name; });
        if (!seen) node_params.push_back(p);
      }
    }
    // A net parameter name is declared once, whether it propagates or is an alias.
    auto taken = [&](std::string_view name) {
      return std::any_of(plan.params.begin(), plan.params.end(),
                         [&](const NetParam& np) { return np.param.name == name; }) ||
             std::any_of(node_params.begin(), node_params.end(),
                         [&](const Param& q) { return q.name == name; });
    };
    for (const Param& p : node_params) {
      if (static_cast<int>(plan.params.size()) >= kMaxNetParams) break;
      if (!p.HasDefault()) {
        if (rng.Chance(35))
          plan.params.push_back({Param{p.type, p.name, "", false}, p.name, false});
        continue;
      }
      const int roll = rng.Below(100);
      if (roll < 12) {
        plan.params.push_back({Param{p.type, p.name, Literal(rng, p.type), false}, p.name, false});
      } else if (roll < 22) {
        bool base = false;
        for (const QuantityName& q : kQuantityNames) base = base || q.name == p.name;
        if (base && !LookUpQuantity(p.name).alias.empty() &&
            !taken(LookUpQuantity(p.name).alias)) {
          const std::string alias(LookUpQuantity(p.name).alias);
          plan.params.push_back({Param{p.type, alias, Literal(rng, p.type), false}, p.name, true});
        }
      }
    }
  }
  auto same_name = [&](const std::string& name) -> NetParam* {
    for (NetParam& np : plan.params) {
      if (!np.alias && np.param.name == name) return &np;
    }
    return nullptr;
  };
  auto alias_for = [&](const std::string& name) -> NetParam* {
    for (NetParam& np : plan.params) {
      if (np.alias && np.feeds == name) return &np;
    }
    return nullptr;
  };

  // Assignments on every transition into a node.
  for (Transition& t : plan.transitions) {
    if (t.target < 0) continue;
    const Model& m =
        models[static_cast<std::size_t>(plan.nodes[static_cast<std::size_t>(t.target)])];
    for (const Param& p : m.params) {
      if (p.robot) continue;
      NetParam* same = same_name(p.name);
      NetParam* alias = alias_for(p.name);
      if (same != nullptr && rng.Chance(p.HasDefault() ? 90 : 80)) {
        same->used = true;  // propagated
      } else if (alias != nullptr && rng.Chance(60)) {
        t.assigns.push_back({p.name, alias->param.name});
        alias->used = true;
      } else if (!p.HasDefault() || rng.Chance(10)) {
        t.assigns.push_back({p.name, Literal(rng, p.type)});
      }
    }
  }
  // Make sure every net parameter is used at least once.
  for (NetParam& np : plan.params) {
    if (np.used) continue;
    for (Transition& t : plan.transitions) {
      if (t.target < 0) continue;
      const Model& m =
          models[static_cast<std::size_t>(plan.nodes[static_cast<std::size_t>(t.target)])];
      const bool has = std::any_of(m.params.begin(), m.params.end(),
                                   [&](const Param& p) { return p.name == np.feeds; });
      if (!has) continue;
      auto it = std::find_if(t.assigns.begin(), t.assigns.end(),
                             [&](const Assign& a) { return a.param == np.feeds; });
      if (np.alias) {
        if (it != t.assigns.end()) {
          it->value = np.param.name;
        } else {
          t.assigns.push_back({np.feeds, np.param.name});
        }
      } else if (it != t.assigns.end()) {
        t.assigns.erase(it);
      }
      np.used = true;
      break;
    }
  }
  return plan;
}

std::string TransitionLine(const NetPlan& plan, const std::vector<std::string>& sources, int target,
                           const std::vector<Assign>& assigns) {
  std::string line = "  ";
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (i > 0) line += ", ";
    line += sources[i];
  }
  line += " -> ";
  line += IsOutcomeTarget(target) ? plan.outcomes[static_cast<std::size_t>(OutcomeIndex(target))]
                                  : "n" + std::to_string(target);
  if (!assigns.empty()) {
    line += " (";
    for (std::size_t i = 0; i < assigns.size(); ++i) {
      if (i > 0) line += ", ";
      line += assigns[i].param + " = " + assigns[i].value;
    }
    line += ")";
  }
  return line + ";\n";
}

// The net's text after the header: parameters, outcomes, nodes, transitions.
std::string NetBody(Rng& rng, Kind kind, const std::string& name, const NetPlan& plan,
                    const std::vector<Model>& models, const std::vector<std::string>& node_types) {
  std::string text;
  if (plan.nodes.size() <= 50 && rng.Chance(80)) {
    text += "/**\n * " + name + " runs " + std::to_string(plan.nodes.size()) + " steps:\n";
    for (std::size_t i = 0; i < plan.nodes.size(); ++i) {
      text += " *   n" + std::to_string(i) + (i < 10 ? "   " : "  ") + node_types[i] + "\n";
    }
    text += " * and ends with ";
    for (std::size_t i = 0; i < plan.outcomes.size(); ++i) {
      text += (i == 0 ? "" : i + 1 == plan.outcomes.size() ? " or " : ", ") + plan.outcomes[i];
    }
    text += ".\n";
    if (!plan.params.empty()) {
      text += " *\n * Parameters:\n";
      for (const NetParam& np : plan.params) {
        text += " *   " + np.param.name + ": " + ParamDoc(np.param) + "\n";
      }
    }
    text += " */\n";
  }
  text += Keyword(kind) + " " + name + " {\n";
  std::vector<Param> params;
  for (const NetParam& np : plan.params) params.push_back(np.param);
  AppendParameters(text, params, rng, 40);
  text += "  outcomes ";
  for (std::size_t i = 0; i < plan.outcomes.size(); ++i) {
    if (i > 0) text += ", ";
    text += plan.outcomes[i];
  }
  text += ";\n\n";
  for (std::size_t i = 0; i < plan.nodes.size(); ++i) {
    text += "  " + node_types[i] + " n" + std::to_string(i) + ";\n";
  }
  text += "\n";

  // Outcomes that end the net may be collected at the end, as people write `a:x, b:y -> failed;`.
  const bool collect = rng.Chance(25);
  const bool grouped = rng.Chance(60);  // a blank line between the transitions of each node
  std::vector<std::vector<std::string>> collected(plan.outcomes.size());
  int current = -2;
  for (std::size_t ti = 0; ti < plan.transitions.size(); ++ti) {
    const Transition& t = plan.transitions[ti];
    const std::string source =
        t.source < 0
            ? "start"
            : "n" + std::to_string(t.source) + ":" +
                  models[static_cast<std::size_t>(plan.nodes[static_cast<std::size_t>(t.source)])]
                      .outcomes[static_cast<std::size_t>(t.outcome)];
    if (IsOutcomeTarget(t.target) && t.source >= 0) {
      const int q = OutcomeIndex(t.target);
      if (collect && (q > 0 || plan.outcomes.size() == 1)) {
        collected[static_cast<std::size_t>(q)].push_back(source);
        continue;
      }
    }
    if (t.source != current && t.source >= 0 && grouped) {
      text += "\n";
      if (rng.Chance(25)) {
        text += "  // after n" + std::to_string(t.source) + " (" +
                node_types[static_cast<std::size_t>(t.source)] + ")\n";
      }
    }
    current = t.source;
    if (t.target >= 0 && t.source >= t.target) text += "  // retry\n";
    text += TransitionLine(plan, {source}, t.target, t.assigns);
  }
  for (std::size_t q = 0; q < collected.size(); ++q) {
    if (collected[q].empty()) continue;
    // Short groups on one line, long ones in chunks.
    for (std::size_t from = 0; from < collected[q].size(); from += 4) {
      const std::size_t to = std::min(collected[q].size(), from + 4);
      std::vector<std::string> group(collected[q].begin() + static_cast<long>(from),
                                     collected[q].begin() + static_cast<long>(to));
      text += TransitionLine(plan, group, OutcomeTarget(static_cast<int>(q)), {});
    }
  }
  text += "}\n";
  return text;
}

// ---------------------------------------------------------------------------------------------
// Library mode

struct KindInfo {
  int percent;
  std::vector<std::string_view> stems;
  std::string_view doc;
  int min_nodes, max_nodes;
  int recent;  // "nearby" lower-layer models a node prefers
};

const std::array<KindInfo, 4>& KindInfos() {
  static const std::array<KindInfo, 4> infos = {
      KindInfo{60, {}, "", 0, 0, 0},
      KindInfo{25,
               {"Screwing", "PickAndPlace", "Fasten", "Align", "Stack", "Feed", "Join", "Insertion",
                "Regrasp", "Handover"},
               "a skill of the synthetic library: a net of actions",
               3,
               12,
               45},
      KindInfo{12,
               {"AssembleHousing", "MountCover", "PrepareFixture", "KitParts", "InspectSeam",
                "FitBearing", "RouteCable"},
               "a task of the synthetic library: a net of skills",
               2,
               8,
               20},
      KindInfo{3,
               {"GearboxLine", "PumpCell", "ValveAssembly", "MotorLine", "Palletizing"},
               "a process of the synthetic library: a net of tasks",
               2,
               6,
               10},
  };
  return infos;
}

// Keeps the kinds close to their target shares; a net kind only once its node kind exists.
Kind ChooseKind(int index, const std::array<int, 4>& counts) {
  int best = 0;
  long best_deficit = 0;
  bool found = false;
  for (int k = 0; k < 4; ++k) {
    if (k > 0 && counts[static_cast<std::size_t>(k - 1)] == 0) continue;
    const long deficit =
        static_cast<long>(index + 1) * KindInfos()[static_cast<std::size_t>(k)].percent -
        100L * counts[static_cast<std::size_t>(k)];
    if (!found || deficit > best_deficit) {
      best = k;
      best_deficit = deficit;
      found = true;
    }
  }
  return static_cast<Kind>(best);
}

std::vector<std::string> NetOutcomeNames(Rng& rng, Kind kind) {
  static const std::vector<std::vector<std::string>> one = {{"done"}, {"ok"}, {"finished"}};
  static const std::vector<std::vector<std::string>> two = {
      {"ok", "failed"},    {"ok", "failed"},      {"ok", "failed"},
      {"fixed", "failed"}, {"placed", "dropped"}, {"done", "aborted"}};
  static const std::vector<std::vector<std::string>> three = {
      {"ok", "retry", "failed"}, {"ok", "partial", "failed"}, {"fixed", "loose", "failed"}};
  const int roll = rng.Below(100);
  const int single = kind == Kind::kSkill ? 12 : 20;
  if (roll < single) return rng.Pick(one);
  if (roll < 82) return rng.Pick(two);
  return rng.Pick(three);
}

int PickNodeModel(Rng& rng, const std::vector<int>& pool, int recent) {
  if (rng.Chance(65)) {
    const int window = std::min(static_cast<int>(pool.size()), recent);
    return pool[pool.size() - 1 - static_cast<std::size_t>(rng.Below(window))];
  }
  return rng.Pick(pool);
}

struct Counts {
  std::array<int, 4> by_kind{};
};

void GenerateLibrary(Rng& rng, Writer& writer, int num_models, std::uint64_t seed, Counts& counts) {
  writer.Write("robot/Robot.cd", RobotDiagram());
  writer.Write("domain/Domain.cd", DomainDiagram());

  const int packages = std::max(1, (num_models + kModelsPerPackage - 1) / kModelsPerPackage);
  const int package_width = std::max(3, Digits(packages - 1));
  const int name_width = std::max(5, Digits(std::max(0, num_models - 1)));

  std::vector<Model> models;
  models.reserve(static_cast<std::size_t>(num_models));
  std::array<std::vector<int>, 4> by_kind;
  std::string text;
  for (int i = 0; i < num_models; ++i) {
    const Kind kind = ChooseKind(i, counts.by_kind);
    const KindInfo& info = KindInfos()[static_cast<std::size_t>(kind)];
    const std::string package = "lib.p" + Padded(i / kModelsPerPackage, package_width);
    Model model;
    if (kind == Kind::kAction) {
      const Method& method = PickMethod(rng);
      const std::string name = std::string(rng.Pick(method.verbs)) + Padded(i, name_width);
      model = MakeAction(rng, method, name, package, ActionOptions{}, seed, text);
    } else {
      model.kind = kind;
      model.name = std::string(rng.Pick(info.stems)) + Padded(i, name_width);
      model.package = package;
      const std::vector<int>& pool = by_kind[static_cast<std::size_t>(kind) - 1];
      const int node_count = rng.Range(info.min_nodes, info.max_nodes);
      std::vector<int> nodes;
      for (int j = 0; j < node_count; ++j) nodes.push_back(PickNodeModel(rng, pool, info.recent));

      NetShape shape;
      const NetPlan plan = PlanNet(rng, models, nodes, NetOutcomeNames(rng, kind), shape);
      for (const NetParam& np : plan.params) model.params.push_back(np.param);
      model.outcomes = plan.outcomes;

      // Imports: per foreign package a wildcard, single imports, or qualified names.
      std::vector<std::string> foreign;  // packages in first-use order
      for (int m : plan.nodes) {
        const std::string& p = models[static_cast<std::size_t>(m)].package;
        if (p != package && std::find(foreign.begin(), foreign.end(), p) == foreign.end()) {
          foreign.push_back(p);
        }
      }
      std::vector<int> mode(foreign.size());  // 0 wildcard, 1 single, 2 qualified
      for (int& md : mode) {
        const int roll = rng.Below(100);
        md = roll < 40 ? 0 : roll < 85 ? 1 : 2;
      }
      std::set<std::string> imports;
      std::vector<std::string> node_types;
      for (int m : plan.nodes) {
        const Model& node = models[static_cast<std::size_t>(m)];
        if (node.package == package) {
          node_types.push_back(node.name);
          continue;
        }
        const auto f = static_cast<std::size_t>(
            std::find(foreign.begin(), foreign.end(), node.package) - foreign.begin());
        if (mode[f] == 0) {
          imports.insert("import " + node.package + ".*;");
          node_types.push_back(node.name);
        } else if (mode[f] == 1) {
          imports.insert("import " + node.package + "." + node.name + ";");
          node_types.push_back(node.name);
        } else {
          node_types.push_back(node.package + "." + node.name);
        }
      }
      text = ModelHeader(model.name, kind, info.doc, seed);
      text += "package " + package + ";\n\n";
      for (const std::string& line : imports) text += line + "\n";
      if (!imports.empty()) text += "\n";
      text += NetBody(rng, kind, model.name, plan, models, node_types);
    }
    writer.Write(PackageFolder(package) + "/" + model.name + Extension(kind), text);
    ++counts.by_kind[static_cast<std::size_t>(kind)];
    by_kind[static_cast<std::size_t>(kind)].push_back(i);
    models.push_back(std::move(model));
  }
}

// ---------------------------------------------------------------------------------------------
// Net-size mode

void GenerateScaleNet(Rng& rng, Writer& writer, int node_count, int action_count,
                      std::uint64_t seed, Counts& counts) {
  writer.Write("robot/Robot.cd", RobotDiagram());
  const std::string package = "scale";
  const int width = std::max(3, Digits(action_count - 1));
  std::vector<Model> models;
  std::string text;
  for (int a = 0; a < action_count; ++a) {
    const std::string name = "ScaleAct" + Padded(a, width);
    const Method& method = PickMethod(rng);
    models.push_back(MakeAction(rng, method, name, package, ActionOptions{2, 10}, seed, text));
    writer.Write(package + "/" + name + ".action", text);
    ++counts.by_kind[static_cast<std::size_t>(Kind::kAction)];
  }
  std::vector<int> nodes;
  for (int j = 0; j < node_count; ++j) nodes.push_back(rng.Below(action_count));
  NetShape shape;
  shape.chain_percent = 85;
  shape.window = 64;
  shape.back_percent = 5;
  shape.forward_node_percent = 30;
  shape.with_params = false;
  const NetPlan plan = PlanNet(rng, models, nodes, {"ok", "failed", "aborted"}, shape);
  std::vector<std::string> node_types;
  for (int m : plan.nodes) node_types.push_back(models[static_cast<std::size_t>(m)].name);
  const std::string name = "Scale" + std::to_string(node_count);
  text = ModelHeader(name, Kind::kSkill, "one large skill for scaling the net analyses", seed);
  text += "package " + package + ";\n\n";
  text += NetBody(rng, Kind::kSkill, name, plan, models, node_types);
  writer.Write(package + "/" + name + ".skill", text);
  ++counts.by_kind[static_cast<std::size_t>(Kind::kSkill)];
}

// ---------------------------------------------------------------------------------------------
// Command line

[[noreturn]] void Usage(const std::string& problem) {
  std::cerr << "lr_gen_library: " << problem << "\n"
            << "usage: lr_gen_library OUT_DIR NUM_MODELS [--seed N] [--net-size N]\n";
  std::exit(2);
}

std::uint64_t ParseNumber(const std::string& text, const std::string& what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 18) {
    Usage(what + " must be a non-negative integer, got `" + text + "`");
  }
  return std::stoull(text);
}

// Refuses to write into a folder that holds anything but an earlier output of this program,
// whose generated folders it then removes, so that no stale model survives a smaller run.
void PrepareOutput(const fs::path& out) {
  if (!fs::exists(out)) {
    fs::create_directories(out);
    return;
  }
  if (!fs::is_directory(out)) throw std::runtime_error(out.string() + " is not a directory");
  if (fs::is_empty(out)) return;
  if (!fs::exists(out / kMarkerFile)) {
    throw std::runtime_error(out.string() +
                             " is not empty and was not written by lr_gen_library; "
                             "choose an empty or new folder");
  }
  for (const char* generated : {"robot", "domain", "lib", "scale"}) fs::remove_all(out / generated);
  fs::remove(out / kMarkerFile);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::uint64_t seed = 1;
  long net_size = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seed" || arg == "--net-size") {
      if (i + 1 >= argc) Usage(arg + " needs a value");
      const std::uint64_t value = ParseNumber(argv[++i], arg);
      if (arg == "--seed") {
        seed = value;
      } else {
        if (value < 1 || value > 10000000) Usage("--net-size must be in 1..10000000");
        net_size = static_cast<long>(value);
      }
    } else if (arg == "-h" || arg == "--help") {
      Usage("writes a synthetic LightRocks model library (see bench/README.md)");
    } else if (!arg.empty() && arg[0] == '-') {
      Usage("unknown option `" + arg + "`");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) Usage("expected OUT_DIR and NUM_MODELS");
  const std::uint64_t num_models = ParseNumber(positional[1], "NUM_MODELS");
  if (num_models > 10000000) Usage("NUM_MODELS must be at most 10000000");

  try {
    const fs::path out = positional[0];
    PrepareOutput(out);
    {
      std::ofstream marker(out / kMarkerFile, std::ios::binary);
      marker << "lr_gen_library output; this folder is replaced by the next run\n";
    }
    Rng rng(seed);
    Writer writer(out);
    Counts counts;
    int diagrams = 0;
    if (net_size > 0) {
      // NUM_MODELS caps the number of distinct actions the big skill draws its nodes from.
      const int actions = static_cast<int>(std::max<std::uint64_t>(
          1, std::min<std::uint64_t>(num_models, static_cast<std::uint64_t>(net_size))));
      GenerateScaleNet(rng, writer, static_cast<int>(net_size), actions, seed, counts);
      diagrams = 1;
    } else {
      GenerateLibrary(rng, writer, static_cast<int>(num_models), seed, counts);
      diagrams = 2;
    }
    const long models =
        diagrams + counts.by_kind[0] + counts.by_kind[1] + counts.by_kind[2] + counts.by_kind[3];
    std::cout << "models " << models << " (" << diagrams << " class diagrams, " << counts.by_kind[0]
              << " actions, " << counts.by_kind[1] << " skills, " << counts.by_kind[2] << " tasks, "
              << counts.by_kind[3] << " processes), files " << writer.files() << ", lines "
              << writer.lines() << ", bytes " << writer.bytes() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lr_gen_library: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
