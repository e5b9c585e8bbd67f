# Hardware abstraction layer: interfaces in include/hal, one sibling folder per backend.
add_library(antsm_hal_interfaces INTERFACE)
target_include_directories(antsm_hal_interfaces INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_library(antsm::hal ALIAS antsm_hal_interfaces)
