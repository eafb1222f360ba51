file(GLOB LR_EXPLANATION_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/explanations/LR*.md")
set(LR_EXPLANATIONS_CC "${CMAKE_CURRENT_BINARY_DIR}/generated/explanations.cc")
add_custom_command(
  OUTPUT "${LR_EXPLANATIONS_CC}"
  COMMAND ${CMAKE_COMMAND} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/docs/explanations
          -DOUTPUT=${LR_EXPLANATIONS_CC} -P ${PROJECT_SOURCE_DIR}/cmake/embed_explanations.cmake
  DEPENDS ${LR_EXPLANATION_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_explanations.cmake
  COMMENT "Embedding diagnostic explanations")

add_library(lr_driver
  driver.cc
  explain_command.cc
  fmt_command.cc
  check_command.cc
  config.cc
  statechart_command.cc
  verify_command.cc
  "${LR_EXPLANATIONS_CC}"
)
target_include_directories(lr_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_driver PUBLIC lr_verification lr_analysis lr_reports lr_frontend
                      PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(lr_driver PUBLIC LR_VERSION="${PROJECT_VERSION}")

add_executable(lightrocks main.cc)
target_link_libraries(lightrocks PRIVATE lr_driver CLI11::CLI11)
