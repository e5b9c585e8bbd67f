# Cross builds only (CMAKE_CROSSCOMPILING): the board support of the QEMU mps2 machines and
# the target images. See toolchain/README.md.

# Board support: start-up, vector table, fault reporting, semihosting, SysTick/DWT.
add_library(antsm_board_mps2 OBJECT mps2/startup.cpp mps2/semihosting.cpp mps2/cycle_counter.cpp)
target_include_directories(antsm_board_mps2 PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/mps2")
target_link_libraries(antsm_board_mps2 PRIVATE antsm_warnings)

set(antsm_linker_script "${CMAKE_CURRENT_SOURCE_DIR}/mps2/${ANTSM_TARGET_BOARD}.ld")
if(NOT EXISTS "${antsm_linker_script}")
  message(FATAL_ERROR "toolchain: no linker script for ANTSM_TARGET_BOARD='${ANTSM_TARGET_BOARD}' "
                      "(expected ${antsm_linker_script})")
endif()

# antsm_add_target_image(<name> SOURCES <src...> [NO_HEAP_CHECK] [HEADERS_ONLY])
# An ELF image <name>.elf for the board of this build, linked with the firmware library and
# the board support, with a map file. HEADERS_ONLY: the image uses header-only firmware (the
# joint board) and does not depend on the firmware library, so building it does not compile
# the controllers. Unless NO_HEAP_CHECK, a post-link step fails the build if an allocator is
# linked (toolchain/cmake/check_no_heap_symbols.cmake).
function(antsm_add_target_image name)
  cmake_parse_arguments(arg "NO_HEAP_CHECK;HEADERS_ONLY" "" "SOURCES" ${ARGN})
  set(antsm_linker_script "${PROJECT_SOURCE_DIR}/toolchain/mps2/${ANTSM_TARGET_BOARD}.ld")
  add_executable(${name} ${arg_SOURCES} $<TARGET_OBJECTS:antsm_board_mps2>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS
                        "${antsm_linker_script};${PROJECT_SOURCE_DIR}/toolchain/mps2/sections.ld")
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/toolchain/mps2")
  if(arg_HEADERS_ONLY)
    target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}"
                               "${PROJECT_SOURCE_DIR}/hal/include")
    target_link_libraries(${name} PRIVATE Eigen3::Eigen antsm_warnings)
  else()
    target_link_libraries(${name} PRIVATE antsm::firmware antsm_warnings)
  endif()
  antsm_firmware_flags(${name} NO_MALLOC)
  target_link_options(${name} PRIVATE "-L${PROJECT_SOURCE_DIR}/toolchain/mps2"
                      "-T${antsm_linker_script}" "-Wl,-Map=$<TARGET_FILE:${name}>.map")
  if(NOT arg_NO_HEAP_CHECK)
    add_custom_command(TARGET ${name} POST_BUILD
      COMMAND "${CMAKE_COMMAND}" -DNM=${ANTSM_ARM_NM} -DARCHIVE=$<TARGET_FILE:${name}>
              -P "${PROJECT_SOURCE_DIR}/toolchain/cmake/check_no_heap_symbols.cmake"
      VERBATIM)
  endif()
endfunction()

if(ANTSM_TARGET_BOARD STREQUAL "mps2-an500")
  # The arm controller, one image per law role of the thesis (images/arm_image.hpp).
  foreach(role consensus consensus_ukf teleop_master teleop_slave smms_leader smms_follower)
    string(REPLACE "_" "-" image "${role}")
    antsm_add_target_image(arm-controller-${image} SOURCES images/arm_controller_${role}.cpp)
  endforeach()
elseif(ANTSM_TARGET_BOARD STREQUAL "mps2-an386")
  antsm_add_target_image(joint-board HEADERS_ONLY SOURCES images/joint_board_main.cpp)
endif()
