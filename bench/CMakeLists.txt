# Benchmarks, built with -DFOREARM_BENCH=ON (make bench). Not part of make test.
find_package(benchmark REQUIRED)

add_executable(bench_orientation_update bench_orientation_update.cpp)
target_link_libraries(bench_orientation_update PRIVATE forearm_orientation benchmark::benchmark)

add_executable(bench_latency bench_latency.cpp)
target_link_libraries(bench_latency PRIVATE forearm_lab forearm_bus CLI11::CLI11 Threads::Threads)
target_compile_definitions(bench_latency PRIVATE FOREARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# The LSL source: LSL sample -> IMU message latency and CPU at 1 kHz.
add_executable(bench_lsl_source bench_lsl_source.cpp)
target_link_libraries(bench_lsl_source PRIVATE forearm_lab forearm_bus CLI11::CLI11 Threads::Threads)
target_compile_definitions(bench_lsl_source PRIVATE FOREARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

set_target_properties(bench_orientation_update bench_latency bench_lsl_source PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(bench_allan bench_allan.cpp)
target_link_libraries(bench_allan PRIVATE forearm_noise CLI11::CLI11 Threads::Threads)
set_target_properties(bench_allan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(bench_calibration bench_calibration.cpp)
target_link_libraries(bench_calibration PRIVATE forearm_calibration forearm_acquisition CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(bench_calibration PRIVATE ${CMAKE_SOURCE_DIR}/test)
set_target_properties(bench_calibration PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# Orientation filters: throughput of each step, and the 5-s drift target.
add_executable(bench_filters bench_filters.cpp)
target_link_libraries(bench_filters PRIVATE forearm_orientation benchmark::benchmark)
target_include_directories(bench_filters PRIVATE ${CMAKE_SOURCE_DIR}/test)
add_executable(bench_drift bench_drift.cpp)
target_link_libraries(bench_drift PRIVATE forearm_acquisition forearm_orientation CLI11::CLI11)
target_include_directories(bench_drift PRIVATE ${CMAKE_SOURCE_DIR}/test)
set_target_properties(bench_filters bench_drift PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(bench_viz bench_viz.cpp)
target_link_libraries(bench_viz PRIVATE forearm_viz CLI11::CLI11)
set_target_properties(bench_viz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# forearm-lsl-out: SETPOINT on LCM -> LSL inlet (liblsl kept on the machine by the tests' config).
add_executable(bench_lsl_out bench_lsl_out.cpp ${CMAKE_SOURCE_DIR}/test/support/lsl_scope.cpp)
target_link_libraries(bench_lsl_out PRIVATE forearm_lab forearm_lsl_out CLI11::CLI11 Threads::Threads)
target_include_directories(bench_lsl_out PRIVATE ${CMAKE_SOURCE_DIR}/test)
target_compile_definitions(bench_lsl_out PRIVATE FOREARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           FOREARM_VENV_PYTHON="${FOREARM_PYTHON_VENV}")
set_target_properties(bench_lsl_out PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# Serial link: throughput through a pty into forearm-acquire.
add_executable(bench_serial bench_serial.cpp)
target_link_libraries(bench_serial PRIVATE forearm_acquisition forearm_lab CLI11::CLI11 Threads::Threads)
target_compile_definitions(bench_serial PRIVATE FOREARM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set_target_properties(bench_serial PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The gyro-only path's bias estimation: drift against the floor, bias error over time.
add_executable(bench_bias bench_bias.cpp)
target_link_libraries(bench_bias PRIVATE forearm_acquisition forearm_orientation CLI11::CLI11)
target_include_directories(bench_bias PRIVATE ${CMAKE_SOURCE_DIR}/test)
set_target_properties(bench_bias PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
