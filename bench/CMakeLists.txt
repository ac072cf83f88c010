add_executable(bench_static bench_static.cc)
target_link_libraries(bench_static PRIVATE mcswift::fit benchmark::benchmark mcswift_warnings)
target_compile_definitions(bench_static PRIVATE
  MCSWIFT_DEMO_CAMPAIGN="${PROJECT_SOURCE_DIR}/data/demo/campaign.yaml")
add_executable(bench_footprint bench_footprint.cc)
target_link_libraries(bench_footprint PRIVATE mcswift::footprints benchmark::benchmark mcswift_warnings)
add_executable(footprint_accuracy footprint_accuracy.cc)
target_link_libraries(footprint_accuracy PRIVATE mcswift::footprints mcswift_warnings)
