add_library(mcswift_data error.cc text.cc units.cc channels.cc campaign.cc tir.cc tydex.cc mf_reader.cc)
target_include_directories(mcswift_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_data PUBLIC yaml-cpp PRIVATE mcswift_warnings)
add_library(mcswift::data ALIAS mcswift_data)
