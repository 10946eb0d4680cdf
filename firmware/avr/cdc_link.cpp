#include "cdc_link.h"

#include <Arduino.h>
#include <avr/interrupt.h>
#include <string.h>

CdcLink::CdcLink(const char* serial) : PluggableUSBModule(0, 0, nullptr), serial_(serial) {
  PluggableUSB().plug(this);
}

int CdcLink::read() { return Serial.available() > 0 ? Serial.read() : -1; }

uint8_t CdcLink::write_some(const uint8_t* data, uint8_t n) {
  if (!USBDevice.configured() || !Serial.dtr()) return 0;
  const uint8_t sreg = SREG;
  cli();
  UENUM = CDC_TX;
  uint8_t i = 0;
  // RWAL: the bank in the CPU's hands has room.
  while (i < n && (UEINTX & (1 << RWAL))) {
    UEDATX = data[i++];
    // A full bank goes to the USB controller at once (FIFOCON and TXINI cleared, as USBCore's
    // ReleaseTX); the other bank, if free, takes the rest. No zero-length packet follows.
    if (!(UEINTX & (1 << RWAL))) UEINTX = 0x3A;
  }
  SREG = sreg;
  return i;
}

int CdcLink::getInterface(uint8_t*) { return 0; }
int CdcLink::getDescriptor(USBSetup&) { return 0; }
bool CdcLink::setup(USBSetup&) { return false; }

uint8_t CdcLink::getShortName(char* name) {
  // USBCore's buffer holds ISERIAL_MAX_LEN bytes with the terminating NUL it appends.
  const uint8_t n = strnlen(serial_, ISERIAL_MAX_LEN - 1);
  memcpy(name, serial_, n);
  return n;
}
