# bench/: programs that measure and print numbers (never pass/fail on timing).
foreach(part reaction record pingpong laws system)
  if(part STREQUAL "record" AND TARGET talus-record-bench)
    continue()  # already added by recorder/
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt AND NOT part IN_LIST TALUS_EXCLUDE_PARTS)
    add_subdirectory(${part})
  endif()
endforeach()
