cmake_minimum_required(VERSION 3.20)
# Runs `tentacle config -c INI`; passes if it exits 2, prints nothing on stdout, and its stderr
# contains the text of EXPECT (%DATA% replaced by the data folder).
execute_process(COMMAND ${BIN} config -c ${INI}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${EXPECT} want)
string(STRIP "${want}" want)
string(REPLACE "%DATA%" "${DATA}" want "${want}")
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "exit status ${rc}, expected 2\nstderr: ${err}")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "wrote to stdout on a refusal:\n${out}")
endif()
string(FIND "${err}" "${want}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "stderr does not contain the expected message\nexpected: ${want}\ngot:      ${err}")
endif()
