# The Pike coupling's order of accuracy: pike_motor_crank at dt and dt/2
# (one Gauss-Seidel pass per step) against the monolithic integration; the
# errors must shrink by 2 (first order in the coupling step), each within
# the program's own bound (20 dt).  cmake -DCOUPLED=... -DDECK=... -P pike_order.cmake
foreach(dt 0.01 0.005)
  execute_process(COMMAND ${COUPLED} --deck=${DECK} --dt=${dt} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pike_motor_crank --dt=${dt} failed (${rc})")
  endif()
  string(REGEX MATCH "error ([-+0-9.eE]+)" line "${out}")
  if(NOT line)
    message(FATAL_ERROR "no 'error' line from pike_motor_crank --dt=${dt}")
  endif()
  list(APPEND errors ${CMAKE_MATCH_1})
endforeach()
list(GET errors 0 e1)
list(GET errors 1 e2)
# CMake has no floating-point arithmetic: awk forms the ratio
string(REGEX REPLACE "^-" "" e1 "${e1}")
string(REGEX REPLACE "^-" "" e2 "${e2}")
execute_process(COMMAND awk "BEGIN { r = ${e1} / ${e2}; print r; exit !(r > 1.8 && r < 2.3) }"
                OUTPUT_VARIABLE ratio RESULT_VARIABLE bad)
message("error ratio dt / (dt/2) = ${ratio}")
if(bad)
  message(FATAL_ERROR "the coupling is not first order: error ratio ${ratio}, expected 1.8 to 2.3")
endif()
