/* Build-time configuration of the reference firmware (protocol version 1 has no SET_REPORT:
 * rate and ranges are fixed by the build and announced in feature report 0x02). Override with
 * `make firmware FA_ODR_HZ=400 FA_ACCEL_RANGE_G=8 FA_EMG_CHANNELS=2`. */
#ifndef FOREARM_BOARD_CONFIG_H
#define FOREARM_BOARD_CONFIG_H

#ifndef FA_ODR_HZ
#define FA_ODR_HZ 1000
#endif
#ifndef FA_GYRO_RANGE_DPS
#define FA_GYRO_RANGE_DPS 2000
#endif
#ifndef FA_ACCEL_RANGE_G
#define FA_ACCEL_RANGE_G 4
#endif
/* sEMG envelope inputs fitted on A0 and A1 (0, 1 or 2). Off by default: an open analog pin
 * reads noise that would be announced as valid EMG. */
#ifndef FA_EMG_CHANNELS
#define FA_EMG_CHANNELS 0
#endif
/* ADC reference in mV: AVcc, 5 V on a Leonardo or 5 V Pro Micro. */
#ifndef FA_ADC_VREF_MV
#define FA_ADC_VREF_MV 5000
#endif
/* The link to the host: 0 the vendor HID interface (docs/hid_protocol.md), 1 frames of
 * docs/serial_protocol.md over USB CDC; the Makefile sets it from FA_LINK=hid|serial. */
#ifndef FA_LINK_SERIAL
#define FA_LINK_SERIAL 0
#endif
#define FA_FIRMWARE_MAJOR 1
#define FA_FIRMWARE_MINOR 0

#if FA_ODR_HZ != 100 && FA_ODR_HZ != 200 && FA_ODR_HZ != 400 && FA_ODR_HZ != 1000
#error "FA_ODR_HZ must be 100, 200, 400 or 1000 (rates the BMX055 gyroscope filter supports)"
#endif
#if FA_GYRO_RANGE_DPS != 125 && FA_GYRO_RANGE_DPS != 250 && FA_GYRO_RANGE_DPS != 500 && \
    FA_GYRO_RANGE_DPS != 1000 && FA_GYRO_RANGE_DPS != 2000
#error "FA_GYRO_RANGE_DPS must be 125, 250, 500, 1000 or 2000"
#endif
#if FA_ACCEL_RANGE_G != 2 && FA_ACCEL_RANGE_G != 4 && FA_ACCEL_RANGE_G != 8 && \
    FA_ACCEL_RANGE_G != 16
#error "FA_ACCEL_RANGE_G must be 2, 4, 8 or 16"
#endif
#if FA_EMG_CHANNELS < 0 || FA_EMG_CHANNELS > 2
#error "FA_EMG_CHANNELS must be 0, 1 or 2"
#endif

#endif
