# The core follows the plugins' declared outputs: no paper output name in core/ outside the
# paper's comparison columns (check_names.cmake), and a whole study, report and plot on a
# fixture model with other names, 3 and 2 objectives, and its misuses (check_outputs.cmake).
add_test(NAME outputs_no_paper_names
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_names.cmake)
add_test(NAME outputs_fixture_model
  COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR}/bin/tentacle
          -DPLUGINS=${TN_FIXTURE_DIR}/models -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
          -DHAVE_PLOT=${PLPLOT_FOUND}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.cmake)
set_tests_properties(outputs_fixture_model PROPERTIES TIMEOUT 600)
