# ctest: `cdpm-design eval` prints the wrapped evaluation as JSON, and a bad file gives its
# one-line error and a non-zero exit. -D CDPM=<cdpm-design> EXAMPLE=<schedule> BAD=<malformed>
execute_process(COMMAND ${CDPM} eval --schedule ${EXAMPLE} --s 12.5 --json
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT result EQUAL 0 OR NOT out MATCHES "\"s_used\": 2.5,"
   OR NOT out MATCHES "\"clamped\": false" OR NOT out MATCHES "\"tensions_ref\": \\[")
  message(FATAL_ERROR "eval --json: exit ${result}\n${out}\n${err}")
endif()
string(JSON n_rows LENGTH "${out}" K_T)
string(JSON n_cols LENGTH "${out}" K_T 0)
if(NOT n_rows EQUAL 4 OR NOT n_cols EQUAL 4)
  message(FATAL_ERROR "eval --json: K_T is ${n_rows} x ${n_cols}")
endif()
execute_process(COMMAND ${CDPM} eval --schedule ${BAD} --s 1
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(expected "cdpm-design eval: error: ${BAD}: schedule.samples[7].K_T[2][1]: expected a finite number, got \"abc\"\n")
if(result EQUAL 0 OR NOT err STREQUAL expected OR NOT out STREQUAL "")
  message(FATAL_ERROR "eval on a bad file: exit ${result}\nstdout: ${out}\nstderr: ${err}\nexpected: ${expected}")
endif()
