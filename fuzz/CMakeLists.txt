# libFuzzer targets: one per parser, one for images, one for the pipeline (-DMCSWIFT_FUZZ=ON with clang; see
# fuzz/README.md). Each target checks a property, not only the absence of a
# crash: a parse either succeeds or raises InputError, and what it accepts
# satisfies the parser's contract.
foreach(target fuzz_tir fuzz_tydex fuzz_channels fuzz_campaign)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE mcswift::data)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_image fuzz_image.cc)
target_link_libraries(fuzz_image PRIVATE mcswift::footprints mcswift::data)
target_link_options(fuzz_image PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_pipeline fuzz_pipeline.cc)
target_link_libraries(fuzz_pipeline PRIVATE mcswift::pipeline mcswift::reports mcswift::footprints mcswift::data)
target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
