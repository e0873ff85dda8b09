cmake_minimum_required(VERSION 3.22)
project(furrow VERSION 0.1.0
  DESCRIPTION "Real-time co-simulation of agricultural robot vehicles"
  LANGUAGES CXX)

# FURROW_CONTROL_ONLY builds just furrow::core and furrow::control (the
# embedded controller library) and needs only Eigen and Ceres: the proof
# that the deployable library carries none of the simulator's dependencies.
option(FURROW_CONTROL_ONLY "Build only the embedded controller library" OFF)
include(CMakeDependentOption)
cmake_dependent_option(FURROW_BUILD_TESTS "Build the tests" ON
  "NOT FURROW_CONTROL_ONLY" OFF)
cmake_dependent_option(FURROW_BUILD_APPS "Build the executables" ON
  "NOT FURROW_CONTROL_ONLY" OFF)
option(FURROW_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The Python package (python/; pybind11 and the Python headers). `pip
# install .` turns it on (pyproject.toml); the C++ build leaves it off.
option(FURROW_BUILD_PYTHON "Build the Python module furrow._core" OFF)

# FURROW_SANITIZE builds everything (libraries, apps, tests) with the
# sanitizers listed, for example "address,undefined" or "thread"
# (scripts/sanitize.sh). Undefined behaviour aborts instead of printing
# and going on, so a finding fails its test. FURROW_SANITIZE is also a
# compile definition: the tests that replace malloc to count allocations
# skip themselves, since the sanitizer's runtime owns the allocator.
set(FURROW_SANITIZE "" CACHE STRING
  "Sanitizers to build with (-fsanitize=...), empty for none")
# FURROW_FUZZ (clang only) instruments the libraries for libFuzzer and
# builds the harnesses in fuzz/ (scripts/fuzz.sh).
option(FURROW_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(FURROW_SANITIZE)
  add_compile_options(-fsanitize=${FURROW_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FURROW_SANITIZE})
  if(FURROW_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_compile_definitions(FURROW_SANITIZE="${FURROW_SANITIZE}")
endif()
if(FURROW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FURROW_FUZZ needs clang (libFuzzer): configure with "
      "-DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FurrowHelpers)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- dependencies ----------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Ceres: the estimators of the deployable controller library.
find_package(Ceres REQUIRED QUIET)
if(NOT FURROW_CONTROL_ONLY)
  find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode arkode)
  # NLopt's C++ build (target NLopt::nlopt_cxx). Debian and Ubuntu install
  # two NLoptConfig.cmake, the C build's in <libdir>/cmake/nlopt and the C++
  # build's in <libdir>/cmake/nlopt_cxx: NAMES nlopt_cxx makes the standard
  # search (every prefix, lib/<arch>, lib*, share) look in nlopt_cxx*
  # folders only, so the C build is never the one found.
  find_package(NLopt CONFIG REQUIRED NAMES nlopt_cxx CONFIGS NLoptConfig.cmake)
  if(NOT TARGET NLopt::nlopt_cxx)
    message(FATAL_ERROR "NLopt at ${NLopt_DIR} has no NLopt::nlopt_cxx target: "
      "Furrow needs NLopt's C++ build (Debian: libnlopt-cxx-dev); point "
      "NLopt_DIR at its cmake/nlopt_cxx folder")
  endif()
  find_package(urdfdom REQUIRED)
  find_package(fcl 0.7 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  # GeoJSON fields in WGS84 or a named CRS, to the local ENU frame (config).
  find_package(PROJ CONFIG REQUIRED)
  find_package(LCM REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(Threads REQUIRED)
  # MPI (optional): `mpirun -n N furrow study ...` runs a study's runs on
  # N processes. Unset, FURROW_WITH_MPI becomes ON when an MPI C library is
  # found (Debian: libopenmpi-dev); ON requires one; OFF builds without.
  # Furrow calls MPI's C API from C++: MPI::MPI_CXX without the deprecated
  # MPI C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  if(NOT DEFINED FURROW_WITH_MPI)
    find_package(MPI COMPONENTS CXX QUIET)
    if(MPI_CXX_FOUND)
      set(FURROW_WITH_MPI ON CACHE BOOL "Run studies on MPI processes")
    else()
      set(FURROW_WITH_MPI OFF CACHE BOOL "Run studies on MPI processes")
    endif()
  elseif(FURROW_WITH_MPI)
    find_package(MPI REQUIRED COMPONENTS CXX)
  endif()
  message(STATUS "Furrow: MPI studies ${FURROW_WITH_MPI}")
endif()

# ---- layer: core (Eigen) ---------------------------------------------------
furrow_add_library(core
  SOURCES src/core/error.cc src/core/geometry.cc src/core/blas_threads.cc
  PUBLIC_LINKS Eigen3::Eigen
  PRIVATE_LINKS ${CMAKE_DL_LIBS})

# ---- layer: control + estimation (core) ------------------------------------
furrow_add_library(control
  SOURCES src/control/route_manager.cc src/control/heading_error_tracker.cc
          src/estimation/ekf_localizer.cc src/control/ekf_tracker_controller.cc
          src/control/route.cc src/control/path_trackers.cc
          src/control/coverage.cc src/control/field.cc
          src/control/cell_decomposition.cc src/control/speed_control.cc
          src/control/feeding.cc src/estimation/wheel_radius_estimator.cc
          src/estimation/reader_health.cc src/control/mission_controller.cc
          src/control/arm_ik.cc
  PUBLIC_LINKS furrow::core
  PRIVATE_LINKS Ceres::ceres)

install(TARGETS furrow_core furrow_control EXPORT furrowControlTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/furrow/core include/furrow/control
                  include/furrow/estimation
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow)
install(EXPORT furrowControlTargets NAMESPACE furrow::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)

if(NOT FURROW_CONTROL_ONLY)
  # ---- the map: tags, landmarks, walls, cages (core) ------------------------
  # What the plant's sensors sense and the controller's estimator maps: both
  # sides link it.
  furrow_add_library(world
    SOURCES src/world/world.cc
    PUBLIC_LINKS furrow::core)

  # ---- control-side configuration (control, world, yaml-cpp, PROJ, JSON) ----
  # The scenario's controller, route and map sections read into a
  # MissionConfig, with the vehicle facts a controller knows (the URDF read
  # without urdfdom; the simulator's io shares that math): what
  # furrow-controller loads, without the simulator.
  furrow_add_library(config
    SOURCES src/config/yaml_reader.cc src/config/urdf_description.cc
            src/config/controller_reader.cc src/config/world_reader.cc
            src/config/route_reader.cc src/config/mission_loader.cc
            src/config/urdf_arms.cc src/config/geojson_field.cc
    PUBLIC_LINKS furrow::control furrow::world
    PRIVATE_LINKS yaml-cpp PROJ::proj nlohmann_json::nlohmann_json)
  target_include_directories(furrow_config PRIVATE ${PROJECT_SOURCE_DIR}/src)

  # ---- layer: plant, sensors (core, world) ---------------------------------
  furrow_add_library(plant
    SOURCES src/plant/kinematic_bicycle.cc src/plant/dynamic_bicycle.cc
            src/plant/four_wheel_vehicle.cc src/plant/differential_drive.cc
            src/plant/actuators.cc src/plant/terrain.cc src/plant/vehicle.cc
            src/sensors/pose_sensor.cc src/sensors/sensors.cc
            src/plant/collision.cc
            src/plant/arm_plant.cc
    PUBLIC_LINKS furrow::core furrow::world
    PRIVATE_LINKS fcl)

  # ---- layer: sim (the above, SUNDIALS) ------------------------------------
  furrow_add_library(sim
    SOURCES src/sim/scheduler.cc src/sim/integrator.cc src/sim/one_step_solver.cc
            src/sim/cosimulator.cc src/sim/metrics.cc src/sim/scenario_runner.cc
            src/sim/path_comparison.cc src/sim/realtime_pacer.cc
    PUBLIC_LINKS furrow::control furrow::plant
    PRIVATE_LINKS SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
                  SUNDIALS::sunnonlinsolfixedpoint
                  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

  # ---- layer: dse (sim, NLopt) ---------------------------------------------
  furrow_add_library(dse
    SOURCES src/dse/parameter_range.cc src/dse/search.cc
            src/dse/design_space.cc src/dse/criterion.cc
            src/dse/task_pool.cc src/dse/study.cc
            src/dse/run_codec.cc src/dse/mpi_runner.cc
    PUBLIC_LINKS furrow::sim Threads::Threads
    PRIVATE_LINKS NLopt::nlopt_cxx)
  if(FURROW_WITH_MPI)
    target_link_libraries(furrow_dse PRIVATE MPI::MPI_CXX)
    target_compile_definitions(furrow_dse PRIVATE FURROW_HAVE_MPI=1)
  endif()

  # ---- layer: io (sim, dse, yaml-cpp, urdfdom, nlohmann-json) --------------
  furrow_add_library(io
    SOURCES src/io/scenario_loader.cc src/io/vehicle_reader.cc
            src/io/sensors_reader.cc
            src/io/urdf_vehicle.cc src/io/outputs.cc
            src/io/csv_table.cc src/io/study_loader.cc src/io/study_runner.cc
            src/io/study_journal.cc src/io/study_outputs.cc
    PUBLIC_LINKS furrow::sim furrow::dse furrow::config
    PRIVATE_LINKS yaml-cpp urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
  target_include_directories(furrow_io PRIVATE ${PROJECT_SOURCE_DIR}/src)

  # ---- LCM message types and layer: lcm (core, LCM) ------------------------
  furrow_lcm_types(furrow_lcmtypes
    lcmtypes/vehicle_state_t.lcm lcmtypes/pose_t.lcm lcmtypes/gnss_t.lcm
    lcmtypes/imu_t.lcm lcmtypes/encoders_t.lcm lcmtypes/tag_edge_t.lcm
    lcmtypes/landmark_t.lcm lcmtypes/vision_t.lcm lcmtypes/radius_t.lcm
    lcmtypes/arm_t.lcm
    lcmtypes/command_t.lcm lcmtypes/estimator_state_t.lcm
    lcmtypes/event_t.lcm lcmtypes/control_tick_t.lcm)
  furrow_add_library(lcm
    SOURCES src/lcm/lcm_bridge.cc src/lcm/contract_messages.cc
            src/lcm/event_log.cc src/lcm/message_catalog.cc
    PUBLIC_LINKS furrow::core furrow_lcmtypes
    PRIVATE_LINKS LCM::lcm)

  # ---- deployment: the controller as an LCM node (control, lcm), and the
  # simulator's side of software in the loop (sim, deploy) -----------------
  furrow_add_library(deploy
    SOURCES src/deploy/controller_node.cc src/deploy/replay.cc
    PUBLIC_LINKS furrow::control furrow::lcm)
  furrow_add_library(sil
    SOURCES src/deploy/software_in_the_loop.cc
    PUBLIC_LINKS furrow::deploy furrow::sim)

  # The deployable controller node for a robot's own build:
  # find_package(furrow COMPONENTS deploy) -> furrow::deploy (control + lcm;
  # needs LCM, not the simulator's dependencies).
  install(TARGETS furrow_lcmtypes furrow_lcm furrow_deploy furrow_world
                  furrow_config
    EXPORT furrowDeployTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES include/furrow/deploy/controller_node.h
                include/furrow/deploy/replay.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow/deploy)
  install(DIRECTORY include/furrow/lcm include/furrow/world
                    include/furrow/config
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow)
  install(EXPORT furrowDeployTargets NAMESPACE furrow::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)
  install(FILES cmake/FindLCM.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)

  install(TARGETS furrow_plant furrow_sim furrow_dse furrow_io
    EXPORT furrowSimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/furrow/plant include/furrow/sensors
                    include/furrow/sim include/furrow/dse include/furrow/io
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow)
  install(EXPORT furrowSimTargets NAMESPACE furrow::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)

  # Software in the loop, the simulator's side of the LCM contract: it links
  # the sim targets and furrow::deploy, so it has an export of its own that
  # find_package(furrow COMPONENTS sim) loads after both.
  install(TARGETS furrow_sil EXPORT furrowSilTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES include/furrow/deploy/software_in_the_loop.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/furrow/deploy)
  install(EXPORT furrowSilTargets NAMESPACE furrow::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)
endif()

configure_package_config_file(cmake/furrowConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/furrowConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/furrowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/furrowConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/furrowConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/furrow)

if(FURROW_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(FURROW_BUILD_PYTHON AND NOT FURROW_CONTROL_ONLY)
  add_subdirectory(python)
endif()

# ---- data files under share/furrow: what an installed furrow reads --------
#   scripts/   the plotting and report scripts `furrow plot` and `furrow
#              report` run (found beside the executable, ../share/furrow),
#              the plotting venv's pinned requirements and its setup
#              script, and lcm_spy.sh
#   lcmtypes/  the LCM message definitions (for lcm-gen in other languages)
#   java/      furrow_lcmtypes.jar, the Java types lcm-spy decodes with
#   config/    the example scenarios, vehicles, studies and their data, in
#              the source tree's layout (their relative paths still hold)
if(NOT FURROW_CONTROL_ONLY)
  set(FURROW_DATA_DESTINATION ${CMAKE_INSTALL_DATADIR}/furrow)
  install(DIRECTORY scripts/ DESTINATION ${FURROW_DATA_DESTINATION}/scripts
    FILES_MATCHING PATTERN "plot_*.py" PATTERN "report*.py"
                   PATTERN "requirements-plot.txt"
    PATTERN "sanitizers" EXCLUDE)
  install(PROGRAMS scripts/setup_plot_env.sh scripts/lcm_spy.sh
    DESTINATION ${FURROW_DATA_DESTINATION}/scripts)
  install(DIRECTORY lcmtypes/ DESTINATION ${FURROW_DATA_DESTINATION}/lcmtypes
    FILES_MATCHING PATTERN "*.lcm")
  if(FURROW_LCMTYPES_JAR)
    install(FILES ${FURROW_LCMTYPES_JAR} DESTINATION ${FURROW_DATA_DESTINATION}/java)
  endif()
  install(DIRECTORY config/ DESTINATION ${FURROW_DATA_DESTINATION}/config)
endif()

if(FURROW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

if(FURROW_FUZZ AND NOT FURROW_CONTROL_ONLY)
  add_subdirectory(fuzz)
endif()

if(FURROW_BUILD_BENCHMARKS AND NOT FURROW_CONTROL_ONLY)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
