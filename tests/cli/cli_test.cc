// End-to-end tests of the `lightrocks` binary: exit codes, output, and that nothing a user
// wrote changes unless asked.
#include <algorithm>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out;
};

// Runs the binary with `args` (shell words) from the source folder; stderr goes to stdout when
// `merge` is set.
Result Lightrocks(const std::string& args, bool merge = false) {
  const std::string command = "cd '" LR_SOURCE_DIR "' && '" LR_BINARY "' " + args +
                              (merge ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cli, VersionAndHelp) {
  Result version = Lightrocks("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("lightrocks 0.", 0), 0u) << version.out;
  Result help = Lightrocks("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  EXPECT_NE(help.out.find("explain"), std::string::npos);
}

TEST(Cli, ShippedModelsCheckClean) {
  Result r = Lightrocks("check models");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(": 0 errors, 0 warnings"), std::string::npos) << r.out;
}

TEST(Cli, MissingPathIsExitCode2WithOneLine) {
  Result r = Lightrocks("check does/not/exist", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("does/not/exist"), std::string::npos);
}

TEST(Cli, UsageErrorsAreExitCode2) {
  EXPECT_EQ(Lightrocks("frobnicate").status, 2);
  EXPECT_EQ(Lightrocks("check --format yaml models").status, 2);
  EXPECT_EQ(Lightrocks("explain LR999").status, 2);
  EXPECT_EQ(Lightrocks("").status, 2);
}

TEST(Cli, ErrorsAreExitCode1AndRendered) {
  Result r = Lightrocks("check tests/golden/cases/lr104_transition -I tests/golden/cases/lr104_transition "
                 "-I tests/golden/lib");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("error[LR104]: `grip` (action `Grip`) has no outcome `slipped`"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("   14 |   grip:slipped -> missed;\n      |        ^~~~~~~"), std::string::npos)
      << r.out;
}

TEST(Cli, WarningsAloneAreExitCode0) {
  Result r = Lightrocks("check tests/golden/cases/lr108_unused_import -I "
                 "tests/golden/cases/lr108_unused_import -I tests/golden/lib");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning[LR108]"), std::string::npos);
}

TEST(Cli, JsonOutputIsValidAndComplete) {
  Result r = Lightrocks("check --format json tests/golden/cases/lr102_duplicate -I "
                 "tests/golden/cases/lr102_duplicate -I tests/golden/lib");
  EXPECT_EQ(r.status, 1);
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["tool"]["name"], "lightrocks");
  ASSERT_FALSE(json["findings"].empty());
  const auto& first = json["findings"][0];
  EXPECT_EQ(first["code"], "LR102");
  EXPECT_EQ(first["severity"], "error");
  EXPECT_TRUE(first["location"]["start"]["line"].is_number());
  EXPECT_EQ(json["summary"]["errors"], json["findings"].size());
}

TEST(Cli, OutputIsByteForByteDeterministic) {
  const std::string args = "check --format json tests/golden/cases -I tests/golden/lib";
  EXPECT_EQ(Lightrocks(args).out, Lightrocks(args).out);
}

TEST(Cli, FmtCheckPassesOnShippedModels) {
  Result r = Lightrocks("fmt --check models");
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(Cli, FmtChangesFilesOnlyWithWrite) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  const std::string messy = "package demo;\nskill S{outcomes ok;A a;start->a;a->ok;}\n";
  std::ofstream(dir / "demo/S.skill") << messy;
  Result printed = Lightrocks("fmt '" + dir.string() + "'");
  EXPECT_EQ(printed.status, 0);
  EXPECT_NE(printed.out.find("  start -> a;\n"), std::string::npos) << printed.out;
  EXPECT_EQ(Read(dir / "demo/S.skill"), messy);
  Result check = Lightrocks("fmt --check '" + dir.string() + "'");
  EXPECT_EQ(check.status, 1);
  EXPECT_EQ(Read(dir / "demo/S.skill"), messy);
  Result write = Lightrocks("fmt --write '" + dir.string() + "'");
  EXPECT_EQ(write.status, 0);
  EXPECT_EQ(Read(dir / "demo/S.skill"), printed.out);
  EXPECT_EQ(Lightrocks("fmt --check '" + dir.string() + "'").status, 0);
  fs::remove_all(dir);
}

TEST(Cli, FmtRefusesFilesWithSyntaxErrors) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt-broken";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  const std::string broken = "package demo;\nskill S { outcomes ok; start -> ; }\n";
  std::ofstream(dir / "demo/S.skill") << broken;
  Result r = Lightrocks("fmt --write '" + dir.string() + "'", true);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("LR003"), std::string::npos);
  EXPECT_EQ(Read(dir / "demo/S.skill"), broken);
  fs::remove_all(dir);
}

TEST(Cli, ExplainPrintsTheLongExplanation) {
  Result r = Lightrocks("explain lr404");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("# LR404:", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("## Erroneous example"), std::string::npos);
}

}  // namespace

namespace {

std::string TempFile(const std::string& name) {
  return (fs::temp_directory_path() / ("lr-cli-" + name)).string();
}

// True when the file validates against the official SARIF 2.1.0 schema (python3-jsonschema).
bool ValidatesAsSarif(const std::string& path) {
  const std::string validate =
      "/usr/bin/python3 -c \"import json, jsonschema, sys; "
      "jsonschema.validate(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])))\" " + path +
      " '" LR_SOURCE_DIR "/tests/schemas/sarif-schema-2.1.0.json' 2>&1";
  return std::system(validate.c_str()) == 0;
}

TEST(CliReports, SarifOfVerifyCarriesConfigurationsAsNumbers) {
  const std::string out = TempFile("faulty-verify.sarif");
  Result r = Lightrocks("verify --workcell models/examples/faulty/cells/FaultyCell.workcell "
                        "models/examples/faulty/motions/Sweep.skill --format sarif -o " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(ValidatesAsSarif(out)) << "SARIF does not validate";
  const auto sarif = nlohmann::json::parse(Read(out));
  bool found = false;
  for (const auto& result : sarif["runs"][0]["results"]) {
    if (result["ruleId"] != "LR602" && result["ruleId"] != "LR608") continue;
    ASSERT_TRUE(result.contains("properties")) << result.dump();
    const auto& joints = result["properties"]["joints"];
    ASSERT_EQ(joints.size(), 7u) << result.dump();
    for (const auto& value : joints) EXPECT_TRUE(value.is_number_float()) << result.dump();
    found = true;
  }
  EXPECT_TRUE(found);
}

TEST(CliReports, SarifValidatesAgainstTheSchema) {
  const std::string out = TempFile("faulty.sarif");
  Result r = Lightrocks("check models/examples/faulty --format sarif -o " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(ValidatesAsSarif(out)) << "SARIF does not validate";
  const auto sarif = nlohmann::json::parse(Read(out));
  const auto& run = sarif["runs"][0];
  EXPECT_EQ(run["tool"]["driver"]["name"], "lightrocks");
  const auto& rules = run["tool"]["driver"]["rules"];
  // One rule per code of frontend/diagnostic_codes.def.
  std::size_t codes = 0;
  std::istringstream registry(Read(LR_SOURCE_DIR "/frontend/diagnostic_codes.def"));
  for (std::string line; std::getline(registry, line);) codes += line.rfind("LR_DIAGNOSTIC(LR", 0) == 0;
  EXPECT_EQ(rules.size(), codes);
  for (const auto& rule : rules) {
    EXPECT_FALSE(rule["fullDescription"]["text"].get<std::string>().empty()) << rule["id"];
    EXPECT_NE(rule["help"]["text"].get<std::string>().find("## Erroneous example"),
              std::string::npos)
        << rule["id"];
  }
  bool saw_flow = false, saw_related = false;
  for (const auto& result : run["results"]) {
    const auto& region = result["locations"][0]["physicalLocation"]["region"];
    EXPECT_GE(region["startLine"].get<int>(), 1);
    EXPECT_EQ(result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                  .get<std::string>()
                  .rfind("models/examples/faulty/", 0),
              0u);
    EXPECT_EQ(result["partialFingerprints"]["lightrocks/v1"].get<std::string>().size(), 16u);
    if (result["ruleId"] == "LR404") saw_flow = result.contains("codeFlows");
    if (result.contains("relatedLocations")) saw_related = true;
  }
  EXPECT_TRUE(saw_flow) << "LR404's witness is not a codeFlow";
  EXPECT_TRUE(saw_related);
}

TEST(CliReports, JunitHasOneSuitePerFileAndAFailurePerError) {
  Result r = Lightrocks("check models/examples/faulty --format junit");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites", 0), 0u);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = r.out.find(what); at != std::string::npos; at = r.out.find(what, at + 1)) ++n;
    return n;
  };
  // One suite and one case per model file, one failure per error of `check`.
  const auto json = nlohmann::json::parse(Lightrocks("check models/examples/faulty --format json").out);
  EXPECT_EQ(count("<testsuite "), json["summary"]["files"].get<std::size_t>());
  EXPECT_EQ(count("<testcase "), json["summary"]["files"].get<std::size_t>());
  EXPECT_EQ(count("<failure "), json["summary"]["errors"].get<std::size_t>());
  EXPECT_GE(count("<failure "), 15u);
  EXPECT_NE(r.out.find("<failure type=\"LR404\""), std::string::npos);
}

TEST(CliReports, SeverityConfigurationAndWerror) {
  const std::string config = TempFile("severity.toml");
  std::ofstream(config) << "roots = [\"" LR_SOURCE_DIR "/models\"]\n[severity]\nLR409 = \"off\"\n"
                           "LR402 = \"error\"\n";
  Result r = Lightrocks("check models/examples/faulty --config " + config);
  EXPECT_EQ(r.out.find("LR409"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error[LR402]"), std::string::npos) << r.out;
  // Warnings alone pass, unless --werror.
  Result shipped = Lightrocks("check models/assembly/common/MoveTo.action");
  EXPECT_EQ(shipped.status, 0);
  Result warnings = Lightrocks("check models/examples/faulty/PlaceTwice.skill --format json");
  const auto json = nlohmann::json::parse(warnings.out);
  EXPECT_GT(json["summary"]["warnings"].get<int>(), 0);
}

TEST(CliReports, WerrorMakesWarningsFail) {
  const std::string args =
      "check tests/golden/cases/lr108_unused_import -I tests/golden/cases/lr108_unused_import "
      "-I tests/golden/lib";
  EXPECT_EQ(Lightrocks(args).status, 0);
  EXPECT_EQ(Lightrocks(args + " --werror").status, 1);
}

TEST(CliReports, BaselineReportsOnlyNewFindings) {
  const std::string baseline = TempFile("baseline.json");
  Result first = Lightrocks("check models/examples/faulty --write-baseline " + baseline);
  EXPECT_EQ(first.status, 0) << first.out;  // recording the findings accepts them
  Result again = Lightrocks("check models/examples/faulty --baseline " + baseline);
  EXPECT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("no findings"), std::string::npos) << again.out;
  // A finding the baseline does not know is reported.
  Result other = Lightrocks("check tests/golden/cases/lr104_transition -I "
                            "tests/golden/cases/lr104_transition -I tests/golden/lib --baseline " +
                            baseline);
  EXPECT_EQ(other.status, 1);
  EXPECT_EQ(Lightrocks("check models --baseline /nonexistent.json").status, 2);
}

TEST(CliReports, ExcludedFolderIsSkippedUnlessNamed) {
  Result all = Lightrocks("check models");
  EXPECT_EQ(all.status, 0);
  EXPECT_EQ(all.out.find("faulty"), std::string::npos);
  Result named = Lightrocks("check models/examples/faulty");
  EXPECT_EQ(named.status, 1);
}

TEST(CliReports, InvalidConfigurationIsAUsageError) {
  const std::string config = TempFile("bad.toml");
  std::ofstream(config) << "[severity]\nLR409 = \"loud\"\n";
  Result r = Lightrocks("check models --config " + config, true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("LR409"), std::string::npos);
}

}  // namespace

namespace {

TEST(CliSimulate, PrintsStepsAndWritesTheTrace) {
  const std::string trace = testing::TempDir() + "/lr-cli-trace.jsonl";
  Result run = Lightrocks("simulate ScrewAssembly --workcell models/cells/ScrewCell.workcell "
                          "models/assembly/screwing models/assembly/common --trace " + trace);
  EXPECT_EQ(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("ScrewAssembly/first/pick/grasp"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("run finished with `assembled`"), std::string::npos) << run.out;
  std::istringstream lines(Read(trace));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(nlohmann::json::parse(line)["kind"], "header");
  EXPECT_EQ(Lightrocks("simulate NoSuchModel --workcell models/cells/ScrewCell.workcell "
                       "models/assembly/screwing")
                .status,
            2);
  EXPECT_EQ(Lightrocks("simulate ScrewAssembly --workcell models/cells/ScrewCell.workcell "
                       "--max-cycles 0 models/assembly/screwing")
                .status,
            2);
}

TEST(CliGenerate, ListsTargetsWritesFilesAndRefusesBrokenModels) {
  Result list = Lightrocks("generate --list");
  EXPECT_EQ(list.status, 0);
  EXPECT_NE(list.out.find("scxml\t"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("dot\t"), std::string::npos) << list.out;
  const fs::path dir = fs::path(testing::TempDir()) / "lr-cli-generate";
  fs::remove_all(dir);
  Result scxml = Lightrocks("generate --target scxml -o " + dir.string() + " models/assembly/screwing");
  EXPECT_EQ(scxml.status, 0) << scxml.out;
  EXPECT_TRUE(fs::exists(dir / "assembly/screwing/ScrewAssembly.scxml"));
  EXPECT_EQ(Lightrocks("generate --target cobol -o " + dir.string() + " models").status, 2);
  fs::remove_all(dir);
  // `all`: every target in its own folder, the same files as one target at a time.
  Result all = Lightrocks("generate --target all -o " + dir.string() + " models/assembly/screwing");
  EXPECT_EQ(all.status, 0) << all.out;
  for (const char* file : {"cpp/lightrocks_models.h", "cpp/lightrocks_robot_api.h", "dot/assembly/screwing/ScrewAssembly.dot",
                           "promela/assembly/screwing/ScrewAssembly.pml", "scxml/assembly/screwing/ScrewAssembly.scxml"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file << "\n" << all.out;
  }
  EXPECT_NE(all.out.find("generated 2 cpp files in " + (dir / "cpp").string()), std::string::npos) << all.out;
  std::ifstream alone_stream(dir / "scxml/assembly/screwing/ScrewAssembly.scxml");
  const std::string from_all((std::istreambuf_iterator<char>(alone_stream)), std::istreambuf_iterator<char>());
  fs::remove_all(dir);
  ASSERT_EQ(Lightrocks("generate --target scxml -o " + dir.string() + " models/assembly/screwing").status, 0);
  std::ifstream one_stream(dir / "assembly/screwing/ScrewAssembly.scxml");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(one_stream)), std::istreambuf_iterator<char>()), from_all);
  fs::remove_all(dir);
  // Models with errors: the findings, and nothing written.
  Result broken = Lightrocks("generate --target dot -o " + dir.string() +
                             " models/examples/faulty/NoStart.skill -I models");
  EXPECT_EQ(broken.status, 1) << broken.out;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(CliAnalyze, ProbabilitiesGatesAndFormats) {
  const fs::path dir = fs::path(testing::TempDir()) / "lr-cli-analyze";
  fs::create_directories(dir);
  {
    std::ofstream config(dir / "gates.toml");
    config << "[thresholds]\nmin_success_probability = 0.99\nmax_expected_cycle_time = \"1 s\"\n"
              "[thresholds.ScrewAssembly]\nsuccess_outcomes = [\"assembled\"]\n";
  }
  Result text = Lightrocks("analyze -I models models/assembly/screwing models/assembly/common --config " +
                           (dir / "gates.toml").string());
  EXPECT_EQ(text.status, 0) << text.out;  // the gates are warnings
  EXPECT_NE(text.out.find("process assembly.screwing.ScrewAssembly"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("warning[LR502]"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("warning[LR503]"), std::string::npos) << text.out;
  Result json = Lightrocks("analyze models/assembly/screwing models/assembly/common --format json");
  EXPECT_EQ(json.status, 0);
  const nlohmann::json report = nlohmann::json::parse(json.out);
  bool screwing = false;
  for (const auto& net : report["results"]["nets"]) {
    if (net["model"] != "assembly.screwing.Screwing") continue;
    screwing = true;
    EXPECT_NEAR(net["outcomes"]["fixed"].get<double>(), 0.7 / 0.82, 1e-12);
    EXPECT_NEAR(net["expected_runs"]["assembly.screwing.Spin"].get<double>(), 1 / 0.82, 1e-12);
  }
  EXPECT_TRUE(screwing) << json.out;
  // Statistics with a line that names nothing: LR504, an error.
  {
    std::ofstream stats(dir / "stats.csv");
    stats << "path,outcome,count\nScrewing/spin,tightened,99\nScrewing/nowhere,done,1\n";
  }
  Result stats = Lightrocks("analyze models/assembly/screwing models/assembly/common --outcome-stats " +
                            (dir / "stats.csv").string() + " --format sarif");
  EXPECT_EQ(stats.status, 1) << stats.out;
  EXPECT_NE(stats.out.find("\"ruleId\": \"LR504\""), std::string::npos) << stats.out;
  // Durations from the simulation in the workcell.
  Result simulated = Lightrocks("analyze --workcell models/cells/ScrewCell.workcell "
                                "models/assembly/screwing models/assembly/common "
                                "models/cells/ScrewCell.workcell");
  EXPECT_EQ(simulated.status, 0) << simulated.out;
  EXPECT_NE(simulated.out.find("simulated, 0 from `duration`, 0 zero"), std::string::npos)
      << simulated.out;
  EXPECT_EQ(Lightrocks("analyze models --outcome-stats /does/not/exist.csv").status, 2);
  fs::remove_all(dir);
}

TEST(CliVerify, NumericOptionsAreCheckedNumbersInRange) {
  // A word, a value that rounds to nothing or would never end, NaN: one line, exit 2 (these
  // aborted or hung before).
  for (const char* option : {"--resolution-mm abc", "--resolution-mm 0.0000001", "--resolution-mm nan",
                             "--min-clearance-mm -1", "--plan-iterations 0",
                             "--plan-iterations 2.5", "--plan-iterations 1e9", "--max-cycles 0",
                             "--joint-margin-deg x", "--motions exact", "--motions 1"}) {
    const Result bad = Lightrocks(std::string("verify ") + option +
                                      " --workcell models/cells/ScrewCell.workcell models/assembly/screwing",
                                  true);
    EXPECT_EQ(bad.status, 2) << option << ": " << bad.out;
    EXPECT_EQ(std::count(bad.out.begin(), bad.out.end(), '\n'), 1) << option << ": " << bad.out;
    EXPECT_EQ(bad.out.rfind("lightrocks: error: ", 0), 0u) << option << ": " << bad.out;
  }
}

TEST(CliVerify, ExitCodesAndTables) {
  Result clean = Lightrocks("verify --workcell models/cells/ScrewCell.workcell models/assembly/screwing");
  EXPECT_EQ(clean.status, 0) << clean.out;
  EXPECT_NE(clean.out.find("| pose | verdict | joints | solved from | min clearance | closest bodies |"),
            std::string::npos)
      << clean.out;
  EXPECT_NE(clean.out.find("| aboveScrew | ok |"), std::string::npos) << clean.out;
  // The cycle time per simulated process, also for CI in JSON.
  Result json = Lightrocks("verify --workcell models/cells/ScrewCell.workcell models/assembly/screwing "
                           "--format json");
  const nlohmann::json results = nlohmann::json::parse(json.out)["results"];
  ASSERT_EQ(results["simulations"].size(), 1u) << json.out;
  const auto& screwing = results["simulations"][0];
  EXPECT_EQ(screwing["model"], "ScrewAssembly");
  EXPECT_EQ(screwing["outcomes_reached"], nlohmann::json({"assembled", "failed"}));
  EXPECT_GT(screwing["cycle_time"]["max"].get<double>(), screwing["cycle_time"]["min"].get<double>());
  EXPECT_GT(screwing["motions_checked"].get<int>(), 10);
  Result faulty = Lightrocks(
      "verify --workcell models/examples/faulty/cells/FaultyCell.workcell "
      "models/examples/faulty/motions/Sweep.skill --format sarif");
  EXPECT_EQ(faulty.status, 1);
  EXPECT_NE(faulty.out.find("\"ruleId\": \"LR603\""), std::string::npos);
  // Motion findings carry the simulated path that leads to them as a SARIF code flow.
  bool motion_flow = false;
  const nlohmann::json sarif = nlohmann::json::parse(faulty.out);
  for (const auto& result : sarif["runs"][0]["results"]) {
    if (result["ruleId"] != "LR603") continue;
    const auto& steps = result["codeFlows"][0]["threadFlows"][0]["locations"];
    motion_flow = motion_flow || (steps.size() >= 2 && steps[0]["location"]["message"]["text"] == "begin:reached");
  }
  EXPECT_TRUE(motion_flow) << faulty.out;
  EXPECT_EQ(Lightrocks("verify models/assembly/screwing").status, 2);  // no --workcell
  EXPECT_EQ(Lightrocks("verify --workcell does/not/exist.workcell models").status, 2);
}

// `--motions certified` checks every motion by conservative advancement on distances: the
// shipped screwing study stays clean, the faulty sweep still collides, and the text output says
// how the motions were checked.
TEST(CliVerify, CertifiedMotionsGiveTheVerdictsOfSampling) {
  const std::string screwing =
      "--workcell models/cells/ScrewCell.workcell models/assembly/screwing";
  const Result sampled = Lightrocks("verify " + screwing);
  const Result certified = Lightrocks("verify --motions certified " + screwing);
  EXPECT_EQ(sampled.status, 0) << sampled.out;
  EXPECT_EQ(certified.status, 0) << certified.out;
  EXPECT_NE(sampled.out.find("motions: resolution-bounded sampling"), std::string::npos)
      << sampled.out;
  EXPECT_NE(certified.out.find("motions: certified by conservative advancement"),
            std::string::npos)
      << certified.out;
  const Result faulty = Lightrocks(
      "verify --motions certified --workcell models/examples/faulty/cells/FaultyCell.workcell "
      "models/examples/faulty/motions/Sweep.skill");
  EXPECT_EQ(faulty.status, 1) << faulty.out;
  EXPECT_NE(faulty.out.find("error[LR603]"), std::string::npos) << faulty.out;
  EXPECT_NE(faulty.out.find("the path was certified by conservative advancement"),
            std::string::npos)
      << faulty.out;
}

// `--workcell` is compared with the loaded files in one canonical form, however it is spelled:
// LR109 (an `@pose` the workcell does not teach) was skipped when the path was absolute, or
// relative with a `..` that leaves the folder, while the folder was given relatively.
TEST(CliCheck, WorkcellIsFoundHoweverItsPathIsSpelled) {
  const std::string folder = "tests/golden/cases/lr109_unknown_pose";
  const std::string cell = folder + "/demo/Cell.workcell";
  const std::string source = fs::canonical(LR_SOURCE_DIR).string();
  const std::string up = "../" + fs::canonical(LR_SOURCE_DIR).filename().string() + "/";
  const std::pair<std::string, std::string> spellings[] = {
      {folder, cell},
      {folder, source + "/" + cell},                                   // absolute
      {folder, "./" + folder + "/../lr109_unknown_pose/demo/./Cell.workcell"},  // ./ and ..
      {folder, up + cell},                                             // out and back in
      {source + "/" + folder, cell},                                   // the folder absolute
  };
  for (const auto& [paths, workcell] : spellings) {
    const Result r = Lightrocks("check " + paths + " -I " + paths + " -I tests/golden/lib --workcell " +
                                workcell + " --format json");
    EXPECT_EQ(r.status, 1) << workcell << "\n" << r.out;
    const nlohmann::json findings = nlohmann::json::parse(r.out, nullptr, false)["findings"];
    std::vector<std::string> codes;
    for (const auto& finding : findings) codes.push_back(finding["code"].get<std::string>());
    EXPECT_EQ(codes, std::vector<std::string>{"LR109"}) << paths << " --workcell " << workcell << "\n" << r.out;
  }
  // `verify` looks the workcell up the same way, and checks the models against it first.
  const Result verify = Lightrocks("verify --workcell " + up + cell + " " + folder + " -I " + folder +
                                       " -I tests/golden/lib",
                                   true);
  EXPECT_EQ(verify.out.find("holds no workcell"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find("Pick.skill:11:31: error[LR109]"), std::string::npos) << verify.out;
}

}  // namespace

// Issue 14, items 5 and 6 (a new user's first steps): the usage without a command, "did you
// mean" for commands and options, `--color` on every command that prints findings, `fmt
// --check` as a unified diff, and `--write-baseline` saying what it wrote.
namespace {

const std::vector<std::string> kCommands = {"check",  "fmt",     "verify",     "simulate",
                                            "robot",  "report",  "statechart", "analyze",
                                            "generate", "explain"};

TEST(CliUsage, BareCommandPrintsTheUsageAndEveryCommand) {
  const Result bare = Lightrocks("", true);
  EXPECT_EQ(bare.status, 2);  // a usage error (docs/decisions.md); `--help` is the exit-0 way
  EXPECT_NE(bare.out.find("Usage: lightrocks [OPTIONS] SUBCOMMAND"), std::string::npos) << bare.out;
  for (const std::string& command : kCommands) {
    EXPECT_NE(bare.out.find("\n  " + command + " "), std::string::npos) << command << "\n" << bare.out;
  }
  // The usage is the error output: nothing on stdout.
  EXPECT_EQ(Lightrocks("").out, "");
  // A command group alone: its own usage and sub-commands.
  const Result robot = Lightrocks("robot", true);
  EXPECT_EQ(robot.status, 2);
  EXPECT_NE(robot.out.find("Usage: lightrocks robot [OPTIONS] SUBCOMMAND"), std::string::npos) << robot.out;
  EXPECT_NE(robot.out.find("\n  acm "), std::string::npos) << robot.out;
}

TEST(CliUsage, MisspelledCommandsGetTheClosest) {
  for (const std::string& command : kCommands) {
    const std::string typo = command.substr(0, 1) + command.substr(2);  // a letter lost
    const Result r = Lightrocks(typo + " models", true);
    EXPECT_EQ(r.status, 2) << typo;
    EXPECT_EQ(r.out, "lightrocks: error: `lightrocks` has no command `" + typo + "`; did you mean `" +
                         command + "`? (`lightrocks --help` lists the commands)\n");
  }
  const Result nested = Lightrocks("robot acn some.urdf", true);
  EXPECT_EQ(nested.status, 2);
  EXPECT_NE(nested.out.find("`lightrocks robot` has no command `acn`; did you mean `acm`?"),
            std::string::npos)
      << nested.out;
  // Nothing close: no guess, still the pointer to the list.
  EXPECT_EQ(Lightrocks("frobnicate", true).out,
            "lightrocks: error: `lightrocks` has no command `frobnicate` (`lightrocks --help` lists the "
            "commands)\n");
}

TEST(CliUsage, MisspelledLongOptionsGetTheClosest) {
  // Each command, in `lightrocks` and in `lightrocks-verify`, with a long option one edit away:
  // arguments, the typo, what was meant, and the command it was given to.
  const std::vector<std::array<std::string, 4>> cases = {
      {"check models", "--werorr", "--werror", "check"},
      {"fmt models", "--chek", "--check", "fmt"},
      {"analyze models", "--colr=never", "--color", "analyze"},
      {"generate models", "--trget", "--target", "generate"},
      {"statechart Screwing", "--formt", "--format", "statechart"},
      {"explain", "--al", "--all", "explain"},
      {"verify models", "--workcel", "--workcell", "verify"},
      {"simulate Screwing", "--scenaro", "--scenario", "simulate"},
      {"analyze --workcell models/cells/ScrewCell.workcell models", "--outcome-stat", "--outcome-stats",
       "analyze"},
      {"report models", "--titel", "--title", "report"},
      {"robot acm x.urdf", "--sampels", "--samples", "robot acm"},
      {"", "--verison", "--version", ""}};
  for (const auto& [args, typo, meant, command] : cases) {
    const Result r = Lightrocks(args + " " + typo, true);
    EXPECT_EQ(r.status, 2) << args << " " << typo;
    const std::string path = command.empty() ? "lightrocks" : "lightrocks " + command;
    const std::string option = typo.substr(0, typo.find('='));
    EXPECT_EQ(r.out, "lightrocks: error: `" + path + "` has no option `" + option + "`; did you mean `" +
                         meant + "`? (`" + path + " --help` lists its options)\n")
        << args;
  }
}

// Every command that prints findings takes `--color auto|always|never` (docs/decisions.md):
// `always` paints the severity, `never` and `auto` into a pipe do not, anything else is a usage
// error.
TEST(CliUsage, ColorIsAcceptedByEveryCommandThatPrintsFindings) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-color";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  std::ofstream(dir / "demo/S.skill") << "package demo;\nskill S { outcomes ok; start -> ; }\n";
  const std::string wrong_mount =
      "models/examples/faulty/cells/WrongMountCell.workcell models/examples/faulty/cells/WrongMountCell.workcell";
  const std::string hand = "tests/verification/robots/hand_description/urdf/";
  const std::vector<std::string> commands = {
      "check models/examples/faulty/NoStart.skill -I models",
      "analyze models/examples/faulty/NoStart.skill -I models",
      "generate --target dot -o '" + (dir / "out").string() + "' models/examples/faulty/NoStart.skill -I models",
      "fmt '" + dir.string() + "'",
      "statechart models/examples/faulty/NoStart.skill -I models",
      "verify -I models --workcell " + wrong_mount,
      "simulate ScrewAssembly models/assembly/screwing -I models --workcell " + wrong_mount,
      "analyze -I models models/assembly/screwing --workcell " + wrong_mount,
      "robot acm " + hand + "arm_hand.urdf --tool " + hand + "offset_gripper.urdf --mount flang"};
  const std::string painted = "\x1b[1;31merror[LR";
  for (const std::string& command : commands) {
    const Result always = Lightrocks(command + " --color always", true);
    EXPECT_EQ(always.status, 1) << command << "\n" << always.out;
    EXPECT_NE(always.out.find(painted), std::string::npos) << command << "\n" << always.out;
    for (const char* plain : {" --color never", " --color auto", ""}) {
      const Result r = Lightrocks(command + plain, true);
      EXPECT_EQ(r.status, 1) << command << plain << "\n" << r.out;
      EXPECT_NE(r.out.find("error[LR"), std::string::npos) << command << plain << "\n" << r.out;
      EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << command << plain << "\n" << r.out;
    }
    EXPECT_EQ(Lightrocks(command + " --color sometimes").status, 2) << command;
  }
  fs::remove_all(dir);
}

// `fmt --check` prints what `fmt --write` would change as a unified diff, the one GNU diff
// prints, which `patch -p0` applies; it changes nothing and exits 1.
TEST(CliFmt, CheckPrintsTheUnifiedDiffOfWhatWriteWouldChange) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt-diff";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  // A canonical file, then two lines far apart laid out badly: two hunks.
  const fs::path file = dir / "demo/Pick.skill";
  std::ofstream(file) << "package demo;\nskill Pick{outcomes ok;\nA a;A b;A c;A d;A e;A f;A g;A h;A i;A j;A k;A l;\n"
                         "start->a;a->b;b->c;c->d;d->e;e->f;f->g;g->h;h->i;i->j;j->k;k->l;l->ok;}\n";
  const std::string canonical = Lightrocks("fmt '" + file.string() + "'").out;
  ASSERT_NE(canonical.find("  start -> a;\n"), std::string::npos) << canonical;
  std::string messy = canonical;
  messy.replace(messy.find("  A b;\n"), 7, "  A   b ;\n");
  messy.replace(messy.find("  k -> l;\n"), 10, "  k->l;\n");
  std::ofstream(file, std::ios::binary | std::ios::trunc) << messy;
  const std::string path = file.string();

  const Result check = Lightrocks("fmt --check '" + path + "'");
  EXPECT_EQ(check.status, 1);
  EXPECT_EQ(Read(file), messy);  // nothing written
  EXPECT_EQ(check.out.rfind("--- " + path + "\n+++ " + path + "\n@@ -", 0), 0u) << check.out;
  EXPECT_EQ(std::count(check.out.begin(), check.out.end(), '@'), 8) << check.out;  // two hunks
  EXPECT_NE(check.out.find("\n-  A   b ;\n+  A b;\n"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("\n-  k->l;\n+  k -> l;\n"), std::string::npos) << check.out;
  // Byte for byte what `diff -u` prints for the same change.
  const fs::path formatted = dir / "formatted.skill";
  std::ofstream(formatted, std::ios::binary) << canonical;
  FILE* pipe = popen(("diff -u --label '" + path + "' --label '" + path + "' '" + path + "' '" +
                      formatted.string() + "'").c_str(), "r");
  std::string gnu;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) gnu.append(buffer.data(), n);
  pclose(pipe);
  EXPECT_EQ(check.out, gnu);
  // Applied with `patch -p0`, it gives what `--write` writes.
  std::ofstream(dir / "fmt.patch", std::ios::binary) << check.out;
  ASSERT_EQ(std::system(("cd / && patch -s -p0 < '" + (dir / "fmt.patch").string() + "'").c_str()), 0);
  EXPECT_EQ(Read(file), canonical);
  // Canonical files: no diff, exit 0.
  const Result clean = Lightrocks("fmt --check '" + path + "'", true);
  EXPECT_EQ(clean.status, 0);
  EXPECT_EQ(clean.out, "");
  fs::remove_all(dir);
}

TEST(CliFmt, CheckDiffMarksALastLineWithoutNewline) {
  const fs::path dir = fs::temp_directory_path() / "lr-cli-fmt-eol";
  fs::remove_all(dir);
  fs::create_directories(dir / "demo");
  const fs::path file = dir / "demo/S.skill";
  std::ofstream(file) << "package demo;\n\nskill S {\n  outcomes ok;\n\n  A a;\n\n  start -> a;\n  a -> ok;\n}";
  const Result check = Lightrocks("fmt --check '" + file.string() + "'");
  EXPECT_EQ(check.status, 1);
  const std::string path = file.string();
  EXPECT_EQ(check.out, "--- " + path + "\n+++ " + path +
                           "\n@@ -7,4 +7,4 @@\n \n   start -> a;\n   a -> ok;\n-}\n\\ No newline at end of file\n+}\n");
  fs::remove_all(dir);
}

TEST(CliReports, WriteBaselineSaysWhatItWroteAndSucceeds) {
  const std::string baseline = TempFile("written-baseline.json");
  fs::remove(baseline);
  const auto json = nlohmann::json::parse(Lightrocks("check models/examples/faulty --format json").out);
  const int findings = json["summary"]["errors"].get<int>() + json["summary"]["warnings"].get<int>() +
                       json["summary"]["notes"].get<int>();
  ASSERT_GT(findings, 1);
  const Result r = Lightrocks("check models/examples/faulty --write-baseline " + baseline, true);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "wrote baseline " + baseline + " with " + std::to_string(findings) + " findings\n");
  EXPECT_FALSE(nlohmann::json::parse(Read(baseline))["fingerprints"].empty());
  // The baseline then accepts them all.
  EXPECT_EQ(Lightrocks("check models/examples/faulty --baseline " + baseline).status, 0);
  fs::remove(baseline);
}

// ---------------------------------------------------------------------------------------------
// `analyze` on sub-nets (issue 14, item 5): simulated durations and success outcomes reach every
// net, not only the top-level one.

// The nets of `analyze --format json`, by qualified name.
std::map<std::string, nlohmann::ordered_json> AnalyzedNets(const std::string& args) {
  const Result r = Lightrocks("analyze --format json " + args);
  EXPECT_EQ(r.status, 0) << r.out;
  const nlohmann::ordered_json report = nlohmann::ordered_json::parse(r.out);
  std::map<std::string, nlohmann::ordered_json> nets;
  for (const auto& net : report["results"]["nets"]) {
    nets[net["model"].get<std::string>()] = net;
  }
  return nets;
}

TEST(CliAnalyzeSubNets, WorkcellDurationsGiveEverySubNetItsTimeFromTheSameRuns) {
  auto nets = AnalyzedNets("--workcell models/cells/LightbulbCell.workcell models/assembly/lightbulb "
                           "models/cells/LightbulbCell.workcell");
  const std::string pkg = "assembly.lightbulb.";
  for (const char* name :
       {"ScrewInLightbulb", "PickUpBulb", "DeliverBulb", "ScrewBulb", "ActivateSwitch", "PressSwitch"}) {
    const nlohmann::ordered_json& net = nets[pkg + name];
    ASSERT_TRUE(net.contains("expected_time")) << name;
    EXPECT_GT(net["expected_time"].get<double>(), 0.5) << name;  // every one moves the arm
    EXPECT_GT(net["durations"]["simulated"].get<int>(), 0) << name;
  }
  // Each task runs once in the process: the process's expected time is the tasks' times weighted
  // by the probability of getting to them, so every task's time is the one the process used.
  auto time = [&](const char* name) { return nets[pkg + name]["expected_time"].get<double>(); };
  auto p = [&](const char* name, const char* outcome) {
    return nets[pkg + name]["outcomes"][outcome].get<double>();
  };
  const double picked = p("PickUpBulb", "pickedUp");
  const double delivered = picked * p("DeliverBulb", "delivered");
  const double screwed = delivered * p("ScrewBulb", "screwedIn");
  EXPECT_NEAR(time("ScrewInLightbulb"),
              time("PickUpBulb") + picked * time("DeliverBulb") + delivered * time("ScrewBulb") +
                  screwed * time("ActivateSwitch"),
              1e-9);
}

TEST(CliAnalyzeSubNets, NetsWithoutAListedSuccessOutcomeSucceedWithTheirFirst) {
  const fs::path dir = fs::path(testing::TempDir()) / "lr-cli-analyze-success";
  fs::create_directories(dir);
  std::ofstream(dir / "lightrocks.toml") << "[thresholds]\nsuccess_outcomes = [\"done\"]\n";
  const std::string args = "-I models models/assembly/lightbulb --config " + (dir / "lightrocks.toml").string();
  const Result text = Lightrocks("analyze " + args);
  EXPECT_EQ(text.out.find("success ():"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("success (pickedUp): 0.9\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("success (lightOn): 0.622317\n"), std::string::npos) << text.out;
  for (const auto& [name, net] : AnalyzedNets(args)) {
    ASSERT_EQ(net["success_outcomes"].size(), 1u) << name;
    const std::string success = net["success_outcomes"][0].get<std::string>();
    EXPECT_EQ(success, net["outcomes"].begin().key()) << name;  // the first declared outcome
    EXPECT_NEAR(net["success_probability"].get<double>(), net["outcomes"][success].get<double>(),
                1e-12)
        << name;
    // Its success path is no failure path.
    for (const auto& failure : net["failure_paths"]) EXPECT_NE(failure["end"], success) << name;
  }
  fs::remove_all(dir);
}

}  // namespace

// SRDF group states are taught poses for LR109 too (docs/verification.md, "SRDF group states"):
// `check --workcell` reported LR109 for a model's `@home` that only the robot's SRDF teaches,
// while `verify` used the state.
namespace {

const char kArmSrdf[] =
    "<?xml version=\"1.0\"?>\n"
    "<robot name=\"arm\">\n"
    "  <group name=\"arm\"><chain base_link=\"base_link\" tip_link=\"tool0\"/></group>\n"
    "  <group_state name=\"home\" group=\"arm\">\n"
    "    <joint name=\"joint1\" value=\"0\"/>\n"
    "    <joint name=\"joint2\" value=\"0.2\"/>\n"
    "    <joint name=\"joint3\" value=\"0.3\"/>\n"
    "  </group_state>\n"
    "</robot>\n";

// The 3-joint arm of tests/golden/cases/lr618_unchecked_motions: its task `Fetch` goes to `@pick`
// and then to `@home` (or `home`, spelled so), the workcell teaches `pick` and names the SRDF
// `srdf`, which teaches `home`. Returns the arguments of a check or verify.
std::string SrdfStateCase(const std::string& name, const std::string& srdf,
                          const std::string& home = "home") {
  const fs::path source = fs::path(LR_SOURCE_DIR) / "tests/golden/cases/lr618_unchecked_motions";
  const fs::path dir = fs::path(testing::TempDir()) / ("lr-cli-srdf-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "cells");
  fs::copy(source / "demo", dir / "demo", fs::copy_options::recursive);
  fs::copy(source / "robots", dir / "robots", fs::copy_options::recursive);
  std::ofstream(dir / "robots/arm.srdf") << srdf;
  std::string fetch = Read(source / "demo/Fetch.task");
  fetch.replace(fetch.find("@home"), 5, "@" + home);
  std::ofstream(dir / "demo/Fetch.task") << fetch;
  std::ofstream(dir / "cells/Cell.workcell")
      << "package cells;\n\nimport demo.Robot;\n\nworkcell Cell {\n"
         "  robot arm urdf \"../robots/arm.urdf\" srdf \"../robots/arm.srdf\" base (0 m, 0 m, 0.5 m);\n"
         "  tool gripper urdf \"../robots/gripper.urdf\" mount tool0 tcp (0 m, 0 m, 0.09 m);\n"
         "  box table size (0.6 m, 0.6 m, 0.04 m) at (0.5 m, 0 m, 0.41 m);\n"
         "  pose pick joints (0 deg, 30 deg, 30 deg);\n"
         "  bind Arm -> arm;\n}\n";
  return "--workcell '" + (dir / "cells/Cell.workcell").string() + "' -I '" + dir.string() +
         "' '" + (dir / "demo").string() + "'";
}

std::vector<std::string> Codes(const std::string& json) {
  std::vector<std::string> codes;
  const nlohmann::json report = nlohmann::json::parse(json, nullptr, false);
  if (report.is_discarded()) return {"(no JSON)"};
  for (const auto& finding : report["findings"]) codes.push_back(finding["code"].get<std::string>());
  return codes;
}

TEST(CliCheck, SrdfGroupStatesAreTaughtPoses) {
  const std::string args = SrdfStateCase("known", kArmSrdf);
  const Result check = Lightrocks("check " + args + " --format json");
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_EQ(Codes(check.out), std::vector<std::string>{}) << check.out;
  // `verify` agrees: the state is the pose, and every motion is checked.
  const Result verify = Lightrocks("verify " + args, true);
  EXPECT_EQ(verify.status, 0) << verify.out;
  EXPECT_EQ(verify.out.find("[LR109]"), std::string::npos) << verify.out;
  EXPECT_NE(verify.out.find("| home | ok | (0.0, 11.5, 17.2) deg | SRDF group state |"),
            std::string::npos)
      << verify.out;
}

TEST(CliCheck, MisspelledSrdfGroupStateIsOneLR109WithTheState) {
  const std::string args = SrdfStateCase("misspelled", kArmSrdf, "homw");
  const Result check = Lightrocks("check " + args);
  EXPECT_EQ(check.status, 1) << check.out;
  EXPECT_NE(check.out.find("error[LR109]: the workcell has no taught pose `homw`"), std::string::npos)
      << check.out;
  EXPECT_NE(check.out.find("help: did you mean `@home`?"), std::string::npos) << check.out;
  // The note points at the robot line's `srdf "…"`, where the workcell takes the state from.
  EXPECT_NE(check.out.find("note: pose `home` is taught here (") , std::string::npos) << check.out;
  EXPECT_NE(check.out.find("cells/Cell.workcell:6:44)"), std::string::npos) << check.out;
  const Result verify = Lightrocks("verify " + args + " --format json");
  EXPECT_EQ(Codes(verify.out), (std::vector<std::string>{"LR616", "LR109"})) << verify.out;
}

TEST(CliCheck, UnreadableSrdfTeachesNothing) {
  // Not XML: `verify` reports the file (LR610), and no state is known to either command.
  const std::string args = SrdfStateCase("broken", "<robot name=\"arm\"><group_state name=\"home\"");
  const Result check = Lightrocks("check " + args + " --format json");
  EXPECT_EQ(check.status, 1) << check.out;
  EXPECT_EQ(Codes(check.out), std::vector<std::string>{"LR109"}) << check.out;
  const Result verify = Lightrocks("verify " + args);
  EXPECT_EQ(verify.status, 1) << verify.out;
  EXPECT_NE(verify.out.find("error[LR610]: the SRDF is not well-formed XML"), std::string::npos)
      << verify.out;
}

}  // namespace
