// The firmware's BMX055/BMI055 driver (firmware/driver/bmx055.c) against the register model of
// the chip (test/support/bmx055_model.*): the init sequence, the register codes of every range
// and rate, scaling through the host's conversion, burst-read decoding with sign extension,
// temperature, saturation and bus errors.
#include "../firmware/driver/bmx055.h"
#include "../firmware/protocol/forearm_hid_report.h"
#include "acquisition/hid_report.hpp"
#include "support/bmx055_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace forearm {
namespace {

using test::Bmx055Model;
using Part = Bmx055Model::Part;
using Write = Bmx055Model::Write;

bmx_settings settings(uint16_t odr, uint16_t gyro_dps, uint8_t accel_g) {
  bmx_settings s;
  s.odr_hz = odr;
  s.gyro_range_dps = gyro_dps;
  s.accel_range_g = accel_g;
  return s;
}

TEST(FirmwareBmx055, InitResetsBothPartsWaitsAndConfiguresThemInDatasheetOrder) {
  Bmx055Model chip;
  const bmx_i2c bus = chip.bus();
  bmx_dev dev;
  const bmx_settings s = settings(1000, 2000, 4);
  ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
  EXPECT_EQ(dev.accel_addr, 0x18);
  EXPECT_EQ(dev.gyro_addr, 0x68);
  // Written from the datasheet's register descriptions, independently of the driver's tables.
  const std::vector<Write> expected = {
      {0x18, 0x14, 0xB6},  // accelerometer BGW_SOFTRESET
      {0x68, 0x14, 0xB6},  // gyroscope BGW_SOFTRESET
      {0x18, 0x11, 0x00},  // PMU_LPW: normal mode
      {0x18, 0x0F, 0x05},  // PMU_RANGE: +-4 g
      {0x18, 0x10, 0x0F},  // PMU_BW: 1000 Hz (2000 Hz data)
      {0x18, 0x13, 0x00},  // ACCD_HBW: filtered, shadowed
      {0x68, 0x11, 0x00},  // LPM1: normal mode
      {0x68, 0x0F, 0x00},  // RANGE: +-2000 deg/s
      {0x68, 0x10, 0x01},  // BW: 2000 Hz ODR, 230 Hz filter
      {0x68, 0x13, 0x00},  // RATE_HBW: filtered, shadowed
  };
  EXPECT_EQ(chip.writes(), expected);
  // The gyroscope needs 30 ms after its reset; nothing was sent to a part still starting up.
  EXPECT_GE(chip.now_ms(), 30.0);
  EXPECT_EQ(chip.transfers_while_busy(), 0);
}

TEST(FirmwareBmx055, EveryRangeAndRateLandsInItsRegister) {
  struct {
    uint16_t dps;
    uint8_t code;
  } gyro[] = {{2000, 0}, {1000, 1}, {500, 2}, {250, 3}, {125, 4}};
  struct {
    uint8_t g;
    uint8_t code;
  } accel[] = {{2, 0x03}, {4, 0x05}, {8, 0x08}, {16, 0x0C}};
  // Rate: accelerometer bandwidth = output rate (data at twice that), gyroscope internal rate at
  // least twice the output rate with its filter below half of the output rate.
  struct {
    uint16_t odr;
    uint8_t acc_bw;
    uint8_t gyr_bw;
  } rate[] = {{100, 0x0C, 0x04}, {200, 0x0D, 0x03}, {400, 0x0E, 0x02}, {1000, 0x0F, 0x01}};
  for (const auto& g : gyro) {
    for (const auto& a : accel) {
      for (const auto& r : rate) {
        Bmx055Model chip;
        const bmx_i2c bus = chip.bus();
        bmx_dev dev;
        const bmx_settings s = settings(r.odr, g.dps, a.g);
        ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK) << g.dps << " " << int(a.g) << " " << r.odr;
        EXPECT_EQ(chip.reg(Part::kGyro, 0x0F), g.code);
        EXPECT_EQ(chip.reg(Part::kAccel, 0x0F), a.code);
        EXPECT_EQ(chip.reg(Part::kAccel, 0x10), r.acc_bw);
        EXPECT_EQ(chip.reg(Part::kGyro, 0x10) & 0x0F, r.gyr_bw);
      }
    }
  }
}

TEST(FirmwareBmx055, UnsupportedSettingsAreRefusedBeforeTouchingTheChip) {
  for (const bmx_settings& s : {settings(500, 2000, 4), settings(1000, 300, 4),
                                settings(1000, 2000, 3), settings(2000, 2000, 4)}) {
    Bmx055Model chip;
    const bmx_i2c bus = chip.bus();
    bmx_dev dev;
    EXPECT_EQ(bmx_init(&dev, &bus, &s), BMX_BAD_SETTING);
    EXPECT_TRUE(chip.writes().empty());
    EXPECT_EQ(chip.reads(), 0);
  }
}

TEST(FirmwareBmx055, FindsThePartsAtTheirAlternateAddresses) {
  Bmx055Model chip(0x19, 0x69);
  const bmx_i2c bus = chip.bus();
  bmx_dev dev;
  const bmx_settings s = settings(200, 500, 8);
  ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
  EXPECT_EQ(dev.accel_addr, 0x19);
  EXPECT_EQ(dev.gyro_addr, 0x69);
  EXPECT_EQ(chip.reg(Part::kAccel, 0x0F), 0x08);
}

TEST(FirmwareBmx055, MissingPartsAndBusErrorsAreNamed) {
  const bmx_settings s = settings(1000, 2000, 4);
  bmx_dev dev;
  {
    Bmx055Model chip(0, 0x68);
    const bmx_i2c bus = chip.bus();
    EXPECT_EQ(bmx_init(&dev, &bus, &s), BMX_NO_ACCEL);
    EXPECT_STREQ(bmx_status_text(BMX_NO_ACCEL), "no accelerometer (chip id 0xFA) at 0x18 or 0x19");
  }
  {
    Bmx055Model chip(0x18, 0);
    const bmx_i2c bus = chip.bus();
    EXPECT_EQ(bmx_init(&dev, &bus, &s), BMX_NO_GYRO);
  }
  {
    Bmx055Model chip;
    const bmx_i2c bus = chip.bus();
    ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
    chip.fail_next_transfers(1);
    bmx_reading r;
    EXPECT_EQ(bmx_read(&dev, &r), BMX_BUS_ERROR);
    EXPECT_EQ(bmx_read(&dev, &r), BMX_OK);  // the next transfer works again
  }
}

// A register that does not keep what was written is found by the read-back.
TEST(FirmwareBmx055, ConfigurationThatDoesNotReadBackFailsInit) {
  struct StuckRange {
    Bmx055Model chip;
    bmx_i2c inner = chip.bus();
  } s;
  bmx_i2c bus = s.inner;
  bus.ctx = &s;
  bus.read = [](void* ctx, uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len) {
    auto* self = static_cast<StuckRange*>(ctx);
    const int rc = self->inner.read(self->inner.ctx, addr, reg, data, len);
    if (rc == 0 && addr == 0x18 && reg == 0x0F) data[0] = 0x03;  // stuck at +-2 g
    return rc;
  };
  bus.write = [](void* ctx, uint8_t addr, uint8_t reg, uint8_t value) {
    auto* self = static_cast<StuckRange*>(ctx);
    return self->inner.write(self->inner.ctx, addr, reg, value);
  };
  bus.delay_ms = [](void* ctx, uint16_t ms) {
    auto* self = static_cast<StuckRange*>(ctx);
    self->inner.delay_ms(self->inner.ctx, ms);
  };
  bmx_dev dev;
  const bmx_settings settings16 = settings(1000, 2000, 16);
  EXPECT_EQ(bmx_init(&dev, &bus, &settings16), BMX_VERIFY_FAILED);
}

TEST(FirmwareBmx055, BurstReadDecodesRawRegisterBytes) {
  Bmx055Model chip;
  const bmx_i2c bus = chip.bus();
  bmx_dev dev;
  const bmx_settings s = settings(1000, 2000, 2);
  ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
  // Accelerometer: x = 0x7FF (MSB 0x7F, LSB 0xF1 with new_data), y = -1 (0xFF, 0xF0),
  // z = -2048 (0x80, 0x01: low nibble 0, only new_data). Gyroscope: x = 0x8000, y = 0x7FFF,
  // z = 0xFFFF. Temperature 0xD2 = -46.
  const uint8_t acc[7] = {0xF1, 0x7F, 0xF0, 0xFF, 0x01, 0x80, 0xD2};
  const uint8_t gyr[6] = {0x00, 0x80, 0xFF, 0x7F, 0xFF, 0xFF};
  for (int i = 0; i < 7; ++i) chip.set_reg(Part::kAccel, uint8_t(0x02 + i), acc[i]);
  for (int i = 0; i < 6; ++i) chip.set_reg(Part::kGyro, uint8_t(0x02 + i), gyr[i]);
  bmx_reading r;
  ASSERT_EQ(bmx_read(&dev, &r), BMX_OK);
  EXPECT_EQ(r.accel[0], 2047);
  EXPECT_EQ(r.accel[1], -1);
  EXPECT_EQ(r.accel[2], -2048);
  EXPECT_EQ(r.gyro[0], -32768);
  EXPECT_EQ(r.gyro[1], 32767);
  EXPECT_EQ(r.gyro[2], -1);
  EXPECT_EQ(r.temperature, -46);
  EXPECT_TRUE(r.gyro_saturated);
  EXPECT_TRUE(r.accel_saturated);
  // Reading the LSBs consumed the new_data bits, as on the chip.
  EXPECT_EQ(chip.reg(Part::kAccel, 0x02) & 1, 0);
}

TEST(FirmwareBmx055, SignExtensionOfEvery12BitAccelerationCount) {
  for (int c = -2048; c <= 2047; ++c) {
    const unsigned u = unsigned(c) & 0xFFFu;
    ASSERT_EQ(bmx_accel_from_regs(uint8_t((u & 0xF) << 4 | 1), uint8_t(u >> 4)), c);
  }
  for (int c : {-32768, -32767, -256, -1, 0, 1, 255, 256, 32767}) {
    const unsigned u = unsigned(c) & 0xFFFFu;
    EXPECT_EQ(bmx_gyro_from_regs(uint8_t(u), uint8_t(u >> 8)), c);
  }
}

TEST(FirmwareBmx055, CountsInsideTheRangeAreNotSaturated) {
  Bmx055Model chip;
  const bmx_i2c bus = chip.bus();
  bmx_dev dev;
  const bmx_settings s = settings(1000, 2000, 2);
  ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
  chip.set_accel_counts(-2047, 2046, 0);
  chip.set_gyro_counts(-32767, 32766, 0);
  bmx_reading r;
  ASSERT_EQ(bmx_read(&dev, &r), BMX_OK);
  EXPECT_FALSE(r.accel_saturated);
  EXPECT_FALSE(r.gyro_saturated);
}

// Physical value -> chip (datasheet sensitivity) -> driver -> report -> host parser -> SI.
TEST(FirmwareBmx055, ScalingPerRangeThroughTheHostsConversion) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (uint16_t dps : {125, 250, 500, 1000, 2000}) {
    for (uint8_t g : {2, 4, 8, 16}) {
      Bmx055Model chip;
      const bmx_i2c bus = chip.bus();
      bmx_dev dev;
      const bmx_settings s = settings(1000, dps, g);
      ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
      const double w[3] = {0.8 * dps, -0.31 * dps, 0.05 * dps};
      const double a[3] = {-0.9 * g, 0.42 * g, 0.013 * g};
      chip.set_rate_dps(w[0], w[1], w[2]);
      chip.set_accel_g(a[0], a[1], a[2]);
      chip.set_temperature_c(31.5);
      bmx_reading r;
      ASSERT_EQ(bmx_read(&dev, &r), BMX_OK);

      fa_sample sample{};
      for (int i = 0; i < 3; ++i) {
        sample.gyro[i] = r.gyro[i];
        sample.accel[i] = r.accel[i];
      }
      sample.temperature = r.temperature;
      sample.flags = FA_TEMPERATURE_VALID;
      uint8_t bytes[FA_REPORT_SIZE];
      fa_encode_input_report(bytes, &sample, 1, 0);
      hid::DeviceConfig config;
      config.gyro_range_dps = dps;
      config.accel_range_g = g;
      const auto parsed = hid::parse_input_report(bytes, sizeof bytes, config);
      ASSERT_TRUE(parsed.ok()) << parsed.reason;
      const hid::SiSample si = hid::to_si(parsed.value.samples[0], config);
      for (int i = 0; i < 3; ++i) {
        // The datasheet's 16.4 LSB/(deg/s) and the protocol's 2000/32768 differ by 0.1 %; one
        // count of rounding on top.
        const double w_tol = 0.0015 * std::abs(w[i]) * kDeg + 1.0 / chip.gyro_lsb_per_dps() * kDeg;
        EXPECT_NEAR(si.gyro_rad_s[i], w[i] * kDeg, w_tol) << dps << " deg/s axis " << i;
        const double a_tol = 0.6 / chip.accel_lsb_per_g() * hid::kStandardGravity;
        EXPECT_NEAR(si.accel_m_s2[i], a[i] * hid::kStandardGravity, a_tol)
            << int(g) << " g axis " << i;
      }
      EXPECT_DOUBLE_EQ(si.temperature_c, 31.5);
      EXPECT_FALSE(si.gyro_saturated);
      EXPECT_FALSE(si.accel_saturated);
    }
  }
}

TEST(FirmwareBmx055, TemperatureCountsAsTheDatasheetScalesThem) {
  Bmx055Model chip;
  const bmx_i2c bus = chip.bus();
  bmx_dev dev;
  const bmx_settings s = settings(100, 2000, 4);
  ASSERT_EQ(bmx_init(&dev, &bus, &s), BMX_OK);
  // 0.5 K per count around 23 degC: -46 is 0 degC, 127 is 86.5 degC, -128 is -41 degC.
  for (auto [count, celsius] :
       std::vector<std::pair<int, double>>{{0, 23.0}, {-46, 0.0}, {127, 86.5}, {-128, -41.0}}) {
    chip.set_temperature_count(count);
    bmx_reading r;
    ASSERT_EQ(bmx_read(&dev, &r), BMX_OK);
    EXPECT_EQ(r.temperature, count);
    hid::RawSample raw;
    raw.temperature = r.temperature;
    raw.flags = hid::kTemperatureValid;
    EXPECT_DOUBLE_EQ(hid::to_si(raw, hid::DeviceConfig{}).temperature_c, celsius);
  }
}

}  // namespace
}  // namespace forearm
