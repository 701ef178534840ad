# One executable per test file, tests/<part>/test_*.c, each registered with ctest as <part>_<name>.
# Tests run from the source tree root so data paths (modules/, vehicle/, scenarios/) resolve.
foreach(part modules vehicle control fleet world dds scenarios)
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
    set_tests_properties(${exe} PROPERTIES ENVIRONMENT "SHOAL_CLI=$<TARGET_FILE:shoal_cli>" TIMEOUT 300)
  endforeach()
endforeach()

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
endif()
