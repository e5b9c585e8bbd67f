# Fails if any object in ARCHIVE (a static library or an ELF image) references or defines an
# allocator: malloc, free, realloc, calloc, _sbrk (and newlib's reentrant _r forms), or a
# global operator new/delete. Run as:
#   cmake -DNM=<nm> -DARCHIVE=<file> -P check_no_heap_symbols.cmake
cmake_policy(VERSION 3.25)
if(NOT NM OR NOT ARCHIVE)
  message(FATAL_ERROR "check_no_heap_symbols: NM and ARCHIVE must be set")
endif()
if(NOT EXISTS "${ARCHIVE}")
  message(FATAL_ERROR "check_no_heap_symbols: ${ARCHIVE} does not exist")
endif()
execute_process(COMMAND "${NM}" -A "${ARCHIVE}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_no_heap_symbols: ${NM} failed (${rc}): ${err}")
endif()
string(REPLACE ";" "," symbols "${symbols}")
string(REPLACE "\n" ";" lines "${symbols}")
set(c_allocators "malloc|free|realloc|calloc|_sbrk|sbrk|_sbrk_r|_malloc_r|_free_r|_realloc_r|_calloc_r")
# Itanium mangling: _Znw/_Zna are new/new[], _Zdl/_Zda delete/delete[], with all their sized,
# aligned and nothrow variants.
set(hits "")
list(LENGTH lines n)
foreach(line IN LISTS lines)
  # Placement new (_ZnwmPv, _ZnamPv) only returns its argument: not an allocator.
  if(line MATCHES " [UTWtw] _Zn[wa][jm]Pv$")
    continue()
  endif()
  if(line MATCHES " [UTWtw] (${c_allocators})$" OR line MATCHES " [UTWtw] _Z(nw|na|dl|da)[jmP]")
    list(APPEND hits "${line}")
  endif()
endforeach()
if(hits)
  list(JOIN hits "\n  " listing)
  message(FATAL_ERROR "check_no_heap_symbols: ${ARCHIVE} references an allocator:\n  ${listing}")
endif()
message(STATUS "check_no_heap_symbols: ${ARCHIVE}: ${n} symbol lines, no allocator referenced")
