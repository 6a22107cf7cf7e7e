# Another vendor's DDS against real Talus processes: Eclipse Cyclone DDS (Debian's
# cyclonedds-dev), with C types generated from idl/ by Cyclone's own idlc.
find_package(CycloneDDS CONFIG REQUIRED)
enable_language(C)
idlc_generate(TARGET talus_cyclone_types
  FILES
    ${PROJECT_SOURCE_DIR}/idl/Common.idl
    ${PROJECT_SOURCE_DIR}/idl/SensorSample.idl
    ${PROJECT_SOURCE_DIR}/idl/SafetyStatus.idl
    ${PROJECT_SOURCE_DIR}/idl/OperatorRequest.idl
  INCLUDES ${PROJECT_SOURCE_DIR}/idl
  WARNINGS no-implicit-extensibility)
add_executable(talus-cyclone-probe cyclone_probe.c)
target_link_libraries(talus-cyclone-probe PRIVATE talus_cyclone_types CycloneDDS::ddsc m)

talus_add_gtest(talus_interop_test
  SOURCES cyclone_interop_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration
  LOCK talus_full_rig)
add_dependencies(talus_interop_test talus-cyclone-probe talus-bridge talus-supervisor talus-controller talus-record
  talus-launch)
