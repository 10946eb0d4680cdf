/* The forearm IMU board's HID reports (docs/hid_protocol.md, protocol version 1), encoded into
 * the exact bytes the host reads. Plain C99 with no Arduino or I/O, so the firmware sends what
 * the host tests encode: the host's parser (src/acquisition/hid_report.*) stays the reference
 * and test/firmware/test_firmware_report.cpp checks this encoder against it field by field. */
#ifndef FOREARM_HID_REPORT_H
#define FOREARM_HID_REPORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FA_VENDOR_ID 0x1209u
#define FA_PRODUCT_ID 0xA055u
#define FA_PROTOCOL_VERSION 1u
#define FA_INPUT_REPORT_ID 0x01u
#define FA_FEATURE_REPORT_ID 0x02u
#define FA_REPORT_SIZE 64u /* both reports, report id included */
#define FA_SAMPLE_SIZE 30u
#define FA_SAMPLE_OFFSET 4u
#define FA_MAX_SAMPLES_PER_REPORT 2u
#define FA_SERIAL_SIZE 32u /* NUL-padded: at most 31 characters */

/* Sample flags (byte 25 of a sample). */
#define FA_GYRO_SATURATED (1u << 0)
#define FA_ACCEL_SATURATED (1u << 1)
#define FA_MAG_VALID (1u << 2)
#define FA_TEMPERATURE_VALID (1u << 3)
#define FA_EMG0_VALID (1u << 4)
#define FA_EMG1_VALID (1u << 5)
/* Report flags (byte 3 of an input report). */
#define FA_FIFO_OVERFLOW (1u << 0)

typedef struct {
  uint16_t counter;
  uint32_t timestamp_us;
  int16_t gyro[3];
  int16_t accel[3]; /* right-aligned, sign-extended */
  int16_t mag[3];   /* 1/16 uT */
  int8_t temperature;
  uint8_t flags;
  uint16_t emg[2];
} fa_sample;

typedef struct {
  uint16_t gyro_range_dps;
  uint8_t accel_range_g;
  uint8_t gyro_bits;
  uint8_t accel_bits;
  uint8_t samples_per_report;
  uint16_t odr_hz;
  uint8_t firmware_major;
  uint8_t firmware_minor;
  uint32_t emg_lsb_nv;
  uint8_t emg_channels;
  char serial[FA_SERIAL_SIZE]; /* NUL-terminated; bytes after the NUL are sent as 0 */
} fa_config;

/* The HID report descriptor: vendor usage page 0xFF00, usage 0x01, one application collection
 * with input report 0x01 and feature report 0x02 of 63 bytes each (64 with the id). In flash
 * (PROGMEM) on AVR, so read it there with pgm_read_byte. */
#define FA_REPORT_DESCRIPTOR_SIZE 31u
extern const uint8_t fa_report_descriptor[FA_REPORT_DESCRIPTOR_SIZE];

/* Input report 0x01 with n samples (1 or 2; the slot of an absent second sample is all zero). */
void fa_encode_input_report(uint8_t out[FA_REPORT_SIZE], const fa_sample* samples, uint8_t n,
                            uint8_t report_flags);
/* One sample's 30 bytes, as in an input report (and in a serial sample frame). */
void fa_encode_sample(uint8_t out[FA_SAMPLE_SIZE], const fa_sample* sample);
/* Feature report 0x02. */
void fa_encode_feature_report(uint8_t out[FA_REPORT_SIZE], const fa_config* config);

#ifdef __cplusplus
}
#endif

#endif
