# e2e: `speechface head make --style procedural` run twice, as two processes, writes the same
# bytes (a generator that depended on addresses, hash order, threads or the clock would not);
# the shipped MakeHuman head's bytes are checked against assets/head by
# MakeHumanHead.CommittedAssetsAreUpToDate.
# Run as: cmake -DSPEECHFACE=<binary> -DOUT=<folder> -P head_make.cmake
file(REMOVE_RECURSE ${OUT})
foreach(run a b)
  execute_process(COMMAND ${SPEECHFACE} head make --style procedural --meridians 32 --out ${OUT}/${run}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "head.obj: [0-9]+ vertices")
    message(FATAL_ERROR "head make (${run}) failed (${rc}): ${out}${err}")
  endif()
endforeach()
foreach(file head.obj binding.toml)
  file(SIZE ${OUT}/a/${file} size)
  if(size LESS 1000)
    message(FATAL_ERROR "${file} is only ${size} bytes")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/${file} ${OUT}/b/${file} RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "two runs of head make wrote different ${file}")
  endif()
endforeach()
