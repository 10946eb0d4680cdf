/* BMX055 / BMI055 accelerometer and gyroscope register sequences. Section names refer to the
 * Bosch BMX055 datasheet (BST-BMX055-DS000); the BMI055 datasheet (BST-BMI055-DS000) has the
 * same registers under the same names. */
#include "bmx055.h"

uint8_t bmx_accel_range_code(uint8_t range_g) {
  /* Accelerometer register 0x0F PMU_RANGE, bits 3:0 range: 0b0011 +-2 g, 0b0101 +-4 g,
   * 0b1000 +-8 g, 0b1100 +-16 g; every other code is reserved. */
  switch (range_g) {
    case 2:
      return 0x03u;
    case 4:
      return 0x05u;
    case 8:
      return 0x08u;
    case 16:
      return 0x0Cu;
    default:
      return 0xFFu;
  }
}

uint8_t bmx_gyro_range_code(uint16_t range_dps) {
  /* Gyroscope register 0x0F RANGE, bits 2:0: 0 +-2000, 1 +-1000, 2 +-500, 3 +-250,
   * 4 +-125 deg/s. */
  switch (range_dps) {
    case 2000:
      return 0x00u;
    case 1000:
      return 0x01u;
    case 500:
      return 0x02u;
    case 250:
      return 0x03u;
    case 125:
      return 0x04u;
    default:
      return 0xFFu;
  }
}

uint8_t bmx_accel_bw_code(uint16_t odr_hz) {
  /* Accelerometer register 0x10 PMU_BW, bits 4:0 filter bandwidth: 0x0C 125 Hz, 0x0D 250 Hz,
   * 0x0E 500 Hz, 0x0F 1000 Hz. The filtered data update at twice the bandwidth ("Data
   * acquisition", filtered data), so bandwidth = output rate keeps two fresh accelerometer
   * samples per firmware sample and no sample is repeated. */
  switch (odr_hz) {
    case 100:
      return 0x0Cu;
    case 200:
      return 0x0Du;
    case 400:
      return 0x0Eu;
    case 1000:
      return 0x0Fu;
    default:
      return 0xFFu;
  }
}

uint8_t bmx_gyro_bw_code(uint16_t odr_hz) {
  /* Gyroscope register 0x10 BW, bits 3:0 (internal data rate / filter bandwidth): 0x01
   * 2000 Hz / 230 Hz, 0x02 1000 Hz / 116 Hz, 0x03 400 Hz / 47 Hz, 0x04 200 Hz / 23 Hz. The
   * internal rate is at least twice the firmware's and the filter below half of it, so the
   * firmware's free-running sampling neither aliases nor reads one sensor sample twice. */
  switch (odr_hz) {
    case 100:
      return 0x04u;
    case 200:
      return 0x03u;
    case 400:
      return 0x02u;
    case 1000:
      return 0x01u;
    default:
      return 0xFFu;
  }
}

int16_t bmx_accel_from_regs(uint8_t lsb, uint8_t msb) {
  /* "Acceleration data": 12 bits in two's complement, MSB register = bits 11:4, LSB register
   * bits 7:4 = bits 3:0 (bit 0 is new_data). Left-aligned in 16 bits, an arithmetic shift by 4
   * right-aligns and sign-extends; done on the unsigned value and corrected so that it does not
   * depend on how the compiler shifts negative numbers. */
  uint16_t raw = (uint16_t)(((uint16_t)msb << 8) | (lsb & 0xF0u)) >> 4;
  return (raw & 0x0800u) ? (int16_t)((int32_t)raw - 4096) : (int16_t)raw;
}

int16_t bmx_gyro_from_regs(uint8_t lsb, uint8_t msb) {
  /* "Rate data": 16 bits two's complement, LSB register first. */
  uint16_t raw = (uint16_t)(((uint16_t)msb << 8) | lsb);
  return (raw & 0x8000u) ? (int16_t)((int32_t)raw - 65536) : (int16_t)raw;
}

static int probe(const bmx_i2c* bus, uint8_t addr, uint8_t id_reg, uint8_t id) {
  uint8_t v = 0;
  return bus->read(bus->ctx, addr, id_reg, &v, 1) == 0 && v == id;
}

/* Writes a register and reads it back through `mask` (reserved bits may read differently). */
static bmx_status write_verified(const bmx_i2c* bus, uint8_t addr, uint8_t reg, uint8_t value,
                                 uint8_t mask) {
  uint8_t back = 0;
  if (bus->write(bus->ctx, addr, reg, value) != 0) return BMX_BUS_ERROR;
  if (bus->read(bus->ctx, addr, reg, &back, 1) != 0) return BMX_BUS_ERROR;
  return ((back ^ value) & mask) == 0 ? BMX_OK : BMX_VERIFY_FAILED;
}

bmx_status bmx_init(bmx_dev* dev, const bmx_i2c* bus, const bmx_settings* s) {
  const uint8_t acc_range = bmx_accel_range_code(s->accel_range_g);
  const uint8_t gyr_range = bmx_gyro_range_code(s->gyro_range_dps);
  const uint8_t acc_bw = bmx_accel_bw_code(s->odr_hz);
  const uint8_t gyr_bw = bmx_gyro_bw_code(s->odr_hz);
  bmx_status st;
  dev->bus = *bus;
  dev->settings = *s;
  if (acc_range == 0xFFu || gyr_range == 0xFFu || acc_bw == 0xFFu || gyr_bw == 0xFFu)
    return BMX_BAD_SETTING;

  /* Chip ids: accelerometer 0x00 BGW_CHIPID = 0xFA, gyroscope 0x00 CHIP_ID = 0x0F. */
  if (probe(bus, BMX_ACCEL_ADDR_LOW, BMX_ACC_BGW_CHIPID, BMX_ACC_CHIP_ID))
    dev->accel_addr = BMX_ACCEL_ADDR_LOW;
  else if (probe(bus, BMX_ACCEL_ADDR_HIGH, BMX_ACC_BGW_CHIPID, BMX_ACC_CHIP_ID))
    dev->accel_addr = BMX_ACCEL_ADDR_HIGH;
  else
    return BMX_NO_ACCEL;
  if (probe(bus, BMX_GYRO_ADDR_LOW, BMX_GYR_CHIP_ID_REG, BMX_GYR_CHIP_ID))
    dev->gyro_addr = BMX_GYRO_ADDR_LOW;
  else if (probe(bus, BMX_GYRO_ADDR_HIGH, BMX_GYR_CHIP_ID_REG, BMX_GYR_CHIP_ID))
    dev->gyro_addr = BMX_GYRO_ADDR_HIGH;
  else
    return BMX_NO_GYRO;

  /* Soft reset of both parts (register 0x14 BGW_SOFTRESET, 0xB6), so a board restarted without a
   * power cycle starts from the reset values. The part does not acknowledge while it resets, so
   * the result of the write is not checked. The accelerometer is up after 1.8 ms, the gyroscope
   * after 30 ms ("Power modes", start-up time). */
  (void)bus->write(bus->ctx, dev->accel_addr, BMX_ACC_BGW_SOFTRESET, BMX_SOFTRESET_CMD);
  (void)bus->write(bus->ctx, dev->gyro_addr, BMX_GYR_BGW_SOFTRESET, BMX_SOFTRESET_CMD);
  bus->delay_ms(bus->ctx, 30);

  /* Accelerometer: normal mode (0x11 PMU_LPW = 0: not suspended, no low-power mode), range,
   * bandwidth, filtered data with shadowing (0x13 ACCD_HBW = 0: data_high_bw 0, shadow_dis 0:
   * reading an LSB locks its MSB, so a burst read is one instant). */
  if ((st = write_verified(bus, dev->accel_addr, BMX_ACC_PMU_LPW, 0x00u, 0xE0u)) != BMX_OK)
    return st;
  if ((st = write_verified(bus, dev->accel_addr, BMX_ACC_PMU_RANGE, acc_range, 0x0Fu)) != BMX_OK)
    return st;
  if ((st = write_verified(bus, dev->accel_addr, BMX_ACC_PMU_BW, acc_bw, 0x1Fu)) != BMX_OK)
    return st;
  if ((st = write_verified(bus, dev->accel_addr, BMX_ACC_ACCD_HBW, 0x00u, 0xC0u)) != BMX_OK)
    return st;
  /* Gyroscope: normal mode (0x11 LPM1 = 0), range, bandwidth (bit 7 of BW reads 1, masked),
   * filtered data with shadowing (0x13 RATE_HBW = 0). */
  if ((st = write_verified(bus, dev->gyro_addr, BMX_GYR_LPM1, 0x00u, 0xA0u)) != BMX_OK) return st;
  if ((st = write_verified(bus, dev->gyro_addr, BMX_GYR_RANGE, gyr_range, 0x07u)) != BMX_OK)
    return st;
  if ((st = write_verified(bus, dev->gyro_addr, BMX_GYR_BW, gyr_bw, 0x0Fu)) != BMX_OK) return st;
  if ((st = write_verified(bus, dev->gyro_addr, BMX_GYR_RATE_HBW, 0x00u, 0xC0u)) != BMX_OK)
    return st;
  return BMX_OK;
}

bmx_status bmx_read(const bmx_dev* dev, bmx_reading* out) {
  uint8_t g[6], a[7];
  uint8_t i;
  if (dev->bus.read(dev->bus.ctx, dev->gyro_addr, BMX_GYR_RATE_X_LSB, g, sizeof g) != 0)
    return BMX_BUS_ERROR;
  if (dev->bus.read(dev->bus.ctx, dev->accel_addr, BMX_ACC_ACCD_X_LSB, a, sizeof a) != 0)
    return BMX_BUS_ERROR;
  out->gyro_saturated = 0;
  out->accel_saturated = 0;
  for (i = 0; i < 3; ++i) {
    out->gyro[i] = bmx_gyro_from_regs(g[2 * i], g[2 * i + 1]);
    out->accel[i] = bmx_accel_from_regs(a[2 * i], a[2 * i + 1]);
    /* A count at either end of the range is a clipped value. */
    if (out->gyro[i] == -32767 - 1 || out->gyro[i] == 32767) out->gyro_saturated = 1;
    if (out->accel[i] == -2048 || out->accel[i] == 2047) out->accel_saturated = 1;
  }
  /* "Temperature sensor": 0x08 ACCD_TEMP, two's complement, 0.5 K per count, 0 at 23 degC. */
  out->temperature = (int8_t)(a[6] >= 0x80u ? (int16_t)a[6] - 256 : (int16_t)a[6]);
  return BMX_OK;
}

const char* bmx_status_text(bmx_status s) {
  switch (s) {
    case BMX_OK:
      return "ok";
    case BMX_BAD_SETTING:
      return "rate or range not supported";
    case BMX_NO_ACCEL:
      return "no accelerometer (chip id 0xFA) at 0x18 or 0x19";
    case BMX_NO_GYRO:
      return "no gyroscope (chip id 0x0F) at 0x68 or 0x69";
    case BMX_BUS_ERROR:
      return "I2C transfer not acknowledged";
    case BMX_VERIFY_FAILED:
      return "configuration register did not read back";
  }
  return "unknown";
}
