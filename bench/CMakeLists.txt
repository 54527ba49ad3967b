# Work-precision benchmark of the integrators and the lookup rate (BENCHMARKS.md sections 1 and 3).
add_executable(orbmaint_bench_integrators bench_integrators.cpp)
target_link_libraries(orbmaint_bench_integrators PRIVATE orbmaint::io)
target_compile_options(orbmaint_bench_integrators PRIVATE ${ORBMAINT_WARNINGS})

add_executable(orbmaint_bench_lookup bench_lookup.cpp)
target_link_libraries(orbmaint_bench_lookup PRIVATE orbmaint::io)
target_compile_options(orbmaint_bench_lookup PRIVATE ${ORBMAINT_WARNINGS})

# The sample trajectory of Appendix D for every integrator (BENCHMARKS.md section 2).
add_executable(orbmaint_bench_simulate bench_simulate.cpp)
target_link_libraries(orbmaint_bench_simulate PRIVATE orbmaint::core)
target_compile_options(orbmaint_bench_simulate PRIVATE ${ORBMAINT_WARNINGS})

# The data that validates the catalogue's trust figures (BENCHMARKS.md section 7).
add_executable(orbmaint_bench_trust bench_trust.cpp)
target_link_libraries(orbmaint_bench_trust PRIVATE orbmaint::io)
target_compile_options(orbmaint_bench_trust PRIVATE ${ORBMAINT_WARNINGS})
