# run.mat (sil/report/mat_file.hpp) read back by GNU Octave, Debian's octave package: real antsm
# runs of the three kinds, every column against timeseries.csv and figures against summary.json
# (run_octave_check.sh, check_mat.m). The script names the missing program if Octave is absent.
if(TARGET antsm)
  find_program(ANTSM_OCTAVE_CLI octave-cli)
  if(NOT ANTSM_OCTAVE_CLI)
    set(ANTSM_OCTAVE_CLI octave-cli)
  endif()
  add_test(NAME octave_mat_readback
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_octave_check.sh" $<TARGET_FILE:antsm>
                   "${ANTSM_OCTAVE_CLI}")
  set_tests_properties(octave_mat_readback PROPERTIES LABELS "component" TIMEOUT 60)
endif()
