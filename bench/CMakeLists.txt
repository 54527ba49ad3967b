# Work-precision benchmark of the integrators (issue 4) and the lookup rate (issue 3).
add_executable(orbmaint_bench_integrators bench_integrators.cpp)
target_link_libraries(orbmaint_bench_integrators PRIVATE orbmaint::io)
target_compile_options(orbmaint_bench_integrators PRIVATE ${ORBMAINT_WARNINGS})

add_executable(orbmaint_bench_lookup bench_lookup.cpp)
target_link_libraries(orbmaint_bench_lookup PRIVATE orbmaint::io)
target_compile_options(orbmaint_bench_lookup PRIVATE ${ORBMAINT_WARNINGS})

# The sample trajectory of Appendix D for every integrator (issue 2's table in BENCHMARKS.md).
add_executable(orbmaint_bench_simulate bench_simulate.cpp)
target_link_libraries(orbmaint_bench_simulate PRIVATE orbmaint::core)
target_compile_options(orbmaint_bench_simulate PRIVATE ${ORBMAINT_WARNINGS})
