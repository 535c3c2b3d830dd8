# Paper-reproduction report: scripts/paper-report against a real nashgridd, the findings checked.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  find_program(NG_GNUPLOT gnuplot)
  set(NG_REPORT_ARGS "")
  if(NOT NG_GNUPLOT)
    message(STATUS "gnuplot not found: the report test runs without plots")
    set(NG_REPORT_ARGS --no-plots)
  endif()
  add_test(NAME report_paper_findings_hold_on_city
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/check_report.py
                   --script ${PROJECT_SOURCE_DIR}/scripts/paper-report
                   --daemon $<TARGET_FILE:nashgridd> ${NG_REPORT_ARGS})
  set_tests_properties(report_paper_findings_hold_on_city PROPERTIES TIMEOUT 60)
else()
  message(STATUS "python3 not found: the paper-report test is skipped")
endif()
