# network API tests: the cases tests/api/cases/{assemble,simulate,network,examples}-*.json run in
# api_cases (tests/api/common.cmake); no executable of their own.
