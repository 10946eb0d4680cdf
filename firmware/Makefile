# Reference firmware of the forearm IMU board (ATmega32u4, Arduino Leonardo / 5 V Pro Micro),
# built with Debian's gcc-avr, avr-libc and arduino-core-avr only. arduino-mk is not used: the
# packaged core's WString.cpp does not compile with avr-gcc 5.4, so the core sources this
# firmware needs are compiled directly.
#   make -C firmware [OUT=dir] [FA_LINK=hid] [FA_ODR_HZ=1000 FA_GYRO_RANGE_DPS=2000 FA_ACCEL_RANGE_G=4 FA_EMG_CHANNELS=0]
# writes $(OUT)/forearm-imu-32u4.hex and fails when flash or RAM exceed the limits below.
# FA_LINK=serial builds $(OUT)/forearm-imu-32u4-serial.hex instead: the same board speaking
# docs/serial_protocol.md over the core's USB CDC serial port, in place of the vendor HID interface.

OUT ?= ../build/firmware
ARDUINO ?= /usr/share/arduino/hardware/arduino/avr
CORE := $(ARDUINO)/cores/arduino
WIRE := $(ARDUINO)/libraries/Wire/src

FA_ODR_HZ ?= 1000
FA_GYRO_RANGE_DPS ?= 2000
FA_ACCEL_RANGE_G ?= 4
FA_EMG_CHANNELS ?= 0
FA_LINK ?= hid

ifeq ($(FA_LINK),hid)
NAME := forearm-imu-32u4
LINK_FLAGS := -DCDC_DISABLED
LINK_CORE_CXX :=
LINK_C :=
LINK_CXX := avr/vendor_hid.cpp
else ifeq ($(FA_LINK),serial)
NAME := forearm-imu-32u4-serial
LINK_FLAGS := -DFA_LINK_SERIAL=1
LINK_CORE_CXX := CDC.cpp
LINK_C := protocol/forearm_serial_frame.c board/serial_link.c
LINK_CXX := avr/cdc_link.cpp
else
$(error FA_LINK must be hid or serial, not '$(FA_LINK)')
endif

# 32 KB flash less the 4 KB Caterina bootloader; of 2.5 KB RAM, .data + .bss may use 2048 bytes
# so that at least 512 bytes stay for the stack. The deepest path, a USB control request
# (GET_DESCRIPTOR in the USB interrupt) arriving while the sampling loop waits in a TWI read,
# adds up to about 300 bytes by avr-gcc -fstack-usage's frame sizes (poll 71, bmx_read 30,
# twi_readFrom 18, USB_COM_vect 53, getInterface 29, and the calls between).
FLASH_LIMIT ?= 28672
RAM_LIMIT ?= 2048

CC := avr-gcc
CXX := avr-g++
MCU_FLAGS := -mmcu=atmega32u4 -DF_CPU=16000000L -DARDUINO=10813 -DARDUINO_AVR_LEONARDO -DARDUINO_ARCH_AVR \
  -DUSB_VID=0x1209 -DUSB_PID=0xA055 '-DUSB_PRODUCT="forearm IMU"' '-DUSB_MANUFACTURER="forearm lab"' $(LINK_FLAGS)
CONFIG_FLAGS := -DFA_ODR_HZ=$(FA_ODR_HZ) -DFA_GYRO_RANGE_DPS=$(FA_GYRO_RANGE_DPS) \
  -DFA_ACCEL_RANGE_G=$(FA_ACCEL_RANGE_G) -DFA_EMG_CHANNELS=$(FA_EMG_CHANNELS)
INCLUDES := -I$(CORE) -I$(ARDUINO)/variants/leonardo -I$(WIRE)
COMMON := $(MCU_FLAGS) $(CONFIG_FLAGS) $(INCLUDES) -Os -ffunction-sections -fdata-sections -Wall -flto
CFLAGS := $(COMMON) -std=gnu99
CXXFLAGS := $(COMMON) -std=gnu++11 -fno-exceptions -fno-threadsafe-statics
LDFLAGS := -mmcu=atmega32u4 -Os -flto -Wl,--gc-sections

CORE_C := wiring.c wiring_digital.c wiring_analog.c hooks.c
CORE_CXX := main.cpp abi.cpp new.cpp USBCore.cpp PluggableUSB.cpp $(LINK_CORE_CXX)
OWN_C := protocol/forearm_hid_report.c driver/bmx055.c board/imu_board.c $(LINK_C)
OWN_CXX := avr/forearm_imu.cpp $(LINK_CXX)

# Each link has objects of its own (the core is compiled with or without CDC), so the two
# variants can be built one after the other into the same OUT.
OBJDIR := $(OUT)/obj-$(FA_LINK)
OBJ := $(addprefix $(OBJDIR)/core/,$(CORE_C:.c=.o) $(CORE_CXX:.cpp=.o)) $(OBJDIR)/core/twi.o \
  $(addprefix $(OBJDIR)/,$(OWN_C:.c=.o) $(OWN_CXX:.cpp=.o))
ELF := $(OUT)/$(NAME).elf
HEX := $(OUT)/$(NAME).hex
# Objects depend on the configuration through this stamp, so a changed option rebuilds them.
STAMP := $(OBJDIR)/config-$(FA_ODR_HZ)-$(FA_GYRO_RANGE_DPS)-$(FA_ACCEL_RANGE_G)-$(FA_EMG_CHANNELS).stamp

.PHONY: all size clean
all: size

$(STAMP):
	@mkdir -p $(OBJDIR)
	@rm -f $(OBJDIR)/config-*.stamp
	@touch $@

$(OBJDIR)/core/%.o: $(CORE)/%.c $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@
$(OBJDIR)/core/%.o: $(CORE)/%.cpp $(STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -c $< -o $@
$(OBJDIR)/core/twi.o: $(WIRE)/utility/twi.c $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@
$(OBJDIR)/%.o: %.c $(wildcard */*.h) $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Wextra -c $< -o $@
$(OBJDIR)/%.o: %.cpp $(wildcard */*.h) $(STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -Wextra -c $< -o $@

$(ELF): $(OBJ)
	$(CC) $(LDFLAGS) $^ -o $@

$(HEX): $(ELF)
	avr-objcopy -O ihex -R .eeprom $< $@

# Prints the figures and fails the build when a limit is exceeded.
size: $(HEX)
	@set -e; \
	text=$$(avr-size -A $(ELF) | awk '$$1==".text"{print $$2}'); \
	data=$$(avr-size -A $(ELF) | awk '$$1==".data"{print $$2}'); \
	bss=$$(avr-size -A $(ELF) | awk '$$1==".bss"{print $$2}'); \
	flash=$$((text + data)); ram=$$((data + bss)); \
	echo "$(NAME): flash $$flash of $(FLASH_LIMIT) bytes, RAM $$ram of $(RAM_LIMIT) bytes (.data $$data + .bss $$bss; 2560 on the chip)"; \
	echo "  $(abspath $(HEX))"; \
	if [ $$flash -gt $(FLASH_LIMIT) ]; then echo "$(NAME): flash $$flash bytes exceeds $(FLASH_LIMIT) (32 KB less the 4 KB bootloader)" >&2; rm -f $(HEX); exit 1; fi; \
	if [ $$ram -gt $(RAM_LIMIT) ]; then echo "forearm-imu-32u4: RAM $$ram bytes exceeds $(RAM_LIMIT) (2560 less the stack's margin)" >&2; rm -f $(HEX); exit 1; fi

clean:
	rm -rf $(OUT)
