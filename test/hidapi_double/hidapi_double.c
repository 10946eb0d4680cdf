/* A test double of the hidapi C library (the functions src/acquisition/hidapi_transport.cpp
 * calls, with hidapi's own signatures from <hidapi/hidapi.h>), loaded into the unmodified
 * forearm-acquire with LD_PRELOAD. It serves one scripted forearm board, so the host's hidapi
 * code runs through open, feature report, streaming, timeouts, an unplug and the replug the way
 * it does with a real board; the reports are encoded by the firmware's own encoder.
 *
 * FOREARM_HIDAPI_DOUBLE_SCRIPT names the script, one command a line ('#' starts a comment):
 *   device SERIAL                 the USB serial (iSerialNumber) enumeration shows
 *   feature GYRO_DPS ACCEL_G GYRO_BITS ACCEL_BITS SPR ODR_HZ FW_MAJ FW_MIN EMG_LSB_NV EMG_CH SERIAL
 *   report FLAGS N  S1 [S2]       an input report with N samples; each sample is 15 numbers:
 *                                 counter t_us gx gy gz ax ay az mx my mz temp flags emg0 emg1
 *   pause SECONDS                 nothing is sent (reads time out and return 0)
 *   unplug SECONDS                reads fail (-1), enumeration and open find nothing, then the
 *                                 board is back and the script goes on
 * A report is released N/ODR seconds after the one before (the time its samples take to
 * measure), counting from the first read; after the script reads time out for ever.
 * FOREARM_HIDAPI_DOUBLE_LOG, if set, gets one line a report when it is released:
 *   COUNTER_OF_FIRST_SAMPLE RELEASE_TIME_US (CLOCK_REALTIME, the scheduled release) */
#define _POSIX_C_SOURCE 200809L
#include <hidapi/hidapi.h>

#include "protocol/forearm_hid_report.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <wchar.h>

struct hid_device_ {
  int unplugged; /* this handle saw the unplug: it stays dead, as a hidraw fd does */
};

enum kind { REPORT, PAUSE, UNPLUG };

struct event {
  enum kind kind;
  double seconds; /* pause/unplug length; for a report, the time its samples take */
  uint8_t bytes[FA_REPORT_SIZE];
  unsigned first_counter;
};

static struct {
  int loaded;
  char usb_serial[64];
  uint8_t feature[FA_REPORT_SIZE];
  double odr_hz;
  struct event* events;
  size_t n_events, next;
  int started;
  double t_next;       /* monotonic time the next event is due */
  double unplug_until; /* monotonic; 0 when plugged in */
  FILE* log;
  const wchar_t* error;
} g;

static double mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double real_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void sleep_until(double t) {
  const double d = t - mono_s();
  if (d <= 0) return;
  struct timespec ts;
  ts.tv_sec = (time_t)d;
  ts.tv_nsec = (long)((d - (double)ts.tv_sec) * 1e9);
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {}
}

static void die(const char* path, int line, const char* what) {
  fprintf(stderr, "hidapi double: %s line %d: %s\n", path, line, what);
  exit(2);
}

static long number(char** p, const char* path, int line) {
  char* end;
  const long v = strtol(*p, &end, 0);
  if (end == *p) die(path, line, "expected a number");
  *p = end;
  return v;
}

static void load(void) {
  if (g.loaded) return;
  g.loaded = 1;
  g.error = L"hidapi double: no error";
  const char* path = getenv("FOREARM_HIDAPI_DOUBLE_SCRIPT");
  if (path == NULL) return; /* no board */
  FILE* f = fopen(path, "r");
  if (f == NULL) die(path, 0, "cannot open");
  const char* log = getenv("FOREARM_HIDAPI_DOUBLE_LOG");
  if (log != NULL && (g.log = fopen(log, "w")) == NULL) die(log, 0, "cannot write");
  char buf[4096];
  int line = 0;
  size_t cap = 0;
  while (fgets(buf, sizeof buf, f) != NULL) {
    ++line;
    char* hash = strchr(buf, '#');
    if (hash) *hash = '\0';
    char word[32];
    int used = 0;
    if (sscanf(buf, "%31s%n", word, &used) != 1) continue;
    char* p = buf + used;
    if (strcmp(word, "device") == 0) {
      if (sscanf(p, "%63s", g.usb_serial) != 1) die(path, line, "device: expected a serial");
      continue;
    }
    if (strcmp(word, "feature") == 0) {
      fa_config c;
      memset(&c, 0, sizeof c);
      c.gyro_range_dps = (uint16_t)number(&p, path, line);
      c.accel_range_g = (uint8_t)number(&p, path, line);
      c.gyro_bits = (uint8_t)number(&p, path, line);
      c.accel_bits = (uint8_t)number(&p, path, line);
      c.samples_per_report = (uint8_t)number(&p, path, line);
      c.odr_hz = (uint16_t)number(&p, path, line);
      c.firmware_major = (uint8_t)number(&p, path, line);
      c.firmware_minor = (uint8_t)number(&p, path, line);
      c.emg_lsb_nv = (uint32_t)number(&p, path, line);
      c.emg_channels = (uint8_t)number(&p, path, line);
      if (sscanf(p, "%31s", c.serial) != 1) die(path, line, "feature: expected a serial last");
      g.odr_hz = c.odr_hz;
      fa_encode_feature_report(g.feature, &c);
      continue;
    }
    if (g.n_events == cap) {
      cap = cap ? 2 * cap : 256;
      g.events = realloc(g.events, cap * sizeof *g.events);
      if (g.events == NULL) die(path, line, "out of memory");
    }
    struct event* e = &g.events[g.n_events];
    memset(e, 0, sizeof *e);
    if (strcmp(word, "report") == 0) {
      fa_sample s[FA_MAX_SAMPLES_PER_REPORT];
      const uint8_t flags = (uint8_t)number(&p, path, line);
      const long n = number(&p, path, line);
      if (n < 1 || n > (long)FA_MAX_SAMPLES_PER_REPORT) die(path, line, "report: 1 or 2 samples");
      if (g.odr_hz <= 0) die(path, line, "report before feature");
      for (long i = 0; i < n; ++i) {
        s[i].counter = (uint16_t)number(&p, path, line);
        s[i].timestamp_us = (uint32_t)strtoul(p, &p, 0);
        for (int a = 0; a < 3; ++a) s[i].gyro[a] = (int16_t)number(&p, path, line);
        for (int a = 0; a < 3; ++a) s[i].accel[a] = (int16_t)number(&p, path, line);
        for (int a = 0; a < 3; ++a) s[i].mag[a] = (int16_t)number(&p, path, line);
        s[i].temperature = (int8_t)number(&p, path, line);
        s[i].flags = (uint8_t)number(&p, path, line);
        s[i].emg[0] = (uint16_t)number(&p, path, line);
        s[i].emg[1] = (uint16_t)number(&p, path, line);
      }
      e->kind = REPORT;
      e->seconds = (double)n / g.odr_hz;
      e->first_counter = s[0].counter;
      fa_encode_input_report(e->bytes, s, (uint8_t)n, flags);
    } else if (strcmp(word, "pause") == 0 || strcmp(word, "unplug") == 0) {
      e->kind = word[0] == 'p' ? PAUSE : UNPLUG;
      if (sscanf(p, "%lf", &e->seconds) != 1 || e->seconds < 0) die(path, line, "expected seconds");
    } else {
      die(path, line, "unknown command (device, feature, report, pause, unplug)");
    }
    ++g.n_events;
  }
  fclose(f);
}

static int plugged(void) {
  load();
  if (g.usb_serial[0] == '\0' && g.feature[0] == 0) return 0;
  if (g.unplug_until > 0 && mono_s() < g.unplug_until) return 0;
  return 1;
}

int HID_API_EXPORT HID_API_CALL hid_init(void) {
  load();
  return 0;
}

int HID_API_EXPORT HID_API_CALL hid_exit(void) { return 0; }

static wchar_t* widen(const char* s) {
  const size_t n = strlen(s);
  wchar_t* w = calloc(n + 1, sizeof *w);
  for (size_t i = 0; i < n; ++i) w[i] = (wchar_t)(unsigned char)s[i];
  return w;
}

struct hid_device_info HID_API_EXPORT* HID_API_CALL hid_enumerate(unsigned short vendor_id,
                                                                  unsigned short product_id) {
  if (!plugged()) return NULL;
  if ((vendor_id != 0 && vendor_id != FA_VENDOR_ID) ||
      (product_id != 0 && product_id != FA_PRODUCT_ID))
    return NULL;
  struct hid_device_info* d = calloc(1, sizeof *d);
  d->path = strdup("/dev/hidraw-double");
  d->vendor_id = FA_VENDOR_ID;
  d->product_id = FA_PRODUCT_ID;
  d->serial_number = widen(g.usb_serial);
  d->release_number = 0x0100;
  d->manufacturer_string = widen("forearm lab");
  d->product_string = widen("forearm IMU");
  d->usage_page = 0xFF00;
  d->usage = 0x01;
  d->interface_number = 0;
  d->bus_type = HID_API_BUS_USB;
  return d;
}

void HID_API_EXPORT HID_API_CALL hid_free_enumeration(struct hid_device_info* devs) {
  while (devs != NULL) {
    struct hid_device_info* next = devs->next;
    free(devs->path);
    free(devs->serial_number);
    free(devs->manufacturer_string);
    free(devs->product_string);
    free(devs);
    devs = next;
  }
}

HID_API_EXPORT hid_device* HID_API_CALL hid_open_path(const char* path) {
  if (!plugged() || strcmp(path, "/dev/hidraw-double") != 0) {
    g.error = L"No such device";
    return NULL;
  }
  if (g.unplug_until > 0) {
    /* Replugged: the samples measured while away are lost on the board; the next one is
     * measured from now. */
    g.t_next = mono_s();
    g.unplug_until = 0;
  }
  return calloc(1, sizeof(hid_device));
}

void HID_API_EXPORT HID_API_CALL hid_close(hid_device* dev) { free(dev); }

int HID_API_EXPORT HID_API_CALL hid_get_feature_report(hid_device* dev, unsigned char* data,
                                                       size_t length) {
  if (dev->unplugged || !plugged()) {
    g.error = L"No such device";
    return -1;
  }
  /* hidapi: data[0] is the report id asked for; the answer includes it. */
  if (length < 1 || data[0] != FA_FEATURE_REPORT_ID) {
    g.error = L"Broken pipe";
    return -1;
  }
  const size_t n = length < FA_REPORT_SIZE ? length : FA_REPORT_SIZE;
  memcpy(data, g.feature, n);
  return (int)n;
}

int HID_API_EXPORT HID_API_CALL hid_read_timeout(hid_device* dev, unsigned char* data,
                                                 size_t length, int milliseconds) {
  if (dev->unplugged) {
    g.error = L"No such device";
    return -1;
  }
  const double now = mono_s();
  if (!g.started) {
    g.started = 1;
    g.t_next = now;
  }
  for (;;) {
    if (g.next >= g.n_events) { /* the script is over: a silent board */
      if (milliseconds > 0) sleep_until(now + milliseconds * 1e-3);
      return 0;
    }
    struct event* e = &g.events[g.next];
    const double due = g.t_next + (e->kind == REPORT ? e->seconds : 0.0);
    const double limit = milliseconds < 0 ? 1e300 : now + milliseconds * 1e-3;
    if (due > limit) {
      sleep_until(limit);
      return 0;
    }
    sleep_until(due);
    ++g.next;
    if (e->kind == PAUSE) {
      g.t_next = due + e->seconds;
      continue;
    }
    if (e->kind == UNPLUG) {
      dev->unplugged = 1;
      g.unplug_until = mono_s() + e->seconds;
      g.error = L"No such device";
      return -1;
    }
    g.t_next = due;
    if (g.log != NULL) {
      fprintf(g.log, "%u %.0f\n", e->first_counter, (real_s() - (mono_s() - due)) * 1e6);
      fflush(g.log);
    }
    const size_t n = length < FA_REPORT_SIZE ? length : FA_REPORT_SIZE;
    memcpy(data, e->bytes, n);
    return (int)n;
  }
}

HID_API_EXPORT const wchar_t* HID_API_CALL hid_error(hid_device* dev) {
  (void)dev;
  return g.error;
}
