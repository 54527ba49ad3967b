find_package(Catch2 2 REQUIRED)
include(Catch)

# No entry may pass by running nothing. Catch2 reports a test spec that matches no case with
# "No test cases matched" and "No tests ran" but exits 0, and a Python test that reached no check
# prints "0 passed". Every entry of this directory, including those added below this point, fails
# on these lines (the call is deferred to the end of the directory).
set(ORBMAINT_RAN_NOTHING "No tests ran|No test cases matched|(^|[^0-9])0 passed")
function(orbmaint_fail_entries_that_run_nothing)
  get_property(entries DIRECTORY PROPERTY TESTS)
  foreach(entry IN LISTS entries)
    set_property(TEST ${entry} APPEND PROPERTY FAIL_REGULAR_EXPRESSION "${ORBMAINT_RAN_NOTHING}")
  endforeach()
endfunction()
cmake_language(DEFER CALL orbmaint_fail_entries_that_run_nothing)

add_executable(orbmaint_tests test_main.cpp test_physics.cpp test_legacy.cpp test_sliding.cpp test_config.cpp test_lookup.cpp test_cvode.cpp test_geo.cpp test_mission.cpp
               test_catalogue_file.cpp test_trust.cpp test_lanes.cpp test_sweep.cpp)
target_link_libraries(orbmaint_tests PRIVATE orbmaint::io Catch2::Catch2)
target_compile_options(orbmaint_tests PRIVATE ${ORBMAINT_WARNINGS})
target_compile_definitions(orbmaint_tests PRIVATE ORBMAINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One ctest entry per Catch2 case, run by its exact name. Case names avoid the test spec's brackets
# (a "]" once merged five cases into one entry that matched nothing, and Catch2 exits 0 then: the
# expression makes it a failure). --warn NoAssertions fails a case that checks nothing (Catch2 v2
# takes one --warn only). Discovered entries are added at ctest time, so they get the expression
# here, not from the deferred call above.
catch_discover_tests(orbmaint_tests EXTRA_ARGS --warn NoAssertions
                     PROPERTIES FAIL_REGULAR_EXPRESSION "${ORBMAINT_RAN_NOTHING}")

# The command line as a user runs it: error messages, exit codes, outputs, the README example.
if(ORBMAINT_BUILD_APPS)
  add_test(NAME cli COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:orbmaint>
           ${PROJECT_SOURCE_DIR})
  add_test(NAME catalogue_and_lookup COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_catalogue.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME mission_lookup COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mission_lookup.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME mission_catalogue COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mission_catalogue.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME geo_study COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_geo_cli.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  # Interruptions, damaged checkpoints, a full disk, signals and output checks never change a result.
  add_test(NAME data_safety COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_data_safety.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  # The README's quick-start catalogue and lookup, run as written: every printed line as shown.
  add_test(NAME readme_lookup COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_readme_lookup.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  # Several hundred malformed run files, flags and catalogue files, each refused cleanly (exit 2, one line).
  add_test(NAME bad_input COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py $<TARGET_FILE:orbmaint>
           ${PROJECT_SOURCE_DIR})
  # The legacy law against the 1994 listing itself, compiled with gfortran: identical to the last bit.
  add_test(NAME legacy_vs_fortran_1994 COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fortran_legacy.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  # Catalogues shared across MPI ranks: identical to one process's, resumed after kill -9 on other rank counts.
  if(ORBMAINT_MPI)
    add_test(NAME mpi_catalogue COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.py $<TARGET_FILE:orbmaint>
             ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  endif()
endif()

# The Python module against the command line of the same build (tests/python, pytest).
if(TARGET orbmaint_python AND ORBMAINT_BUILD_APPS)
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:orbmaint_python>/.. PYTHONDONTWRITEBYTECODE=1
                   ORBMAINT_BIN=$<TARGET_FILE:orbmaint> ORBMAINT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   /usr/bin/python3 -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-tmp
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
endif()

# Consumer projects prove that the installed package is relocatable, that find_package(orbmaint
# COMPONENTS core) needs nothing but a compiler, and that orbmaint::io links. They are built with this
# build's compiler and flags (a sanitized library links only into a sanitized consumer).
if(ORBMAINT_INSTALL)
  add_test(NAME find_package_consumer
           COMMAND ${CMAKE_COMMAND} -DORBMAINT_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find-package
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find-package-work
                   -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                   -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/find-package/run.cmake)
endif()

# The library compiles against Debian's parallel HDF5 too, whose headers include mpi.h.
add_test(NAME parallel_hdf5_builds
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/parallel-hdf5-work
                 -DGENERATOR=${CMAKE_GENERATOR} -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/parallel_hdf5_builds.cmake)

# A SUNDIALS 7 installation is refused at configure time with a message saying 6.x is required.
add_test(NAME sundials_7_refused
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSUNDIALS_DIR=${SUNDIALS_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sundials-7-work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/sundials_7_refused.cmake)

# The benchmark's quick mode runs in CI (a few seconds) and its plot is drawn from the CSV.
if(ORBMAINT_BUILD_BENCH)
  add_test(NAME bench_quick
           COMMAND ${CMAKE_COMMAND} -E env sh -c
                   "$<TARGET_FILE:orbmaint_bench_integrators> --quick --csv work_precision_quick.csv && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/plot_work_precision.py work_precision_quick.csv work_precision_quick.png")
endif()
