# `antsm sweep` as a Slurm job array (scripts/slurm_sweep.sbatch) on a private single-node
# cluster that the test starts and stops itself (munged, slurmctld, slurmd, all files in a
# temporary folder), the shards merged by `antsm sweep-merge` and compared with the same sweep
# in one process (README.md here). Skipped (exit 77) without Debian's slurm-wlm and munge, or
# when not run as root. About 15 s; its own time limits end it well within TIMEOUT, so its
# EXIT trap always stops the daemons.
if(TARGET antsm AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME slurm_sweep_shards
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_slurm_sweep.sh" $<TARGET_FILE:antsm>
                   "${PROJECT_SOURCE_DIR}/scripts/slurm_sweep.sbatch")
  set_tests_properties(slurm_sweep_shards PROPERTIES LABELS "component" TIMEOUT 180
                       SKIP_RETURN_CODE 77 PROCESSORS 2)
endif()
