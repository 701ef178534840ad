cmake_minimum_required(VERSION 3.20)
project(shoal VERSION 0.1.0 LANGUAGES C CXX)

# C11 everywhere. A C++ compiler is enabled only where a C++ library forces it (world/'s OctoMap
# shim).
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHOAL_WERROR "Treat warnings as errors (CI builds)" OFF)
option(SHOAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(SHOAL_BUILD_TESTS "Build the test suite" ON)
option(SHOAL_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets in tests/fuzz/ (needs clang: CC=clang CXX=clang++). Everything is built with
# ASan + UBSan and libFuzzer's coverage; a separate build tree (scripts/fuzz.sh: build/fuzz).
option(SHOAL_FUZZ "Build the libFuzzer targets (clang)" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
# world/: local NED <-> WGS-84 through PROJ (a geodesy library, not hand-written ellipsoid
# formulas), and geo-referenced bathymetry rasters (GeoTIFF, BAG, NetCDF) through GDAL.
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
pkg_check_modules(GDAL REQUIRED IMPORTED_TARGET gdal)
# Checkpoints end with an XXH64 checksum of their bytes (scenarios/checkpoint.c).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(LAPACK REQUIRED)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_library(SLICOT_LIB slicot REQUIRED)
# world/: the seabed lives in an OctoMap (C++; the shim world/octomap_shim.cpp is the only C++ file).
# Its config defines the non-namespaced targets octomap, octomath (and OCTOMAP_INCLUDE_DIRS/LIBRARIES).
find_package(octomap REQUIRED)

# Determinism (CONTRIBUTING.md §9): no FMA contraction, so results do not depend on the instruction set.
set(SHOAL_C_FLAGS -Wall -Wextra -ffp-contract=off)
if(SHOAL_WERROR)
  list(APPEND SHOAL_C_FLAGS -Werror)
endif()
if(SHOAL_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SHOAL_FUZZ needs clang: CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(SHOAL_SANITIZE)
  # A sanitized Debug build is optimised at -O1 (AddressSanitizer's own advice for speed): at -O0
  # the statistical navigation tests (hundreds of lanes, hours of simulated time) take minutes
  # each under ASan. -fno-omit-frame-pointer keeps the reports' stacks whole. (-ffp-contract=off
  # holds at every level, so the bits do not depend on it.)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<$<CONFIG:Debug>:-O1>)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# fleet/dds/: state, commands and events over Cyclone DDS. idlc_generate() makes an INTERFACE
# library whose generated .c would be compiled into every consumer: compile it once, here.
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
idlc_generate(TARGET shoal_dds_idl FILES ${PROJECT_SOURCE_DIR}/fleet/dds/shoal.idl
  ${PROJECT_SOURCE_DIR}/fleet/dds/ros2.idl
  BASE_DIR ${PROJECT_SOURCE_DIR})
get_target_property(SHOAL_DDS_IDL_SOURCES shoal_dds_idl INTERFACE_SOURCES)
add_library(shoal_dds_types STATIC ${SHOAL_DDS_IDL_SOURCES})
add_dependencies(shoal_dds_types shoal_dds_idl_generate)
target_include_directories(shoal_dds_types PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/shoal>)
target_link_libraries(shoal_dds_types PUBLIC CycloneDDS::ddsc)

# One library per part, so a program that needs only the vehicle model links (and finds) only what
# that part needs: find_package(shoal COMPONENTS vehicle) asks for libyaml, GSL and LAPACK alone.
# The parts and what each stands on (data flows one way):
#   vehicle   = modules/ + vehicle/ + vehicle/control/  (libyaml, GSL, LAPACKE, SLICOT)
#   world     = world/                                  (vehicle; OctoMap behind the C++ shim)
#   fleet     = fleet/                                  (vehicle, world; OpenMP)
#   dds       = fleet/dds/                              (vehicle, fleet; Cyclone DDS)
#   scenarios = scenarios/                              (all of the above; jansson)
# `shoal` is every part at once. Sources are globbed so each part owns its own files.
set(SHOAL_COMPONENTS vehicle world fleet dds scenarios)
file(GLOB SHOAL_vehicle_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/modules/base/*.c
  ${PROJECT_SOURCE_DIR}/modules/*.c
  ${PROJECT_SOURCE_DIR}/vehicle/*.c ${PROJECT_SOURCE_DIR}/vehicle/control/*.c)
# thrust.c's loops over lanes of one vehicle (vehicle/control/thrust_lanes.h: selects, divisions,
# a square root) vectorise only when sqrt need not set errno and a select may evaluate both arms;
# neither option changes a value (sqrt is correctly rounded either way; nothing reassociates).
set_source_files_properties(${PROJECT_SOURCE_DIR}/vehicle/control/thrust.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The same for fl.c's baseline copy of the feedback-linearisation laws over lanes
# (vehicle/control/fl_lanes.h: selects, divisions, square roots).
set_source_files_properties(${PROJECT_SOURCE_DIR}/vehicle/control/fl.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
file(GLOB SHOAL_world_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/world/*.c
  ${PROJECT_SOURCE_DIR}/world/*.cpp)
# The procedural surface's per-bin sum vectorises only when a comparison may be evaluated
# unconditionally (it cannot trap then); the results are the same bits (no value changes).
set_source_files_properties(${PROJECT_SOURCE_DIR}/world/surface.c PROPERTIES COMPILE_OPTIONS
  -fno-trapping-math)
file(GLOB SHOAL_fleet_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fleet/*.c)
# The stepper's loop over a block's Euler angles (vehicle/shoal_arc.h: selects, a division and a
# square root) vectorises only when sqrt need not set errno and a select may evaluate both arms
# (neither option changes a value: sqrt is correctly rounded either way, and nothing reassociates).
set_source_files_properties(${PROJECT_SOURCE_DIR}/fleet/fleet_step.c PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
# The same for fleet_world.c's sonar reject over a chunk's lanes (selects around divisions).
set_source_files_properties(${PROJECT_SOURCE_DIR}/fleet/fleet_world.c PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
file(GLOB SHOAL_dds_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fleet/dds/*.c)
file(GLOB SHOAL_scenarios_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.c)
foreach(part ${SHOAL_COMPONENTS})
  add_library(shoal_${part} STATIC ${SHOAL_${part}_SOURCES})
  target_compile_options(shoal_${part} PRIVATE ${SHOAL_C_FLAGS})
  # modules/base/ (the ground floor: status, YAML tree, maths, paths, limits) is on the include
  # path of every part, so its headers are included by name alone ("shoal_status.h").
  target_include_directories(shoal_${part} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/modules/base>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/shoal>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/shoal/modules/base>)
  # Where the shipped data (module catalogue, vehicle files, scenarios) live, for default paths.
  target_compile_definitions(shoal_${part} PUBLIC
    $<BUILD_INTERFACE:SHOAL_DATA_DIR="${PROJECT_SOURCE_DIR}">
    $<INSTALL_INTERFACE:SHOAL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/shoal">)
endforeach()
target_link_libraries(shoal_vehicle PUBLIC PkgConfig::YAML GSL::gsl ${SLICOT_LIB} ${LAPACKE_LIB}
  ${LAPACK_LIBRARIES} m)
target_link_libraries(shoal_world PUBLIC shoal_vehicle)
target_link_libraries(shoal_world PRIVATE octomap octomath PkgConfig::PROJ PkgConfig::GDAL)
target_link_libraries(shoal_fleet PUBLIC shoal_world shoal_vehicle OpenMP::OpenMP_C)
target_link_libraries(shoal_dds PUBLIC shoal_fleet shoal_vehicle shoal_dds_types Threads::Threads)
target_link_libraries(shoal_scenarios PUBLIC shoal_fleet shoal_dds PkgConfig::JANSSON)
target_link_libraries(shoal_scenarios PRIVATE PkgConfig::XXHASH)
add_library(shoal INTERFACE)
target_link_libraries(shoal INTERFACE shoal_scenarios)

file(GLOB SHOAL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/cli/*.c)
# `shoal monitor --web`: civetweb serves the page and its WebSocket (one small C library with
# WebSockets built in, Debian's libcivetweb-dev); the page (HTML, JS, CSS in scenarios/cli/web/)
# is compiled into the program.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIB civetweb REQUIRED)
set(SHOAL_WEB_FILES ${PROJECT_SOURCE_DIR}/scenarios/cli/web/index.html
  ${PROJECT_SOURCE_DIR}/scenarios/cli/web/monitor.js ${PROJECT_SOURCE_DIR}/scenarios/cli/web/monitor.css)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/web_assets.c
  COMMAND ${CMAKE_COMMAND} -DOUT=${PROJECT_BINARY_DIR}/web_assets.c
          "-DNAMES=shoal_web_index_html;shoal_web_monitor_js;shoal_web_monitor_css"
          "-DFILES=${SHOAL_WEB_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${SHOAL_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake VERBATIM)
add_executable(shoal_cli ${SHOAL_CLI_SOURCES} ${PROJECT_BINARY_DIR}/web_assets.c)
target_include_directories(shoal_cli PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(shoal_cli PRIVATE ${CIVETWEB_LIB})
set_target_properties(shoal_cli PROPERTIES OUTPUT_NAME shoal)
target_compile_options(shoal_cli PRIVATE ${SHOAL_C_FLAGS})
target_link_libraries(shoal_cli PRIVATE shoal)

if(SHOAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHOAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHOAL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install and an exported CMake package, one export set per part:
#   find_package(shoal COMPONENTS vehicle) then link shoal::shoal_vehicle; find_package(shoal) then
#   shoal::shoal (every part). Only each part's face (its public headers) is installed.
set(SHOAL_vehicle_HEADERS modules/base/shoal_status.h modules/base/shoal_doc.h modules/base/shoal_math.h
  modules/base/shoal_path.h modules/base/shoal_limits.h modules/shoal_modules.h vehicle/shoal_vehicle.h
  vehicle/shoal_terms.h vehicle/control/shoal_ctrl.h)
file(GLOB SHOAL_TERM_HEADERS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/vehicle/terms/*.h)
list(APPEND SHOAL_vehicle_HEADERS ${SHOAL_TERM_HEADERS})
set(SHOAL_world_HEADERS world/shoal_world.h)
set(SHOAL_fleet_HEADERS fleet/shoal_fleet.h)
set(SHOAL_dds_HEADERS fleet/dds/shoal_dds.h fleet/dds/shoal_ros2.h)
set(SHOAL_scenarios_HEADERS scenarios/shoal_scenario.h)
install(TARGETS shoal_dds_types EXPORT shoal_ddsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_BINARY_DIR}/fleet/dds/shoal.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shoal/fleet/dds)
foreach(part ${SHOAL_COMPONENTS})
  install(TARGETS shoal_${part} EXPORT shoal_${part}Targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT shoal_${part}Targets NAMESPACE shoal:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
  foreach(h ${SHOAL_${part}_HEADERS})
    get_filename_component(hdir ${h} DIRECTORY)
    install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shoal/${hdir})
  endforeach()
endforeach()
install(TARGETS shoal EXPORT shoal_scenariosTargets)
install(TARGETS shoal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(part modules vehicle fleet world scenarios)
  install(DIRECTORY ${part}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shoal/${part}
    FILES_MATCHING PATTERN "*.yaml")
endforeach()
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/shoalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/shoalConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shoalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shoalConfig.cmake ${PROJECT_BINARY_DIR}/shoalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
