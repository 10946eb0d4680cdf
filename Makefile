# forearm: the two commands a user needs are `make demo` and `make test`.
# Both install missing Debian packages first (scripts/setup.sh, a no-op when all are present).

BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
DEMO_DIR ?= sessions

.PHONY: all setup configure build test demo bench firmware format clean

all: build

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 300

demo: build
	@bash scripts/demo.sh $(BUILD) $(DEMO_DIR)

bench: setup
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) -DFOREARM_BENCH=ON > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)
	@cmake --build $(BUILD) -j $(JOBS)
	@bash bench/run.sh $(BUILD)

# The IMU board's firmware (firmware/, avr-gcc; not part of the CMake build):
# $(BUILD)/firmware/forearm-imu-32u4.hex, with its flash and RAM figures
# (FA_LINK=serial: forearm-imu-32u4-serial.hex, the serial protocol over USB CDC).
firmware: setup
	@$(MAKE) --no-print-directory -C firmware OUT=$(abspath $(BUILD))/firmware

# The code style (.clang-format), applied to every C and C++ file; ctest 'format' checks it.
format: setup
	@git ls-files '*.c' '*.h' '*.cpp' '*.hpp' | grep -v '^test/\(layering\|format\)/' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
