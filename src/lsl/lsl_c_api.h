#pragma once
// The part of liblsl's C API (lsl_c.h, liblsl >= 1.14) that forearm calls. The library comes in
// PyPI's pylsl wheel, which ships liblsl.so without its headers, so the declarations forearm
// uses are repeated here, with the same names, types and values as liblsl's own headers
// (include/lsl/{common,streaminfo,xml,outlet,inlet,resolver}.h of github.com/sccn/liblsl).
// Nothing here implements LSL: every function is liblsl's.

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LSL_IRREGULAR_RATE 0.0
#define LSL_FOREVER 32000000.0

typedef struct lsl_streaminfo_struct_* lsl_streaminfo;
typedef struct lsl_outlet_struct_* lsl_outlet;
typedef struct lsl_inlet_struct_* lsl_inlet;
typedef struct lsl_xml_ptr_struct_* lsl_xml_ptr;

typedef enum {
  cft_undefined = 0,
  cft_float32 = 1,
  cft_double64 = 2,
  cft_string = 3,
  cft_int32 = 4,
  cft_int16 = 5,
  cft_int8 = 6,
  cft_int64 = 7,
  _cft_maxval = 0x7f000000
} lsl_channel_format_t;

typedef enum {
  lsl_no_error = 0,
  lsl_timeout_error = -1,
  lsl_lost_error = -2,
  lsl_argument_error = -3,
  lsl_internal_error = -4,
  _lsl_error_code_maxval = 0x7f000000
} lsl_error_code_t;

// common.h
const char* lsl_last_error(void);
int32_t lsl_library_version(void);
const char* lsl_library_info(void);
double lsl_local_clock(void);
void lsl_destroy_string(char* s);

// streaminfo.h
lsl_streaminfo lsl_create_streaminfo(const char* name, const char* type, int32_t channel_count,
                                     double nominal_srate, lsl_channel_format_t channel_format,
                                     const char* source_id);
void lsl_destroy_streaminfo(lsl_streaminfo info);
lsl_streaminfo lsl_copy_streaminfo(lsl_streaminfo info);
const char* lsl_get_name(lsl_streaminfo info);
const char* lsl_get_type(lsl_streaminfo info);
int32_t lsl_get_channel_count(lsl_streaminfo info);
double lsl_get_nominal_srate(lsl_streaminfo info);
lsl_channel_format_t lsl_get_channel_format(lsl_streaminfo info);
const char* lsl_get_source_id(lsl_streaminfo info);
const char* lsl_get_uid(lsl_streaminfo info);
const char* lsl_get_hostname(lsl_streaminfo info);
lsl_xml_ptr lsl_get_desc(lsl_streaminfo info);
char* lsl_get_xml(lsl_streaminfo info);  // free with lsl_destroy_string

// xml.h
lsl_xml_ptr lsl_first_child(lsl_xml_ptr e);
lsl_xml_ptr lsl_next_sibling(lsl_xml_ptr e);
lsl_xml_ptr lsl_next_sibling_n(lsl_xml_ptr e, const char* name);
lsl_xml_ptr lsl_child(lsl_xml_ptr e, const char* name);
int32_t lsl_empty(lsl_xml_ptr e);
const char* lsl_name(lsl_xml_ptr e);
const char* lsl_child_value_n(lsl_xml_ptr e, const char* name);
lsl_xml_ptr lsl_append_child(lsl_xml_ptr e, const char* name);
lsl_xml_ptr lsl_append_child_value(lsl_xml_ptr e, const char* name, const char* value);

// outlet.h
lsl_outlet lsl_create_outlet(lsl_streaminfo info, int32_t chunk_size, int32_t max_buffered);
void lsl_destroy_outlet(lsl_outlet out);
int32_t lsl_push_sample_dtp(lsl_outlet out, const double* data, double timestamp,
                            int32_t pushthrough);
int32_t lsl_push_sample_strtp(lsl_outlet out, const char** data, double timestamp,
                              int32_t pushthrough);
int32_t lsl_push_chunk_dtnp(lsl_outlet out, const double* data, unsigned long data_elements,
                            const double* timestamps, int32_t pushthrough);
int32_t lsl_have_consumers(lsl_outlet out);
int32_t lsl_wait_for_consumers(lsl_outlet out, double timeout);

// inlet.h
lsl_inlet lsl_create_inlet(lsl_streaminfo info, int32_t max_buflen, int32_t max_chunklen,
                           int32_t recover);
void lsl_destroy_inlet(lsl_inlet in);
lsl_streaminfo lsl_get_fullinfo(lsl_inlet in, double timeout, int32_t* ec);
void lsl_open_stream(lsl_inlet in, double timeout, int32_t* ec);
double lsl_time_correction(lsl_inlet in, double timeout, int32_t* ec);
double lsl_time_correction_ex(lsl_inlet in, double* remote_time, double* uncertainty,
                              double timeout, int32_t* ec);
unsigned long lsl_pull_chunk_d(lsl_inlet in, double* data_buffer, double* timestamp_buffer,
                               unsigned long data_buffer_elements,
                               unsigned long timestamp_buffer_elements, double timeout,
                               int32_t* ec);
double lsl_pull_sample_str(lsl_inlet in, char** buffer, int32_t buffer_elements, double timeout,
                           int32_t* ec);
double lsl_pull_sample_d(lsl_inlet in, double* buffer, int32_t buffer_elements, double timeout,
                         int32_t* ec);
uint32_t lsl_samples_available(lsl_inlet in);

// resolver.h
int32_t lsl_resolve_all(lsl_streaminfo* buffer, uint32_t buffer_elements, double wait_time);
int32_t lsl_resolve_bypred(lsl_streaminfo* buffer, uint32_t buffer_elements, const char* pred,
                           int32_t minimum, double timeout);

#ifdef __cplusplus
}
#endif
