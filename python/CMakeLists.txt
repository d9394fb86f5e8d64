# The Python module `ala` (docs/python.md): the compiled part `_ala` (src/, pybind11 over the
# program's own code paths: lighting/app, lighting/ala, framework/sim) and the package around it
# (ala/: __init__.py re-exports `_ala`, framework.py, the type stubs). Both land in
# build/python/ala/, so that `PYTHONPATH=build/python python3 -c "import ala"` works from the
# build tree; `cmake --install` puts the package into the prefix's site-packages.
file(GLOB ALA_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects) nor stripping.
pybind11_add_module(_ala MODULE NO_EXTRAS ${ALA_PYTHON_SOURCES})
target_link_libraries(_ala PRIVATE ala_lighting ala_example_sir Python3::NumPy)
target_include_directories(_ala PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(_ala PRIVATE ${ALA_WARNINGS})
set(ALA_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ala)
set_target_properties(_ala PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ALA_PYTHON_PACKAGE_DIR})

# The package's Python files and stubs, copied next to the module (again whenever they change).
file(GLOB ALA_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ala/*)
foreach(f ${ALA_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${ALA_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# Installed into the interpreter's site-packages under the prefix (ALA_PYTHON_INSTALL_DIR, set by
# cmake/AlaPython.cmake).
install(TARGETS _ala LIBRARY DESTINATION ${ALA_PYTHON_INSTALL_DIR}/ala)
install(FILES ${ALA_PYTHON_FILES} DESTINATION ${ALA_PYTHON_INSTALL_DIR}/ala)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
