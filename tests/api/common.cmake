# common API tests: problem details and decoding helpers; the data-driven case runner.
ng_add_unit_test(test_problem api/test_problem.c LIBS ng_api)

# api_cases runs every tests/api/cases/*.json. ng_api is linked whole so that the runner's weak
# references find every handler that has landed, and skip the cases of those that have not.
add_executable(api_cases api/run_cases.c)
target_link_libraries(api_cases PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,ng_api>" ng_core
                                        PkgConfig::CMOCKA PkgConfig::JANSSON)
ng_target_defaults(api_cases)
add_test(NAME api_cases COMMAND api_cases ${CMAKE_CURRENT_SOURCE_DIR}/api/cases)
