/* The board's serial link (docs/serial_protocol.md), without the port: it hands out the bytes to
 * write next, one whole frame after another (the rest of a frame the port took only part of, then
 * a device-info frame if the host asked for one, then the oldest queued sample as a sample
 * frame), and watches the received bytes for the host's device-info request. Frames never
 * interleave, so a port that takes a few bytes at a time (USB CDC, a UART's buffer) sends valid
 * frames. Plain C99: the AVR build's serial variant (firmware/avr/cdc_link.*) wires it to USB
 * CDC, and test/firmware/test_firmware_serial_frame.cpp runs it against the host's decoder. */
#ifndef FOREARM_SERIAL_LINK_H
#define FOREARM_SERIAL_LINK_H

#include "../protocol/forearm_serial_frame.h"
#include "imu_board.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  fa_request_reader requests;
  uint8_t info_asked;
  uint8_t frame[FA_SERIAL_MAX_FRAME];
  uint8_t length; /* of the frame in `frame` */
  uint8_t sent;   /* of its bytes written so far */
} fa_serial_link;

void fa_serial_link_init(fa_serial_link* link);

/* Every byte received from the host. */
void fa_serial_link_receive(fa_serial_link* link, uint8_t byte);

/* Points `*bytes` at what to write next and answers how many (0: nothing to send). The info
 * frame carries `board->config` (set by fa_board_init, also when the IMU is missing). */
uint8_t fa_serial_link_next(fa_serial_link* link, fa_board* board, const uint8_t** bytes);

/* The port took `n` of the bytes fa_serial_link_next offered. */
void fa_serial_link_wrote(fa_serial_link* link, uint8_t n);

#ifdef __cplusplus
}
#endif

#endif
