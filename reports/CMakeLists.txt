add_library(mcswift_reports findings.cc results.cc conversions.cc tir_eval.cc fit_source.cc diagnosis_json.cc html_report.cc plots.cc)
target_include_directories(mcswift_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_reports PUBLIC mcswift::pipeline mcswift::fit mcswift::diagnosis mcswift::data
  PRIVATE nlohmann_json::nlohmann_json mcswift_warnings)
add_library(mcswift::reports ALIAS mcswift_reports)
