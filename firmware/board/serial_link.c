#include "serial_link.h"

void fa_serial_link_init(fa_serial_link* link) {
  fa_request_reader_init(&link->requests);
  link->info_asked = 0;
  link->length = 0;
  link->sent = 0;
}

void fa_serial_link_receive(fa_serial_link* link, uint8_t byte) {
  if (fa_request_reader_feed(&link->requests, byte)) link->info_asked = 1;
}

uint8_t fa_serial_link_next(fa_serial_link* link, fa_board* board, const uint8_t** bytes) {
  if (link->sent == link->length) {
    fa_sample s;
    uint8_t flags;
    link->sent = 0;
    link->length = 0;
    if (link->info_asked) {
      link->length = fa_encode_info_frame(link->frame, &board->config);
      link->info_asked = 0;
    } else if (fa_board_take_sample(board, &s, &flags)) {
      link->length = fa_encode_sample_frame(link->frame, &s, flags);
    }
  }
  *bytes = link->frame + link->sent;
  return (uint8_t)(link->length - link->sent);
}

void fa_serial_link_wrote(fa_serial_link* link, uint8_t n) {
  const uint8_t left = (uint8_t)(link->length - link->sent);
  link->sent = (uint8_t)(link->sent + (n < left ? n : left));
}
