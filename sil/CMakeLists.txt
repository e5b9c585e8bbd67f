# Host-only software-in-the-loop harness: plant physics, reports and the tools.
find_package(CLI11 REQUIRED)

add_library(antsm_sil STATIC
  report/atomic_file.cpp
  report/csv_table.cpp
  report/plotter.cpp
)
target_include_directories(antsm_sil PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(antsm_sil PRIVATE ANTSM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(antsm_sil PUBLIC antsm::firmware antsm::hal PRIVATE antsm_warnings antsm_sanitizers)

add_executable(antsm-pd-demo tool/pd_demo.cpp)
target_link_libraries(antsm-pd-demo PRIVATE antsm_sil CLI11::CLI11 antsm_warnings antsm_sanitizers)
