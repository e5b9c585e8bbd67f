# The firmware: everything that runs on the targets. Compiled with the rules of DESIGN.md
# (no exceptions, no RTTI, Eigen forbidden to allocate) on host and target alike.

set(antsm_firmware_sources
  math/instantiations.cpp
  model/phantom_omni.cpp
  model/two_link_planar.cpp
  model/instantiations.cpp
  estimation/instantiations.cpp
  protocol/instantiations.cpp
  node/instantiations.cpp
  control/teleop/instantiations.cpp
  control/smms/instantiations.cpp
)
list(TRANSFORM antsm_firmware_sources PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set_property(GLOBAL PROPERTY ANTSM_FIRMWARE_SOURCES "${antsm_firmware_sources}")

# antsm_add_firmware_library(<name> <NO_MALLOC|RUNTIME_NO_MALLOC>)
# The production library uses EIGEN_NO_MALLOC. The heap test builds a twin with
# EIGEN_RUNTIME_NO_MALLOC so it can switch Eigen's allocation guard on at run time; both
# are compiled from the same sources (never mixed in one binary: the macros change Eigen's
# inline functions).
function(antsm_add_firmware_library name eigen_malloc_mode)
  get_property(srcs GLOBAL PROPERTY ANTSM_FIRMWARE_SOURCES)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/hal/include")
  target_link_libraries(${name} PUBLIC Eigen3::Eigen PRIVATE antsm_warnings antsm_sanitizers)
  antsm_firmware_flags(${name} ${eigen_malloc_mode})
endfunction()

antsm_add_firmware_library(antsm_firmware NO_MALLOC)
add_library(antsm::firmware ALIAS antsm_firmware)
