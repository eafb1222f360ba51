// Structure tests of the HTML report: the page is parsed as XML (it is written XHTML-compatible)
// and its elements are checked, not its bytes.
#include "reports/html/html_report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/report.h"
#include "reports/html/charts.h"
#include "reports/html/execution_view.h"
#include "reports/html/html_writer.h"

namespace lr {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = LR_SOURCE_DIR;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The page of the report `options` describes, gathered by the pipeline; `gate_passed` gets
// the gate's verdict (what `lightrocks report` exits with).
std::string RenderReport(const ReportOptions& options, bool* gate_passed = nullptr) {
  const ReportResult result = GatherReport(options);
  EXPECT_TRUE(result.ok()) << result.problem_message;
  for (const IoProblem& problem : result.run->io_problems) ADD_FAILURE() << problem.message;
  if (gate_passed != nullptr) *gate_passed = result.data.gate_passed;
  return html::RenderHtmlReport(result.data);
}

// The page of the report of `paths` (with `workcell` when given) against the shipped models.
std::string Report(std::vector<std::string> paths, const std::string& workcell,
                   bool* gate_passed = nullptr) {
  return RenderReport(ReportOptionsFor(std::move(paths), {kRoot + "/models"}, workcell),
                      gate_passed);
}

struct Page {
  pugi::xml_document doc;
  pugi::xml_parse_result parsed;
  explicit Page(const std::string& html) { parsed = doc.load_string(html.c_str()); }
  pugi::xpath_node_set All(const char* xpath) const { return doc.select_nodes(xpath); }
  pugi::xml_node One(const char* xpath) const { return doc.select_node(xpath).node(); }
};

std::size_t Count(const Page& page, const std::string& xpath) {
  return page.All(xpath.c_str()).size();
}

bool HasClass(pugi::xml_node node, const std::string& cls) {
  std::istringstream classes(node.attribute("class").value());
  for (std::string c; classes >> c;) {
    if (c == cls) return true;
  }
  return false;
}

// The diagram node (a Graphviz `g.node`) of `net` whose label's first line is `name`.
pugi::xml_node DiagramNode(const Page& page, const std::string& net_id, const std::string& name) {
  for (const pugi::xpath_node& n :
       page.All(("//div[@id='" + net_id + "']//*[local-name()='g' and contains(@class,'node')]")
                    .c_str())) {
    for (const pugi::xpath_node text : n.node().select_nodes(".//*[local-name()='text']")) {
      if (std::string(text.node().text().get()) == name) return n.node();
    }
  }
  return {};
}

std::string NetId(const Page& page, const std::string& qualified_name) {
  return page
      .One(("//div[@class='net' or @class='net hidden'][@data-name='" + qualified_name + "']")
               .c_str())
      .attribute("id")
      .value();
}

class ScrewingReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    html_ = new std::string(
        Report({kRoot + "/models/assembly/screwing", kRoot + "/models/cells/ScrewCell.workcell"},
               kRoot + "/models/cells/ScrewCell.workcell", &gate_passed_));
  }
  static void TearDownTestSuite() { delete html_; }
  static std::string* html_;
  static bool gate_passed_;
};
std::string* ScrewingReport::html_ = nullptr;
bool ScrewingReport::gate_passed_ = false;

TEST_F(ScrewingReport, IsWellFormedAndSelfContained) {
  Page page(*html_);
  ASSERT_TRUE(page.parsed) << page.parsed.description() << " at " << page.parsed.offset;
  EXPECT_TRUE(gate_passed_);
  // Nothing is loaded from elsewhere: no external scripts, styles, images or frames, and every
  // link stays inside the page.
  EXPECT_EQ(Count(page, "//*[@src]"), 0u);
  EXPECT_EQ(Count(page, "//*[local-name()='link']"), 0u);
  EXPECT_EQ(
      Count(page, "//*[local-name()='img' or local-name()='iframe' or local-name()='object']"), 0u);
  for (const pugi::xpath_node& a : page.All("//*[@href or @*[local-name()='href']]")) {
    std::string href = a.node().attribute("href").value();
    if (href.empty()) href = a.node().attribute("xlink:href").value();
    EXPECT_EQ(href.rfind('#', 0), 0u) << href;
  }
  EXPECT_EQ(html_->find("https://"), std::string::npos);
}

TEST_F(ScrewingReport, SummaryCountsTheFindings) {
  Page page(*html_);
  const std::size_t findings = Count(page, "//article[contains(@class,'finding')]");
  EXPECT_EQ(std::to_string(findings),
            page.One("//section[@id='findings']").attribute("data-count").value());
  std::size_t counted = 0;
  for (const char* id : {"count-errors", "count-warnings", "count-notes"}) {
    counted += std::stoul(page.One(("//td[@id='" + std::string(id) + "']").c_str()).text().get());
  }
  EXPECT_EQ(counted, findings);
  EXPECT_STREQ(page.One("//span[@id='verdict']").text().get(), "passed");
  // The screwing skill's unbounded retry loop is the one note of the case study.
  const pugi::xml_node lr409 = page.One("//article[@data-code='LR409']");
  ASSERT_TRUE(lr409);
  EXPECT_TRUE(lr409.select_node(".//pre[@class='excerpt']/mark"));
  EXPECT_GE(lr409.select_nodes(".//ol[@class='witness-path']/li").size(), 3u);
  EXPECT_TRUE(lr409.select_node(".//p[@class='help']"));
  // The configuration used is listed.
  bool clearance = false;
  for (const pugi::xpath_node& row : page.All("//table[@class='config']//tr")) {
    if (std::string(row.node().child("th").text().get()) == "minimum clearance") {
      clearance = std::string(row.node().child("td").text().get()) == "10 mm";
    }
  }
  EXPECT_TRUE(clearance);
}

TEST_F(ScrewingReport, DrawsEveryNetWithDrillDown) {
  Page page(*html_);
  // The four nets of the screwing package and the two skills of assembly.common they use.
  EXPECT_EQ(Count(page, "//section[@id='diagrams']/div[contains(@class,'net')]"), 6u);
  const std::string process = NetId(page, "assembly.screwing.ScrewAssembly");
  const std::string task = NetId(page, "assembly.screwing.GraspAndScrew");
  ASSERT_FALSE(process.empty());
  ASSERT_FALSE(task.empty());
  const pugi::xml_node first = DiagramNode(page, process, "first");
  ASSERT_TRUE(first);
  EXPECT_TRUE(HasClass(first, "kind-task"));
  // The bottom of the drill-down: an action node opens the action's source.
  const pugi::xml_node spin = DiagramNode(page, NetId(page, "assembly.screwing.Screwing"), "spin");
  ASSERT_TRUE(spin);
  const std::string action =
      std::string(spin.select_node(".//*[local-name()='a']").node().attribute("xlink:href").value())
          .substr(1);
  const pugi::xml_node panel = page.One(("//div[@id='" + action + "']").c_str());
  EXPECT_STREQ(panel.attribute("data-name").value(), "assembly.screwing.Spin");
  EXPECT_NE(std::string(panel.child("pre").text().get()).find("action Spin"), std::string::npos);
  // Clicking `first` opens the task's diagram.
  const pugi::xml_node link = first.select_node(".//*[local-name()='a']").node();
  EXPECT_EQ(std::string(link.attribute("xlink:href").value()), "#" + task);
  // start, two nodes, two outcomes; four transitions plus the start transition.
  EXPECT_EQ(
      page.All(("//div[@id='" + process + "']//*[local-name()='g' and contains(@class,'node')]")
                   .c_str())
          .size(),
      5u);
  EXPECT_EQ(
      page.All(("//div[@id='" + process + "']//*[local-name()='g' and contains(@class,'edge')]")
                   .c_str())
          .size(),
      5u);
  // The LR409 note is at the transition `regrasp:closed -> spin`; its source node shows it.
  const pugi::xml_node regrasp =
      DiagramNode(page, NetId(page, "assembly.screwing.Screwing"), "regrasp");
  ASSERT_TRUE(regrasp);
  EXPECT_TRUE(HasClass(regrasp, "sev-note"));
}

TEST_F(ScrewingReport, PoseAndMotionTablesWithClearancePlots) {
  Page page(*html_);
  std::set<std::string> poses;
  for (const pugi::xpath_node& row : page.All("//table[@class='poses']/tr[td]")) {
    poses.insert(row.node().child("td").text().get());
  }
  EXPECT_EQ(poses, (std::set<std::string>{"aboveScrew", "aboveThread", "graspScrew", "thread"}));
  const pugi::xpath_node_set motions = page.All("//table[@class='motions']/tr[td]");
  ASSERT_GT(motions.size(), 5u);
  // The first motion of the replayed run is a PTP from home, sampled 24 times.
  const pugi::xml_node approach = motions.first().node();
  EXPECT_STREQ(approach.child("td").text().get(), "first/pick/approach");
  const pugi::xml_node profile = approach.select_node(".//*[local-name()='polyline']").node();
  ASSERT_TRUE(profile);
  std::istringstream points(profile.attribute("points").value());
  std::size_t n = 0;
  for (std::string p; points >> p;) ++n;
  EXPECT_EQ(n, 24u);
}

TEST_F(ScrewingReport, ProbabilitiesAndExecutionView) {
  Page page(*html_);
  const pugi::xml_node process =
      page.One("//div[@class='net-probability'][@data-net='assembly.screwing.ScrewAssembly']");
  ASSERT_TRUE(process);
  EXPECT_EQ(process.select_nodes(".//*[local-name()='rect' and contains(@class,'bar')]").size(),
            2u);
  EXPECT_TRUE(page.One("//section[@id='probabilities']/*[local-name()='svg']"));  // cycle times
  // One replayed run of the process, with a slider over its steps and both projections.
  const pugi::xml_node trace = page.One("//div[@id='trace-0']");
  ASSERT_TRUE(trace);
  const std::size_t steps = std::stoul(trace.attribute("data-steps").value());
  EXPECT_GT(steps, 5u);
  EXPECT_EQ(std::stoul(page.One("//input[@id='slider-0']").attribute("max").value()), steps - 1);
  EXPECT_EQ(trace.select_nodes(".//ol[@class='steps']/li").size(), steps);
  EXPECT_TRUE(page.One("//button[@id='play-0']"));
  EXPECT_GT(page.All("//*[@id='top-0']//*[local-name()='path']").size(),
            2u);  // table, fixture, post
  EXPECT_GT(page.All("//*[@id='side-0']//*[local-name()='path']").size(), 2u);
  EXPECT_NE(html_->find("var LR_TRACES = ["), std::string::npos);
}

TEST_F(ScrewingReport, SameInputsSameBytes) {
  const std::string again =
      Report({kRoot + "/models/assembly/screwing", kRoot + "/models/cells/ScrewCell.workcell"},
             kRoot + "/models/cells/ScrewCell.workcell");
  EXPECT_TRUE(again == *html_);
}

// With `--scenario`, the replayed run follows it: the first pick misses, the retry succeeds.
TEST(HtmlReport, ReplaysAScenario) {
  const fs::path scenario = fs::temp_directory_path() / "lr_report_test_missed.scenario";
  std::ofstream(scenario) << "first/pick/grasp missed\nretry/pick/grasp grasped\n"
                             "retry/place/seat inContact\nretry/screwing/spin tightened\n";
  ReportOptions options = ReportOptionsFor(
      {kRoot + "/models/assembly/screwing", kRoot + "/models/cells/ScrewCell.workcell"},
      {kRoot + "/models"}, kRoot + "/models/cells/ScrewCell.workcell");
  options.scenario_path = scenario.string();
  bool gate_passed = false;
  Page page(RenderReport(options, &gate_passed));
  EXPECT_TRUE(gate_passed);
  ASSERT_TRUE(page.parsed);
  EXPECT_EQ(Count(page, "//article[@data-code='LR614']"), 0u);
  const std::string summary =
      page.One("//div[@id='trace-0']/p[@class='trace-summary']").text().get();
  EXPECT_NE(summary.find("scenario"), std::string::npos) << summary;
  EXPECT_NE(summary.find("ends with `assembled`"), std::string::npos) << summary;
  std::vector<std::string> steps;
  for (const pugi::xpath_node& li : page.All("//div[@id='trace-0']/ol[@class='steps']/li")) {
    steps.push_back(li.node().text().get());
  }
  auto has = [&](const std::string& step) {
    return std::any_of(steps.begin(), steps.end(),
                       [&](const std::string& s) { return s.find(step) != std::string::npos; });
  };
  EXPECT_TRUE(has("first/pick/grasp:missed"));
  EXPECT_TRUE(has("retry/pick/grasp:grasped"));
  EXPECT_TRUE(has("retry/screwing/spin:tightened"));
}

TEST(HtmlReport, FaultyLibraryMarksUnreachableNodesAndDeadTransitions) {
  bool gate_passed = true;
  const std::string html = Report({kRoot + "/models/examples/faulty"}, "", &gate_passed);
  Page page(html);
  ASSERT_TRUE(page.parsed) << page.parsed.description();
  EXPECT_FALSE(gate_passed);
  EXPECT_STREQ(page.One("//span[@id='verdict']").text().get(), "failed");
  const pugi::xml_node spare =
      DiagramNode(page, NetId(page, "examples.faulty.PlaceTwice"), "spare");
  ASSERT_TRUE(spare);
  EXPECT_TRUE(HasClass(spare, "unreachable"));
  EXPECT_TRUE(HasClass(spare, "sev-warning"));
  const std::string stuck = NetId(page, "examples.faulty.StuckTask");
  EXPECT_EQ(
      page.All(("//div[@id='" + stuck +
                "']//*[local-name()='g' and contains(@class,'edge') and contains(@class,'dead')]")
                   .c_str())
          .size(),
      1u);
  const pugi::xml_node grip = DiagramNode(page, NetId(page, "examples.faulty.GripNoRetry"), "grip");
  ASSERT_TRUE(grip);
  EXPECT_TRUE(HasClass(grip, "sev-error"));  // LR404
  // Under the diagram, the finding links to its full text.
  const pugi::xml_node link = page.One(("//div[@id='" + NetId(page, "examples.faulty.GripNoRetry") +
                                        "']/ul[@class='net-findings']/li/a")
                                           .c_str());
  ASSERT_TRUE(link);
  const std::string target = std::string(link.attribute("href").value()).substr(1);
  EXPECT_STREQ(page.One(("//article[@id='" + target + "']").c_str()).attribute("data-code").value(),
               "LR404");
  // Without a workcell: no poses, no motions, no replay, and it says so.
  EXPECT_TRUE(page.One("//section[@id='poses']/p[@class='empty']"));
  EXPECT_TRUE(page.One("//section[@id='execution']/p[@class='empty']"));
  EXPECT_EQ(Count(page, "//div[contains(@class,'trace')]"), 0u);
}

// The lightbulb case study as a new user reports it: from its folder, on `.`, with the cell
// (issue 14, item 5).
class LightbulbReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path page = fs::temp_directory_path() / "lr_report_test_lightbulb.html";
    fs::remove(page);
    const std::string command = "cd '" + kRoot + "/models/assembly/lightbulb' && '" LR_BINARY
                                "' report --workcell ../../cells/LightbulbCell.workcell . "
                                "../../cells/LightbulbCell.workcell -o '" +
                                page.string() + "' > /dev/null 2>&1";
    const int status = std::system(command.c_str());
    exit_code_ = WEXITSTATUS(status);
    html_ = new std::string(Slurp(page.string()));
  }
  static void TearDownTestSuite() { delete html_; }
  static std::string* html_;
  static int exit_code_;
};
std::string* LightbulbReport::html_ = nullptr;
int LightbulbReport::exit_code_ = -1;

// The text of an element and everything in it.
std::string AllText(pugi::xml_node node) {
  std::string text;
  for (const pugi::xpath_node& t : node.select_nodes(".//text()")) text += t.node().value();
  return text;
}

TEST_F(LightbulbReport, TitleNamesTheProcessAndTheFolderNotDot) {
  Page page(*html_);
  ASSERT_TRUE(page.parsed) << page.parsed.description();
  EXPECT_EQ(exit_code_, 0);
  EXPECT_STREQ(page.One("//title").text().get(), "LightRocks report: ScrewInLightbulb (lightbulb)");
  EXPECT_STREQ(page.One("//header/h1").text().get(),
               "LightRocks report: ScrewInLightbulb (lightbulb)");
}

TEST_F(LightbulbReport, OpensOnTheTopLevelProcess) {
  Page page(*html_);
  const pugi::xpath_node_set shown = page.All("//section[@id='diagrams']/div[@class='net']");
  ASSERT_EQ(shown.size(), 1u);  // the others are hidden until chosen
  EXPECT_STREQ(shown.first().node().attribute("data-name").value(),
               "assembly.lightbulb.ScrewInLightbulb");
  EXPECT_STREQ(shown.first().node().attribute("id").value(), "net-0");  // the script shows net 0
  EXPECT_STREQ(page.One("//select[@id='net-select']/option").text().get(),
               "process assembly.lightbulb.ScrewInLightbulb");
}

TEST_F(LightbulbReport, EverySubNetHasItsSimulatedExpectedTime) {
  Page page(*html_);
  std::size_t nets = 0;
  for (const pugi::xpath_node& div : page.All("//div[@class='net-probability']")) {
    const std::string net = div.node().attribute("data-net").value();
    const std::string line = div.node().child("p").text().get();
    const std::size_t at = line.find("expected time ");
    ASSERT_NE(at, std::string::npos) << net << ": " << line;
    EXPECT_GT(std::stod(line.substr(at + 14)), 0.5) << net << ": " << line;  // each moves the arm
    ++nets;
  }
  EXPECT_EQ(nets, 6u);  // the process, its four tasks and PressSwitch
}

TEST_F(LightbulbReport, IdenticalMotionsAreOneRowWithTheirCount) {
  Page page(*html_);
  const pugi::xpath_node_set rows = page.All("//table[@class='motions']/tr[td]");
  ASSERT_GT(rows.size(), 5u);
  std::set<std::string> seen;
  std::size_t runs = 0, repeated = 0;
  for (const pugi::xpath_node& row : rows) {
    std::string cells;
    for (const pugi::xml_node td : row.node().children("td")) cells += AllText(td) + "\n";
    EXPECT_TRUE(seen.insert(cells).second) << "a repeated row:\n" << cells;
    const std::size_t count = std::stoul(row.node().attribute("data-runs").value());
    EXPECT_STREQ(row.node().select_node("td[@class='num runs']").node().text().get(),
                 ("×" + std::to_string(count)).c_str());
    runs += count;
    repeated += count > 1;
  }
  EXPECT_GT(repeated, 0u);  // the exhaustive run meets the motions after `screw` three times
  // The counts add up to the motions checked.
  const std::string summary = page.One("//p[@class='motions-summary']").text().get();
  EXPECT_EQ(summary.rfind(std::to_string(runs) + " motions checked", 0), 0u) << summary;
}

TEST_F(LightbulbReport, OkMotionsBelowTheMinimumClearanceSayWhy) {
  Page page(*html_);
  std::size_t explained = 0;
  for (const pugi::xpath_node& row : page.All("//table[@class='motions']/tr[td]")) {
    const pugi::xml_node tr = row.node();
    const std::string where = tr.child("td").text().get();
    const pugi::xml_node verdict = tr.select_node("td[@class='verdict']").node();
    ASSERT_TRUE(verdict) << where;
    const std::string clearance = tr.select_node("td[@class='num'][1]").node().text().get();
    const bool below = clearance != "—" && std::stod(clearance) < 10;
    const pugi::xml_node why = verdict.child("div");
    const bool ok = std::string(verdict.text().get()) == "ok";
    EXPECT_EQ(static_cast<bool>(why), ok && below) << where << " at " << clearance;
    if (!why) continue;
    ++explained;
    const std::string text = why.text().get();
    EXPECT_EQ(text.rfind(clearance + " between `", 0), 0u) << text;  // what, and where
    EXPECT_NE(text.find("is below the minimum clearance of 10 mm, and that is ok: "),
              std::string::npos)
        << text;
    if (where == "activate/press/push") {  // compliant, 3 mm from the switch
      EXPECT_NE(text.find("compliant motion is meant to end in contact"), std::string::npos)
          << text;
      EXPECT_NE(text.find("bulb with lampHolder"), std::string::npos) << text;
    } else {
      EXPECT_NE(text.find("checked at the taught poses (LR607)"), std::string::npos) << text;
    }
  }
  EXPECT_EQ(explained, 2u);  // the push and the lift off the switch
}

// A finding in a process transition's assignments colours the transition and the node it
// assigns, as a finding at a skill's transition colours its source node.
TEST(HtmlReport, FindingsOnProcessTransitionsColourTheProcessDiagram) {
  const fs::path dir = fs::temp_directory_path() / "lr_report_test_transition";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "BadBulb.process")
      << "import assembly.lightbulb.PickUpBulb;\nimport assembly.lightbulb.DeliverBulb;\n"
         "import domain.Assembly;\n\nprocess BadBulb {\n  parameters {\n    Workpiece bulb;\n  }\n"
         "  outcomes delivered, failed;\n\n  PickUpBulb pickUp;\n  DeliverBulb deliver;\n\n"
         "  start -> pickUp (aboveBulb = @aboveBulb, bulbPose = @graspBulb);\n"
         "  pickUp:pickedUp -> deliver (viaPose = @transit, aboveThread = @aboveThread,\n"
         "                              threadPose = @thread, bogus = @thread);\n"
         "  pickUp:notPickedUp -> failed;\n  deliver:delivered -> delivered;\n"
         "  deliver:notDelivered -> failed;\n}\n";
  bool gate_passed = true;
  Page page(RenderReport(ReportOptionsFor({dir.string()}, {dir.string(), kRoot + "/models"}, ""),
                         &gate_passed));
  EXPECT_FALSE(gate_passed);
  ASSERT_TRUE(page.parsed);
  const pugi::xml_node finding = page.One("//article[@data-code='LR304']");
  ASSERT_TRUE(finding);
  const std::string process = NetId(page, "BadBulb");
  ASSERT_EQ(process, "net-0");
  // The finding links to the process diagram, which lists it under `deliver`.
  EXPECT_STREQ(finding.select_node(".//p[@class='see']/a").node().attribute("href").value(),
               "#net-0");
  EXPECT_NE(std::string(page.One("//div[@id='net-0']/ul[@class='net-findings']/li").text().get())
                .find("deliver"),
            std::string::npos);
  const pugi::xml_node deliver = DiagramNode(page, process, "deliver");
  ASSERT_TRUE(deliver);
  EXPECT_TRUE(HasClass(deliver, "sev-error"));
  EXPECT_FALSE(HasClass(DiagramNode(page, process, "pickUp"), "sev-error"));
  // The edge `pickUp:pickedUp -> deliver` (the second: start's is the first) is red too.
  std::vector<std::string> coloured;
  for (const pugi::xpath_node& edge : page.All(
           "//div[@id='net-0']//*[local-name()='g' and contains(@class,'edge') and "
           "contains(@class,'sev-error')]")) {
    coloured.push_back(edge.node().attribute("id").value());
  }
  EXPECT_EQ(coloured, (std::vector<std::string>{"d-0-e1"}));
  fs::remove_all(dir);
}

html::ReportData Hostile() {
  const std::string evil = "<script>alert('x')</script>&amp;\"";
  html::ReportData data;
  data.title = evil;
  data.version = "0";
  data.inputs = {evil};
  data.config = {{evil, evil}};
  html::Finding f;
  f.code = "LR404";
  f.severity = "error";
  f.message = evil;
  f.location = evil;
  f.excerpt = {{1, evil, evil, evil}};
  f.notes = {{evil, evil}};
  f.help = evil;
  f.witness = {evil};
  f.net = 0;
  data.findings.push_back(f);
  html::NetGraph net;
  net.name = net.qualified_name = net.kind = net.file = evil;
  net.nodes = {{html::NetNode::Kind::kStart, "start", "", "", -1, -1, "", false, {}},
               {html::NetNode::Kind::kNode, evil, evil, "skill", 0, -1, "error", false, {0}},
               {html::NetNode::Kind::kOutcome, evil, "", "", -1, -1, "", false, {}}};
  net.edges = {{0, 1, "", false, ""}, {1, 2, evil, true, evil}};
  data.nets.push_back(net);
  data.workcell = evil;
  data.poses.push_back({evil, evil, evil, 0.02, evil, 10});
  data.motions.push_back(
      {evil, evil, evil, evil, evil, evil, 1, 0.01, {{0, 0.01, false}, {1, 0, true}}, evil, evil});
  // An ok compliant motion closer than the minimum: its explanation names bodies and contacts.
  data.motions.push_back(
      {evil, evil, evil, "compliant", "ok", evil, 1, 0.001, {{0, 0.001, false}}, evil, evil});
  data.compliant_contacts = {evil};
  data.probabilities.push_back({evil, true, "", {{evil, 1}}, 0, 0, 2.0, 1, {evil}});
  html::Trace trace;
  trace.root = trace.mode = trace.end = evil;
  trace.joint_names = {evil};
  html::TraceStep step;
  step.chain = {evil, evil};
  step.active = {{0, 1}};
  step.action = step.call = step.kind = step.outcome = step.held = step.note = evil;
  step.joints_deg = {1};
  step.bodies.push_back({evil, "robot", {}});
  trace.steps.push_back(step);
  data.traces.push_back(trace);
  return data;
}

TEST(HtmlReport, EscapesEveryString) {
  const std::string html = html::RenderHtmlReport(Hostile());
  Page page(html);
  ASSERT_TRUE(page.parsed) << page.parsed.description() << " at " << page.parsed.offset;
  // Only the page's own two scripts; the hostile text is text.
  EXPECT_EQ(Count(page, "//*[local-name()='script']"), 2u);
  EXPECT_EQ(std::string(page.One("//title").text().get()), "<script>alert('x')</script>&amp;\"");
  EXPECT_EQ(std::string(page.One("//article//span[@class='message']").text().get()),
            "<script>alert('x')</script>&amp;\"");
  const std::string why = page.One("//td[@class='verdict']/div[@class='why']").text().get();
  EXPECT_NE(why.find("(<script>alert('x')</script>&amp;\")"), std::string::npos) << why;
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  // In the trace data the markup characters are JSON escapes.
  EXPECT_NE(html.find("\\u003cscript\\u003ealert"), std::string::npos);
}

TEST(HtmlWriter, EscapesAndNumbers) {
  EXPECT_EQ(html::Escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
  EXPECT_EQ(html::JsonString("</script>\n"), "\"\\u003c/script\\u003e\\n\"");
  EXPECT_EQ(html::Number(1.25000, 4), "1.25");
  EXPECT_EQ(html::Number(-0.00001, 2), "0");
  EXPECT_EQ(html::Number(3, 1), "3");
  // Invalid UTF-8 from a model file becomes U+FFFD; valid sequences pass.
  EXPECT_EQ(html::Escape("a\xff\xc3\xa4"), "a\xEF\xBF\xBD\xC3\xA4");
}

// `lightrocks report` hands over to `lightrocks-verify`, like `verify`; without a workcell it
// still reports check and analyze, and the exit code is the gate's.
TEST(ReportCommand, RunsThroughTheMainExecutable) {
  const fs::path page = fs::temp_directory_path() / "lr_report_test_cli.html";
  fs::remove(page);
  const std::string command = "cd '" + kRoot +
                              "' && '" LR_BINARY "' report -I models models/examples/faulty -o '" +
                              page.string() + "' > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);  // the faulty library fails the gate
  Page parsed(Slurp(page.string()));
  ASSERT_TRUE(parsed.parsed);
  EXPECT_STREQ(parsed.One("//span[@id='verdict']").text().get(), "failed");
  EXPECT_GT(Count(parsed, "//article[@data-severity='error']"), 5u);
}

TEST(ExecutionView, ProjectsABoxOntoTopAndSide) {
  html::Body box{"b", "obstacle", {}};
  for (int c = 0; c < 8; ++c) {
    box.corners[c] = {c & 1 ? 0.2 : 0.0, c & 2 ? 0.1 : 0.0, c & 4 ? 0.05 : 0.0};
  }
  // Seen from above: the 200 x 100 mm rectangle, y up (negated on the page).
  EXPECT_EQ(html::ProjectedPath(box, true), "M0 -100 L200 -100 L200 0 L0 0 Z");
  EXPECT_EQ(html::ProjectedPath(box, false), "M0 -50 L200 -50 L200 0 L0 0 Z");
}

// Readable plots: labelled axes with ticks and units, the minimum labelled at its height.
TEST(Charts, ClearancePlotHasLabelledAxesWithTicksAndUnits) {
  const std::string svg = html::ClearancePlotSvg(
      {{0, 0.043, false}, {0.25, 0.021, false}, {0.5, 0.003, false}, {1, 0.030, false}}, 0.01);
  Page page(svg);
  ASSERT_TRUE(page.parsed) << svg;
  const pugi::xml_node root = page.One("/*");
  EXPECT_GE(std::stod(root.attribute("width").value()), 300);
  EXPECT_GE(std::stod(root.attribute("height").value()), 120);
  // Clearance ticks from 0 over the largest value (43 mm) in round steps, with their labels.
  std::vector<double> ticks;
  std::map<double, double> tick_y;  // label → height of its tick
  const pugi::xpath_node_set labels = page.All("//*[local-name()='text'][@class='tick-label y']");
  const pugi::xpath_node_set marks = page.All("//*[local-name()='line'][@class='tick y']");
  ASSERT_EQ(labels.size(), marks.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    ticks.push_back(std::stod(labels[k].node().text().get()));
    tick_y[ticks.back()] = std::stod(marks[k].node().attribute("y1").value());
  }
  EXPECT_EQ(ticks, (std::vector<double>{0, 10, 20, 30, 40, 50}));
  std::vector<std::string> along;
  for (const pugi::xpath_node& t : page.All("//*[local-name()='text'][@class='tick-label x']")) {
    along.push_back(t.node().text().get());
  }
  EXPECT_EQ(along, (std::vector<std::string>{"0%", "25%", "50%", "75%", "100%"}));
  EXPECT_STREQ(page.One("//*[local-name()='text'][@class='axis-title y']").text().get(),
               "clearance (mm)");
  EXPECT_NE(std::string(page.One("//*[local-name()='text'][@class='axis-title x']").text().get())
                .find("% of"),
            std::string::npos);
  // The minimum: a line at the height of the 10 mm tick, labelled with its value.
  const pugi::xml_node minimum = page.One("//*[local-name()='line'][@class='minimum']");
  EXPECT_DOUBLE_EQ(std::stod(minimum.attribute("y1").value()), tick_y[10]);
  EXPECT_STREQ(page.One("//*[local-name()='text'][@class='minimum-label']").text().get(),
               "min 10 mm");
}

TEST(Charts, ClearancePlotMarksCollisions) {
  const std::string svg =
      html::ClearancePlotSvg({{0, 0.05, false}, {0.5, 0, true}, {1, 0.05, false}}, 0.01);
  Page page(svg);
  ASSERT_TRUE(page.parsed);
  EXPECT_EQ(Count(page, "//*[local-name()='circle'][@class='collision']"), 1u);
  EXPECT_EQ(Count(page, "//*[local-name()='line'][@class='minimum']"), 1u);
}

}  // namespace
}  // namespace lr
