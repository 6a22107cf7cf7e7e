#pragma once
// What a refusal says: the message of the exception `f` throws, or "(no error)" when it throws none.
// Tests of bad files and inputs compare it with the file:line:key they expect.
#include <exception>
#include <functional>
#include <string>

namespace talus::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace talus::testing
