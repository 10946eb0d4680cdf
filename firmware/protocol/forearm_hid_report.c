/* Byte layout of docs/hid_protocol.md; little-endian, offsets from the report id. */
#include "forearm_hid_report.h"

#include <string.h>

#ifdef __AVR__
#include <avr/pgmspace.h>
#define FA_IN_FLASH PROGMEM
#else
#define FA_IN_FLASH
#endif

/* HID 1.11, 6.2.2: short items, tag/type/size byte then data. */
const uint8_t fa_report_descriptor[FA_REPORT_DESCRIPTOR_SIZE] FA_IN_FLASH = {
    0x06, 0x00,
    0xFF,       /* Usage Page (Vendor Defined 0xFF00) */
    0x09, 0x01, /* Usage (0x01) */
    0xA1, 0x01, /* Collection (Application) */
    0x15, 0x00, /*   Logical Minimum (0) */
    0x26, 0xFF,
    0x00,                       /*   Logical Maximum (255) */
    0x75, 0x08,                 /*   Report Size (8 bits) */
    0x85, FA_INPUT_REPORT_ID,   /*   Report ID (1) */
    0x95, 0x3F,                 /*   Report Count (63) */
    0x09, 0x02,                 /*   Usage (0x02) */
    0x81, 0x02,                 /*   Input (Data, Variable, Absolute) */
    0x85, FA_FEATURE_REPORT_ID, /*   Report ID (2) */
    0x95, 0x3F,                 /*   Report Count (63) */
    0x09, 0x03,                 /*   Usage (0x03) */
    0xB1, 0x02,                 /*   Feature (Data, Variable, Absolute) */
    0xC0                        /* End Collection */
};

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t* p, uint32_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
  p[2] = (uint8_t)(v >> 16);
  p[3] = (uint8_t)(v >> 24);
}

void fa_encode_sample(uint8_t out[FA_SAMPLE_SIZE], const fa_sample* s) {
  uint8_t* p = out;
  uint8_t i;
  put_u16(p + 0, s->counter);
  put_u32(p + 2, s->timestamp_us);
  for (i = 0; i < 3; ++i) {
    put_u16(p + 6 + 2 * i, (uint16_t)s->gyro[i]);
    put_u16(p + 12 + 2 * i, (uint16_t)s->accel[i]);
    put_u16(p + 18 + 2 * i, (uint16_t)s->mag[i]);
  }
  p[24] = (uint8_t)s->temperature;
  p[25] = s->flags;
  put_u16(p + 26, s->emg[0]);
  put_u16(p + 28, s->emg[1]);
}

void fa_encode_input_report(uint8_t out[FA_REPORT_SIZE], const fa_sample* samples, uint8_t n,
                            uint8_t report_flags) {
  uint8_t i;
  memset(out, 0, FA_REPORT_SIZE);
  out[0] = FA_INPUT_REPORT_ID;
  out[1] = FA_PROTOCOL_VERSION;
  out[2] = n;
  out[3] = report_flags;
  for (i = 0; i < n && i < FA_MAX_SAMPLES_PER_REPORT; ++i) {
    fa_encode_sample(out + FA_SAMPLE_OFFSET + (uint16_t)i * FA_SAMPLE_SIZE, &samples[i]);
  }
}

void fa_encode_feature_report(uint8_t out[FA_REPORT_SIZE], const fa_config* c) {
  uint8_t i;
  memset(out, 0, FA_REPORT_SIZE);
  out[0] = FA_FEATURE_REPORT_ID;
  out[1] = FA_PROTOCOL_VERSION;
  put_u16(out + 2, c->gyro_range_dps);
  out[4] = c->accel_range_g;
  out[5] = c->gyro_bits;
  out[6] = c->accel_bits;
  out[7] = c->samples_per_report;
  put_u16(out + 8, c->odr_hz);
  out[10] = c->firmware_major;
  out[11] = c->firmware_minor;
  put_u32(out + 12, c->emg_lsb_nv);
  out[16] = c->emg_channels;
  /* The last byte of the field stays 0, so the host always finds the terminating NUL. */
  for (i = 0; i < FA_SERIAL_SIZE - 1 && c->serial[i] != '\0'; ++i)
    out[20 + i] = (uint8_t)c->serial[i];
}
