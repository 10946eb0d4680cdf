#include "vendor_hid.h"

#include "../protocol/forearm_hid_report.h"

#include <avr/interrupt.h>
#include <string.h>

namespace {

// HID 1.11 class constants (Device Class Definition for HID 1.11, 7.1 and 7.2).
constexpr uint8_t kHidDescriptorType = 0x21;
constexpr uint8_t kReportDescriptorType = 0x22;
constexpr uint8_t kGetReport = 0x01;
constexpr uint8_t kGetIdle = 0x02;
constexpr uint8_t kSetIdle = 0x0A;
constexpr uint8_t kSetProtocol = 0x0B;
constexpr uint8_t kReportTypeFeature = 0x03;
// The report descriptor is fa_report_descriptor (../protocol/), where the host tests parse it.

struct __attribute__((packed)) HidDescriptor {
  uint8_t length, type;
  uint16_t hid_version;
  uint8_t country, descriptors, report_type;
  uint16_t report_length;
};

struct __attribute__((packed)) InterfaceDescriptors {
  InterfaceDescriptor interface;
  HidDescriptor hid;
  EndpointDescriptor in;
};

}  // namespace

VendorHid::VendorHid(const uint8_t* feature, const char* serial)
    : PluggableUSBModule(1, 1, endpoint_type_), feature_(feature), serial_(serial) {
  endpoint_type_[0] = EP_TYPE_INTERRUPT_IN;
  PluggableUSB().plug(this);
}

int VendorHid::getInterface(uint8_t* interface_count) {
  *interface_count += 1;
  // Class HID (3), subclass 0 and protocol 0: no boot protocol.
  InterfaceDescriptors d = {
      D_INTERFACE(pluggedInterface, 1, USB_DEVICE_CLASS_HUMAN_INTERFACE, 0, 0),
      {9, kHidDescriptorType, 0x0111, 0, 1, kReportDescriptorType, FA_REPORT_DESCRIPTOR_SIZE},
      D_ENDPOINT(USB_ENDPOINT_IN(pluggedEndpoint), USB_ENDPOINT_TYPE_INTERRUPT, FA_REPORT_SIZE, 1),
  };
  return USB_SendControl(0, &d, sizeof d);
}

int VendorHid::getDescriptor(USBSetup& setup) {
  if (setup.bmRequestType != REQUEST_DEVICETOHOST_STANDARD_INTERFACE) return 0;
  if (setup.wValueH != kReportDescriptorType || setup.wIndex != pluggedInterface) return 0;
  return USB_SendControl(TRANSFER_PGM, fa_report_descriptor, FA_REPORT_DESCRIPTOR_SIZE);
}

bool VendorHid::setup(USBSetup& setup) {
  if (setup.wIndex != pluggedInterface) return false;
  if (setup.bmRequestType == REQUEST_DEVICETOHOST_CLASS_INTERFACE) {
    if (setup.bRequest == kGetReport && setup.wValueH == kReportTypeFeature &&
        setup.wValueL == FA_FEATURE_REPORT_ID) {
      // The report id leads the data because the device uses numbered reports (HID 1.11, 7.2.1).
      USB_SendControl(0, feature_, FA_REPORT_SIZE);
      return true;
    }
    if (setup.bRequest == kGetIdle) {
      USB_SendControl(0, &idle_, 1);
      return true;
    }
    return false;  // anything else, GET_REPORT of the input report included, is stalled
  }
  if (setup.bmRequestType == REQUEST_HOSTTODEVICE_CLASS_INTERFACE) {
    if (setup.bRequest == kSetIdle) {
      idle_ = setup.wValueH;  // reports are sent on new data only; the value is just kept
      return true;
    }
    if (setup.bRequest == kSetProtocol) return true;  // report protocol is the only one
  }
  return false;
}

uint8_t VendorHid::getShortName(char* name) {
  // USBCore's buffer holds ISERIAL_MAX_LEN bytes with the terminating NUL it appends.
  const uint8_t n = strnlen(serial_, ISERIAL_MAX_LEN - 1);
  memcpy(name, serial_, n);
  return n;
}

bool VendorHid::can_send() {
  if (!USBDevice.configured()) return false;
  const uint8_t sreg = SREG;
  cli();
  UENUM = pluggedEndpoint;
  // RWAL: a bank is free; byte count 0: nothing half written in it.
  const bool free = (UEINTX & (1 << RWAL)) && UEBCLX == 0;
  SREG = sreg;
  return free;
}

bool VendorHid::send(const uint8_t* report) {
  if (!USBDevice.configured()) return false;
  const uint8_t sreg = SREG;
  cli();
  UENUM = pluggedEndpoint;
  bool sent = false;
  if ((UEINTX & (1 << RWAL)) && UEBCLX == 0) {
    for (uint8_t i = 0; i < FA_REPORT_SIZE; ++i) UEDATX = report[i];
    // Hand the bank to the USB controller (FIFOCON and TXINI cleared), as USBCore's ReleaseTX.
    // A 64-byte packet ends an interrupt transfer of 64 bytes: no zero-length packet follows.
    UEINTX = 0x3A;
    sent = true;
  }
  SREG = sreg;
  return sent;
}
