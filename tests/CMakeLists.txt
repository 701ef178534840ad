# The sanitizer build is the light run: cases that need hundreds of lanes or hours of simulated
# time for their statistics skip themselves there (shoal_test_light in tests/shoal_test.h); the
# Release build runs every case.
if(SHOAL_SANITIZE)
  set(shoal_test_light 1)
else()
  set(shoal_test_light 0)
endif()
# One executable per test file, tests/<part>/test_*.c, each registered with ctest as <part>_<name>.
# Tests run from the source tree root so data paths (modules/, vehicle/, scenarios/) resolve.
foreach(part modules vehicle control fleet world dds scenarios cli)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/test_*.c)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    set(exe ${part}_${name})
    add_executable(${exe} ${src})
    target_compile_options(${exe} PRIVATE ${SHOAL_C_FLAGS})
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${exe} PRIVATE shoal)
    if(part STREQUAL "world")
      target_link_libraries(${exe} PRIVATE PkgConfig::GDAL) # tests write their own rasters
    endif()
    add_test(NAME ${exe} COMMAND ${exe} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${exe} PROPERTIES ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>;SHOAL_TEST_LIGHT=${shoal_test_light}" TIMEOUT 300)
  endforeach()
endforeach()
# test_thrust_lanes compiles vehicle/control/thrust_lanes.h's body itself (baseline and AVX2), with
# the options under which its loops vectorise, as fleet/fleet_step.c and thrust.c compile it.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/control/test_thrust_lanes.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# test_fl_lanes likewise for vehicle/control/fl_lanes.h's body (as fleet_step.c and fl.c compile it).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/control/test_fl_lanes.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# test_checkpoint_corrupt resumes once per byte of a checkpoint and once per 8-byte word of it;
# since the checkpoint holds the fleet's configurations (48.7 kB, was 6.8 kB) that is ~30 s of
# CPU, which on the shared 2-core machine went past 300 s of wall time.
if(TEST scenarios_test_checkpoint_corrupt)
  set_tests_properties(scenarios_test_checkpoint_corrupt PROPERTIES TIMEOUT 900)
endif()

# Every public header compiled as C++ and called from C++.
add_executable(cxx_test_headers ${CMAKE_CURRENT_SOURCE_DIR}/cxx/test_headers.cpp)
target_link_libraries(cxx_test_headers PRIVATE shoal)
add_test(NAME cxx_test_headers COMMAND cxx_test_headers WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The embedding examples of the README, built in the tree and against an installed package.
foreach(ex embed_vehicle embed_fleet)
  add_executable(${ex}_intree ${CMAKE_CURRENT_SOURCE_DIR}/install/embed/${ex}.c)
  target_compile_options(${ex}_intree PRIVATE ${SHOAL_C_FLAGS})
  target_link_libraries(${ex}_intree PRIVATE shoal)
endforeach()
set(SHOAL_EMBED_CFLAGS "")
if(SHOAL_SANITIZE)
  set(SHOAL_EMBED_CFLAGS "-fsanitize=address,undefined -fno-sanitize-recover=all")
endif()
add_test(NAME install_test_embed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} "${SHOAL_EMBED_CFLAGS}")
set_tests_properties(install_test_embed PROPERTIES TIMEOUT 300)

# The live map in a real browser: Debian's headless Chromium driven over its DevTools protocol
# (tests/web/cdp.py, standard-library Python), in a network namespace of its own when root.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME web_test_map
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/test_web_map.py
            ${CMAKE_CURRENT_BINARY_DIR}/web_map.png
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_test_map PROPERTIES TIMEOUT 180
    ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>" RUN_SERIAL TRUE)
  add_test(NAME web_test_hostile
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/test_web_hostile.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_test_hostile PROPERTIES TIMEOUT 120
    ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>")
endif()

# `shoal monitor` on a terminal: a tmux pane is its pseudo-terminal, capture-pane reads the screen.
find_program(SHOAL_TMUX tmux)
if(Python3_Interpreter_FOUND AND SHOAL_TMUX)
  add_test(NAME cli_test_monitor_tui
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_monitor_tui.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_test_monitor_tui PROPERTIES TIMEOUT 150
    ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>")
  # Ctrl-Z in the view: the terminal given back while stopped, taken again by fg (dash's job
  # control in a tmux pane).
  add_test(NAME cli_test_monitor_suspend
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_monitor_suspend.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_test_monitor_suspend PROPERTIES TIMEOUT 90
    ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>")
else()
  message(STATUS "shoal: tmux or Python 3 not found: cli_test_monitor_tui not built")
endif()

# Interoperability with a DDS that is not Cyclone: Fast DDS, ROS 2's default middleware
# (libfastrtps-dev, fastddsgen; scripts/deps.sh installs both). The test's types are generated by
# fastddsgen at build time from tests/ros2/idl/; without Fast DDS the test is not built.
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(SHOAL_FASTDDSGEN fastddsgen)
if(fastcdr_FOUND AND fastrtps_FOUND AND SHOAL_FASTDDSGEN)
  set(ros2_gen ${CMAKE_CURRENT_BINARY_DIR}/ros2_gen)
  set(ros2_idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2/idl/ros2_interop.idl)
  set(ros2_gen_files ${ros2_gen}/ros2_interop.cxx ${ros2_gen}/ros2_interop.h
    ${ros2_gen}/ros2_interopPubSubTypes.cxx ${ros2_gen}/ros2_interopPubSubTypes.h)
  add_custom_command(OUTPUT ${ros2_gen_files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ros2_gen}
    COMMAND ${SHOAL_FASTDDSGEN} -replace -d ${ros2_gen} ${ros2_idl}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DEPENDS ${ros2_idl} VERBATIM)
  add_executable(ros2_test_fastdds ${CMAKE_CURRENT_SOURCE_DIR}/ros2/test_fastdds.cpp
    ${ros2_gen}/ros2_interop.cxx ${ros2_gen}/ros2_interopPubSubTypes.cxx)
  target_include_directories(ros2_test_fastdds PRIVATE ${ros2_gen})
  target_link_libraries(ros2_test_fastdds PRIVATE fastrtps fastcdr)
  add_dependencies(ros2_test_fastdds shoal_cli)
  add_test(NAME ros2_test_fastdds COMMAND ros2_test_fastdds WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Debian's libfastrtps 2.9 frees its statistics reader with a sized delete of the wrong size
  # (allocated in StatisticsReaderImpl, freed in ~RTPSReader, both inside the library, when the
  # participant is torn down): under SHOAL_SANITIZE only that one ASan check is off, for this test.
  set(ros2_env "SHOAL_CLI=$<TARGET_FILE:shoal_cli>")
  if(SHOAL_SANITIZE)
    list(APPEND ros2_env "ASAN_OPTIONS=new_delete_type_mismatch=0")
  endif()
  set_tests_properties(ros2_test_fastdds PROPERTIES ENVIRONMENT "${ros2_env}" TIMEOUT 120)
else()
  message(STATUS "shoal: Fast DDS (libfastrtps-dev, fastddsgen) not found: ros2_test_fastdds not built")
endif()

# scenarios/ has no circle of files (scripts/scn_layers.sh), checked on a fixture with one too.
add_test(NAME scenarios_test_layers COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/test_layers.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The longest tests start first (ctest -j runs higher COST first; a fresh clone has no timing
# history to schedule by), so two cores are not left waiting on one long test at the end.
foreach(t scenarios_test_checkpoint_corrupt fleet_test_nav_aiding scenarios_test_dds_route
          web_test_map scenarios_test_dds_answer fleet_test_fleet_nav scenarios_test_resume_library
          scenarios_test_nav scenarios_test_shard_batch)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST 100)
  endif()
endforeach()
