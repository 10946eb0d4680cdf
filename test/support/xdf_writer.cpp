#include "support/xdf_writer.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace forearm::test {

namespace {

void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(char((v >> (8 * i)) & 0xFF));
}

void put_double(std::string& out, double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  put_le(out, bits, 8);
}

void put_value(std::string& out, const std::string& format, double v) {
  if (format == "float32") {
    const float f = float(v);
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_le(out, bits, 4);
  } else if (format == "double64") {
    put_double(out, v);
  } else if (format == "int8") {
    put_le(out, uint64_t(int64_t(v)), 1);
  } else if (format == "int16") {
    put_le(out, uint64_t(int64_t(v)), 2);
  } else if (format == "int32") {
    put_le(out, uint64_t(int64_t(v)), 4);
  } else if (format == "int64") {
    put_le(out, uint64_t(int64_t(v)), 8);
  } else {
    throw std::invalid_argument("XdfWriter: no numeric format '" + format + "'");
  }
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

}  // namespace

XdfWriter::XdfWriter(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {
  if (!f_) throw std::runtime_error("XdfWriter: cannot create " + path);
  std::fwrite("XDF:", 1, 4, f_);
  pos_ = 4;
  ends_.push_back(pos_);
  chunk(1, "<?xml version=\"1.0\"?><info><version>1.0</version></info>");
}

XdfWriter::~XdfWriter() { close(); }

void XdfWriter::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

std::string XdfWriter::varlen(uint64_t v) const {
  int n = length_bytes_;
  if (n == 0) n = v < 256 ? 1 : v <= 0xFFFFFFFFull ? 4 : 8;
  if ((n == 1 && v >= 256) || (n == 4 && v > 0xFFFFFFFFull)) {
    throw std::invalid_argument("XdfWriter: " + std::to_string(v) + " does not fit " +
                                std::to_string(n) + " bytes");
  }
  std::string out(1, char(n));
  put_le(out, v, n);
  return out;
}

void XdfWriter::chunk(uint16_t tag, const std::string& content) {
  std::string out = varlen(content.size() + 2);
  put_le(out, tag, 2);
  out += content;
  std::fwrite(out.data(), 1, out.size(), f_);
  pos_ += int64_t(out.size());
  ends_.push_back(pos_);
}

void XdfWriter::raw_chunk(uint16_t tag, const std::string& content) { chunk(tag, content); }

void XdfWriter::stream_header(const XdfStreamSpec& s) {
  std::string c;
  put_le(c, s.id, 4);
  c += "<?xml version=\"1.0\"?>\n<info>\n  <name>" + s.name + "</name>\n  <type>" + s.type +
       "</type>\n  <channel_count>" + std::to_string(s.channels) +
       "</channel_count>\n  <nominal_srate>" + number(s.srate) +
       "</nominal_srate>\n  <channel_format>" + s.format + "</channel_format>\n  <source_id>" +
       s.source_id +
       "</source_id>\n  <version>1.1000000000000001</version>\n  <created_at>1234.5</created_at>\n"
       "  <uid>0f2d1e3c</uid>\n  <session_id>default</session_id>\n  <hostname>lab</hostname>\n  "
       "<desc>";
  if (!s.labels_units.empty()) {
    c += "\n    <channels>";
    for (const auto& [label, unit] : s.labels_units) {
      c += "\n      <channel><label>" + label + "</label><unit>" + unit + "</unit><type>" + s.type +
           "</type></channel>";
    }
    c += "\n    </channels>\n  ";
  }
  c += "<acquisition><manufacturer>test</manufacturer></acquisition></desc>\n</info>\n";
  chunk(2, c);
}

void XdfWriter::samples(const XdfStreamSpec& s, const std::vector<double>& t,
                        const std::vector<bool>& stamped, const std::vector<double>& values) {
  std::string c;
  put_le(c, s.id, 4);
  c += varlen(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    if (stamped[k]) {
      c.push_back(8);
      put_double(c, t[k]);
    } else {
      c.push_back(0);
    }
    for (int ch = 0; ch < s.channels; ++ch)
      put_value(c, s.format, values[k * size_t(s.channels) + size_t(ch)]);
  }
  chunk(3, c);
}

void XdfWriter::string_samples(const XdfStreamSpec& s, const std::vector<double>& t,
                               const std::vector<std::string>& values) {
  std::string c;
  put_le(c, s.id, 4);
  c += varlen(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    c.push_back(8);
    put_double(c, t[k]);
    for (int ch = 0; ch < s.channels; ++ch) {
      const std::string& v = values[k * size_t(s.channels) + size_t(ch)];
      c += varlen(v.size());
      c += v;
    }
  }
  chunk(3, c);
}

void XdfWriter::clock_offset(uint32_t id, double collection_time_s, double offset_s) {
  std::string c;
  put_le(c, id, 4);
  put_double(c, collection_time_s);
  put_double(c, offset_s);
  chunk(4, c);
}

void XdfWriter::boundary() {
  // LabRecorder's boundary UUID.
  static const unsigned char uuid[16] = {0x43, 0xA5, 0x46, 0xDC, 0xCB, 0xF5, 0x41, 0x0F,
                                         0xB3, 0x0E, 0xD5, 0x46, 0x73, 0x83, 0xCB, 0xE4};
  chunk(5, std::string(reinterpret_cast<const char*>(uuid), 16));
}

void XdfWriter::footer(uint32_t id, double first_t, double last_t, int64_t count) {
  std::string c;
  put_le(c, id, 4);
  c += "<?xml version=\"1.0\"?>\n<info>\n  <first_timestamp>" + number(first_t) +
       "</first_timestamp>\n  <last_timestamp>" + number(last_t) +
       "</last_timestamp>\n  <sample_count>" + std::to_string(count) + "</sample_count>\n</info>\n";
  chunk(6, c);
}

}  // namespace forearm::test
