# The house style holds: every C++ file of the tree is formatted as .clang-format says.
add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(style.clang_format PROPERTIES LABELS unit TIMEOUT 300)
