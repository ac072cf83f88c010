add_library(mcswift_model params.cc extensions.cc)
target_include_directories(mcswift_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_model PRIVATE mcswift_warnings)
add_library(mcswift::model ALIAS mcswift_model)
