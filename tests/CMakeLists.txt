include(GoogleTest)

# Each test's timeout, s: MCSWIFT_TEST_TIMEOUT when set around a call.
function(mcswift_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main mcswift_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT MCSWIFT_TEST_TIMEOUT)
    set(MCSWIFT_TEST_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${MCSWIFT_TEST_TIMEOUT})
endfunction()

mcswift_test(test_model mcswift::model Ceres::ceres)
mcswift_test(test_tandem mcswift::model Ceres::ceres)
mcswift_test(test_data mcswift::data mcswift::synth)
mcswift_test(test_fit mcswift::pipeline mcswift::fit mcswift::synth)
mcswift_test(test_reports mcswift::reports nlohmann_json::nlohmann_json)
mcswift_test(test_tir mcswift::reports mcswift::data)
mcswift_test(test_tydex mcswift::data mcswift::synth)
mcswift_test(test_footprints mcswift::footprints mcswift::data opencv_imgcodecs)
mcswift_test(test_contact mcswift::pipeline mcswift::fit mcswift::footprints opencv_imgcodecs)
mcswift_test(test_enveloping mcswift::pipeline mcswift::fit mcswift::synth)
mcswift_test(test_relaxation mcswift::pipeline mcswift::fit mcswift::synth)
# A second drum simulator, written from MODEL.md and the seed without this
# code (tests/independent/README.md): the ring fit is checked on its data.
add_executable(independent_drum_sim independent/drum_sim.cc)
target_link_libraries(independent_drum_sim PRIVATE Eigen3::Eigen)
mcswift_test(test_cli mcswift::synth mcswift::data nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(test_cli PRIVATE MCSWIFT_BIN="$<TARGET_FILE:mcswift>"
                                            MCSWIFT_INDEPENDENT_DRUM="$<TARGET_FILE:independent_drum_sim>")
add_dependencies(test_cli mcswift independent_drum_sim)
# Whole diagnoses with drum runs: 4 min alone on 2 threads with the seed's
# drum contact (its Magic Formula solve), more beside another test.
set(MCSWIFT_TEST_TIMEOUT 900)
mcswift_test(test_diagnosis mcswift::pipeline mcswift::diagnosis mcswift::reports mcswift::synth)
unset(MCSWIFT_TEST_TIMEOUT)
add_test(NAME Report.RendersInHeadlessChromium
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:mcswift>)
set_tests_properties(Report.RendersInHeadlessChromium PROPERTIES TIMEOUT 300)
mcswift_test(test_modal mcswift::fit)
mcswift_test(test_ring mcswift::sim mcswift::fit)
mcswift_test(test_ring_fit mcswift::pipeline mcswift::fit mcswift::synth)
mcswift_test(test_mf_reader mcswift::data)
mcswift_test(test_propertyfile mcswift::reports mcswift::data mcswift::synth)
mcswift_test(test_templates mcswift::model Ceres::ceres)
mcswift_test(test_residuals mcswift::fit)
# Every command quoted in docs/ is tied to the figures it claims (or marked
# a timing or a synopsis): scripts/check-docs.py re-runs the tied ones.
add_test(NAME Docs.EveryQuotedCommandIsTiedOrMarked
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check-docs.py --list)
