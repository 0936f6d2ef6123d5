# Adversarial plugins and inputs: the third-party plugins of tests/fixtures/odd/ through the
# commands a user runs (plugins.sh), and command lines nobody had tried (inputs.sh); each case
# checks the exit status, the message and that a refusal writes nothing.
set(TN_ODD_FIXTURE_DIR ${TN_FIXTURE_DIR}/odd)
file(MAKE_DIRECTORY ${TN_ODD_FIXTURE_DIR})
set(TN_HARDEN_FIXTURES "")
foreach(n fx_odd fx_oddkinds)
  add_library(fixture_${n} MODULE ${PROJECT_SOURCE_DIR}/tests/fixtures/odd/${n}.c)
  set_target_properties(fixture_${n} PROPERTIES PREFIX "" OUTPUT_NAME ${n}
    LIBRARY_OUTPUT_DIRECTORY ${TN_ODD_FIXTURE_DIR})
  target_link_libraries(fixture_${n} PRIVATE tentacle m)
  list(APPEND TN_HARDEN_FIXTURES fixture_${n})
endforeach()
# One model per file with a name at fault (a refusal skips the whole file).
file(MAKE_DIRECTORY ${TN_ODD_FIXTURE_DIR}/names)
foreach(v RANGE 1 12)
  add_library(fixture_fx_oddname_${v} MODULE ${PROJECT_SOURCE_DIR}/tests/fixtures/odd/fx_oddname.c)
  set_target_properties(fixture_fx_oddname_${v} PROPERTIES PREFIX "" OUTPUT_NAME fx_oddname_${v}
    LIBRARY_OUTPUT_DIRECTORY ${TN_ODD_FIXTURE_DIR}/names)
  target_compile_definitions(fixture_fx_oddname_${v} PRIVATE FX_VARIANT=${v})
  target_link_libraries(fixture_fx_oddname_${v} PRIVATE tentacle)
  list(APPEND TN_HARDEN_FIXTURES fixture_fx_oddname_${v})
endforeach()
add_custom_target(harden_fixtures ALL DEPENDS ${TN_HARDEN_FIXTURES})
find_program(TN_HARDEN_SH sh)
if(TN_HARDEN_SH)
  add_test(NAME harden_plugins
    COMMAND ${TN_HARDEN_SH} ${CMAKE_CURRENT_SOURCE_DIR}/plugins.sh ${CMAKE_BINARY_DIR}/bin/tentacle
            ${TN_ODD_FIXTURE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-plugins ${PROJECT_SOURCE_DIR})
  set_tests_properties(harden_plugins PROPERTIES TIMEOUT 600)
endif()
if(TN_HARDEN_SH)
  add_test(NAME harden_inputs
    COMMAND ${TN_HARDEN_SH} ${CMAKE_CURRENT_SOURCE_DIR}/inputs.sh ${CMAKE_BINARY_DIR}/bin/tentacle
            ${CMAKE_CURRENT_BINARY_DIR}/work-inputs)
endif()
