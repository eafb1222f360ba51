// End-to-end tests of the `lightrocks` binary: exit codes, output, and that nothing a user
// wrote changes unless asked.
#include <algorithm>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
  EXPECT_EQ(first.status, 1);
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
                             "--min-clearance-mm -1", "--plan-budget nan", "--max-cycles 0",
                             "--joint-margin-deg x"}) {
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

}  // namespace
