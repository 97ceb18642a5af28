# Runs one libFuzzer target on RUNS generated inputs from the fixed SEED (one process:
# the same binary and corpus give the same inputs every time), seeded from a scratch copy
# of SEEDS (files or folders; the committed corpus is never written to). Fails on any
# finding (libFuzzer exits non-zero and writes the input to WORK/artifacts/).
#   cmake -DFUZZER=... -DSEEDS=a;b -DWORK=dir -DRUNS=30000 -DSEED=1 -P run_fuzzer.cmake
# (RUNS=0: run every seed once and stop.)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
foreach(seed IN LISTS SEEDS)
  if(NOT EXISTS ${seed})
    continue()
  endif()
  if(IS_DIRECTORY ${seed})
    file(GLOB _files ${seed}/*)
  else()
    set(_files ${seed})
  endif()
  foreach(f IN LISTS _files)
    if(NOT IS_DIRECTORY ${f})
      # folder_name: two seed folders may hold files of the same name
      get_filename_component(_dir ${f} DIRECTORY)
      get_filename_component(_dir ${_dir} NAME)
      get_filename_component(_name ${f} NAME)
      file(COPY_FILE ${f} ${WORK}/corpus/${_dir}_${_name})
    endif()
  endforeach()
endforeach()
# RUNS 0: every seed once, no mutation (the regression check of past findings).
execute_process(
  COMMAND ${FUZZER} -runs=${RUNS} -seed=${SEED} -timeout=20 -rss_limit_mb=2048
          -max_len=65536 -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/
          ${WORK}/corpus
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  file(GLOB _found ${WORK}/artifacts/*)
  message(FATAL_ERROR "${FUZZER}: finding (exit status ${result}): ${_found}")
endif()
