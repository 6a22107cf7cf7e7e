# The project's own scripts, run on fixtures: the ctest digest that ./talus test prints at the end.
add_test(NAME tooling.ctest_digest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ctest_digest_test.sh
                                           ${PROJECT_SOURCE_DIR}/scripts/ctest-digest.sh)
set_tests_properties(tooling.ctest_digest PROPERTIES LABELS unit TIMEOUT 60)
