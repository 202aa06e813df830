# `speechface hmm score` as a user runs it: a sequence .txt reference against an HTK .lab
# hypothesis with stress digits and silences, JSON out; then a missing hypothesis.
# Expected counts worked out by hand: ref AH B K D, hyp AH P D EH -> H=2 S=1 D=1 I=1.
file(REMOVE_RECURSE ${OUT})
file(WRITE ${OUT}/ref/u1.txt "sil AH0 B K sp D sil\n")
file(WRITE ${OUT}/hyp/u1.lab "0 100000 sil\n100000 200000 AH1\n200000 300000 P\n300000 400000 D\n400000 500000 EH\n")
execute_process(COMMAND ${SPEECHFACE} hmm score --ref ${OUT}/ref --hyp ${OUT}/hyp --format json
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "speechface hmm score failed (${rc}):\n${out}")
endif()
foreach(pair "n;4" "substitutions;1" "deletions;1" "insertions;1" "correct;50" "accuracy;25")
  list(GET pair 0 key)
  list(GET pair 1 want)
  string(JSON got GET "${out}" ${key})
  if(NOT got EQUAL want)
    message(FATAL_ERROR "${key}: expected ${want}, got ${got}\n${out}")
  endif()
endforeach()

file(WRITE ${OUT}/ref/u2.txt "a b\n")
execute_process(COMMAND ${SPEECHFACE} hmm score --ref ${OUT}/ref --hyp ${OUT}/hyp
                ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 1 OR NOT err MATCHES "speechface: error: .*u2\\.lab")
  message(FATAL_ERROR "a missing hypothesis must fail naming it; rc ${rc}:\n${err}")
endif()
