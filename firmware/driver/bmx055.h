/* Bosch BMX055 / BMI055 accelerometer and gyroscope over I2C: probing, soft reset, range and
 * rate, and one burst read of each part per sample. The BMI055 is the BMX055 without its BMM150
 * magnetometer; its accelerometer and gyroscope have the same addresses and registers, so one
 * driver serves both (the magnetometer is not read: the mag-valid flag stays clear).
 *
 * Plain C99 against a tiny I2C interface (read registers, write one register, wait), so the
 * same code runs on the ATmega32u4 and on the host, where test/firmware/test_firmware_bmx055.cpp drives
 * it against a register-level model of the chip (test/support/bmx055_model.*).
 *
 * Register addresses and values: Bosch BMX055 datasheet BST-BMX055-DS000; sections are cited by
 * their titles next to each register in bmx055.c. */
#ifndef FOREARM_BMX055_H
#define FOREARM_BMX055_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* I2C 7-bit addresses: the accelerometer answers at 0x18 or 0x19 (pin SDO1), the gyroscope at
 * 0x68 or 0x69 (SDO2); breakouts differ in how they strap them, so both are probed. */
#define BMX_ACCEL_ADDR_LOW 0x18u
#define BMX_ACCEL_ADDR_HIGH 0x19u
#define BMX_GYRO_ADDR_LOW 0x68u
#define BMX_GYRO_ADDR_HIGH 0x69u

/* Accelerometer registers ("Accelerometer register description"). */
#define BMX_ACC_BGW_CHIPID 0x00u /* reads 0xFA */
#define BMX_ACC_ACCD_X_LSB 0x02u /* 0x02..0x07: X, Y, Z, each LSB then MSB; 0x08 temperature */
#define BMX_ACC_ACCD_TEMP 0x08u
#define BMX_ACC_PMU_RANGE 0x0Fu
#define BMX_ACC_PMU_BW 0x10u
#define BMX_ACC_PMU_LPW 0x11u
#define BMX_ACC_ACCD_HBW 0x13u
#define BMX_ACC_BGW_SOFTRESET 0x14u
#define BMX_ACC_CHIP_ID 0xFAu

/* Gyroscope registers ("Gyroscope register description"). */
#define BMX_GYR_CHIP_ID_REG 0x00u /* reads 0x0F */
#define BMX_GYR_RATE_X_LSB 0x02u  /* 0x02..0x07: X, Y, Z, each LSB then MSB */
#define BMX_GYR_RANGE 0x0Fu
#define BMX_GYR_BW 0x10u
#define BMX_GYR_LPM1 0x11u
#define BMX_GYR_RATE_HBW 0x13u
#define BMX_GYR_BGW_SOFTRESET 0x14u
#define BMX_GYR_CHIP_ID 0x0Fu

#define BMX_SOFTRESET_CMD 0xB6u

/* The bus. Each function answers 0 on success and non-zero when the device did not acknowledge. */
typedef struct {
  void* ctx;
  int (*read)(void* ctx, uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len); /* burst read */
  int (*write)(void* ctx, uint8_t addr, uint8_t reg, uint8_t value);
  void (*delay_ms)(void* ctx, uint16_t ms);
} bmx_i2c;

typedef struct {
  uint16_t odr_hz;         /* 100, 200, 400 or 1000: the rate the firmware samples at */
  uint16_t gyro_range_dps; /* 125, 250, 500, 1000 or 2000 */
  uint8_t accel_range_g;   /* 2, 4, 8 or 16 */
} bmx_settings;

typedef enum {
  BMX_OK = 0,
  BMX_BAD_SETTING,  /* a rate or range the chip does not have */
  BMX_NO_ACCEL,     /* nothing with the accelerometer's chip id at 0x18 or 0x19 */
  BMX_NO_GYRO,      /* nothing with the gyroscope's chip id at 0x68 or 0x69 */
  BMX_BUS_ERROR,    /* a transfer was not acknowledged */
  BMX_VERIFY_FAILED /* a configuration register did not read back as written */
} bmx_status;

typedef struct {
  bmx_i2c bus;
  uint8_t accel_addr;
  uint8_t gyro_addr;
  bmx_settings settings;
} bmx_dev;

typedef struct {
  int16_t gyro[3];    /* counts, 16 bit */
  int16_t accel[3];   /* counts, 12 bit right-aligned and sign-extended */
  int8_t temperature; /* 0.5 K per count, 0 = 23 degC */
  uint8_t gyro_saturated;
  uint8_t accel_saturated;
} bmx_reading;

/* Register codes for a setting, or 0xFF when the chip has no such setting. */
uint8_t bmx_accel_range_code(uint8_t range_g);
uint8_t bmx_gyro_range_code(uint16_t range_dps);
uint8_t bmx_accel_bw_code(uint16_t odr_hz);
uint8_t bmx_gyro_bw_code(uint16_t odr_hz);

/* Finds both parts, resets them and sets ranges and rates. */
bmx_status bmx_init(bmx_dev* dev, const bmx_i2c* bus, const bmx_settings* settings);
/* One sample: a burst read of the gyroscope (6 bytes) and of the accelerometer with its
 * temperature (7 bytes). */
bmx_status bmx_read(const bmx_dev* dev, bmx_reading* out);

/* Decoding of the data registers, exposed for the tests. */
int16_t bmx_accel_from_regs(uint8_t lsb, uint8_t msb);
int16_t bmx_gyro_from_regs(uint8_t lsb, uint8_t msb);

const char* bmx_status_text(bmx_status status);

#ifdef __cplusplus
}
#endif

#endif
