# Benchmarks print tables; they are built by default and never run as tests.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.c)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SHOAL_C_FLAGS})
  target_link_libraries(${name} PRIVATE shoal)
endforeach()
# control_bench compiles vehicle/control/thrust_lanes.h's and fl_lanes.h's bodies itself (baseline
# and AVX2) with the options under which their loops vectorise, as fleet/fleet_step.c, thrust.c and
# fl.c compile them.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/control_bench.c PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
