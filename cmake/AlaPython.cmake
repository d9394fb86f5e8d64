# The Python module `ala` (python/, docs/python.md): built when Python 3 (the interpreter and the
# headers of an extension module), NumPy and pybind11 are found; -DALA_PYTHON=OFF leaves it out,
# -DALA_PYTHON=ON makes their absence an error. The sanitizer and ThreadSanitizer builds leave it
# out by default: an instrumented extension cannot be loaded into an uninstrumented interpreter.
#
# The interpreter is Debian's /usr/bin/python3 when it exists and none was given
# (-DPython3_EXECUTABLE=...): a python3 earlier in PATH (pyenv, a virtual environment) may lack
# NumPy, or be another version than the headers found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
set(_ala_python_default ON)
if(ALA_SANITIZE OR ALA_TSAN OR ALA_FUZZ)
  set(_ala_python_default OFF)
endif()
if(NOT DEFINED ALA_PYTHON OR ALA_PYTHON)
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
endif()
set(_ala_python_found OFF)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(_ala_python_found ON)
endif()
if(NOT _ala_python_found)
  set(_ala_python_default OFF)
endif()
option(ALA_PYTHON "Build the Python module ala (python/, docs/python.md)" ${_ala_python_default})
if(ALA_PYTHON AND NOT _ala_python_found)
  message(FATAL_ERROR "ALA_PYTHON=ON but Python 3 with its development headers, NumPy or pybind11 was not "
                      "found: install python3-dev python3-numpy pybind11-dev or pass -DALA_PYTHON=OFF")
endif()
if(ALA_PYTHON)
  # Where `cmake --install` puts the package under the prefix: the interpreter's platform library
  # directory relative to its prefix. Debian's interpreter names its own scheme (deb_system:
  # lib/python3/dist-packages), others the standard one (lib/python3.X/site-packages).
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import os, sys, sysconfig
scheme = 'deb_system' if 'deb_system' in sysconfig.get_scheme_names() else 'posix_prefix'
print(os.path.relpath(sysconfig.get_path('platlib', scheme), sys.prefix))"
    OUTPUT_VARIABLE _ala_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(ALA_PYTHON_INSTALL_DIR ${_ala_site} CACHE STRING "Where `cmake --install` puts the package ala, under the prefix")
  message(STATUS "ala: Python module ON (${Python3_EXECUTABLE}, NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "ala: Python module OFF")
endif()
