# The Python module (sil/python) against the antsm CLI: pytest (Debian python3-pytest) with the
# interpreter the module was built for, the module's folder on PYTHONPATH and the CLI's path in
# ANTSM_CLI. Nothing is written into the source tree: no pytest cache, temporary folders in
# the build tree.
get_target_property(antsm_python_interpreter antsm_python ANTSM_PYTHON_INTERPRETER)
add_test(NAME python_module
         COMMAND "${antsm_python_interpreter}" -m pytest -q -p no:cacheprovider
                 "--basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp" "${CMAKE_CURRENT_SOURCE_DIR}"
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(python_module PROPERTIES
  LABELS "component"
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:antsm_python>;PYTHONDONTWRITEBYTECODE=1;ANTSM_CLI=$<TARGET_FILE:antsm>;ANTSM_PROJECT_VERSION=${PROJECT_VERSION}")
