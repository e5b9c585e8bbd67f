# ccache as the compiler launcher of every build (host and cross), when it is installed and
# the user has not chosen a launcher. ccache keys each object on the preprocessed source, the
# compiler and its arguments, so nothing it returns can outlive a change to what the object
# was built from; `make test` on a machine that has built before recompiles only what changed.
#
# The settings, passed in the environment of each compile so that no user configuration is
# needed or changed:
#   CCACHE_BASEDIR      the repository: paths inside it are hashed relative to it, so two
#                       clones of the repository share their objects;
#   CCACHE_NOHASHDIR    the build directory is not part of the key (-g objects name it in their
#                       debug information only);
#   CCACHE_SLOPPINESS   pch_defines,time_macros: what ccache needs to cache translation units
#                       that use the precompiled headers of the test programs (the .gch/.pch
#                       itself is still hashed, so a changed header misses); Clang also
#                       needs its precompiled headers built without a time stamp.
option(ANTSM_CCACHE "Compile through ccache when it is installed" ON)
if(ANTSM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER AND NOT CMAKE_C_COMPILER_LAUNCHER)
  find_program(ANTSM_CCACHE_PROGRAM ccache)
  # The target builds write a call graph per object (-fcallgraph-info, the frame sizes of
  # toolchain/checks/check_stack.py). ccache before 4.10 neither stores nor restores that
  # file: an object served from the cache comes without it, and the stack check would lose
  # the compiler's frame sizes. Those builds then compile without ccache.
  if(ANTSM_CCACHE_PROGRAM AND CMAKE_CXX_FLAGS MATCHES "-fcallgraph-info")
    execute_process(COMMAND "${ANTSM_CCACHE_PROGRAM}" --version OUTPUT_VARIABLE antsm_ccache_v
                    ERROR_QUIET)
    string(REGEX MATCH "[0-9]+\\.[0-9]+(\\.[0-9]+)?" antsm_ccache_v "${antsm_ccache_v}")
    if(NOT antsm_ccache_v OR antsm_ccache_v VERSION_LESS 4.10)
      message(STATUS "antsm: not using ccache ${antsm_ccache_v}: it does not cache the "
                     "-fcallgraph-info files this build writes (ccache 4.10 does)")
      set(ANTSM_CCACHE_PROGRAM "")
    endif()
  endif()
  if(ANTSM_CCACHE_PROGRAM)
    get_filename_component(antsm_repository "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
    set(antsm_launcher
        env "CCACHE_BASEDIR=${antsm_repository}" CCACHE_NOHASHDIR=1
        CCACHE_SLOPPINESS=pch_defines,time_macros
        "${ANTSM_CCACHE_PROGRAM}")
    # ccache fails every compile when its cache directory is unusable (a read-only or
    # missing home, say): one trial compile decides, and the build goes without it then.
    set(antsm_probe "${CMAKE_BINARY_DIR}/CMakeFiles/antsm-ccache-probe.cpp")
    file(WRITE "${antsm_probe}" "int antsm_ccache_probe() { return 1; }\n")
    execute_process(COMMAND ${antsm_launcher} "${CMAKE_CXX_COMPILER}" -c "${antsm_probe}"
                            -o "${antsm_probe}.o"
                    RESULT_VARIABLE antsm_probe_rc OUTPUT_QUIET ERROR_VARIABLE antsm_probe_err)
    if(antsm_probe_rc EQUAL 0)
      set(CMAKE_C_COMPILER_LAUNCHER ${antsm_launcher})
      set(CMAKE_CXX_COMPILER_LAUNCHER ${antsm_launcher})
      add_compile_options("$<$<COMPILE_LANG_AND_ID:CXX,Clang>:SHELL:-Xclang -fno-pch-timestamp>")
      message(STATUS "antsm: compiling through ${ANTSM_CCACHE_PROGRAM}")
    else()
      string(STRIP "${antsm_probe_err}" antsm_probe_err)
      message(STATUS "antsm: not using ccache, its trial compile failed: ${antsm_probe_err}")
    endif()
  endif()
endif()
