# Tests of rig-report (label unit): the key figures against analytic cases, the log reader, the
# SVG plotter, the whole command on logs of real runs, and the report rendered by headless
# Chromium. The logs come from report_write_test_log / test_log.cc: the model and the mock ECU
# stepped here, written in the format `rig sim --mode fast --record` writes.
add_library(report_test_log STATIC ${CMAKE_CURRENT_SOURCE_DIR}/test_log.cc)
target_include_directories(report_test_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(report_test_log PUBLIC hilrig::ecu_link sim_core hilrig::lcmtypes
  PRIVATE hilrig::warnings)

add_executable(report_write_test_log ${CMAKE_CURRENT_SOURCE_DIR}/write_test_log_main.cc)
target_link_libraries(report_write_test_log PRIVATE report_test_log hilrig::warnings)

add_executable(report_tests
  ${CMAKE_CURRENT_SOURCE_DIR}/kpi_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/log_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/svg_plot_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/report_test.cc)
target_link_libraries(report_tests PRIVATE hilrig_report report_test_log GTest::gmock
  GTest::gtest GTest::gtest_main hilrig::warnings)
target_compile_definitions(report_tests PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(report_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_test(NAME report_renders_in_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_in_chromium.sh $<TARGET_FILE_DIR:rig-report>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(report_renders_in_chromium PROPERTIES LABELS unit TIMEOUT 300)
# The script runs both executables.
add_dependencies(report_tests rig-report report_write_test_log)

# The contract with the recorder: `rig sim --record` logs read by `rig report` give rig sim's
# own summary figures.
add_test(NAME report_reads_rig_sim_record
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rig_sim_record.sh $<TARGET_FILE_DIR:rig>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(report_reads_rig_sim_record PROPERTIES LABELS unit TIMEOUT 120)
