add_library(lr_reports
  fingerprint.cc
  json_report.cc
  junit_report.cc
  location.cc
  sarif_report.cc
  statechart_report.cc
  text_report.cc
)
target_link_libraries(lr_reports PUBLIC lr_frontend lr_analysis PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(lr_reports PRIVATE LR_VERSION="${PROJECT_VERSION}")
