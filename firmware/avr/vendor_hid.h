/* The board's USB interface: one vendor-defined HID interface (usage page 0xFF00, usage 0x01)
 * with numbered reports, input 0x01 on an interrupt IN endpoint (64 bytes, bInterval 1) and
 * feature 0x02 answered on GET_REPORT, as docs/hid_protocol.md says. A PluggableUSB module of
 * its own because the Arduino core's HID class leaves GET_REPORT unanswered, and because its
 * send path adds a zero-length packet after every full 64-byte packet, which would cost every
 * report a second frame and halve the report rate. */
#ifndef FOREARM_VENDOR_HID_H
#define FOREARM_VENDOR_HID_H

#include <PluggableUSB.h>
#include <stdint.h>

class VendorHid : public PluggableUSBModule {
 public:
  // `feature` (64 bytes, report id first) is what GET_REPORT answers; `serial` is the USB
  // iSerialNumber (at most ISERIAL_MAX_LEN - 1 = 19 characters). Both must outlive the module.
  VendorHid(const uint8_t* feature, const char* serial);

  // True when the host configured the device and the endpoint has a free bank.
  bool can_send();
  // Queues one 64-byte input report as one full-size packet; false when it could not.
  bool send(const uint8_t* report);

 protected:
  int getInterface(uint8_t* interface_count) override;
  int getDescriptor(USBSetup& setup) override;
  bool setup(USBSetup& setup) override;
  uint8_t getShortName(char* name) override;

 private:
  uint8_t endpoint_type_[1];
  const uint8_t* feature_;
  const char* serial_;
  uint8_t idle_ = 0;
};

#endif
