/* Frames of docs/serial_protocol.md: 0x00, COBS(payload, CRC high, CRC low), 0x00. */
#include "forearm_serial_frame.h"

#include <string.h>

uint16_t fa_crc16_ccitt_false(const uint8_t* data, uint16_t size) {
  uint16_t crc = 0xFFFFu;
  uint16_t i;
  uint8_t b;
  for (i = 0; i < size; ++i) {
    crc ^= (uint16_t)((uint16_t)data[i] << 8);
    for (b = 0; b < 8; ++b)
      crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
  }
  return crc;
}

/* Payloads here are at most 66 bytes with the CRC, so one COBS block (up to 254) holds them. */
static uint8_t encode_frame(uint8_t* out, uint8_t* body, uint8_t n) {
  const uint16_t crc = fa_crc16_ccitt_false(body, n);
  uint8_t code_at = 1, code = 1, len = 2, i;
  body[n] = (uint8_t)(crc >> 8);
  body[n + 1] = (uint8_t)crc;
  out[0] = 0;
  for (i = 0; i < n + 2; ++i) {
    if (body[i] == 0) {
      out[code_at] = code;
      code_at = len++;
      code = 1;
    } else {
      out[len++] = body[i];
      ++code;
    }
  }
  out[code_at] = code;
  out[len++] = 0;
  return len;
}

uint8_t fa_encode_sample_frame(uint8_t* out, const fa_sample* sample, uint8_t report_flags) {
  uint8_t body[FA_SERIAL_SAMPLE_PAYLOAD + 2];
  body[0] = FA_SERIAL_SAMPLE_FRAME;
  body[1] = FA_PROTOCOL_VERSION;
  body[2] = report_flags;
  fa_encode_sample(body + 3, sample);
  return encode_frame(out, body, FA_SERIAL_SAMPLE_PAYLOAD);
}

uint8_t fa_encode_info_frame(uint8_t* out, const fa_config* config) {
  uint8_t body[FA_REPORT_SIZE + 2];
  fa_encode_feature_report(body, config);
  return encode_frame(out, body, FA_REPORT_SIZE);
}

void fa_request_reader_init(fa_request_reader* r) { r->n = 0; }

uint8_t fa_request_reader_feed(fa_request_reader* r, uint8_t byte) {
  /* COBS is one-to-one, so the request (payload 03 01, CRC 0x587D) has one encoding. */
  static const uint8_t kRequest[5] = {0x05, FA_SERIAL_INFO_REQUEST, FA_PROTOCOL_VERSION, 0x58,
                                      0x7D};
  uint8_t match;
  if (byte != 0) {
    if (r->n < sizeof r->chunk) r->chunk[r->n] = byte;
    if (r->n < 255) ++r->n;
    return 0;
  }
  match = r->n == sizeof kRequest && memcmp(r->chunk, kRequest, sizeof kRequest) == 0;
  r->n = 0;
  return match;
}
