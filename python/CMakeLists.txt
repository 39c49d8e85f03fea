# The Python module `silo` (docs/python.md): the package python/silo/ with its
# compiled part silo._silo, built into ${PROJECT_BINARY_DIR}/python so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import silo"
# works after the README's build; `cmake --install` puts the package into the
# site-packages of that Python under the install prefix.
#
# The interpreter is Debian's /usr/bin/python3 unless SILO_PYTHON_EXECUTABLE says
# otherwise: a python3 earlier on PATH may be another one, without NumPy.
set(SILO_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
set(silo_python_help "install pybind11-dev python3-dev python3-numpy (bash scripts/install-deps.sh), \
point SILO_PYTHON_EXECUTABLE at another interpreter, or configure with -DSILO_BUILD_PYTHON=OFF")
if(NOT EXISTS ${SILO_PYTHON_EXECUTABLE})
  message(FATAL_ERROR "silo Python module: no interpreter at SILO_PYTHON_EXECUTABLE=${SILO_PYTHON_EXECUTABLE}; "
    "${silo_python_help}")
endif()
set(Python_EXECUTABLE ${SILO_PYTHON_EXECUTABLE})
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_Interpreter_FOUND OR NOT Python_Development.Module_FOUND)
  message(FATAL_ERROR "silo Python module: no Python development files (Python.h) for ${SILO_PYTHON_EXECUTABLE}; "
    "${silo_python_help}")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "silo Python module: pybind11 not found; ${silo_python_help}")
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE silo_numpy_missing
  OUTPUT_QUIET ERROR_QUIET)
if(silo_numpy_missing)
  message(FATAL_ERROR "silo Python module: ${Python_EXECUTABLE} cannot import numpy; ${silo_python_help}")
endif()

set(SILO_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/silo)
# NO_EXTRAS: no link-time optimization (the libraries are not LTO objects) and no strip.
pybind11_add_module(silo_python MODULE NO_EXTRAS bindings.cpp study_bindings.cpp)
set_target_properties(silo_python PROPERTIES OUTPUT_NAME _silo LIBRARY_OUTPUT_DIRECTORY ${SILO_PYTHON_PACKAGE_DIR})
target_link_libraries(silo_python PRIVATE silo_study)
silo_configure_target(silo_python)
target_compile_definitions(silo_python PRIVATE SILO_VERSION="${PROJECT_VERSION}")
# The pure-Python part, the type stubs and the PEP 561 marker, next to the module.
set(SILO_PYTHON_FILES __init__.py _scene.py _gsd.py __init__.pyi py.typed)
foreach(file ${SILO_PYTHON_FILES})
  configure_file(silo/${file} ${SILO_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: the first
# site-packages folder of the interpreter that lies under CMAKE_INSTALL_PREFIX
# (Debian, prefix /usr/local: lib/python3.11/dist-packages), else the standard
# lib/pythonX.Y/site-packages.
execute_process(COMMAND ${Python_EXECUTABLE} -c "
import os, site, sys, sysconfig
prefix = os.path.realpath(sys.argv[1])
for d in site.getsitepackages():
    d = os.path.realpath(d)
    if d.startswith(prefix + os.sep):
        print(os.path.relpath(d, prefix)); break
else:
    print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', {'base': prefix, 'platbase': prefix}), prefix))
" ${CMAKE_INSTALL_PREFIX} OUTPUT_VARIABLE silo_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
# -DSILO_PYTHON_INSTALL_DIR=... (relative to the prefix) overrides it.
if(NOT SILO_PYTHON_INSTALL_DIR)
  set(SILO_PYTHON_INSTALL_DIR ${silo_python_site})
endif()
install(TARGETS silo_python LIBRARY DESTINATION ${SILO_PYTHON_INSTALL_DIR}/silo)
list(TRANSFORM SILO_PYTHON_FILES PREPEND silo/ OUTPUT_VARIABLE silo_python_sources)
install(FILES ${silo_python_sources} DESTINATION ${SILO_PYTHON_INSTALL_DIR}/silo)
