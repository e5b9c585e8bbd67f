# Scenario specs (Catch2 v2, BDD style): the thesis's claims asserted through full SIL runs.
find_package(Catch2 2 REQUIRED)
include(Catch)
add_executable(antsm_scenario_specs
  main.cpp
  spec_omni_network_pd.cpp
  spec_ch4.cpp
  spec_ch4_selection.cpp
  spec_ch5.cpp
  spec_ch6.cpp
  spec_ch7.cpp
  spec_node_wiring.cpp
)
target_include_directories(antsm_scenario_specs PRIVATE "${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_scenario_specs PRIVATE antsm_sil antsm_source_dir Catch2::Catch2 antsm_warnings
                      antsm_sanitizers)
# Catch2's runner instantiates libstdc++'s <regex>, where GCC 12 with the sanitizers reports a
# -Wmaybe-uninitialized false positive inside std::function; the specs themselves keep it.
# The runner is compiled without optimisation: at -O3 it was the build's second-longest unit
# (50 s), and it only parses options and prints results.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O0;-Wno-maybe-uninitialized")
catch_discover_tests(antsm_scenario_specs PROPERTIES LABELS "scenario")
