# Install rules and the Debian package (`make package`, README "Install"). FHS layout under
# CMAKE_INSTALL_PREFIX:
#   bin/antsm, bin/antsm-canopen-bridge, bin/antsm-vcan-{arm,joints,canopen}
#   lib/python3/dist-packages/antsm.<abi>.so   the Python module (sil/python)
#   share/antsm/            the data the tool reads (sil/common/data_dir.hpp): scenarios/,
#                           plot_timeseries.py, mjcf/, eds/, wireshark/antsm_pdo.lua
#   share/doc/antsm/        README.md, copyright, changelog.gz
#   share/man/man1/         antsm.1.gz and one page per node program
include(GNUInstallDirs)

set(antsm_programs antsm antsm-canopen-bridge)
foreach(node arm joints canopen)
  if(TARGET antsm-vcan-${node})
    list(APPEND antsm_programs antsm-vcan-${node})
  endif()
endforeach()
install(TARGETS ${antsm_programs} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# The Python module (sil/python) where Debian's python3 looks for packages of the system.
set(antsm_python_depends "")
if(TARGET antsm_python)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  install(TARGETS antsm_python LIBRARY DESTINATION "lib/python3/dist-packages")
  math(EXPR antsm_python_next "${Python_VERSION_MINOR} + 1")
  set(antsm_python_depends ", python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), \
python3 (<< ${Python_VERSION_MAJOR}.${antsm_python_next}), python3-numpy")
endif()

set(antsm_share "${CMAKE_INSTALL_DATADIR}/antsm")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/sil/scenarios/" DESTINATION "${antsm_share}/scenarios")
install(FILES "${PROJECT_SOURCE_DIR}/sil/report/plot_timeseries.py" DESTINATION "${antsm_share}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/sil/plant/mjcf/" DESTINATION "${antsm_share}/mjcf")
install(FILES "${PROJECT_SOURCE_DIR}/firmware/node/joint_board.eds" RENAME joint-board.eds
        DESTINATION "${antsm_share}/eds")
install(FILES "${PROJECT_SOURCE_DIR}/firmware/node/arm_controller.eds" RENAME arm-controller.eds
        DESTINATION "${antsm_share}/eds")
install(FILES "${PROJECT_SOURCE_DIR}/scripts/antsm_pdo.lua" DESTINATION "${antsm_share}/wireshark")

# Documentation: Debian wants the changelog and the man page compressed with gzip -9n
# (reproducible: no name, no time stamp).
set(antsm_doc "${CMAKE_INSTALL_DOCDIR}")
find_program(ANTSM_GZIP gzip REQUIRED)
set(antsm_pkg_out "${CMAKE_BINARY_DIR}/packaging")
set(ANTSM_PACKAGE_MAINTAINER "antsm maintainers <maintainers@antsm.example>"
    CACHE STRING "Maintainer field of the Debian package")
configure_file("${PROJECT_SOURCE_DIR}/sil/packaging/changelog.in"
               "${CMAKE_BINARY_DIR}/generated/changelog" @ONLY)
set(antsm_doc_source_changelog "${CMAKE_BINARY_DIR}/generated/changelog")
set(antsm_man_pages antsm.1 antsm-canopen-bridge.1 antsm-vcan-arm.1 antsm-vcan-joints.1
    antsm-vcan-canopen.1)
foreach(page IN LISTS antsm_man_pages)
  set(antsm_doc_source_${page} "${PROJECT_SOURCE_DIR}/sil/packaging/${page}")
endforeach()
foreach(doc changelog ${antsm_man_pages})
  add_custom_command(OUTPUT "${antsm_pkg_out}/${doc}.gz"
                     COMMAND "${CMAKE_COMMAND}" -E make_directory "${antsm_pkg_out}"
                     COMMAND "${CMAKE_COMMAND}" -E copy "${antsm_doc_source_${doc}}"
                             "${antsm_pkg_out}/${doc}"
                     COMMAND "${ANTSM_GZIP}" -9nf "${antsm_pkg_out}/${doc}"
                     DEPENDS "${antsm_doc_source_${doc}}"
                     COMMENT "antsm: ${doc}.gz" VERBATIM)
endforeach()
list(TRANSFORM antsm_man_pages APPEND ".gz" OUTPUT_VARIABLE antsm_man_files)
list(TRANSFORM antsm_man_files PREPEND "${antsm_pkg_out}/")
add_custom_target(antsm_package_docs ALL DEPENDS "${antsm_pkg_out}/changelog.gz" ${antsm_man_files})
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/sil/packaging/copyright"
              "${antsm_pkg_out}/changelog.gz" DESTINATION "${antsm_doc}")
install(FILES ${antsm_man_files} DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")

# CPack: one binary .deb for this machine's architecture.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "antsm")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "networked manipulator and teleoperation control: SIL tool and CAN nodes")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${ANTSM_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
# The long description; CPack puts the summary line above it and indents it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "antsm runs the controllers of networked robot manipulators and haptic
teleoperation (nonsingular terminal sliding mode consensus, adaptive gains,
CD-UKF estimation, bilateral and single-master-multiple-slave teleoperation)
in a software-in-the-loop simulation of Phantom Omni and 2-link arms behind a
delayed, lossy network, through the same CANopen joint-board and
arm-controller nodes as the firmware. The package holds the antsm tool with
the bundled scenarios, the SocketCAN node programs and the devices' EDS files.")
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")
# Library dependencies from the binaries (dpkg-shlibdeps), plus what the plots need.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib${antsm_python_depends}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
