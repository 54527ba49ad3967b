cmake_minimum_required(VERSION 3.20)
project(orbmaint VERSION 0.1.0 DESCRIPTION "Single-burn orbit-maintenance mapping engine" LANGUAGES C CXX)

# Top level builds everything; as a subproject only the libraries, unless asked.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(ORBMAINT_TOP_LEVEL ON)
else()
  set(ORBMAINT_TOP_LEVEL OFF)
endif()
option(ORBMAINT_BUILD_APPS "Build the orbmaint command" ${ORBMAINT_TOP_LEVEL})
option(ORBMAINT_BUILD_TESTS "Build the test suite" ${ORBMAINT_TOP_LEVEL})
option(ORBMAINT_BUILD_BENCH "Build the benchmarks" ${ORBMAINT_TOP_LEVEL})
option(ORBMAINT_INSTALL "Generate the install target" ${ORBMAINT_TOP_LEVEL})

if(ORBMAINT_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(ORBMAINT_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(cmake/version.hpp.in ${ORBMAINT_GENERATED_DIR}/orbmaint/version.hpp @ONLY)

# ---- header-only propagator core -------------------------------------------------------------
add_library(orbmaint_core INTERFACE)
add_library(orbmaint::core ALIAS orbmaint_core)
set_target_properties(orbmaint_core PROPERTIES EXPORT_NAME core)
target_include_directories(orbmaint_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${ORBMAINT_GENERATED_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(orbmaint_core INTERFACE cxx_std_20)
# The legacy law reproduces the 1994 program bit for bit only if a*b+c is never fused.
target_compile_options(orbmaint_core INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

# ---- compiled edges: configuration, reports, HDF5 files, the sweep, CVODE (orbmaint::io) ------
# The edges' public headers live in src/orbmaint/io/ exactly as they are installed, so code includes
# them as "orbmaint/io/config.hpp" in the tree and after installation alike. Private headers
# (h5file.hpp, json_values.hpp) stay beside the sources in src/.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
# A parallel HDF5 (Debian's libhdf5-openmpi-dev, chosen with -DHDF5_PREFER_PARALLEL=ON) includes
# mpi.h from its own headers, so the files that include hdf5.h need MPI's include path and the
# link needs MPI's library, though orbmaint calls no parallel HDF5 function.
set(ORBMAINT_HDF5_PARALLEL OFF)
if(HDF5_IS_PARALLEL)
  set(ORBMAINT_HDF5_PARALLEL ON)  # (also read by cmake/orbmaintConfig.cmake.in)
  find_package(MPI REQUIRED COMPONENTS C)
endif()
message(STATUS "orbmaint: HDF5 ${HDF5_VERSION}, parallel ${ORBMAINT_HDF5_PARALLEL}")
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The CVODE edge is written against the SUNDIALS 6 API (realtype, SUNContext_Create(nullptr, ...)),
# which SUNDIALS 7 removed; a 7.x install is refused here rather than failing in the compiler.
find_package(SUNDIALS 6.4...<7 QUIET)
if(NOT SUNDIALS_FOUND)
  message(FATAL_ERROR "SUNDIALS 6.x (6.4 or later, not 7) is required: the CVODE edge uses the 6.x API. "
                      "Considered: ${SUNDIALS_CONSIDERED_CONFIGS} ${SUNDIALS_CONSIDERED_VERSIONS}. "
                      "Point SUNDIALS_DIR to a SUNDIALS 6 installation.")
endif()
# The GEO study's physics (include/orbmaint/geo) is header-only on Eigen: its own component, so that
# a consumer of the LEO core needs nothing but a compiler.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(orbmaint_geo INTERFACE)
add_library(orbmaint::geo ALIAS orbmaint_geo)
set_target_properties(orbmaint_geo PROPERTIES EXPORT_NAME geo)
target_link_libraries(orbmaint_geo INTERFACE orbmaint::core Eigen3::Eigen)
# ERFA (the IAU SOFA routines) for the GEO study's "erfa" time model, as an imported target
# (cmake/FindERFA.cmake) so that the exported package names it instead of its path.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(ERFA REQUIRED)
add_library(orbmaint_io src/config.cpp src/report.cpp src/h5file.cpp src/output_file.cpp src/sweep.cpp src/json_values.cpp src/leo/catalogue.cpp src/leo/catalogue_file.cpp src/leo/catalogue_build.cpp src/block_sweep.cpp
            src/leo/lookup.cpp src/leo/cvode_sliding.cpp src/geo/study.cpp
            src/leo/lookup_request.cpp src/leo/catalogue_run.cpp src/geo/geo_run.cpp src/leo/simulate_run.cpp
            src/leo/taylor_lanes.cpp src/leo/taylor_lanes_2.cpp src/leo/taylor_lanes_4.cpp src/leo/taylor_lanes_8.cpp)
# The side-by-side Taylor jet (src/leo/taylor_lanes.hpp): one kernel per instruction set, picked at
# run time, so the build stays portable. No fused multiply-add anywhere in them: each lane must
# round exactly as the scalar jet does.
set(ORBMAINT_LANES_2_FLAGS -ffp-contract=off)
set(ORBMAINT_LANES_4_FLAGS -ffp-contract=off)
set(ORBMAINT_LANES_8_FLAGS -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND ORBMAINT_LANES_4_FLAGS -mavx2)
  list(APPEND ORBMAINT_LANES_8_FLAGS -mavx512f)
endif()
foreach(w 2 4 8)
  set_source_files_properties(src/leo/taylor_lanes_${w}.cpp PROPERTIES COMPILE_OPTIONS "${ORBMAINT_LANES_${w}_FLAGS}")
endforeach()
add_library(orbmaint::io ALIAS orbmaint_io)
set_target_properties(orbmaint_io PROPERTIES EXPORT_NAME io)
target_include_directories(orbmaint_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Imported targets only, so the exported package names HDF5 and SUNDIALS instead of their paths.
target_link_libraries(orbmaint_io PUBLIC orbmaint::core orbmaint::geo nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                             ERFA::erfa
                      PRIVATE hdf5::hdf5 hdf5::hdf5_hl SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                              SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
                              SUNDIALS::sunnonlinsolfixedpoint_shared)
if(ORBMAINT_HDF5_PARALLEL)
  target_link_libraries(orbmaint_io PRIVATE MPI::MPI_C)
endif()

set(ORBMAINT_WARNINGS $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>)
target_compile_options(orbmaint_io PRIVATE ${ORBMAINT_WARNINGS})

if(ORBMAINT_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(orbmaint apps/orbmaint.cpp apps/cmd_simulate.cpp apps/cmd_catalogue.cpp apps/cmd_lookup.cpp apps/cmd_geo.cpp
                          apps/mpi_team.cpp)
  target_link_libraries(orbmaint PRIVATE orbmaint::io CLI11::CLI11)
  # The command takes HDF5 from its static archives where they are installed beside the shared
  # libraries (Debian's libhdf5-dev has them). The shared library brings curl, TLS and Kerberos for
  # a remote-file driver orbmaint never uses: 31 libraries the loader maps at every start, 12-15 ms
  # of each command (BENCHMARKS.md section 11). The archives come first on the link line, followed
  # by the libraries HDF5 itself names for a static link; --as-needed then drops every shared
  # library nothing binds to. Only a static orbmaint_io can be linked this way, and the archives
  # are compiled -fPIE, so they cannot go into the Python module; the tests keep the shared HDF5,
  # as the library's users link it.
  option(ORBMAINT_STATIC_HDF5 "Link the orbmaint command with HDF5's static archives if installed" ON)
  set(orbmaint_hdf5_archives "")
  set(orbmaint_hdf5_needs "")
  foreach(lib ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
    if(lib MATCHES "libhdf5[a-z_]*\\.so$")
      string(REGEX REPLACE "\\.so$" ".a" archive "${lib}")
      if(EXISTS "${archive}")
        list(APPEND orbmaint_hdf5_archives "${archive}")
      endif()
    else()
      list(APPEND orbmaint_hdf5_needs "${lib}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES orbmaint_hdf5_archives)
  list(LENGTH orbmaint_hdf5_archives orbmaint_hdf5_archive_count)
  get_target_property(orbmaint_io_type orbmaint_io TYPE)
  if(ORBMAINT_STATIC_HDF5 AND orbmaint_hdf5_archive_count EQUAL 2 AND orbmaint_io_type STREQUAL "STATIC_LIBRARY")
    target_link_libraries(orbmaint PRIVATE ${orbmaint_hdf5_archives} ${orbmaint_hdf5_needs})
    target_link_options(orbmaint PRIVATE LINKER:--as-needed)
    message(STATUS "orbmaint: the command links HDF5 statically (${orbmaint_hdf5_archives})")
  else()
    message(STATUS "orbmaint: the command links the shared HDF5 (option ${ORBMAINT_STATIC_HDF5}, "
                   "${orbmaint_hdf5_archive_count} of 2 archives found, orbmaint_io ${orbmaint_io_type})")
  endif()
  # MPI catalogues (mpirun -np N orbmaint catalogue ...) where MPI is installed; only the command
  # links it, so the library and its CMake package stay free of MPI (unless HDF5 is parallel, above).
  find_package(MPI COMPONENTS C QUIET)
  option(ORBMAINT_MPI "Share catalogues across MPI ranks (needs an MPI, e.g. libopenmpi-dev)" ${MPI_C_FOUND})
  if(ORBMAINT_MPI)
    if(NOT MPI_C_FOUND)
      message(FATAL_ERROR "ORBMAINT_MPI is on but no MPI was found (install libopenmpi-dev or set it OFF)")
    endif()
    target_link_libraries(orbmaint PRIVATE MPI::MPI_C)
    target_compile_definitions(orbmaint PRIVATE ORBMAINT_WITH_MPI=1)
  endif()
  message(STATUS "orbmaint: MPI catalogues ${ORBMAINT_MPI}")
  target_compile_options(orbmaint PRIVATE ${ORBMAINT_WARNINGS})
endif()

add_subdirectory(python)  # the Python module (option ORBMAINT_BUILD_PYTHON)

if(ORBMAINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ORBMAINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- the CMake package: components core (nothing but a compiler) and io ---------------------
if(ORBMAINT_INSTALL)
  include(CMakePackageConfigHelpers)
  set(ORBMAINT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/orbmaint)
  install(TARGETS orbmaint_core EXPORT orbmaintCoreTargets)
  install(TARGETS orbmaint_geo EXPORT orbmaintGeoTargets)
  install(TARGETS orbmaint_io EXPORT orbmaintIoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/orbmaint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${ORBMAINT_GENERATED_DIR}/orbmaint/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/orbmaint)
  install(DIRECTORY src/orbmaint/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/orbmaint FILES_MATCHING PATTERN "*.hpp")
  if(ORBMAINT_BUILD_APPS)
    install(TARGETS orbmaint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  # One export file per component: a consumer of core alone never reads the io targets or their
  # dependencies.
  install(EXPORT orbmaintCoreTargets NAMESPACE orbmaint:: DESTINATION ${ORBMAINT_CMAKE_DIR})
  install(EXPORT orbmaintGeoTargets NAMESPACE orbmaint:: DESTINATION ${ORBMAINT_CMAKE_DIR})
  install(EXPORT orbmaintIoTargets NAMESPACE orbmaint:: DESTINATION ${ORBMAINT_CMAKE_DIR})
  configure_package_config_file(cmake/orbmaintConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/orbmaintConfig.cmake
                                INSTALL_DESTINATION ${ORBMAINT_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/orbmaintConfigVersion.cmake
                                   COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/orbmaintConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/orbmaintConfigVersion.cmake
                cmake/FindERFA.cmake
          DESTINATION ${ORBMAINT_CMAKE_DIR})
endif()
