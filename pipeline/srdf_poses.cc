#include "pipeline/srdf_poses.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <pugixml.hpp>
#include <set>
#include <sstream>

namespace lr {
namespace {

namespace fs = std::filesystem;

// The robot description reader's limit (verification/internal/urdf_loader.h,
// kMaxDescriptionBytes): a bigger SRDF is refused there (LR610), so it teaches nothing here.
constexpr std::uintmax_t kMaxSrdfBytes = std::uintmax_t{64} << 20;

// The SRDF's text as the verification reads it, or nullopt.
std::optional<std::string> ReadSrdf(const std::string& path, const SourceOverlays* overlays) {
  if (const std::string* overlay = overlays != nullptr ? overlays->Find(path) : nullptr) {
    if (overlay->size() > kMaxSrdfBytes) return std::nullopt;
    return *overlay;
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > kMaxSrdfBytes) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

std::vector<std::string> SrdfGroupStateNames(std::string_view text) {
  std::vector<std::string> names;
  pugi::xml_document xml;
  if (!xml.load_buffer(text.data(), text.size())) return names;
  std::set<std::string> seen;
  for (const pugi::xml_node element : xml.child("robot").children("group_state")) {
    const std::string name = element.attribute("name").as_string();
    if (!name.empty() && seen.insert(name).second) names.push_back(name);
  }
  return names;
}

void AddSrdfGroupStates(const ast::Workcell& workcell, const std::string& workcell_path,
                        const SourceOverlays* overlays, std::map<std::string, Span>& poses) {
  const ast::RobotItem* robot = nullptr;
  for (const ast::WorkcellItem& item : workcell.items) {
    if (const auto* r = std::get_if<ast::RobotItem>(&item.item)) robot = r;
  }
  if (robot == nullptr || !robot->srdf) return;
  // The path verification::BuildCell gives the SRDF reader.
  const std::string path = (fs::path(workcell_path).parent_path() / robot->srdf->value)
                               .lexically_normal()
                               .generic_string();
  const std::optional<std::string> text = ReadSrdf(path, overlays);
  if (!text) return;
  for (const std::string& name : SrdfGroupStateNames(*text)) {
    poses.try_emplace(name, robot->srdf_span);
  }
}

}  // namespace lr
