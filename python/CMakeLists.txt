# The Python module `orbmaint` (pybind11) for Debian's /usr/bin/python3.
#
# The build puts an importable package in <build dir>/python/orbmaint/ (the compiled extension
# _orbmaint beside __init__.py), so PYTHONPATH=<build dir>/python finds it; `cmake --install`
# copies the same package into ORBMAINT_PYTHON_INSTALL_DIR.
option(ORBMAINT_BUILD_PYTHON "Build the Python module (built when pybind11 is found)" ${ORBMAINT_TOP_LEVEL})
if(NOT ORBMAINT_BUILD_PYTHON)
  return()
endif()

# pybind11 must compile against the interpreter that will import the module: Debian's, unless told.
if(NOT Python_EXECUTABLE AND NOT PYTHON_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
elseif(NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE ${PYTHON_EXECUTABLE})
endif()
set(PYTHON_EXECUTABLE ${Python_EXECUTABLE})
find_package(Python 3 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "orbmaint: pybind11 or the Python headers for ${Python_EXECUTABLE} not found; "
                 "the Python module is not built")
  return()
endif()
message(STATUS "orbmaint: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

# The module links the static orbmaint::io into a shared object, so that library needs PIC.
set_target_properties(orbmaint_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no link-time optimisation (a long link for nothing: the work is in orbmaint::io).
pybind11_add_module(orbmaint_python MODULE NO_EXTRAS orbmaint_module.cpp)
target_link_libraries(orbmaint_python PRIVATE orbmaint::io)
target_compile_options(orbmaint_python PRIVATE ${ORBMAINT_WARNINGS})
set(ORBMAINT_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/orbmaint)
set_target_properties(orbmaint_python PROPERTIES OUTPUT_NAME _orbmaint CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${ORBMAINT_PYTHON_PACKAGE_DIR})
# The pure-Python half of the package, copied beside the extension whenever it changes.
set(ORBMAINT_PYTHON_SOURCES orbmaint/__init__.py)
set(copied)
foreach(f ${ORBMAINT_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND copied ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(orbmaint_python_package ALL DEPENDS ${copied})
add_dependencies(orbmaint_python orbmaint_python_package)

if(ORBMAINT_INSTALL)
  # Debian's interpreter looks in <prefix>/lib/python3.X/dist-packages for prefix /usr/local.
  set(ORBMAINT_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the orbmaint Python package (relative to the prefix)")
  install(TARGETS orbmaint_python LIBRARY DESTINATION ${ORBMAINT_PYTHON_INSTALL_DIR}/orbmaint)
  install(FILES ${ORBMAINT_PYTHON_SOURCES} DESTINATION ${ORBMAINT_PYTHON_INSTALL_DIR}/orbmaint)
endif()
