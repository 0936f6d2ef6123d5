# docs/configuration.md is generated from the option tables: it must match what the command
# prints now (regenerate with scripts/gen-docs).
add_test(NAME docs_configuration
  COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_BINARY_DIR}/bin/tentacle
          -DDOC=${CMAKE_SOURCE_DIR}/docs/configuration.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_configuration_md.cmake)
