# Hardware abstraction layer: interfaces in include/hal, one sibling folder per backend.
add_library(antsm_hal_interfaces INTERFACE)
target_include_directories(antsm_hal_interfaces INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_library(antsm::hal ALIAS antsm_hal_interfaces)

# loopback: the in-process CAN bus of the SIL (finite mailboxes and FIFOs, arbitration,
# exact bit timing).
add_library(antsm_hal_loopback STATIC loopback/loopback_bus.cpp)
target_include_directories(antsm_hal_loopback PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                     "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(antsm_hal_loopback PUBLIC antsm_hal_interfaces PRIVATE antsm_warnings
                      antsm_sanitizers)
add_library(antsm::hal_loopback ALIAS antsm_hal_loopback)

# socketcan: Linux SocketCAN (a CAN_RAW socket on vcan0 or a real controller). Host
# compositions only; firmware never links or includes it. Linux only.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(antsm_hal_socketcan STATIC socketcan/socketcan_open.cpp socketcan/socketcan_port.cpp)
  target_include_directories(antsm_hal_socketcan PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                        "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(antsm_hal_socketcan PUBLIC antsm_hal_interfaces PRIVATE antsm_warnings
                        antsm_sanitizers)
  add_library(antsm::hal_socketcan ALIAS antsm_hal_socketcan)
endif()

# sodium: the agent link's MAC and key generation on Linux hosts (libsodium, Debian's
# libsodium-dev); the targets use the firmware's portable BLAKE2b instead.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
  add_library(antsm_hal_sodium STATIC sodium/sodium_mac.cpp)
  target_include_directories(antsm_hal_sodium PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                     "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(antsm_hal_sodium PUBLIC antsm_hal_interfaces PRIVATE PkgConfig::SODIUM
                        antsm_warnings antsm_sanitizers)
  add_library(antsm::hal_sodium ALIAS antsm_hal_sodium)
endif()

# udp: the agent link between hosts or processes (Linux; host code only).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(antsm_hal_udp STATIC udp/udp_link.cpp)
  target_include_directories(antsm_hal_udp PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                                  "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(antsm_hal_udp PUBLIC antsm_hal_interfaces PRIVATE antsm_warnings
                        antsm_sanitizers)
  add_library(antsm::hal_udp ALIAS antsm_hal_udp)
endif()
