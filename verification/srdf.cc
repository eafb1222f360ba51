// A MoveIt SRDF beside the URDF: `<disable_collisions>` pairs (collision filters) and
// `<group_state>`s (named joint configurations). Each bad entry is reported at its SRDF line and
// left out; the robot stays usable, as MoveIt keeps loading a robot whose SRDF has a bad entry.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "verification/internal/urdf_loader.h"

namespace lr::verification::detail {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const RobotModel& model, bool links) {
  std::vector<std::string> names;
  if (links) {
    for (const Link& link : model.links) names.push_back(link.name);
  } else {
    for (const Joint& joint : model.joints) names.push_back(joint.name);
  }
  return names;
}

// A link or joint the URDF must have; false, reported, when it has not.
bool Known(XmlFile& file, const pugi::xml_node& element, const RobotModel& model,
           const std::string& name, bool link, const std::string& context) {
  const bool found = link ? model.FindLink(name) >= 0 : model.FindJoint(name) >= 0;
  if (found) return true;
  const char* what = link ? "link" : "joint";
  Diagnostic& d =
      file.Report(element, name.empty() ? context + " names no " + what
                                        : context + " names " + what + " `" + name +
                                              "`, which robot `" + model.name + "` does not have");
  if (const std::string close = ClosestName(name, Names(model, link)); !close.empty()) {
    d.help = "did you mean `" + close + "`?";
  }
  return false;
}

void ReadDisableCollisions(XmlFile& file, const pugi::xml_node& element, RobotModel& model) {
  const std::string a = element.attribute("link1").as_string();
  const std::string b = element.attribute("link2").as_string();
  const bool known_a = Known(file, element, model, a, true, "`<disable_collisions>`");
  const bool known_b = Known(file, element, model, b, true, "`<disable_collisions>`");
  if (!known_a || !known_b) return;
  model.filtered_pairs.push_back(
      {a, b, element.attribute("reason").as_string(), file.SpanOf(element)});
}

void ReadGroupState(XmlFile& file, const pugi::xml_node& element, RobotModel& model) {
  NamedState state;
  state.name = element.attribute("name").as_string();
  state.span = file.SpanOf(element);
  if (state.name.empty()) {
    file.Report(element, "`<group_state>` has no `name`");
    return;
  }
  const std::string context = "`<group_state name=\"" + state.name + "\">`";
  for (const pugi::xml_node joint : element.children("joint")) {
    const std::string name = joint.attribute("name").as_string();
    if (!Known(file, joint, model, name, false, context)) continue;
    const std::string text = joint.attribute("value").as_string();
    const std::optional<std::vector<double>> values = ParseNumbers(text);
    if (!values || values->size() != 1 || !std::isfinite((*values)[0])) {
      file.Report(joint, context + " gives joint `" + name + "` the value `" + text +
                             "`, which is not one finite number");
      continue;
    }
    state.values.emplace_back(name, (*values)[0]);
  }
  model.named_states.push_back(std::move(state));
}

}  // namespace

void ReadSrdf(const UrdfOptions& options, SourceManager& sources, DiagnosticSink& sink,
              RobotModel& model) {
  if (options.srdf_path.empty()) return;
  const Span at = options.srdf_referenced_at;
  const std::string normal = fs::path(options.srdf_path).lexically_normal().generic_string();
  auto too_big = [&](std::uintmax_t size) {
    sink.Report(Code::LR610, at,
                "SRDF `" + normal + "` has " + std::to_string(size) +
                    " bytes; descriptions of more than " +
                    std::to_string(kMaxDescriptionBytes >> 20) + " MiB are refused");
  };
  std::string text;
  if (const std::string* overlay =
          options.overlays != nullptr ? options.overlays->Find(normal) : nullptr) {
    if (overlay->size() > kMaxDescriptionBytes) return too_big(overlay->size());
    text = *overlay;
  } else {
    std::error_code ec;
    const bool regular = fs::is_regular_file(normal, ec);
    const std::uintmax_t size = regular ? fs::file_size(normal, ec) : 0;
    std::ifstream in(normal, std::ios::binary);
    if (!regular || !in) {
      sink.Report(Code::LR610, at, "cannot read SRDF `" + normal + "`");
      return;
    }
    if (size > kMaxDescriptionBytes) return too_big(size);
    std::stringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  XmlFile file(sources, sources.Add(normal, std::move(text)), sink, at,
               "the workcell names this SRDF here");
  pugi::xml_document xml;
  const pugi::xml_parse_result parsed = xml.load_buffer(file.text().data(), file.text().size());
  if (!parsed) {
    file.Report(file.SpanAt(static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, parsed.offset))),
                std::string("the SRDF is not well-formed XML: ") + parsed.description());
    return;
  }
  const pugi::xml_node robot = xml.child("robot");
  if (!robot) {
    file.Report(file.SpanAt(0), "the SRDF has no `<robot>` element");
    return;
  }
  for (const pugi::xml_node element : robot.children()) {
    const std::string kind = element.name();
    if (kind == "disable_collisions") ReadDisableCollisions(file, element, model);
    if (kind == "group_state") ReadGroupState(file, element, model);
  }
}

}  // namespace lr::verification::detail
