# libFuzzer targets, one per loader (tests/fuzz/fuzz_*.c), built only in the SHOAL_FUZZ
# configuration (CC=clang): scripts/fuzz.sh builds it in build/fuzz and runs each target for a
# bounded time on its seed corpus.
file(GLOB fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${fuzzers})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${SHOAL_C_FLAGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE shoal)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
