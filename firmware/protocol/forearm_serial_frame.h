/* The serial link's frames (docs/serial_protocol.md) for a board's firmware: sample and
 * device-info frames encoded into the exact bytes the host decodes (COBS, CRC-16/CCITT-FALSE,
 * a 0x00 before and after), and a byte-at-a-time reader that spots the host's device-info
 * request. Plain C99 with no I/O, for any microcontroller with a UART or USB CDC; the host's
 * decoder (src/acquisition/serial_frame.*) stays the reference and
 * test/firmware/test_firmware_serial_frame.cpp checks this code against it. */
#ifndef FOREARM_SERIAL_FRAME_H
#define FOREARM_SERIAL_FRAME_H

#include "forearm_hid_report.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FA_SERIAL_SAMPLE_FRAME 0x01u
#define FA_SERIAL_INFO_FRAME FA_FEATURE_REPORT_ID
#define FA_SERIAL_INFO_REQUEST 0x03u
#define FA_SERIAL_SAMPLE_PAYLOAD (3u + FA_SAMPLE_SIZE)
/* The longest frame on the wire: device info, 64 + 2 CRC + 1 COBS + 2 delimiters. */
#define FA_SERIAL_MAX_FRAME 69u

uint16_t fa_crc16_ccitt_false(const uint8_t* data, uint16_t size);

/* The frame on the wire into `out` (FA_SERIAL_MAX_FRAME bytes will do); returns its length. */
uint8_t fa_encode_sample_frame(uint8_t* out, const fa_sample* sample, uint8_t report_flags);
uint8_t fa_encode_info_frame(uint8_t* out, const fa_config* config);

/* Feed every received byte; fa_request_reader_feed returns 1 when a device-info request has just
 * ended, then answer with the info frame. Anything else between delimiters is ignored. */
typedef struct {
  uint8_t chunk[6];
  uint8_t n; /* bytes since the last delimiter, counted up to 255 */
} fa_request_reader;
void fa_request_reader_init(fa_request_reader* reader);
uint8_t fa_request_reader_feed(fa_request_reader* reader, uint8_t byte);

#ifdef __cplusplus
}
#endif

#endif
