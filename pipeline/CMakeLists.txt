# Campaign (data/) to typed measurements (fit/): channel files, footprint
# images through footprints/ (OpenCV), the base property file; and the order
# of the fitting stages over them (fit_campaign).
add_library(mcswift_pipeline campaign.cc fit_campaign.cc)
target_include_directories(mcswift_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcswift_pipeline PUBLIC mcswift::fit mcswift::data PRIVATE mcswift::footprints
  mcswift_warnings)
add_library(mcswift::pipeline ALIAS mcswift_pipeline)
