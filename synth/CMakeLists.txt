add_library(mcswift_synth synth.cc)
target_include_directories(mcswift_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_synth PUBLIC mcswift::model mcswift::sim mcswift::data mcswift::footprints
  PRIVATE nlohmann_json::nlohmann_json mcswift_warnings)
add_library(mcswift::synth ALIAS mcswift_synth)
