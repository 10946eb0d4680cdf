#pragma once
// A register-level model of the Bosch BMX055's accelerometer and gyroscope (the BMI055 is the
// same without the magnetometer), written from the datasheet (BST-BMX055-DS000) for testing the
// firmware's driver (firmware/driver/bmx055.*) on the host: it holds register values with their
// reset values, applies writes (read-only registers ignore them, a soft reset restores the reset
// values and leaves the part deaf for its start-up time), serves burst reads with auto-increment,
// shapes the data registers as the chip does (12-bit acceleration left-aligned with new_data in
// bit 0, 16-bit rates, 8-bit temperature), and converts physical values with the datasheet's
// sensitivity per range. Time passes only through the bus's delay, so start-up waits are checked.

#include "../../firmware/driver/bmx055.h"

#include <array>
#include <cstdint>
#include <vector>

namespace forearm::test {

class Bmx055Model {
 public:
  enum class Part { kAccel, kGyro };
  struct Write {
    uint8_t addr, reg, value;
    bool operator==(const Write& o) const {
      return addr == o.addr && reg == o.reg && value == o.value;
    }
  };

  // Address 0 leaves a part out (nothing answers for it).
  explicit Bmx055Model(uint8_t accel_addr = BMX_ACCEL_ADDR_LOW,
                       uint8_t gyro_addr = BMX_GYRO_ADDR_LOW);

  // The driver's bus, bound to this model.
  bmx_i2c bus();

  // Register contents as the chip would hold them.
  uint8_t reg(Part part, uint8_t address) const;
  void set_reg(Part part, uint8_t address, uint8_t value);  // bypasses the bus, e.g. raw data bytes

  // Data registers from counts (clipped to the sensor's span) or from physical values with the
  // datasheet's typical sensitivity for the range currently configured.
  void set_accel_counts(int x, int y, int z);
  void set_gyro_counts(int x, int y, int z);
  void set_temperature_count(int c);
  void set_accel_g(double x, double y, double z);
  void set_rate_dps(double x, double y, double z);
  void set_temperature_c(double t);
  double accel_lsb_per_g() const;  // of the configured range
  double gyro_lsb_per_dps() const;

  // The next `n` transfers are not acknowledged (a loose wire).
  void fail_next_transfers(int n) { failing_ = n; }

  const std::vector<Write>& writes() const { return writes_; }
  int reads() const { return reads_; }
  double now_ms() const { return now_ms_; }
  // A transfer arrived while the part was still starting up after a soft reset.
  int transfers_while_busy() const { return busy_hits_; }

 private:
  struct Chip {
    uint8_t addr = 0;
    std::array<uint8_t, 128> regs{};
    double busy_until_ms = -1.0;
  };
  Chip* chip_at(uint8_t addr);
  void reset(Part part);
  int read(uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len);
  int write(uint8_t addr, uint8_t reg, uint8_t value);

  Chip accel_, gyro_;
  std::vector<Write> writes_;
  int reads_ = 0;
  int failing_ = 0;
  int busy_hits_ = 0;
  double now_ms_ = 0.0;
};

}  // namespace forearm::test
