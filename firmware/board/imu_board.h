/* What the forearm IMU board does, without the board: it samples the IMU (and the EMG inputs)
 * on its own clock at the output data rate, numbers the samples, queues them, and packs them
 * into input reports, one or two at a time, when USB can take one. A sample the queue has no
 * room for pushes out the oldest, and the next report says so (FIFO-overflow flag; the counter
 * says how many). The flag means "samples were lost on the board since the last report", so a
 * sampling slot missed by a stalled loop or a failed I2C read sets it too. Plain C99: the AVR main (firmware/avr/) is thin wiring of USB, I2C, the ADC
 * and micros() around this, and test/firmware/test_firmware_board.cpp runs it on the host against the
 * BMX055 register model and the host's own parser. */
#ifndef FOREARM_IMU_BOARD_H
#define FOREARM_IMU_BOARD_H

#include "../driver/bmx055.h"
#include "../protocol/forearm_hid_report.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 16 samples: 16 ms at 1 kHz, on top of the two reports the USB endpoint holds itself. */
#define FA_QUEUE_LENGTH 16u
/* This many failed reads in a row take the IMU for lost (a loose wire): imu_ok drops to 0 and
 * the main loop calls fa_board_init again until the sensor answers. */
#define FA_MAX_READ_ERRORS 100u

typedef struct {
  bmx_dev imu;
  uint8_t imu_ok;
  fa_config config;
  /* EMG envelope input `channel` (0 or 1), in ADC counts; may be null without EMG. */
  uint16_t (*read_emg)(void* ctx, uint8_t channel);
  void* emg_ctx;

  uint32_t period_us;
  uint32_t next_due_us;
  uint16_t counter; /* of the next sample */
  fa_sample queue[FA_QUEUE_LENGTH];
  uint8_t head; /* oldest queued sample */
  uint8_t count;
  uint8_t overflowed; /* since the last report */
  uint32_t samples_lost;
  uint32_t read_errors;
  uint8_t errors_in_a_row;
} fa_board;

/* The EMG LSB of feature report 0x02: nV per count of a `bits`-bit ADC (bits <= 12) over
 * `vref_mv`, rounded. */
uint32_t fa_adc_lsb_nv(uint32_t vref_mv, uint8_t bits);

/* Sets up the IMU with the configuration's rate and ranges. Answers the driver's status; the
 * board can serve its feature report either way. `board` starts zeroed; called again after the
 * IMU was lost, it moves the counter on by the sample slots of the outage, so counter and clock
 * keep stepping together and the host counts the missing samples. */
bmx_status fa_board_init(fa_board* board, const bmx_i2c* bus, const fa_config* config,
                         uint32_t now_us);

/* Called as often as the main loop runs: takes the next sample once its time has come. A
 * loop that stalled for whole periods skips their counter values (the host sees the gap). */
void fa_board_poll(fa_board* board, uint32_t now_us);

/* Fills `out` with an input report of the oldest one or two queued samples; answers 0 (and
 * leaves `out` alone) when nothing is queued. Call it only when USB can take the report. */
uint8_t fa_board_take_report(fa_board* board, uint8_t out[FA_REPORT_SIZE]);

/* The oldest queued sample into `out` and the report flags it goes with (FA_FIFO_OVERFLOW when
 * samples were lost since the last one taken), for a link that sends one sample at a time (the
 * serial protocol's sample frame); answers 0 when nothing is queued. */
uint8_t fa_board_take_sample(fa_board* board, fa_sample* out, uint8_t* report_flags);

#ifdef __cplusplus
}
#endif

#endif
