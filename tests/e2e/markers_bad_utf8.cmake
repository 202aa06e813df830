# e2e: a C3D whose marker labels hold bytes that are not UTF-8 (another vendor's encoding)
# must still print as JSON (issue 19 found "internal error: [json.exception.type_error]").
# Run as: cmake -DSPEECHFACE=<binary> -DPYTHON=<python3> -DC3D=<Qualisys.c3d> -DOUT=<folder> -P markers_bad_utf8.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
# The label "L_IAS" becomes "\xe9_IAS" (Latin-1 e-acute, invalid as UTF-8).
execute_process(COMMAND ${PYTHON} -c
  "import sys; b=open(sys.argv[1],'rb').read(); i=b.index(b'L_IAS'); open(sys.argv[2],'wb').write(b[:i]+b'\\xe9'+b[i+1:])"
  ${C3D} ${OUT}/bad.c3d RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "could not make the damaged copy of ${C3D}")
endif()
execute_process(COMMAND ${SPEECHFACE} markers info ${OUT}/bad.c3d --format json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR err MATCHES "internal error" OR NOT out MATCHES "\"markers\": 55")
  message(FATAL_ERROR "markers info on a C3D with a non-UTF-8 label (${rc}):\n${out}\n${err}")
endif()
