// The forearm IMU board's firmware for an ATmega32u4 with native USB (Arduino Leonardo, 5 V
// SparkFun Pro Micro): wiring of the board logic (../board/imu_board.c) to the link to the host,
// the TWI (I2C at 400 kHz), the ADC (sEMG envelopes on A0, A1) and micros(). The link is the
// build's choice (FA_LINK): the vendor HID interface (vendor_hid.*, docs/hid_protocol.md) or
// frames of docs/serial_protocol.md over USB CDC (cdc_link.*, ../board/serial_link.c); sampling,
// counter, clock and flags are the same in both. The Arduino core's main() calls setup() once
// and loop() forever.

#include <Arduino.h>
#include <avr/boot.h>

#include "../board/imu_board.h"
#include "board_config.h"
#if FA_LINK_SERIAL
#include "../board/serial_link.h"
#include "cdc_link.h"
#else
#include "vendor_hid.h"
#endif

extern "C" {
#include "utility/twi.h"
}

namespace {

// twi.c moves at most TWI_BUFFER_LENGTH (32) bytes per transfer; the driver reads at most 7.
int i2c_read(void*, uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len) {
  if (twi_writeTo(addr, &reg, 1, 1, 0) != 0) return 1;  // register pointer, repeated start
  return twi_readFrom(addr, data, len, 1) == len ? 0 : 1;
}

int i2c_write(void*, uint8_t addr, uint8_t reg, uint8_t value) {
  uint8_t buf[2] = {reg, value};
  return twi_writeTo(addr, buf, 2, 1, 1) == 0 ? 0 : 1;
}

void wait_ms(void*, uint16_t ms) { delay(ms); }

uint16_t read_emg(void*, uint8_t channel) { return uint16_t(analogRead(channel == 0 ? A0 : A1)); }

// "FA055-" and 8 hex digits of a hash of the chip's serial number bytes (signature row 0x0E to
// 0x17 on the ATmega32u4), so two boards never share a serial and one board keeps it forever.
char g_serial[16];

void make_serial() {
  uint32_t h = 2166136261ul;  // FNV-1a
  for (uint8_t a = 0x0E; a <= 0x17; ++a) {
    h ^= boot_signature_byte_get(a);
    h *= 16777619ul;
  }
  static const char hex[] = "0123456789ABCDEF";
  memcpy(g_serial, "FA055-", 6);
  for (uint8_t i = 0; i < 8; ++i) g_serial[6 + i] = hex[(h >> (28 - 4 * i)) & 0xF];
  g_serial[14] = '\0';
}

const bmx_i2c kBus = {nullptr, i2c_read, i2c_write, wait_ms};
fa_config g_config;
fa_board g_board;
#if !FA_LINK_SERIAL
uint8_t g_feature[FA_REPORT_SIZE];
uint8_t g_report[FA_REPORT_SIZE];
#endif
uint32_t g_last_init_ms = 0;

void make_config() {
  g_config.gyro_range_dps = FA_GYRO_RANGE_DPS;
  g_config.accel_range_g = FA_ACCEL_RANGE_G;
  g_config.gyro_bits = 16;
  g_config.accel_bits = 12;
  g_config.samples_per_report = FA_LINK_SERIAL ? 1 : 2;  // a serial frame carries one sample
  g_config.odr_hz = FA_ODR_HZ;
  g_config.firmware_major = FA_FIRMWARE_MAJOR;
  g_config.firmware_minor = FA_FIRMWARE_MINOR;
  g_config.emg_channels = FA_EMG_CHANNELS;
  g_config.emg_lsb_nv =
      FA_EMG_CHANNELS ? fa_adc_lsb_nv(FA_ADC_VREF_MV, 10) : 0;  // the 32u4's 10-bit ADC
  strncpy(g_config.serial, g_serial, sizeof g_config.serial - 1);
#if !FA_LINK_SERIAL
  fa_encode_feature_report(g_feature, &g_config);
#endif
}

// Serial number and feature report are made before main(), so both are ready before
// USBDevice.attach() lets the host ask for them; the USB module is plugged in before it too.
struct Boot {
  Boot() {
    make_serial();
    make_config();
  }
} g_boot;
#if FA_LINK_SERIAL
CdcLink g_usb(g_serial);
fa_serial_link g_link;

// Requests answered, then as many whole frames as the endpoint takes now; the rest of a frame
// waits in g_link for the next loop.
void serve_link() {
  for (int c; (c = g_usb.read()) >= 0;) fa_serial_link_receive(&g_link, uint8_t(c));
  const uint8_t* bytes;
  uint8_t n;
  while ((n = fa_serial_link_next(&g_link, &g_board, &bytes)) != 0) {
    const uint8_t written = g_usb.write_some(bytes, n);
    fa_serial_link_wrote(&g_link, written);
    if (written < n) break;
  }
}
#else
VendorHid g_usb(g_feature, g_serial);

// A report is made only when the endpoint has a free bank, so samples wait in the queue (and
// two go into one report) while the host is late.
void serve_link() {
  if (g_usb.can_send() && fa_board_take_report(&g_board, g_report)) g_usb.send(g_report);
}
#endif

void start_imu() {
  g_board.read_emg = FA_EMG_CHANNELS ? read_emg : nullptr;
  const bmx_status st = fa_board_init(&g_board, &kBus, &g_config, micros());
  g_last_init_ms = millis();
  digitalWrite(LED_BUILTIN, st == BMX_OK ? HIGH : LOW);
}

}  // namespace

void setup() {
  pinMode(LED_BUILTIN, OUTPUT);
  twi_init();
  twi_setFrequency(400000ul);
  // A sensor that holds SDA low must not hang the board: give up a transfer after 2 ms.
  twi_setTimeoutInMicros(2000ul, true);
#if FA_LINK_SERIAL
  fa_serial_link_init(&g_link);
#endif
  start_imu();
}

void loop() {
  // Without an IMU the board still enumerates and serves its feature report (HID) or device-info
  // frame (serial); it looks for the sensor again every second (the LED lights once it is found).
  if (g_board.imu_ok) {
    fa_board_poll(&g_board, micros());
  } else if (millis() - g_last_init_ms >= 1000) {
    start_imu();
  }
  serve_link();
}
