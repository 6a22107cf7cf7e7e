# talus-security: the lab's PKI for DDS Security (docs/security.md): init and check.
add_library(talus_security_documents STATIC documents.cpp)
target_include_directories(talus_security_documents PUBLIC .)
target_link_libraries(talus_security_documents PUBLIC talus_runtime)

add_executable(talus-security main.cpp openssl.cpp)
target_link_libraries(talus-security PRIVATE talus_security_documents talus_runtime)
