# Compile options shared by every project target.
#
# antsm_warnings      : the warning set of the project; warnings are errors.
# antsm_sanitizers    : ASan/UBSan when ANTSM_SANITIZERS is set (host only).
# antsm_firmware_core : what firmware code must be compiled with: no exceptions, no RTTI,
#                       Eigen refusing to allocate (EIGEN_NO_MALLOC).

add_library(antsm_warnings INTERFACE)
target_compile_options(antsm_warnings INTERFACE
  -Wall -Wextra -Wpedantic
  -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wimplicit-fallthrough
  -Werror
  # GCC 12 reports impossible -Wrestrict overlaps inside libstdc++'s string concatenation at
  # -O3 (GCC PR 105329, fixed in 13); the check stays on for every other compiler.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

add_library(antsm_sanitizers INTERFACE)
if(ANTSM_SANITIZERS)
  target_compile_options(antsm_sanitizers INTERFACE
    -fsanitize=${ANTSM_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(antsm_sanitizers INTERFACE -fsanitize=${ANTSM_SANITIZERS})
endif()

# The firmware rules of DESIGN.md as compile flags. The include root is the repository
# root, so firmware code includes "firmware/math/...", which keeps layer checks greppable.
function(antsm_firmware_flags target eigen_malloc_mode)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  if(eigen_malloc_mode STREQUAL "NO_MALLOC")
    target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC)
  elseif(eigen_malloc_mode STREQUAL "RUNTIME_NO_MALLOC")
    target_compile_definitions(${target} PUBLIC EIGEN_RUNTIME_NO_MALLOC)
  else()
    message(FATAL_ERROR "antsm_firmware_flags: unknown Eigen malloc mode '${eigen_malloc_mode}'")
  endif()
  target_compile_definitions(${target} PUBLIC EIGEN_MPL2_ONLY)
  # No stream I/O in firmware objects (Eigen's operator<< would drag <iostream> in). Private:
  # host code linking the firmware may still print matrices; the macro only removes
  # declarations, so mixing it across translation units is not an ODR hazard.
  target_compile_definitions(${target} PRIVATE EIGEN_NO_IO)
endfunction()
