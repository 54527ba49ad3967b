# Configures the project against a stand-in SUNDIALS 7.1.1 package and expects the configure to stop
# with the message that SUNDIALS 6.x is required (the CVODE edge uses the 6.x API). The installed
# SUNDIALS (SUNDIALS_DIR, under its given and its real path) is hidden from the search.
#
# Inputs: SOURCE_DIR (the project), WORK_DIR, SUNDIALS_DIR (the one the build found).
file(REMOVE_RECURSE ${WORK_DIR})
set(fake ${WORK_DIR}/sundials-7)
file(WRITE ${fake}/SUNDIALSConfig.cmake "set(SUNDIALS_FOUND TRUE)\n")
# The most permissive version file, which takes any request for an older version: a plain
# find_package(SUNDIALS 6.4) would accept this package, only the 6.x range refuses it.
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${fake}/SUNDIALSConfigVersion.cmake VERSION 7.1.1 COMPATIBILITY AnyNewerVersion)

# On a merged-/usr system the same directory is also found under / (from /bin on PATH).
file(REAL_PATH ${SUNDIALS_DIR} real_dir)
string(REGEX REPLACE "^/usr/" "/" root_dir ${real_dir})
set(hidden ${SUNDIALS_DIR} ${real_dir} ${root_dir})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DSUNDIALS_DIR=${fake}
                        "-DCMAKE_IGNORE_PATH=${hidden}" -DORBMAINT_BUILD_APPS=OFF
                        -DORBMAINT_BUILD_TESTS=OFF -DORBMAINT_BUILD_BENCH=OFF -DORBMAINT_INSTALL=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX REPLACE "[ \n]+" " " said "${err}")
if(NOT rc OR NOT said MATCHES "SUNDIALS 6\\.x \\(6\\.4 or later, not 7\\) is required.*7\\.1\\.1")
  message(FATAL_ERROR "SUNDIALS 7.1.1 was not refused as expected (exit ${rc}):\n${out}\n${err}")
endif()
message(STATUS "refused: ${said}")
