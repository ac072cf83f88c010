set(DEMO_DIR ${PROJECT_SOURCE_DIR}/data/demo)
file(GLOB_RECURSE DEMO_ABS CONFIGURE_DEPENDS ${DEMO_DIR}/*.yaml ${DEMO_DIR}/*.csv)
set(DEMO_REL "")
foreach(f IN LISTS DEMO_ABS)
  file(RELATIVE_PATH r ${DEMO_DIR} ${f})
  list(APPEND DEMO_REL ${r})
endforeach()
string(REPLACE ";" "|" DEMO_REL_ARG "${DEMO_REL}")
set(DEMO_CC ${CMAKE_CURRENT_BINARY_DIR}/demo_files.cc)
add_custom_command(OUTPUT ${DEMO_CC}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${DEMO_DIR} -DOUT=${DEMO_CC} "-DFILES=${DEMO_REL_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${DEMO_ABS} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding the demo campaign" VERBATIM)

add_executable(mcswift main.cc ${DEMO_CC})
target_link_libraries(mcswift PRIVATE mcswift::pipeline mcswift::fit mcswift::diagnosis mcswift::synth mcswift::reports mcswift::data
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(mcswift PRIVATE -Wall -Wextra)
