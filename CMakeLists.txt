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
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(LAPACK REQUIRED)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_library(SLICOT_LIB slicot REQUIRED)
# world/: the seabed lives in an OctoMap (C++; the shim world/octomap_shim.cpp is the only C++ file).
# Its config defines the non-namespaced targets octomap, octomath (and OCTOMAP_INCLUDE_DIRS/LIBRARIES).
find_package(octomap REQUIRED)

# Determinism (STYLE.md §9): no FMA contraction, so results do not depend on the instruction set.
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
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# fleet/dds/: state, commands and events over Cyclone DDS. idlc_generate() makes an INTERFACE
# library whose generated .c would be compiled into every consumer: compile it once, here.
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
idlc_generate(TARGET shoal_dds_idl FILES ${PROJECT_SOURCE_DIR}/fleet/dds/shoal.idl
  BASE_DIR ${PROJECT_SOURCE_DIR})
get_target_property(SHOAL_DDS_IDL_SOURCES shoal_dds_idl INTERFACE_SOURCES)
add_library(shoal_dds_types STATIC ${SHOAL_DDS_IDL_SOURCES})
add_dependencies(shoal_dds_types shoal_dds_idl_generate)
target_include_directories(shoal_dds_types PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/shoal>)
target_link_libraries(shoal_dds_types PUBLIC CycloneDDS::ddsc)

# One library, one part per folder; sources are globbed so each part owns its own files.
file(GLOB SHOAL_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/modules/*.c
  ${PROJECT_SOURCE_DIR}/vehicle/*.c
  ${PROJECT_SOURCE_DIR}/vehicle/control/*.c
  ${PROJECT_SOURCE_DIR}/fleet/*.c
  ${PROJECT_SOURCE_DIR}/fleet/dds/*.c
  ${PROJECT_SOURCE_DIR}/world/*.c
  ${PROJECT_SOURCE_DIR}/world/*.cpp
  ${PROJECT_SOURCE_DIR}/scenarios/*.c)
add_library(shoal STATIC ${SHOAL_SOURCES})
target_compile_options(shoal PRIVATE ${SHOAL_C_FLAGS})
target_include_directories(shoal PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/shoal>)
target_link_libraries(shoal PUBLIC PkgConfig::YAML PkgConfig::JANSSON GSL::gsl OpenMP::OpenMP_C
  ${SLICOT_LIB} ${LAPACKE_LIB} ${LAPACK_LIBRARIES} m)
target_link_libraries(shoal PRIVATE octomap octomath)
target_link_libraries(shoal PUBLIC shoal_dds_types Threads::Threads)
# Where the shipped data (module catalogue, vehicle files, scenarios) live, for default paths.
target_compile_definitions(shoal PUBLIC
  $<BUILD_INTERFACE:SHOAL_DATA_DIR="${PROJECT_SOURCE_DIR}">
  $<INSTALL_INTERFACE:SHOAL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/shoal">)

file(GLOB SHOAL_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/cli/*.c)
add_executable(shoal_cli ${SHOAL_CLI_SOURCES})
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

# Install and an exported CMake package: find_package(shoal) then link shoal::shoal.
install(TARGETS shoal shoal_dds_types EXPORT shoalTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_BINARY_DIR}/fleet/dds/shoal.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shoal/fleet/dds)
install(TARGETS shoal_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(part modules vehicle fleet world scenarios)
  install(DIRECTORY ${part}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shoal/${part}
    FILES_MATCHING PATTERN "*.h")
  install(DIRECTORY ${part}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shoal/${part}
    FILES_MATCHING PATTERN "*.yaml")
endforeach()
include(CMakePackageConfigHelpers)
install(EXPORT shoalTargets NAMESPACE shoal:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
configure_package_config_file(cmake/shoalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/shoalConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shoalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shoalConfig.cmake ${PROJECT_BINARY_DIR}/shoalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/shoal)
