#include "imu_board.h"

#include <string.h>

uint32_t fa_adc_lsb_nv(uint32_t vref_mv, uint8_t bits) {
  const uint32_t counts = (uint32_t)1 << bits;
  /* vref_mv * 1e6 would overflow 32 bits above 4294 mV: whole counts and the remainder apart. */
  const uint32_t whole = vref_mv / counts, rest = vref_mv % counts;
  return whole * 1000000ul + (rest * 1000000ul + counts / 2) / counts;
}

bmx_status fa_board_init(fa_board* b, const bmx_i2c* bus, const fa_config* config,
                         uint32_t now_us) {
  bmx_settings s;
  bmx_status st;
  if (b->period_us != 0) {
    /* A restart of the sensor, not of the board: the slots since the last one are lost. */
    const uint32_t lost = (now_us - b->next_due_us) / b->period_us;
    b->counter = (uint16_t)(b->counter + lost);
    b->samples_lost += lost;
    b->overflowed = 1;
  }
  b->config = *config;
  b->errors_in_a_row = 0;
  s.odr_hz = config->odr_hz;
  s.gyro_range_dps = config->gyro_range_dps;
  s.accel_range_g = config->accel_range_g;
  st = bmx_init(&b->imu, bus, &s);
  b->imu_ok = st == BMX_OK;
  b->period_us = 1000000ul / config->odr_hz;
  b->next_due_us = now_us;
  return st;
}

static void push(fa_board* b, const fa_sample* s) {
  if (b->count == FA_QUEUE_LENGTH) {
    /* Keep the newest: a controller wants the present, and the counter marks the hole. */
    b->head = (uint8_t)((b->head + 1) % FA_QUEUE_LENGTH);
    --b->count;
    b->overflowed = 1;
    ++b->samples_lost;
  }
  b->queue[(b->head + b->count) % FA_QUEUE_LENGTH] = *s;
  ++b->count;
}

void fa_board_poll(fa_board* b, uint32_t now_us) {
  uint32_t late;
  bmx_reading r;
  fa_sample s;
  if (!b->imu_ok) return;
  late = now_us - b->next_due_us;
  if (late >= 0x80000000ul) return; /* not due yet (the difference wrapped negative) */
  if (late >= b->period_us) {
    /* Whole periods went by without a sample: their counter values are skipped, so counter and
     * clock keep stepping together at the output data rate, as the host expects. */
    const uint32_t missed = late / b->period_us;
    b->counter = (uint16_t)(b->counter + missed);
    b->next_due_us += missed * b->period_us;
    b->samples_lost += missed;
    b->overflowed = 1;
  }
  b->next_due_us += b->period_us;

  if (bmx_read(&b->imu, &r) != BMX_OK) {
    /* The sample slot is spent (counter moves on, the host sees a gap) rather than sent with
     * made-up values. */
    ++b->counter;
    ++b->read_errors;
    ++b->samples_lost;
    b->overflowed = 1;
    if (++b->errors_in_a_row >= FA_MAX_READ_ERRORS) b->imu_ok = 0;
    return;
  }
  b->errors_in_a_row = 0;
  memset(&s, 0, sizeof s);
  s.counter = b->counter++;
  s.timestamp_us = now_us;
  memcpy(s.gyro, r.gyro, sizeof s.gyro);
  memcpy(s.accel, r.accel, sizeof s.accel);
  s.temperature = r.temperature;
  s.flags = FA_TEMPERATURE_VALID;
  if (r.gyro_saturated) s.flags |= FA_GYRO_SATURATED;
  if (r.accel_saturated) s.flags |= FA_ACCEL_SATURATED;
  if (b->read_emg != 0) {
    if (b->config.emg_channels >= 1) {
      s.emg[0] = b->read_emg(b->emg_ctx, 0);
      s.flags |= FA_EMG0_VALID;
    }
    if (b->config.emg_channels >= 2) {
      s.emg[1] = b->read_emg(b->emg_ctx, 1);
      s.flags |= FA_EMG1_VALID;
    }
  }
  push(b, &s);
}

uint8_t fa_board_take_report(fa_board* b, uint8_t out[FA_REPORT_SIZE]) {
  fa_sample two[FA_MAX_SAMPLES_PER_REPORT];
  uint8_t n = b->count < b->config.samples_per_report ? b->count : b->config.samples_per_report;
  uint8_t i;
  if (n == 0) return 0;
  for (i = 0; i < n; ++i) {
    two[i] = b->queue[b->head];
    b->head = (uint8_t)((b->head + 1) % FA_QUEUE_LENGTH);
    --b->count;
  }
  fa_encode_input_report(out, two, n, b->overflowed ? FA_FIFO_OVERFLOW : 0);
  b->overflowed = 0;
  return n;
}

uint8_t fa_board_take_sample(fa_board* b, fa_sample* out, uint8_t* report_flags) {
  if (b->count == 0) return 0;
  *out = b->queue[b->head];
  b->head = (uint8_t)((b->head + 1) % FA_QUEUE_LENGTH);
  --b->count;
  *report_flags = b->overflowed ? FA_FIFO_OVERFLOW : 0;
  b->overflowed = 0;
  return 1;
}
