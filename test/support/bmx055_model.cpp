#include "support/bmx055_model.hpp"

#include <algorithm>
#include <cmath>

namespace forearm::test {
namespace {

// Start-up time after a soft reset: accelerometer 1.8 ms, gyroscope 30 ms.
constexpr double kAccelStartupMs = 1.8;
constexpr double kGyroStartupMs = 30.0;

// Registers the host may write (everything else is read-only or reserved and keeps its value).
bool accel_writable(uint8_t r) {
  return r == 0x0F || r == 0x10 || r == 0x11 || r == 0x13 || r == 0x14 || r >= 0x16;
}
bool gyro_writable(uint8_t r) {
  return r == 0x0F || r == 0x10 || r == 0x11 || r == 0x13 || r == 0x14 || r >= 0x15;
}

int clip(long v, long lo, long hi) { return int(std::min(hi, std::max(lo, v))); }

}  // namespace

Bmx055Model::Bmx055Model(uint8_t accel_addr, uint8_t gyro_addr) {
  accel_.addr = accel_addr;
  gyro_.addr = gyro_addr;
  reset(Part::kAccel);
  reset(Part::kGyro);
  accel_.busy_until_ms = gyro_.busy_until_ms = -1.0;  // powered up long ago
}

void Bmx055Model::reset(Part part) {
  if (part == Part::kAccel) {
    accel_.regs.fill(0);
    accel_.regs[0x00] = 0xFA;  // BGW_CHIPID
    accel_.regs[0x0F] = 0x03;  // PMU_RANGE: +-2 g
    accel_.regs[0x10] = 0x0F;  // PMU_BW: 1000 Hz
    accel_.busy_until_ms = now_ms_ + kAccelStartupMs;
  } else {
    gyro_.regs.fill(0);
    gyro_.regs[0x00] = 0x0F;  // CHIP_ID
    gyro_.regs[0x0F] = 0x00;  // RANGE: +-2000 deg/s
    gyro_.regs[0x10] = 0x80;  // BW: bit 7 reads 1, 2000 Hz unfiltered
    gyro_.busy_until_ms = now_ms_ + kGyroStartupMs;
  }
}

Bmx055Model::Chip* Bmx055Model::chip_at(uint8_t addr) {
  if (addr != 0 && addr == accel_.addr) return &accel_;
  if (addr != 0 && addr == gyro_.addr) return &gyro_;
  return nullptr;
}

int Bmx055Model::read(uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len) {
  ++reads_;
  if (failing_ > 0) {
    --failing_;
    return 1;
  }
  Chip* c = chip_at(addr);
  if (c == nullptr) return 1;
  if (now_ms_ < c->busy_until_ms) {
    ++busy_hits_;
    return 1;
  }
  for (uint8_t i = 0; i < len; ++i) {
    const uint8_t r = uint8_t((reg + i) & 0x7F);
    data[i] = c->regs[r];
    // Reading an acceleration LSB clears its new_data bit.
    if (c == &accel_ && r >= 0x02 && r <= 0x06 && (r % 2) == 0) c->regs[r] &= 0xFE;
  }
  return 0;
}

int Bmx055Model::write(uint8_t addr, uint8_t reg, uint8_t value) {
  if (failing_ > 0) {
    --failing_;
    return 1;
  }
  Chip* c = chip_at(addr);
  if (c == nullptr) return 1;
  if (now_ms_ < c->busy_until_ms) {
    ++busy_hits_;
    return 1;
  }
  writes_.push_back({addr, reg, value});
  const bool is_accel = c == &accel_;
  if (reg == 0x14) {
    if (value == 0xB6) reset(is_accel ? Part::kAccel : Part::kGyro);
    return 0;
  }
  if (!(is_accel ? accel_writable(reg) : gyro_writable(reg))) return 0;
  c->regs[reg & 0x7F] = value;
  if (!is_accel && reg == 0x10) c->regs[0x10] |= 0x80;  // gyroscope BW bit 7 always reads 1
  return 0;
}

bmx_i2c Bmx055Model::bus() {
  bmx_i2c b;
  b.ctx = this;
  b.read = [](void* ctx, uint8_t addr, uint8_t reg, uint8_t* data, uint8_t len) {
    return static_cast<Bmx055Model*>(ctx)->read(addr, reg, data, len);
  };
  b.write = [](void* ctx, uint8_t addr, uint8_t reg, uint8_t value) {
    return static_cast<Bmx055Model*>(ctx)->write(addr, reg, value);
  };
  b.delay_ms = [](void* ctx, uint16_t ms) { static_cast<Bmx055Model*>(ctx)->now_ms_ += ms; };
  return b;
}

uint8_t Bmx055Model::reg(Part part, uint8_t address) const {
  return (part == Part::kAccel ? accel_ : gyro_).regs[address & 0x7F];
}

void Bmx055Model::set_reg(Part part, uint8_t address, uint8_t value) {
  (part == Part::kAccel ? accel_ : gyro_).regs[address & 0x7F] = value;
}

void Bmx055Model::set_accel_counts(int x, int y, int z) {
  const int v[3] = {x, y, z};
  for (int i = 0; i < 3; ++i) {
    // 12 bits two's complement: MSB = bits 11:4, LSB bits 7:4 = bits 3:0, bit 0 new_data.
    const unsigned u = unsigned(clip(v[i], -2048, 2047)) & 0xFFFu;
    accel_.regs[0x02 + 2 * i] = uint8_t(((u & 0xFu) << 4) | 0x01u);
    accel_.regs[0x03 + 2 * i] = uint8_t(u >> 4);
  }
}

void Bmx055Model::set_gyro_counts(int x, int y, int z) {
  const int v[3] = {x, y, z};
  for (int i = 0; i < 3; ++i) {
    const unsigned u = unsigned(clip(v[i], -32768, 32767)) & 0xFFFFu;
    gyro_.regs[0x02 + 2 * i] = uint8_t(u & 0xFFu);
    gyro_.regs[0x03 + 2 * i] = uint8_t(u >> 8);
  }
}

void Bmx055Model::set_temperature_count(int c) {
  accel_.regs[0x08] = uint8_t(clip(c, -128, 127) & 0xFF);
}

double Bmx055Model::accel_lsb_per_g() const {
  // Sensitivity per range: 1024 LSB/g at +-2 g, 512 at 4 g, 256 at 8 g, 128 at 16 g.
  switch (accel_.regs[0x0F] & 0x0F) {
    case 0x03:
      return 1024.0;
    case 0x05:
      return 512.0;
    case 0x08:
      return 256.0;
    case 0x0C:
      return 128.0;
    default:
      return 1024.0;  // reserved codes: the chip keeps +-2 g
  }
}

double Bmx055Model::gyro_lsb_per_dps() const {
  // Sensitivity per range: 16.4 LSB/(deg/s) at 2000, 32.8, 65.6, 131.2, 262.4 at 125 deg/s.
  switch (gyro_.regs[0x0F] & 0x07) {
    case 0:
      return 16.4;
    case 1:
      return 32.8;
    case 2:
      return 65.6;
    case 3:
      return 131.2;
    case 4:
      return 262.4;
    default:
      return 16.4;
  }
}

void Bmx055Model::set_accel_g(double x, double y, double z) {
  const double s = accel_lsb_per_g();
  set_accel_counts(int(std::lround(x * s)), int(std::lround(y * s)), int(std::lround(z * s)));
}

void Bmx055Model::set_rate_dps(double x, double y, double z) {
  const double s = gyro_lsb_per_dps();
  set_gyro_counts(int(std::lround(x * s)), int(std::lround(y * s)), int(std::lround(z * s)));
}

void Bmx055Model::set_temperature_c(double t) {
  // 0.5 K per count, 0 at 23 degC.
  set_temperature_count(int(std::lround((t - 23.0) * 2.0)));
}

}  // namespace forearm::test
