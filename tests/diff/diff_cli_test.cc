// `lightrocks diff` and `check --format codequality` through the binary: exit codes, the
// formats (SARIF against the official schema, JSON against docs/diff-schema.json), bad input,
// fingerprints shared with `check`, and the workcell's poses (lightrocks-verify).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "tests/diff/diff_repo.h"
#include "tests/missing_tool.h"

namespace lr {
namespace {

namespace fs = std::filesystem;
using testing_diff::Quote;
using testing_diff::Repo;
using testing_diff::Shell;

class DiffCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    repo_ = new Repo(testing_diff::BuildRepo());
    std::string pattern = (fs::temp_directory_path() / "lr-diff-cli-XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) scratch_ = pattern;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    if (!scratch_.empty()) fs::remove_all(scratch_, ec);
    delete repo_;  // the repository stays for the next test process (diff_repo.h)
  }
  void SetUp() override {
    if (!testing_diff::HaveGit()) LR_MISSING_TOOL() << repo_->why;
    ASSERT_TRUE(repo_->ok) << repo_->why;
  }
  // `lightrocks ARGS` in the repository; stderr apart unless `merge`.
  static Shell Lightrocks(const std::string& args, bool merge = false) {
    return testing_diff::Run("cd " + Quote(repo_->dir.string()) + " && " LR_BINARY " " + args +
                             (merge ? "" : " 2>/dev/null"));
  }
  static std::string Commit(const std::string& name) { return repo_->commit.at(name); }
  static std::string Out(const std::string& name) { return scratch_ + "/" + name; }

  static Repo* repo_;
  static std::string scratch_;
};

Repo* DiffCli::repo_ = nullptr;
std::string DiffCli::scratch_;

// True when the file validates against `schema` (python3-jsonschema); the message otherwise.
std::string Validate(const std::string& path, const std::string& schema) {
  const Shell r = testing_diff::Run(
      "/usr/bin/python3 -c \"import json, jsonschema, sys; "
      "jsonschema.validate(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])))\" " +
      Quote(path) + " " + Quote(schema));
  return r.status == 0 ? "" : r.out.substr(0, 2000);
}

TEST_F(DiffCli, ExitCodesAndText) {
  const Shell pass = Lightrocks("diff " + Commit("shipped") + " " + Commit("typo"));
  EXPECT_EQ(pass.status, 0) << pass.out;
  EXPECT_NE(pass.out.find("\ndiff passes\n"), std::string::npos) << pass.out;
  EXPECT_NE(pass.out.find("modified skill `assembly.screwing.Screwing` in "
                          "models/assembly/screwing/Screwing.skill"),
            std::string::npos)
      << pass.out;

  const Shell fail = Lightrocks("diff " + Commit("typo") + " " + Commit("dropped"));
  EXPECT_EQ(fail.status, 1) << fail.out;
  EXPECT_NE(fail.out.find("models/assembly/screwing/Screwing.skill:11:3: error[LR404]: outcome "
                          "`opened` of `release` is not handled"),
            std::string::npos)
      << fail.out;
  EXPECT_NE(fail.out.find("node `back` became unreachable"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("\ndiff fails: 1 new error, 2 gates crossed\n"), std::string::npos)
      << fail.out;
}

TEST_F(DiffCli, ThresholdCrossedFailsTheDiff) {
  const Shell r = Lightrocks("diff " + Commit("dropped") + " " + Commit("likely"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("crosses `max_success_probability_drop = 0.01`"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\ndiff fails: 2 gates crossed\n"), std::string::npos) << r.out;
}

TEST_F(DiffCli, BadInputIsOneLineAndExitCode2) {
  for (const std::string& args :
       {std::string("diff no-such-revision ") + Commit("typo"),
        std::string("diff /no/such/folder ") + Commit("typo"),
        "diff " + Commit("shipped") + " " + Commit("typo") + " no/such/path",
        "diff " + Commit("shipped") + " " + Commit("typo") + " --also nonsense",
        std::string("diff -- -x HEAD")}) {
    const Shell r = Lightrocks(args + " 2>&1 >/dev/null", true);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("lightrocks: error: ", 0), 0u) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  // Outside any repository, a revision cannot be named.
  const Shell outside = testing_diff::Run("cd / && " LR_BINARY " diff HEAD~1 HEAD 2>&1 >/dev/null");
  EXPECT_EQ(outside.out.rfind("lightrocks: error: ", 0), 0u) << outside.out;
  EXPECT_EQ(outside.status, 2) << outside.out;
  EXPECT_EQ(std::count(outside.out.begin(), outside.out.end(), '\n'), 1) << outside.out;
}

// Every way the surroundings can fail is one line on stderr and exit 2, never a crash, and leaves
// no temporary tree behind.
TEST_F(DiffCli, BrokenSurroundingsAreOneLineAndExitCode2) {
  const std::string tmp = Out("tmp");
  fs::create_directories(tmp);
  const std::string range = Commit("likely") + " " + Commit("pose");
  const std::string cell = " --workcell models/cells/ScrewCell.workcell";
  for (const auto& [env, args] : std::vector<std::pair<std::string, std::string>>{
           {"PATH=/no/such/folder", "diff HEAD~1 HEAD"},  // no git
           {"TMPDIR=/no/such/folder", "diff " + range},
           {"TMPDIR=/no/such/folder", "diff " + range + cell},
           {"TMPDIR=" + tmp, "diff " + range + " --workcell models/cells/NoSuch.workcell"},
           {"TMPDIR=" + tmp, "diff " + range + cell + " ../../outside"},
           {"TMPDIR=" + tmp, "diff " + range + " /"},
           {"TMPDIR=" + tmp, "diff no-such-revision " + Commit("pose") + cell}}) {
    const Shell r = testing_diff::Run("cd " + Quote(repo_->dir.string()) + " && env " + env +
                                      " " LR_BINARY " " + args + " 2>&1 >/dev/null");
    EXPECT_EQ(r.status, 2) << env << " " << args << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("lightrocks: error: ", 0), 0u) << env << " " << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << env << " " << args << "\n"
                                                               << r.out;
  }
  // The trees of a diff that ran, with and without a workcell, are gone afterwards too.
  for (const std::string& args : {"diff " + range, "diff " + range + cell}) {
    const Shell r = testing_diff::Run("cd " + Quote(repo_->dir.string()) + " && TMPDIR=" +
                                      Quote(tmp) + " " LR_BINARY " " + args + " >/dev/null 2>&1");
    EXPECT_LE(r.status, 1) << args;
  }
  EXPECT_TRUE(fs::is_empty(tmp)) << "left in " << tmp;
}

TEST_F(DiffCli, SarifHasBaselineStatesAndValidates) {
  const std::string schema = std::string(LR_SOURCE_DIR) + "/tests/schemas/sarif-schema-2.1.0.json";
  if (!fs::exists(schema)) GTEST_SKIP() << "no SARIF schema at " << schema;
  // Forwards the dropped transition adds findings; backwards it fixes them.
  std::set<std::string> states;
  for (const auto& [from, to] : {std::pair{"typo", "dropped"}, std::pair{"dropped", "typo"},
                                 std::pair{"likely", "renamed"}}) {
    const std::string out = Out(std::string(from) + "-" + to + ".sarif");
    const Shell r =
        Lightrocks("diff " + Commit(from) + " " + Commit(to) + " --format sarif -o " + out);
    EXPECT_LE(r.status, 1) << r.out;
    EXPECT_EQ(Validate(out, schema), "") << from << " -> " << to;
    const auto sarif = nlohmann::json::parse(testing_diff::ReadText(out));
    for (const auto& result : sarif["runs"][0]["results"]) {
      states.insert(result["baselineState"].get<std::string>());
      EXPECT_EQ(result["partialFingerprints"]["lightrocks/v1"].get<std::string>().size(), 16u);
      if (result["baselineState"] == "absent") {
        EXPECT_EQ(result["kind"], "pass");
        EXPECT_EQ(result["level"], "none");
      }
    }
  }
  EXPECT_EQ(states, (std::set<std::string>{"absent", "new", "unchanged"}));
}

TEST_F(DiffCli, JsonFollowsItsSchemaAndAlsoWritesMoreFormats) {
  const std::string json = Out("dropped.json"), markdown = Out("dropped.md"),
                    quality = Out("dropped-quality.json");
  const Shell r =
      Lightrocks("diff " + Commit("typo") + " " + Commit("dropped") + " --format json -o " + json +
                 " --also markdown=" + markdown + " --also codequality=" + quality);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out, "diff fails: 1 new error, 2 gates crossed (report in " + json + ")\n");
  EXPECT_EQ(Validate(json, std::string(LR_SOURCE_DIR) + "/docs/diff-schema.json"), "");
  const auto doc = nlohmann::json::parse(testing_diff::ReadText(json));
  EXPECT_EQ(doc["result"]["failed"], true);
  EXPECT_EQ(doc["summary"]["new"], 3);
  const std::string md = testing_diff::ReadText(markdown);
  EXPECT_NE(md.find("| new findings | 3 (1 error) |"), std::string::npos) << md;
  EXPECT_NE(md.find("<details><summary>New findings (3)</summary>"), std::string::npos) << md;
  EXPECT_NE(md.find("<details><summary>Semantic changes ("), std::string::npos) << md;
  const auto issues = nlohmann::json::parse(testing_diff::ReadText(quality));
  ASSERT_EQ(issues.size(), 3u) << issues.dump(2);
  std::set<std::string> codes;
  for (const auto& issue : issues)
    codes.insert(issue["check_name"].get<std::string>() + " " +
                 issue["severity"].get<std::string>());
  EXPECT_EQ(codes, (std::set<std::string>{"LR403 minor", "LR404 critical"}));
}

TEST_F(DiffCli, FingerprintsAreThoseOfCheckAtTheTopOfTheRepository) {
  // The work tree holds the last commit; `check` there and the diff into it agree.
  const std::string check = Out("check.sarif"), diff = Out("renamed.sarif");
  const Shell checked = Lightrocks("check models lib --format sarif -o " + check, true);
  ASSERT_EQ(checked.status, 1) << checked.out;  // the LR404 of the dropped transition
  const Shell diffed = Lightrocks(
      "diff " + Commit("pose") + " " + Commit("renamed") + " --format sarif -o " + diff, true);
  ASSERT_EQ(diffed.status, 0) << diffed.out;
  auto fingerprints = [](const std::string& path, bool diff_states) {
    std::multiset<std::string> out;
    const auto sarif = nlohmann::json::parse(testing_diff::ReadText(path));
    for (const auto& result : sarif["runs"][0]["results"]) {
      if (diff_states && result["baselineState"] == "absent") continue;
      out.insert(result["ruleId"].get<std::string>() + " " +
                 result["partialFingerprints"]["lightrocks/v1"].get<std::string>());
    }
    return out;
  };
  const auto from_check = fingerprints(check, false);
  EXPECT_FALSE(from_check.empty());
  EXPECT_EQ(fingerprints(diff, true), from_check);
}

TEST_F(DiffCli, FoldersAsVersions) {
  // The same change as two folders: BASE exported from git, HEAD the work tree.
  const std::string base = Out("base-folder");
  fs::create_directories(base);
  testing_diff::Run("git -C " + Quote(repo_->dir.string()) + " archive " + Commit("pose") +
                    " | tar -x -C " + Quote(base));
  const Shell r = Lightrocks("diff " + Quote(base) + " . --format json");
  EXPECT_EQ(r.status, 0) << r.out;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["base"]["revision"], false);
  EXPECT_EQ(doc["summary"]["new"], 0);
  EXPECT_EQ(doc["summary"]["absent"], 0);
  ASSERT_EQ(doc["files"].size(), 1u) << doc["files"].dump();
  // Without git between two folders, the move is found by the model's qualified name.
  EXPECT_EQ(doc["files"][0]["change"], "renamed");
  EXPECT_EQ(doc["files"][0]["head"], "lib/assembly/screwing/Screwing.skill");
}

TEST_F(DiffCli, MovedPoseWithTheWorkcell) {
  const Shell r = Lightrocks("diff " + Commit("likely") + " " + Commit("pose") +
                             " --workcell models/cells/ScrewCell.workcell --format json");
  EXPECT_EQ(r.status, 1) << r.out;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["workcell"], "models/cells/ScrewCell.workcell");
  ASSERT_EQ(doc["poses"].size(), 1u) << doc["poses"].dump();
  EXPECT_EQ(doc["poses"][0]["pose"], "aboveThread");
  EXPECT_EQ(doc["poses"][0]["before"], "ok");
  EXPECT_EQ(doc["poses"][0]["after"], "unreachable");
  bool unreachable = false;
  for (const auto& f : doc["findings"]) {
    if (f["state"] == "new" && f["code"] == "LR601") unreachable = true;
  }
  EXPECT_TRUE(unreachable) << r.out;
  EXPECT_FALSE(doc["motions"].empty());
  for (const auto& motion : doc["motions"]) {
    // Known by the process they run in: `where` starts with its simple name.
    const std::string process = motion["process"].get<std::string>();
    const std::string where = motion["where"].get<std::string>();
    EXPECT_EQ(where.substr(0, where.find('/')), process.substr(process.rfind('.') + 1)) << where;
  }
  const std::string json = Out("pose.json");
  testing_diff::WriteText(json, r.out);
  EXPECT_EQ(Validate(json, std::string(LR_SOURCE_DIR) + "/docs/diff-schema.json"), "");
  // The processes that name the pose are what the moved pose reaches.
  ASSERT_EQ(doc["reached"].size(), 2u) << doc["reached"].dump();
  EXPECT_EQ(doc["reached"][0]["name"], "assembly.lightbulb.ScrewInLightbulb");
  EXPECT_EQ(doc["reached"][1]["name"], "assembly.screwing.ScrewAssembly");
  EXPECT_EQ(doc["reached"][1]["through"], nlohmann::json::array({"cells.ScrewCell"}));
  // Without the workcell the same commit changes a workcell file and nothing the models do.
  const Shell plain =
      Lightrocks("diff " + Commit("likely") + " " + Commit("pose") + " --format json");
  EXPECT_EQ(plain.status, 0) << plain.out;
  const auto without = nlohmann::json::parse(plain.out);
  EXPECT_EQ(without["poses"].size(), 0u);
  EXPECT_EQ(without["workcell"], nullptr);
}

TEST_F(DiffCli, CheckWritesGitlabCodeQuality) {
  const Shell r =
      testing_diff::Run("cd '" LR_SOURCE_DIR "' && " LR_BINARY
                        " check models/examples/faulty --format codequality 2>/dev/null");
  EXPECT_EQ(r.status, 1);
  const auto issues = nlohmann::json::parse(r.out);
  ASSERT_TRUE(issues.is_array());
  ASSERT_FALSE(issues.empty());
  for (const auto& issue : issues) {
    EXPECT_TRUE(issue["location"]["path"].get<std::string>().starts_with("models/examples/faulty/"))
        << issue.dump();
    EXPECT_GE(issue["location"]["lines"]["begin"].get<int>(), 1);
    EXPECT_EQ(issue["fingerprint"].get<std::string>().size(), 16u);
  }
}

}  // namespace
}  // namespace lr
