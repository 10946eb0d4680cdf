/* The serial variant's port (`make firmware FA_LINK=serial`): the Arduino core's USB CDC ACM
 * serial port, written without blocking. The core's Serial.write waits up to 250 ms for a free
 * bank and follows every full 64-byte packet with a zero-length one; here a write takes what
 * the endpoint's banks hold now and returns, so the sampling loop never stalls on the host, and
 * the core's start-of-frame interrupt sends a part-filled bank every millisecond. The module is
 * also plugged into PluggableUSB, with no interface of its own, only to give the device its USB
 * iSerialNumber (without a plugged module the core's is empty), so the port has a stable
 * /dev/serial/by-id/ name. */
#ifndef FOREARM_CDC_LINK_H
#define FOREARM_CDC_LINK_H

#include <PluggableUSB.h>
#include <stdint.h>

class CdcLink : public PluggableUSBModule {
 public:
  // `serial` is the USB iSerialNumber (at most ISERIAL_MAX_LEN - 1 = 19 characters); it must
  // outlive the module.
  explicit CdcLink(const char* serial);

  // The next received byte, or -1 when none is waiting.
  int read();
  // Writes up to `n` bytes, as many as the endpoint takes now; answers how many. Nothing while
  // no host has the port open (DTR low): the board's queue keeps the samples meanwhile.
  uint8_t write_some(const uint8_t* data, uint8_t n);

 protected:
  int getInterface(uint8_t* interface_count) override;
  int getDescriptor(USBSetup& setup) override;
  bool setup(USBSetup& setup) override;
  uint8_t getShortName(char* name) override;

 private:
  const char* serial_;
};

#endif
