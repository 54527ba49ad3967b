# Configures the project against the parallel HDF5 (-DHDF5_PREFER_PARALLEL=ON finds Debian's
# libhdf5-openmpi-dev, which scripts/install-deps.sh installs) and compiles the three sources that
# include hdf5.h. That HDF5's headers include mpi.h, so they compile only if the build hands them
# MPI's include path (CMakeLists.txt). The configure must report the parallel HDF5, or this test
# would prove nothing.
#
# Inputs: SOURCE_DIR (the project), WORK_DIR, GENERATOR, MAKE_PROGRAM, C_COMPILER, CXX_COMPILER.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
                        -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM} -DCMAKE_C_COMPILER=${C_COMPILER}
                        -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release -DHDF5_PREFER_PARALLEL=ON
                        -DORBMAINT_BUILD_APPS=OFF -DORBMAINT_BUILD_TESTS=OFF -DORBMAINT_BUILD_BENCH=OFF
                        -DORBMAINT_INSTALL=OFF -DORBMAINT_BUILD_PYTHON=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "orbmaint: HDF5 [0-9.]+, parallel ON")
  message(FATAL_ERROR "configuring against the parallel HDF5 failed or found a serial one (exit ${rc}):\n${out}\n${err}")
endif()
# The sources alone where the generator has a target per object file (Makefiles), else the library.
if(GENERATOR MATCHES "Makefiles")
  set(targets src/h5file.o src/geo/study.o src/leo/catalogue_file.o)
else()
  set(targets orbmaint_io)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR} --target ${targets}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "compiling against the parallel HDF5 failed (exit ${rc}):\n${out}\n${err}")
endif()
message(STATUS "compiled against the parallel HDF5: ${targets}")
