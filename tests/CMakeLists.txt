include(GoogleTest)

# Frontend and analysis: the tests CI also runs under AddressSanitizer and UBSan.
add_executable(lr_frontend_tests
  frontend/lexer_test.cc
  frontend/parser_test.cc
  frontend/loader_test.cc
  frontend/printer_test.cc
  frontend/hostile_input_test.cc
  frontend/fuzz_dictionary_test.cc
)
target_link_libraries(lr_frontend_tests PRIVATE lr_driver lr_frontend GTest::gtest_main)
target_compile_definitions(lr_frontend_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_frontend_tests PROPERTIES LABELS sanitize DISCOVERY_TIMEOUT 60)

add_executable(lr_analysis_tests
  analysis/golden_test.cc
  analysis/explanation_test.cc
  analysis/resolve_test.cc
  analysis/net_property_test.cc
  analysis/statechart_test.cc
  analysis/probability_test.cc
  analysis/fix_test.cc
  analysis/recheck_test.cc
)
target_link_libraries(lr_analysis_tests PRIVATE lr_driver lr_analysis lr_verification lr_sim GTest::gtest_main
                      tomlplusplus::tomlplusplus)  # golden.toml of the golden cases
target_compile_definitions(lr_analysis_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_analysis_tests PROPERTIES LABELS sanitize DISCOVERY_TIMEOUT 60)

# Seeded single mutations of the shipped models: one mistake, one finding, where it is.
add_executable(lr_mutation_tests analysis/mutation_test.cc)
target_link_libraries(lr_mutation_tests PRIVATE lr_driver GTest::gtest_main)
target_compile_definitions(lr_mutation_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_mutation_tests PROPERTIES LABELS mutation DISCOVERY_TIMEOUT 60)

add_executable(lr_cli_tests cli/cli_test.cc)
target_link_libraries(lr_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(lr_cli_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LR_BINARY="$<TARGET_FILE:lightrocks>")
add_dependencies(lr_cli_tests lightrocks lightrocks-verify)
gtest_discover_tests(lr_cli_tests PROPERTIES LABELS "cli" DISCOVERY_TIMEOUT 60)

# The installed toolkit: `cmake --install` into a scratch prefix and the installed executables;
# and a `lightrocks` copied without its sibling `lightrocks-verify` (cli/install_test.cmake).
foreach(variant installed alone)
  set(alone OFF)
  if(variant STREQUAL "alone")
    set(alone ON)
  endif()
  add_test(NAME Install.${variant}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test-${variant}
                   -DCXX=${CMAKE_CXX_COMPILER} -DALONE=${alone}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_test.cmake)
  set_tests_properties(Install.${variant} PROPERTIES LABELS cli)
endforeach()

# `lightrocks robot acm` through the binary, on the published robots in ../shared/robots.
add_executable(lr_robot_cli_tests cli/robot_acm_test.cc)
target_link_libraries(lr_robot_cli_tests PRIVATE GTest::gtest_main)
target_include_directories(lr_robot_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})  # tests/missing_tool.h
target_compile_definitions(lr_robot_cli_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LR_BINARY="$<TARGET_FILE:lightrocks>")
add_dependencies(lr_robot_cli_tests lightrocks lightrocks-verify)
gtest_discover_tests(lr_robot_cli_tests PROPERTIES LABELS "cli" DISCOVERY_TIMEOUT 60)

# The libFuzzer targets (docs/fuzzing.md), built with clang and -fsanitize=fuzzer-no-link; the
# target `lr_fuzz` builds them all. Each needs only its own libraries: frontend and analysis,
# the robot description loader, single files of sim/ and cli/; nothing links FCL or OMPL.
# tools/fuzz.sh runs them, reading their names from fuzz-targets.txt in the build folder.
if(LR_FUZZ)
  set(LR_FUZZ_MODEL_TARGETS cd action skill task process workcell)
  set(LR_FUZZ_TARGETS ${LR_FUZZ_MODEL_TARGETS} urdf srdf scenario outcome_stats config)
  add_library(lr_fuzz_models STATIC fuzz/fuzz_models.cc)
  target_link_libraries(lr_fuzz_models PUBLIC lr_analysis)
  target_compile_definitions(lr_fuzz_models PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(target ${LR_FUZZ_MODEL_TARGETS} outcome_stats)
    add_executable(lr_fuzz_${target} fuzz/fuzz_${target}.cc)
    target_link_libraries(lr_fuzz_${target} PRIVATE lr_fuzz_models)
  endforeach()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  foreach(target urdf srdf)
    add_executable(lr_fuzz_${target} fuzz/fuzz_${target}.cc)
    target_link_libraries(lr_fuzz_${target} PRIVATE lr_robot_description Eigen3::Eigen)
    target_compile_definitions(lr_fuzz_${target} PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  add_executable(lr_fuzz_scenario fuzz/fuzz_scenario.cc ${PROJECT_SOURCE_DIR}/sim/scenario.cc)
  target_link_libraries(lr_fuzz_scenario PRIVATE lr_frontend)
  add_executable(lr_fuzz_config fuzz/fuzz_config.cc ${PROJECT_SOURCE_DIR}/pipeline/config.cc)
  target_link_libraries(lr_fuzz_config PRIVATE lr_frontend tomlplusplus::tomlplusplus)
  set(LR_FUZZ_EXECUTABLES)
  foreach(target ${LR_FUZZ_TARGETS})
    target_compile_options(lr_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(lr_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND LR_FUZZ_EXECUTABLES lr_fuzz_${target})
  endforeach()
  add_custom_target(lr_fuzz DEPENDS ${LR_FUZZ_EXECUTABLES})
  list(JOIN LR_FUZZ_TARGETS "\n" LR_FUZZ_TARGET_LINES)
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz-targets.txt "${LR_FUZZ_TARGET_LINES}\n")
endif()

# Scale tests: big inputs, run in the normal build only.
add_executable(lr_scale_tests analysis/scale_test.cc)
target_link_libraries(lr_scale_tests PRIVATE lr_driver GTest::gtest_main)
target_compile_definitions(lr_scale_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_scale_tests PROPERTIES LABELS scale DISCOVERY_TIMEOUT 60)

add_executable(lr_verification_tests
  verification/kinematics_test.cc
  verification/ik_closed_form_test.cc
  verification/collision_test.cc
  verification/certified_motion_test.cc
  verification/verify_test.cc
  verification/determinism_test.cc
  verification/jobs_test.cc
  verification/robot_loading_test.cc
  verification/self_collision_test.cc
  verification/real_robots_test.cc
  verification/collision_prefilter_test.cc
)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
target_link_libraries(lr_verification_tests PRIVATE lr_verify_driver lr_verification Eigen3::Eigen
                      GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(lr_verification_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# The simulation: scenario traces, exhaustive path sets, attach and detach.
add_executable(lr_sim_tests sim/sim_test.cc)
target_link_libraries(lr_sim_tests PRIVATE lr_verify_driver lr_sim GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(lr_sim_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One label per test binary: gtest_discover_tests splits a list of labels into separate
# properties, so "sim;sanitize" left these tests with the label `sim` only. tools/test.sh runs
# the labels `sanitize` and `sim` under the sanitizers.
gtest_discover_tests(lr_sim_tests PROPERTIES LABELS sim DISCOVERY_TIMEOUT 60)

# Generated C++ on the simulation: the C++ of the LBR case studies is generated at build time
# and compiled into the test, which runs it through lr::SimulatedRobot against the interpreter.
file(GLOB_RECURSE LR_LBR_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/assembly/*
     ${PROJECT_SOURCE_DIR}/models/lbr/* ${PROJECT_SOURCE_DIR}/models/domain/*)
set(LR_GENERATED_LBR ${CMAKE_CURRENT_BINARY_DIR}/generated/lbr)
add_custom_command(
  OUTPUT ${LR_GENERATED_LBR}/lightrocks_models.h ${LR_GENERATED_LBR}/lightrocks_robot_api.h
  COMMAND lightrocks generate --target cpp -o ${LR_GENERATED_LBR} -I ${PROJECT_SOURCE_DIR}/models
          ${PROJECT_SOURCE_DIR}/models/assembly ${PROJECT_SOURCE_DIR}/models/lbr ${PROJECT_SOURCE_DIR}/models/domain
  DEPENDS lightrocks ${LR_LBR_MODELS} ${PROJECT_SOURCE_DIR}/codegen/cpp_target.cc
  COMMENT "Generating C++ of the LBR case studies"
  VERBATIM)
add_executable(lr_generated_sim_tests codegen/generated_on_sim_test.cc ${LR_GENERATED_LBR}/lightrocks_models.h
               ${LR_GENERATED_LBR}/lightrocks_robot_api.h)
target_include_directories(lr_generated_sim_tests PRIVATE ${LR_GENERATED_LBR} ${PROJECT_SOURCE_DIR}/runtime)
target_link_libraries(lr_generated_sim_tests PRIVATE lr_driver lr_sim GTest::gtest_main)
target_compile_definitions(lr_generated_sim_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_generated_sim_tests PROPERTIES LABELS codegen DISCOVERY_TIMEOUT 60)

# Code generation: registry, determinism, hostile names, SCXML through Qt's compiler.
find_package(pugixml REQUIRED)
add_executable(lr_codegen_tests codegen/codegen_test.cc)
target_link_libraries(lr_codegen_tests PRIVATE lr_driver lr_codegen pugixml::pugixml GTest::gtest_main)
target_compile_definitions(lr_codegen_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_codegen_tests PROPERTIES LABELS codegen DISCOVERY_TIMEOUT 60)

# The Promela target cross-checked with SPIN (skips when `spin` is not on PATH).
add_executable(lr_promela_tests codegen/promela_test.cc)
target_link_libraries(lr_promela_tests PRIVATE lr_driver lr_codegen GTest::gtest_main)
target_compile_definitions(lr_promela_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_promela_tests PROPERTIES LABELS codegen DISCOVERY_TIMEOUT 60)

# The HTML report: structure tests (parsed with pugixml) and the end-to-end test in headless
# Chromium, whose screenshot stays in report-artifacts/ of the build folder for CI.
add_executable(lr_report_tests reports/html_report_test.cc reports/report_browser_test.cc
               reports/report_pipeline_test.cc)
target_link_libraries(lr_report_tests PRIVATE lr_pipeline_kinematic lr_html_report pugixml::pugixml
                      GTest::gtest_main)
target_compile_definitions(lr_report_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LR_BINARY="$<TARGET_FILE:lightrocks>"
                           LR_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/report-artifacts")
add_dependencies(lr_report_tests lightrocks lightrocks-verify)
gtest_discover_tests(lr_report_tests PROPERTIES LABELS report DISCOVERY_TIMEOUT 60)

# `lightrocks lsp` over real pipes (tests/lsp_stdio): the server as an editor starts it.
add_executable(lr_lsp_stdio_tests lsp_stdio/stdio_test.cc)
target_link_libraries(lr_lsp_stdio_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(lr_lsp_stdio_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LR_BINARY="$<TARGET_FILE:lightrocks>")
add_dependencies(lr_lsp_stdio_tests lightrocks lightrocks-verify)
gtest_discover_tests(lr_lsp_stdio_tests PROPERTIES LABELS lsp DISCOVERY_TIMEOUT 60)

# Editor support (editors/, docs/editors.md), with Node.js, npm and Neovim. 77: a tool is
# missing (a skip; under CI=true the scripts fail instead). The npm packages of the tests are
# installed once per lock file into the build folder, never into the source tree.
set(LR_EDITORS_NPM ${CMAKE_CURRENT_BINARY_DIR}/editors-npm)
add_test(NAME Editors.grammar
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/grammar_test.sh ${LR_EDITORS_NPM})
add_test(NAME Editors.manifest
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/node_test.sh manifest_test.js)
add_test(NAME Editors.client
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/node_test.sh client_test.js)
add_test(NAME Editors.package
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/package_test.sh)
add_test(NAME Editors.client_contract
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/client_contract_test.sh
                 $<TARGET_FILE:lightrocks> ${LR_EDITORS_NPM})
add_test(NAME Editors.nvim_roundtrip
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/editors/nvim_roundtrip.sh $<TARGET_FILE:lightrocks>)
set_tests_properties(Editors.grammar Editors.manifest Editors.client Editors.package
                     Editors.client_contract Editors.nvim_roundtrip
                     PROPERTIES LABELS editors SKIP_RETURN_CODE 77)
set_tests_properties(Editors.grammar Editors.package Editors.client_contract PROPERTIES TIMEOUT 900)
set_tests_properties(Editors.nvim_roundtrip PROPERTIES TIMEOUT 400)

# The language server in-process over pipes (tests/lsp/lsp_test_client.h): one executable for
# every tests/lsp/*_test.cc.
file(GLOB LR_LSP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lsp/*_test.cc)
add_executable(lr_lsp_tests ${LR_LSP_TEST_SOURCES})
target_link_libraries(lr_lsp_tests PRIVATE lr_lsp GTest::gtest_main)
target_include_directories(lr_lsp_tests PRIVATE ${PROJECT_SOURCE_DIR})  # tests/lsp/lsp_test_client.h
target_compile_definitions(lr_lsp_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_lsp_tests PROPERTIES LABELS lsp DISCOVERY_TIMEOUT 60)

# `lightrocks diff` (tests/diff): a git repository built in the test from the shipped models, one
# commit per kind of change, compared through the library and through the binary; the CI
# integrations (action.yml, the GitLab template, the pre-commit hooks) parsed and run.
add_executable(lr_diff_tests diff/diff_test.cc)
target_link_libraries(lr_diff_tests PRIVATE lr_pipeline_diff lr_reports GTest::gtest_main)
target_include_directories(lr_diff_tests PRIVATE ${PROJECT_SOURCE_DIR})  # tests/diff/diff_repo.h
target_compile_definitions(lr_diff_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_diff_tests PROPERTIES LABELS diff DISCOVERY_TIMEOUT 60)
add_executable(lr_diff_kinematic_tests diff/diff_kinematic_test.cc)
target_link_libraries(lr_diff_kinematic_tests PRIVATE lr_pipeline_diff_kinematic lr_reports
                      GTest::gtest_main)
target_include_directories(lr_diff_kinematic_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(lr_diff_kinematic_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lr_diff_kinematic_tests PROPERTIES LABELS diff DISCOVERY_TIMEOUT 60)
add_executable(lr_diff_cli_tests diff/diff_cli_test.cc)
target_link_libraries(lr_diff_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(lr_diff_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(lr_diff_cli_tests PRIVATE LR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           LR_BINARY="$<TARGET_FILE:lightrocks>")
add_dependencies(lr_diff_cli_tests lightrocks lightrocks-verify)
gtest_discover_tests(lr_diff_cli_tests PROPERTIES LABELS diff DISCOVERY_TIMEOUT 60)
add_test(NAME Diff.ci_files
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/diff/ci_files_test.py
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE:lightrocks>)
set_tests_properties(Diff.ci_files PROPERTIES LABELS diff SKIP_RETURN_CODE 77 TIMEOUT 300)
