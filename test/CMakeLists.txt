# One GoogleTest binary per test/<folder>/ (test_<folder>: the tests of one library, or of the
# processes), linked against all forearm libraries; each of its tests is registered with ctest and
# runs in a process of its own. Tests that start processes find the executables through
# FOREARM_BIN_DIR.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB test_folders LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
# The firmware's portable C (report encoder, BMX055 driver, board logic), compiled for the host
# so test_firmware_* run it against the host's parser and the register model. The AVR build is
# firmware/Makefile's, not CMake's.
file(GLOB firmware_host_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/firmware/protocol/*.c
     ${CMAKE_SOURCE_DIR}/firmware/driver/*.c ${CMAKE_SOURCE_DIR}/firmware/board/*.c)
add_library(forearm_firmware_host STATIC ${firmware_host_sources})
set_target_properties(forearm_firmware_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(forearm_firmware_host PRIVATE -pedantic)
target_include_directories(forearm_firmware_host PUBLIC ${CMAKE_SOURCE_DIR}/firmware)
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(forearm_test_support STATIC ${support_sources})
target_include_directories(forearm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src
                           ${CMAKE_SOURCE_DIR}/src/core)
target_link_libraries(forearm_test_support PUBLIC forearm_tools forearm_lab forearm_viz forearm_tracker forearm_task forearm_participant
                      forearm_acquisition forearm_lsl_out forearm_lsl forearm_bus forearm_calibration forearm_noise forearm_streams forearm_participant_model forearm_questionnaire forearm_tac forearm_simulation forearm_records
                      forearm_orientation forearm_common forearm_firmware_host
                      GTest::gtest Threads::Threads)
target_compile_definitions(forearm_test_support PUBLIC
  FOREARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin" FOREARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FOREARM_VENV_PYTHON="${FOREARM_PYTHON_VENV}")

# Headers that nearly every test includes, parsed once per test binary.
set(FOREARM_TEST_PCH <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <string>
    <vector> <map> <memory> <functional> <filesystem>)
foreach(folder ${test_folders})
  file(GLOB sources CONFIGURE_DEPENDS ${folder}/test_*.cpp)
  if(NOT IS_DIRECTORY ${folder} OR NOT sources)
    continue()
  endif()
  get_filename_component(folder_name ${folder} NAME)
  set(name test_${folder_name})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE forearm_test_support GTest::gtest_main)
  target_precompile_headers(${name} PRIVATE ${FOREARM_TEST_PCH})
  add_dependencies(${name} forearm-acquire forearm-track forearm-viz forearm-lab forearm-record forearm-allan
                   forearm-calibrate forearm-task forearm-participant forearm-lsl-out
                   forearm-lsl-device)
  # test/process/ starts real processes on a real bus: its tests run one at a time.
  if(folder_name STREQUAL "process")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)
  endif()
endforeach()

# The hidapi test double (test/hidapi_double/hidapi_double.c): a shared library that
# process/test_process_hid_double.cpp loads into the real forearm-acquire with LD_PRELOAD.
add_library(forearm_hidapi_double SHARED ${CMAKE_CURRENT_SOURCE_DIR}/hidapi_double/hidapi_double.c
            ${CMAKE_SOURCE_DIR}/firmware/protocol/forearm_hid_report.c)
set_target_properties(forearm_hidapi_double PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_include_directories(forearm_hidapi_double PRIVATE ${CMAKE_SOURCE_DIR}/firmware ${HIDAPI_INCLUDE_DIRS})
if(TARGET test_process)
  add_dependencies(test_process forearm_hidapi_double)
  target_compile_definitions(test_process PRIVATE
    FOREARM_HIDAPI_DOUBLE="$<TARGET_FILE:forearm_hidapi_double>")
endif()

# The library layering (cmake/check_layering.cmake): src/ against the graph CMakeLists.txt
# declares, and the checker itself against a fixture with known violations (test/layering/).
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/src
         -DLAYERS=${CMAKE_BINARY_DIR}/layers.txt -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering_finds_violations COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/layering/src
         -DLAYERS=${CMAKE_CURRENT_SOURCE_DIR}/layering/layers.txt -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
# All four planted violations, in order, and a failing exit (the final count); high.hpp is clean.
set_tests_properties(layering_finds_violations PROPERTIES
  PASS_REGULAR_EXPRESSION "src/core/misplaced/: holds the node library misplaced: node libraries live in src/misplaced/.*src/stray/: a folder that is no declared library.*src/core/low/other.hpp: includes #include \"high/high.hpp\", but low may use only: low.*src/core/low/other.hpp: includes #include <lcm/lcm-cpp.hpp>: bus, GL.*4 layering violation"
  FAIL_REGULAR_EXPRESSION "src/high/")

# docs/design.md's library graph as CMakeLists.txt declares it.
add_test(NAME docs_library_graph COMMAND ${CMAKE_COMMAND} -DLAYERS=${CMAKE_BINARY_DIR}/layers.txt
         -DDOC=${CMAKE_SOURCE_DIR}/docs/design.md -P ${CMAKE_SOURCE_DIR}/cmake/check_docs_graph.cmake)
# … and the check itself against a graph with one library's uses gone stale (test/layering/).
add_test(NAME docs_library_graph_finds_stale COMMAND ${CMAKE_COMMAND}
         -DLAYERS=${CMAKE_CURRENT_SOURCE_DIR}/layering/layers.txt
         -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/layering/stale_graph.md
         -P ${CMAKE_SOURCE_DIR}/cmake/check_docs_graph.cmake)
set_tests_properties(docs_library_graph_finds_stale PROPERTIES
  PASS_REGULAR_EXPRESSION "stale_graph.md: the library graph lacks 'high  low'.*1 line")

# The code style (.clang-format): every C/C++ file as clang-format writes it (make format fixes).
find_program(CLANG_FORMAT clang-format)
add_test(NAME format COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
         -P ${CMAKE_SOURCE_DIR}/cmake/check_format.cmake)
add_test(NAME format_finds_unformatted COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/format
         -DCLANG_FORMAT=${CLANG_FORMAT} -P ${CMAKE_SOURCE_DIR}/cmake/check_format.cmake)
set_tests_properties(format_finds_unformatted PROPERTIES
  PASS_REGULAR_EXPRESSION "1 of 1 files are not in the project's style.*src/unformatted.cpp")
