# The plugin SDK end to end (check_sdk.sh): install into a temporary prefix, build the
# examples in examples/plugins/ with find_package(tentacle) and pkg-config, load them, check
# their values and run a short study with each.
find_program(TN_SDK_SH sh)
find_program(TN_SDK_PKG_CONFIG pkg-config)
if(TN_ASAN OR TN_UBSAN)
  # The examples build out of the tree without the sanitizers, and an uninstrumented program
  # cannot load an instrumented libtentacle: the normal build runs this case.
  message(STATUS "tentacle: sdk_examples test skipped in a sanitizer build")
elseif(TN_SDK_SH AND TN_SDK_PKG_CONFIG)
  add_test(NAME sdk_examples
    COMMAND ${TN_SDK_SH} ${CMAKE_CURRENT_SOURCE_DIR}/check_sdk.sh ${CMAKE_COMMAND}
            ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work
            ${CMAKE_C_COMPILER})
  set_tests_properties(sdk_examples PROPERTIES TIMEOUT 300)
else()
  message(STATUS "tentacle: sdk_examples test skipped (needs sh and pkg-config)")
endif()

# A C++ plugin out of the tree (check_cxx.sh, tests/sdk/cxx): C++ is enabled only in that
# project, never in the tree's own build.
find_program(TN_SDK_CXX NAMES c++ g++ clang++)
if(TN_ASAN OR TN_UBSAN)
  message(STATUS "tentacle: sdk_cxx test skipped in a sanitizer build")
elseif(TN_SDK_SH AND TN_SDK_CXX)
  add_test(NAME sdk_cxx
    COMMAND ${TN_SDK_SH} ${CMAKE_CURRENT_SOURCE_DIR}/check_cxx.sh ${CMAKE_COMMAND}
            ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${TN_SDK_CXX})
  set_tests_properties(sdk_cxx PROPERTIES TIMEOUT 300)
else()
  message(STATUS "tentacle: sdk_cxx test skipped (needs sh and a C++ compiler)")
endif()
