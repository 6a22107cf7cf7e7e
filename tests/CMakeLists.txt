# Every test runs through ctest. Each area keeps its tests in its own folder here.
add_subdirectory(support)
foreach(part runtime integration interop gait plant cable laws adaptive sim controller bridge supervisor record arming dashboard perf security deploy style tooling)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt AND NOT part IN_LIST TALUS_EXCLUDE_PARTS)
    add_subdirectory(${part})
  endif()
endforeach()
