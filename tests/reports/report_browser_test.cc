// End to end in headless Chromium: `lightrocks report` of the screwing case study is loaded,
// the page's test hook (`#test-step=N`) moves the slider, and the DOM Chromium serialises after
// the scripts ran is checked; a screenshot is kept under the build folder for CI
// (report-artifacts/, see docs/report.md). Without Chromium: skipped with a message on a
// developer's machine, a failure under CI (tests/missing_tool.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "tests/missing_tool.h"

namespace {

namespace fs = std::filesystem;

std::string Shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[65536];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  pclose(pipe);
  return out;
}

std::string Chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string path = Shell(std::string("command -v ") + name + " 2>/dev/null");
    if (!path.empty()) return path.substr(0, path.find('\n'));
  }
  return {};
}

class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    chromium_ = Chromium();
    if (chromium_.empty())
      LR_MISSING_TOOL()
          << "chromium is not installed (Debian package `chromium`); the browser test is skipped";
    fs::create_directories(artifacts_);
    // CTest runs these tests in parallel: each writes the page under a name of its own and
    // renames it into place, so that none reads a page another is still writing.
    const fs::path written = page_.string() + "." + TestName();
    const std::string command = std::string("cd '") + LR_SOURCE_DIR + "' && '" + LR_BINARY +
                                "' report --workcell models/cells/ScrewCell.workcell -I models "
                                "models/assembly/screwing models/cells/ScrewCell.workcell -o '" +
                                written.string() + "' 2>&1";
    const std::string output = Shell(command);
    ASSERT_TRUE(fs::exists(written)) << output;
    fs::rename(written, page_);
  }

  static std::string TestName() {
    return ::testing::UnitTest::GetInstance()->current_test_info()->name();
  }

  // Chromium with a fresh profile (one per test, as they run in parallel), no network, no
  // first-run work.
  std::string Browser(const std::string& args, const std::string& profile) const {
    const fs::path dir = artifacts_.parent_path() / "report-chromium" / (profile + "-" + TestName());
    fs::remove_all(dir);
    const std::string out =
        Shell("timeout 120 '" + chromium_ +
              "' --headless --no-sandbox --disable-gpu "
              "--disable-background-networking --no-first-run --user-data-dir='" +
              dir.string() + "' " + args + " 2>/dev/null");
    // Only the page and the screenshot are artifacts, not the browser profile.
    fs::remove_all(dir);
    return out;
  }

  std::string DomAtStep(int step) const {
    return Browser(
        "--dump-dom 'file://" + page_.string() + "#test-step=" + std::to_string(step) + "'",
        "profile-dom");
  }

  std::string chromium_;
  fs::path artifacts_ = fs::path(LR_ARTIFACT_DIR);
  fs::path page_ = artifacts_ / "screwing-report.html";
};

std::string BodyAttribute(const std::string& dom, const std::string& name) {
  std::smatch match;
  const std::regex pattern("<body[^>]*\\s" + name + "=\"([^\"]*)\"");
  return std::regex_search(dom, match, pattern) ? match[1].str() : std::string("(absent)");
}

TEST_F(ReportInBrowser, SliderMovesTheHighlightToTheAction) {
  // The first-outcome run of ScrewAssembly: pick opens the gripper, approaches, descends and
  // grasps (step 3); then place approaches over the thread (step 5).
  for (const auto& [step, action] : std::vector<std::pair<int, std::string>>{
           {3, "first/pick/grasp"}, {5, "first/place/approach"}}) {
    const std::string dom = DomAtStep(step);
    ASSERT_FALSE(dom.empty()) << "chromium printed no DOM";
    EXPECT_EQ(BodyAttribute(dom, "data-active-step"), std::to_string(step));
    EXPECT_EQ(BodyAttribute(dom, "data-active-action"), action);
    // The process, task and skill levels are highlighted, in both the net diagrams and the
    // execution view's copies: three levels, two ids each.
    const std::string nodes = BodyAttribute(dom, "data-active-nodes");
    std::size_t ids = 0;
    for (std::size_t at = 0; (at = nodes.find_first_not_of(' ', at)) != std::string::npos;
         at = nodes.find(' ', at)) {
      ++ids;
      if (nodes.find(' ', at) == std::string::npos) break;
    }
    EXPECT_EQ(ids, 6u) << nodes;
    // The action's own node carries `active`, and its label is the action instance.
    const std::string leaf = action.substr(action.rfind('/') + 1);
    const std::regex active("<g id=\"d-[0-9]+-[0-9]+\" class=\"node[^\"]* active\">[\\s\\S]*?</g>");
    std::smatch match;
    ASSERT_TRUE(std::regex_search(dom, match, active)) << "no active node in the diagrams";
    EXPECT_NE(match[0].str().find(">" + leaf + "</text>"), std::string::npos) << match[0].str();
  }
}

TEST_F(ReportInBrowser, DiagramsAndFindingsArePresent) {
  const std::string dom = DomAtStep(0);
  EXPECT_NE(dom.find("<section id=\"diagrams\">"), std::string::npos);
  std::size_t nets = 0, findings = 0;
  for (std::size_t at = 0; (at = dom.find("class=\"net", at)) != std::string::npos; ++at) ++nets;
  for (std::size_t at = 0; (at = dom.find("<article class=\"finding ", at)) != std::string::npos;
       ++at)
    ++findings;
  EXPECT_GE(nets, 6u);
  // One finding in the case study: the LR409 note on the unbounded retry of `Screwing`.
  EXPECT_EQ(findings, 1u);
  EXPECT_NE(dom.find("data-count=\"1\""), std::string::npos);
  EXPECT_EQ(BodyAttribute(dom, "data-shown-net"), "0");
}

TEST_F(ReportInBrowser, Screenshot) {
  const fs::path shot = artifacts_ / "screwing-step-5.png";
  fs::remove(shot);
  Browser("--window-size=1400,1400 --screenshot='" + shot.string() + "' 'file://" + page_.string() +
              "#test-step=5'",
          "profile-shot");
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 20'000u);  // a blank page compresses to a few kB
}

// The page and the browser profile of its own, so that it can run beside the tests above.
class StepListInBrowser : public ReportInBrowser {
 protected:
  StepListInBrowser() { page_ = artifacts_ / "screwing-report-step-list.html"; }
};

// The list of steps under the diagrams has two columns; the highlighted step must stay in its
// own (issue 14, item 5): no step overflows or is split between columns, and none runs under
// the step numbers of the second column, which sit in the gap between the columns. A script
// appended to the page measures the layout Chromium made and writes it on <body>.
TEST_F(StepListInBrowser, HighlightedStepStaysInItsColumn) {
  const std::string probe = R"js(<script>
(function () {
  var items = Array.prototype.slice.call(document.querySelectorAll('#trace-0 ol.steps li'));
  var list = document.querySelector('#trace-0 ol.steps').getBoundingClientRect();
  var lefts = items.map(function (li) { return li.getBoundingClientRect().left; });
  var first = Math.min.apply(null, lefts), second = Math.max.apply(null, lefts);
  var indent = first - list.left;  // where the numbers of the first column are
  var problems = [];
  items.forEach(function (li) {
    var r = li.getBoundingClientRect();
    if (li.getClientRects().length !== 1) problems.push(li.id + ' is split');
    if (li.scrollWidth > li.clientWidth + 1) problems.push(li.id + ' overflows');
    if (second > first && r.left < second - 1 && r.right + indent > second + 1)
      problems.push(li.id + ' runs under the next column');
  });
  document.body.setAttribute('data-step-layout', (second > first ? 'two columns' : 'one column') +
                             (problems.length ? ': ' + problems.join(', ') : ''));
})();
</script>)js";
  std::ifstream in(page_, std::ios::binary);
  std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t body_end = html.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  html.insert(body_end, probe);
  const fs::path probed = artifacts_ / "screwing-report-step-list-probed.html";
  std::ofstream(probed, std::ios::binary) << html;
  for (const char* width : {"700", "1400"}) {
    const std::string dom =
        Browser(std::string("--window-size=") + width + ",1400 --dump-dom 'file://" +
                    probed.string() + "#test-step=3'",
                "profile-layout");
    ASSERT_FALSE(dom.empty()) << "chromium printed no DOM";
    EXPECT_EQ(BodyAttribute(dom, "data-step-layout"), "two columns") << width << " px wide";
  }
  fs::remove(probed);
  fs::remove(page_);
}

}  // namespace
