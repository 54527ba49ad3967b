# Installs the built project, moves the installed tree elsewhere (the package must be relocatable),
# then configures, builds and runs two consumers of it:
#   core/  find_package(orbmaint COMPONENTS core) with every other package disabled and no search
#          path but the prefix: the header-only core needs nothing but a compiler and CMake;
#   io/    find_package(orbmaint) with the usual search, linking orbmaint::io.
# As a control, the io consumer configured like the core one must fail, for want of a dependency:
# otherwise the restriction would prove nothing.
#
# Inputs: ORBMAINT_BINARY_DIR, CONSUMER_SOURCE_DIR (this directory), WORK_DIR, and the build's
# GENERATOR, MAKE_PROGRAM, C_COMPILER, CXX_COMPILER, CXX_FLAGS, BUILD_TYPE (a sanitized library
# needs a sanitized consumer).
file(REMOVE_RECURSE ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${ORBMAINT_BINARY_DIR} --prefix ${WORK_DIR}/staging)
file(RENAME ${WORK_DIR}/staging ${WORK_DIR}/prefix)

# No installed CMake file may name an absolute path (the old export named HDF5's HL library by its
# path): outside comments, no quoted string or list element starts with "/".
file(GLOB_RECURSE package_files ${WORK_DIR}/prefix/*.cmake)
if(NOT package_files)
  message(FATAL_ERROR "no CMake package files installed")
endif()
foreach(file IN LISTS package_files)
  file(STRINGS ${file} lines REGEX "^[^#]*(\"|;)/[^\"]")
  if(lines)
    message(FATAL_ERROR "${file} names absolute paths:\n${lines}")
  endif()
endforeach()

set(build_settings -G ${GENERATOR} -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_CXX_FLAGS=${CXX_FLAGS}
                   -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
# The io consumer enables C as well: CMake's HDF5 module compiles C.
set(io_build_settings ${build_settings} -DCMAKE_C_COMPILER=${C_COMPILER})
# Only the prefix is searched, and every package orbmaint could ever use is disabled.
set(nothing_else -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_FIND_USE_CMAKE_SYSTEM_PATH=OFF
                 -DCMAKE_FIND_USE_SYSTEM_ENVIRONMENT_PATH=OFF -DCMAKE_FIND_USE_CMAKE_ENVIRONMENT_PATH=OFF
                 -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
foreach(package nlohmann_json OpenMP HDF5 SUNDIALS Eigen3 CLI11 Catch2 Threads)
  list(APPEND nothing_else -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()

# The core consumer: configured with nothing else, built, run.
run("core consumer configure" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR}/core -B ${WORK_DIR}/core
    ${build_settings} ${nothing_else})
run("core consumer build" ${CMAKE_COMMAND} --build ${WORK_DIR}/core)
run("core consumer run" ${WORK_DIR}/core/consumer)
message(STATUS "core consumer printed ${run_output}")

# The control: the io consumer cannot configure with nothing else, and says which package is missing.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR}/io -B ${WORK_DIR}/io-nothing-else
                        ${io_build_settings} ${nothing_else}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc OR NOT "${out}${err}" MATCHES "nlohmann_json|OpenMP|HDF5|SUNDIALS")
  message(FATAL_ERROR "control: the io consumer configured without its dependencies (${rc}):\n${out}\n${err}")
endif()

# The io consumer: the usual search, built, run.
run("io consumer configure" ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR}/io -B ${WORK_DIR}/io ${io_build_settings}
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run("io consumer build" ${CMAKE_COMMAND} --build ${WORK_DIR}/io)
run("io consumer run" ${WORK_DIR}/io/consumer)
message(STATUS "io consumer printed ${run_output}")
