file(GLOB LR_EXPLANATION_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/explanations/LR*.md")
set(LR_EXPLANATIONS_CC "${CMAKE_CURRENT_BINARY_DIR}/generated/explanations.cc")
add_custom_command(
  OUTPUT "${LR_EXPLANATIONS_CC}"
  COMMAND ${CMAKE_COMMAND} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/docs/explanations
          -DOUTPUT=${LR_EXPLANATIONS_CC} -P ${PROJECT_SOURCE_DIR}/cmake/embed_explanations.cmake
  DEPENDS ${LR_EXPLANATION_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_explanations.cmake
  COMMENT "Embedding diagnostic explanations")

add_library(lr_driver
  explain_command.cc
  fmt_command.cc
  unified_diff.cc
  check_command.cc
  cli_common.cc
  statechart_command.cc
  analyze_command.cc
  generate_command.cc
  diff_command.cc
  "${LR_EXPLANATIONS_CC}"
)
target_include_directories(lr_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_driver PUBLIC lr_pipeline lr_pipeline_diff lr_analysis lr_codegen lr_reports
                      lr_frontend CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(lr_driver PUBLIC LR_VERSION="${PROJECT_VERSION}")

# `verify` links the verification libraries; it is its own library and executable so that
# `lightrocks` itself starts fast.
add_library(lr_verify_driver verify_command.cc report_command.cc lsp_command.cc
            robot_command.cc)
target_link_libraries(lr_verify_driver PUBLIC lr_driver lr_pipeline_kinematic
                      lr_pipeline_diff_kinematic lr_html_report lr_lsp
                      PRIVATE nlohmann_json::nlohmann_json)

add_executable(lightrocks-verify verify_main.cc)
target_compile_definitions(lr_verify_driver PRIVATE LR_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
target_link_libraries(lightrocks-verify PRIVATE lr_verify_driver CLI11::CLI11)

add_executable(lightrocks main.cc)
target_link_libraries(lightrocks PRIVATE lr_driver CLI11::CLI11)
add_dependencies(lightrocks lightrocks-verify)

# `cmake --install BUILD --prefix PREFIX`: both executables into PREFIX/bin, because `lightrocks`
# runs `lightrocks-verify` from its own folder (main.cc), and the run-time header that generated
# C++ includes as <lightrocks/runtime.h> into PREFIX/include.
include(GNUInstallDirs)
install(TARGETS lightrocks lightrocks-verify RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/lightrocks DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The diagnostics reference, which the language server's codes link to (lsp_command.cc).
install(FILES ${PROJECT_SOURCE_DIR}/docs/diagnostics.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
