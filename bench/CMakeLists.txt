# Benchmarks print tables; they are built by default and never run as tests.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.c)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SHOAL_C_FLAGS})
  target_link_libraries(${name} PRIVATE shoal)
endforeach()
