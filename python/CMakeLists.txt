# The Python module: _crumble (pybind11) beside the crumble package in
# <build>/python/crumble, importable with PYTHONPATH=<build>/python, built for Debian's
# python3 (CRUMBLE_PYTHON). Without pybind11 the rest of the build goes on.
set(Python_EXECUTABLE ${CRUMBLE_PYTHON})
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "python3-dev or pybind11-dev missing (for ${CRUMBLE_PYTHON}): no Python module; its tests will "
                  "be SKIPPED")
  set(CRUMBLE_PYMODULE OFF PARENT_SCOPE)
  return()
endif()
set(CRUMBLE_PYMODULE ON PARENT_SCOPE)
set(pkg ${CMAKE_CURRENT_BINARY_DIR}/crumble)
pybind11_add_module(_crumble module.cpp)
target_link_libraries(_crumble PRIVATE crumble_lib)
set_target_properties(_crumble PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
file(GLOB CRUMBLE_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/crumble/*.py)
set(copied "")
foreach(f ${CRUMBLE_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${pkg}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${pkg}/${name} DEPENDS ${f})
  list(APPEND copied ${pkg}/${name})
endforeach()
add_custom_target(crumble_py ALL DEPENDS ${copied})

# Installed where Debian's python3 finds it under the prefix /usr (the package); under
# another prefix P: PYTHONPATH=P/lib/python3/dist-packages.
set(CRUMBLE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "where the Python package goes, relative to the prefix")
install(TARGETS _crumble LIBRARY DESTINATION ${CRUMBLE_PYTHON_INSTALL_DIR}/crumble)
install(FILES ${CRUMBLE_PY_FILES} DESTINATION ${CRUMBLE_PYTHON_INSTALL_DIR}/crumble)
