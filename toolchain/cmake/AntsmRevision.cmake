# Run at build time (sil/CMakeLists.txt, target antsm_revision): writes OUT, the translation
# unit that tells `antsm --version` the git revision of the source tree, and rewrites it only when
# the revision changes, so an unchanged tree rebuilds nothing. A tree without git history (an
# unpacked source archive) reports "unknown".
#   cmake -DSOURCE_DIR=<repo> -DOUT=<file.cpp> -DVERSION=<x.y.z> -P AntsmRevision.cmake
set(revision "unknown")
find_program(antsm_git git)
if(antsm_git AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${antsm_git}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE failed ERROR_QUIET)
  if(NOT failed AND described)
    set(revision "${described}")
  endif()
endif()
file(WRITE "${OUT}.tmp"
"// Generated at build time by toolchain/cmake/AntsmRevision.cmake.
#include \"sil/tool/version.hpp\"

namespace antsm::sil {

std::string_view antsm_version() { return \"${VERSION}\"; }
std::string_view antsm_revision() { return \"${revision}\"; }

}  // namespace antsm::sil
")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
