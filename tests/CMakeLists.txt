# One ctest case per Check suite (tests/test_*.c), fixture plugins for the loader's refusals,
# one case per malformed configuration in tests/data/config, and any area's extra cases
# (tests/*/CMakeLists.txt).
if(NOT CHECK_FOUND)
  message(FATAL_ERROR "Check is needed for the tests (scripts/install-deps), or -DTN_TESTS=OFF")
endif()

set(TN_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
file(MAKE_DIRECTORY ${TN_FIXTURE_DIR})
file(GLOB TN_FIXTURES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/*.c)
set(TN_FIXTURE_TARGETS "")
foreach(src ${TN_FIXTURES})
  get_filename_component(n ${src} NAME_WE)
  add_library(fixture_${n} MODULE ${src})
  set_target_properties(fixture_${n} PROPERTIES PREFIX "" OUTPUT_NAME ${n}
    LIBRARY_OUTPUT_DIRECTORY ${TN_FIXTURE_DIR})
  target_link_libraries(fixture_${n} PRIVATE tentacle)
  target_include_directories(fixture_${n} SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
  list(APPEND TN_FIXTURE_TARGETS fixture_${n})
endforeach()

# Fault-injecting plugins that load cleanly, in a folder of their own (--plugin-path).
file(MAKE_DIRECTORY ${TN_FIXTURE_DIR}/faults)
file(GLOB TN_FAULT_FIXTURES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/faults/*.c)
foreach(src ${TN_FAULT_FIXTURES})
  get_filename_component(n ${src} NAME_WE)
  add_library(fixture_${n} MODULE ${src})
  set_target_properties(fixture_${n} PROPERTIES PREFIX "" OUTPUT_NAME ${n}
    LIBRARY_OUTPUT_DIRECTORY ${TN_FIXTURE_DIR}/faults)
  target_link_libraries(fixture_${n} PRIVATE tentacle)
  target_include_directories(fixture_${n} SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
  list(APPEND TN_FIXTURE_TARGETS fixture_${n})
endforeach()

# Model plugins for the output tests, in a folder of their own (--plugin-path).
file(MAKE_DIRECTORY ${TN_FIXTURE_DIR}/models)
file(GLOB TN_MODEL_FIXTURES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/models/*.c)
foreach(src ${TN_MODEL_FIXTURES})
  get_filename_component(n ${src} NAME_WE)
  add_library(fixture_${n} MODULE ${src})
  set_target_properties(fixture_${n} PROPERTIES PREFIX "" OUTPUT_NAME ${n}
    LIBRARY_OUTPUT_DIRECTORY ${TN_FIXTURE_DIR}/models)
  target_link_libraries(fixture_${n} PRIVATE tentacle)
  target_include_directories(fixture_${n} SYSTEM PRIVATE ${GSL_INCLUDE_DIRS})
  list(APPEND TN_FIXTURE_TARGETS fixture_${n})
endforeach()

add_library(tn_testutil STATIC ${CMAKE_CURRENT_SOURCE_DIR}/testutil.c)
target_include_directories(tn_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tn_testutil PUBLIC tentacle_host tentacle tn_gsl PkgConfig::CHECK PkgConfig::SQLITE)
target_compile_definitions(tn_testutil PUBLIC
  TN_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  TN_TEST_FIXTURE_DIR="${TN_FIXTURE_DIR}"
  TN_TEST_PLUGIN_DIR="${TN_PLUGIN_BUILD_DIR}"
  TN_TEST_BIN="${CMAKE_BINARY_DIR}/bin/tentacle"
  TN_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
if(TN_HAVE_MPI)
  target_compile_definitions(tn_testutil PUBLIC TN_TEST_MPI=1)
endif()

file(GLOB TN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
list(SORT TN_TEST_SOURCES)
foreach(src ${TN_TEST_SOURCES})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} PRIVATE tn_testutil PkgConfig::SQLITE PkgConfig::JANSSON m)
  add_dependencies(${n} tentacle_cli ${TN_FIXTURE_TARGETS})
  string(REPLACE "test_" "" case ${n})
  add_test(NAME ${case} COMMAND ${n})
  set_tests_properties(${case} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=600;CK_FORK=yes"
    TIMEOUT 900)
endforeach()

# The snapshots' reader and writer are internal to libtentacle-host: compiled into their test.
target_sources(test_snapshot PRIVATE ${CMAKE_SOURCE_DIR}/core/plugin_snapshot.c)
target_include_directories(test_snapshot PRIVATE ${CMAKE_SOURCE_DIR}/core)

# The jansson table (core/json_lazy.c) with a library name that does not exist.
target_sources(test_json_lazy PRIVATE ${CMAKE_SOURCE_DIR}/core/json_lazy.c)
target_include_directories(test_json_lazy PRIVATE ${CMAKE_SOURCE_DIR}/core)
target_compile_definitions(test_json_lazy PRIVATE TN_JANSSON_SONAME="libtn-no-such-jansson.so.4")

# Malformed configurations: tests/data/config/NAME.ini with the message expected on stderr in
# NAME.expect (a substring, after replacing %DATA% with the folder).
file(GLOB TN_BAD_CONFIGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/config/bad_*.ini)
list(SORT TN_BAD_CONFIGS)
foreach(ini ${TN_BAD_CONFIGS})
  get_filename_component(n ${ini} NAME_WE)
  add_test(NAME config_${n}
    COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR}/bin/tentacle -DINI=${ini}
            -DEXPECT=${CMAKE_CURRENT_SOURCE_DIR}/data/config/${n}.expect
            -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data/config
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_config.cmake)
endforeach()

file(GLOB TN_TEST_AREAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT TN_TEST_AREAS)
foreach(f ${TN_TEST_AREAS})
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()

# The CVODE plugin's band solver, compiled into its test (the plugin keeps it internal).
target_sources(test_band PRIVATE ${PROJECT_SOURCE_DIR}/plugins/integrator/sundials/cvode_band.c)
target_link_libraries(test_band PRIVATE tn_sundials_cvode)

# The mlp's choice between two threads and one, compiled into its test (internal to the plugin).
target_sources(test_mlp_pick PRIVATE ${PROJECT_SOURCE_DIR}/plugins/surrogate/mlp/mlp_pick.c)

# The integrator tests run the GSL and SUNDIALS plugins.
foreach(t test_bench_integrators test_gsl_integrators)
  if(TARGET ${t} AND TARGET tn_plugin_gsl)
    add_dependencies(${t} tn_plugin_gsl tn_plugin_sundials)
  endif()
endforeach()

# The front's gaps, compiled into the refine test (internal to libtentacle-host).
target_sources(test_study_refine PRIVATE ${PROJECT_SOURCE_DIR}/core/front_gaps.c)
target_include_directories(test_study_refine PRIVATE ${PROJECT_SOURCE_DIR}/core)

# The bench's curve and fronts, compiled into its test (they are internal to the command).
target_sources(test_bench_studies PRIVATE ${PROJECT_SOURCE_DIR}/core/cli/bench_curve.c
  ${PROJECT_SOURCE_DIR}/core/cli/bench_fronts.c)
target_include_directories(test_bench_studies PRIVATE ${PROJECT_SOURCE_DIR}/core/cli)
