# The Python module `import antsm` (pybind11; usage in README.md here), built into
# <build>/python/ so that PYTHONPATH=<build>/python finds it. Debian: pybind11-dev, python3-dev,
# python3-numpy (and python3-pytest for tests/python).
#
# The interpreter is Debian's python3, the one the plotter runs (sil/report/plotter.cpp) and
# the one python3-numpy serves, unless -DPython_EXECUTABLE=... names another: a python3 found
# first on PATH (pyenv, a virtualenv) may lack NumPy, and the module only loads into the
# Python it was built for. tests/python runs its tests with this interpreter.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the antsm module is built for")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The static libraries it links are position-independent in every host build (sil/CMakeLists.txt).
# NO_EXTRAS: no link-time optimisation or stripping, the flags of the rest of the build.
pybind11_add_module(antsm_python MODULE NO_EXTRAS antsm_module.cpp)
target_link_libraries(antsm_python PRIVATE antsm_sil antsm_warnings antsm_sanitizers)
target_compile_definitions(antsm_python PRIVATE ANTSM_VERSION="${PROJECT_VERSION}")
set_target_properties(antsm_python PROPERTIES
  OUTPUT_NAME antsm
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python"
  # What tests/python runs its tests with.
  ANTSM_PYTHON_INTERPRETER "${Python_EXECUTABLE}")
