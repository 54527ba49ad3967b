find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(orbmaint_tests test_main.cpp test_physics.cpp test_legacy.cpp test_sliding.cpp test_config.cpp test_lookup.cpp test_cvode.cpp test_geo.cpp test_mission.cpp)
target_link_libraries(orbmaint_tests PRIVATE orbmaint::io Catch2::Catch2)
target_compile_options(orbmaint_tests PRIVATE ${ORBMAINT_WARNINGS})
target_compile_definitions(orbmaint_tests PRIVATE ORBMAINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(orbmaint_tests)

# The command line as a user runs it: error messages, exit codes, outputs, the README example.
if(ORBMAINT_BUILD_APPS)
  add_test(NAME cli COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:orbmaint>
           ${PROJECT_SOURCE_DIR})
  add_test(NAME catalogue_and_lookup COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_catalogue.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  add_test(NAME geo_study COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_geo_cli.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
  # The legacy law against the 1994 listing itself, compiled with gfortran: identical to the last bit.
  add_test(NAME legacy_vs_fortran_1994 COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fortran_legacy.py
           $<TARGET_FILE:orbmaint> ${PROJECT_SOURCE_DIR})
endif()

# A consumer project proves that the installed package is usable with find_package(orbmaint).
if(ORBMAINT_INSTALL)
  add_test(NAME find_package_consumer
           COMMAND ${CMAKE_COMMAND} -DORBMAINT_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find-package
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find-package-work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/find-package/run.cmake)
endif()

# The benchmark's quick mode runs in CI (a few seconds) and its plot is drawn from the CSV.
if(ORBMAINT_BUILD_BENCH)
  add_test(NAME bench_quick
           COMMAND ${CMAKE_COMMAND} -E env sh -c
                   "$<TARGET_FILE:orbmaint_bench_integrators> --quick --csv work_precision_quick.csv && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/plot_work_precision.py work_precision_quick.csv work_precision_quick.png")
endif()
