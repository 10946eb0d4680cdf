#include "streams/xdf_file.hpp"

#include "common/enum_names.hpp"
#include "common/text.hpp"

#include <expat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace forearm {

namespace {

enum Tag : uint16_t {
  kFileHeader = 1,
  kStreamHeader = 2,
  kSamples = 3,
  kClockOffset = 4,
  kBoundary = 5,
  kStreamFooter = 6
};

const char* tag_name(uint16_t tag) {
  switch (tag) {
    case kFileHeader:
      return "FileHeader";
    case kStreamHeader:
      return "StreamHeader";
    case kSamples:
      return "Samples";
    case kClockOffset:
      return "ClockOffset";
    case kBoundary:
      return "Boundary";
    case kStreamFooter:
      return "StreamFooter";
  }
  return "unknown tag";
}

// ---- a few bytes at a time, knowing where we are ------------------------------------------

class ByteFile {
 public:
  explicit ByteFile(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "rb")) {
    if (!f_) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
    std::fseek(f_, 0, SEEK_END);
    size_ = std::ftell(f_);
    std::fseek(f_, 0, SEEK_SET);
  }
  ~ByteFile() { std::fclose(f_); }
  ByteFile(const ByteFile&) = delete;
  ByteFile& operator=(const ByteFile&) = delete;

  int64_t pos() const { return pos_; }
  int64_t size() const { return size_; }
  bool at_end() const { return pos_ >= size_; }
  // Reads n bytes; false when the file ends first (nothing is consumed then).
  bool read(void* out, size_t n) {
    if (pos_ + int64_t(n) > size_) return false;
    if (std::fread(out, 1, n, f_) != n) {
      throw std::runtime_error("'" + path_ + "': read error at byte " + std::to_string(pos_) +
                               ": " + std::strerror(errno));
    }
    pos_ += int64_t(n);
    return true;
  }
  void seek(int64_t to) {
    if (std::fseek(f_, long(to), SEEK_SET) != 0) {
      throw std::runtime_error("'" + path_ + "': cannot seek to byte " + std::to_string(to));
    }
    pos_ = to;
  }

 private:
  std::string path_;
  std::FILE* f_;
  int64_t size_ = 0, pos_ = 0;
};

uint64_t le(const unsigned char* b, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[i];
  return v;
}

double le_double(const unsigned char* b) {
  const uint64_t bits = le(b, 8);
  double d;
  std::memcpy(&d, &bits, 8);
  return d;
}

// The chunk being read: errors name it.
struct ChunkPlace {
  const std::string* path;
  int64_t index = 0;  // 1-based
  int64_t start = 0;  // byte offset of its length field
  int64_t end = 0;    // first byte after it
  uint16_t tag = 0;
  int64_t stream = -1;

  std::string where() const {
    std::string w = "'" + *path + "': chunk " + std::to_string(index);
    if (tag)
      w += std::string(" (") + tag_name(tag) +
           (stream >= 0 ? ", stream " + std::to_string(stream) : "") + ")";
    return w + " at byte " + std::to_string(start);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(where() + ": " + what);
  }
};

// Bytes inside the chunk, never past its end.
void read_in(ByteFile& f, const ChunkPlace& c, void* out, size_t n, const char* what) {
  if (f.pos() + int64_t(n) > c.end) {
    c.fail(std::string(what) + " at byte " + std::to_string(f.pos()) +
           " runs past the chunk's end (byte " + std::to_string(c.end) + ")");
  }
  f.read(out, n);
}

// [NumBytes: 1, 4 or 8][value]; `limit` bounds where it may end.
uint64_t read_varlen(ByteFile& f, const ChunkPlace& c, int64_t limit, const char* what) {
  const int64_t at = f.pos();
  unsigned char nb;
  if (at + 1 > limit || !f.read(&nb, 1)) {
    c.fail(std::string(what) + ": the " + (limit == f.size() ? "file" : "chunk") +
           " ends at byte " + std::to_string(at));
  }
  if (nb != 1 && nb != 4 && nb != 8) {
    c.fail(std::string(what) + " at byte " + std::to_string(at) + " has a length field of " +
           std::to_string(nb) + " bytes (expected 1, 4 or 8)");
  }
  unsigned char b[8];
  if (f.pos() + nb > limit || !f.read(b, nb)) {
    c.fail(std::string(what) + " at byte " + std::to_string(at) + ": the " + std::to_string(nb) +
           "-byte value runs past " +
           (limit == f.size() ? "the end of the file" : "the chunk's end"));
  }
  return le(b, nb);
}

// Reads the next chunk's length and tag; false at the end of the file.
bool next_chunk(ByteFile& f, ChunkPlace& c, int64_t index) {
  if (f.at_end()) return false;
  c.index = index;
  c.start = f.pos();
  c.tag = 0;
  c.stream = -1;
  c.end = f.size();
  const uint64_t length = read_varlen(f, c, f.size(), "chunk length");
  if (length < 2) c.fail("chunk length " + std::to_string(length) + " is shorter than its tag");
  const int64_t body = f.pos();
  if (length > uint64_t(f.size() - body)) {
    c.fail("the chunk claims " + std::to_string(length) + " bytes, but the file ends after " +
           std::to_string(f.size() - body) + " (truncated?)");
  }
  c.end = body + int64_t(length);
  unsigned char t[2];
  f.read(t, 2);
  c.tag = uint16_t(le(t, 2));
  return true;
}

uint32_t read_stream_id(ByteFile& f, ChunkPlace& c) {
  unsigned char b[4];
  read_in(f, c, b, 4, "stream id");
  c.stream = int64_t(le(b, 4));
  return uint32_t(c.stream);
}

// ---- the header XML, through expat --------------------------------------------------------

struct XmlNode {
  std::string name, text;
  std::vector<XmlNode> children;
  const XmlNode* child(const std::string& n) const {
    for (const auto& c : children) {
      if (c.name == n) return &c;
    }
    return nullptr;
  }
  std::string text_of(const std::string& n) const {
    const XmlNode* c = child(n);
    return c ? c->text : std::string();
  }
};

struct XmlBuild {
  XmlNode root;
  std::vector<XmlNode*> open;
};

XmlNode parse_xml(const std::string& text, const ChunkPlace& c) {
  XmlBuild b;
  XML_Parser p = XML_ParserCreate("UTF-8");
  if (!p) throw std::runtime_error("out of memory creating the XML parser");
  XML_SetUserData(p, &b);
  XML_SetElementHandler(
      p,
      [](void* ud, const XML_Char* name, const XML_Char**) {
        auto& b = *static_cast<XmlBuild*>(ud);
        XmlNode* parent = b.open.empty() ? nullptr : b.open.back();
        if (!parent) {
          b.root.name = name;
          b.open.push_back(&b.root);
        } else {
          parent->children.push_back(XmlNode{name, {}, {}});
          b.open.push_back(&parent->children.back());
        }
      },
      [](void* ud, const XML_Char*) { static_cast<XmlBuild*>(ud)->open.pop_back(); });
  XML_SetCharacterDataHandler(p, [](void* ud, const XML_Char* s, int len) {
    auto& b = *static_cast<XmlBuild*>(ud);
    if (!b.open.empty()) b.open.back()->text.append(s, size_t(len));
  });
  const bool ok = XML_Parse(p, text.data(), int(text.size()), 1) == XML_STATUS_OK;
  std::string err;
  if (!ok) {
    err = std::string(XML_ErrorString(XML_GetErrorCode(p))) + " at XML line " +
          std::to_string(XML_GetCurrentLineNumber(p)) + ", column " +
          std::to_string(XML_GetCurrentColumnNumber(p));
  }
  XML_ParserFree(p);
  if (!ok) c.fail("the header XML is not well-formed: " + err);
  return std::move(b.root);
}

double parse_number(const std::string& raw, const std::string& field, const ChunkPlace& c) {
  const std::string s = trim(raw);
  char* end = nullptr;
  errno = 0;
  const double v = s.empty() ? NAN : std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    c.fail("info/" + field + " '" + raw + "' is not a number");
  }
  return v;
}

XdfFormat parse_format(const std::string& raw, const ChunkPlace& c) {
  const std::string s = trim(raw);
  static const XdfFormat all[] = {XdfFormat::kFloat32, XdfFormat::kDouble64, XdfFormat::kInt8,
                                  XdfFormat::kInt16,   XdfFormat::kInt32,    XdfFormat::kInt64,
                                  XdfFormat::kString};
  for (XdfFormat f : all) {
    if (s == xdf_format_name(f)) return f;
  }
  c.fail("info/channel_format '" + raw +
         "' is not one of float32, double64, int8, int16, int32, int64, string");
}

void parse_stream_header(XdfStream& s, const std::string& xml, const ChunkPlace& c) {
  const XmlNode root = parse_xml(xml, c);
  if (root.name != "info") c.fail("the header XML's root is <" + root.name + ">, expected <info>");
  s.name = trim(root.text_of("name"));
  s.type = trim(root.text_of("type"));
  s.source_id = trim(root.text_of("source_id"));
  const double count = parse_number(root.text_of("channel_count"), "channel_count", c);
  if (!(count >= 1 && count <= 1e6) || count != std::floor(count)) {
    c.fail("info/channel_count '" + root.text_of("channel_count") +
           "' is not a positive whole number");
  }
  s.channel_count = int(count);
  s.nominal_srate = parse_number(root.text_of("nominal_srate"), "nominal_srate", c);
  if (s.nominal_srate < 0) c.fail("info/nominal_srate is negative");
  s.format = parse_format(root.text_of("channel_format"), c);
  const XmlNode* desc = root.child("desc");
  const XmlNode* chans = desc ? desc->child("channels") : nullptr;
  if (chans) {
    for (const auto& ch : chans->children) {
      if (ch.name != "channel") continue;
      s.channels.push_back(
          {trim(ch.text_of("label")), trim(ch.text_of("unit")), trim(ch.text_of("type"))});
    }
    // Metadata that does not describe every channel describes none usefully.
    if (int(s.channels.size()) != s.channel_count) s.channels.clear();
  }
}

int value_size(XdfFormat f) {
  switch (f) {
    case XdfFormat::kFloat32:
      return 4;
    case XdfFormat::kDouble64:
      return 8;
    case XdfFormat::kInt8:
      return 1;
    case XdfFormat::kInt16:
      return 2;
    case XdfFormat::kInt32:
      return 4;
    case XdfFormat::kInt64:
      return 8;
    case XdfFormat::kString:
      return 0;
  }
  return 0;
}

double decode_value(XdfFormat f, const unsigned char* b) {
  switch (f) {
    case XdfFormat::kFloat32: {
      const uint32_t bits = uint32_t(le(b, 4));
      float v;
      std::memcpy(&v, &bits, 4);
      return double(v);
    }
    case XdfFormat::kDouble64:
      return le_double(b);
    case XdfFormat::kInt8:
      return double(int8_t(b[0]));
    case XdfFormat::kInt16:
      return double(int16_t(uint16_t(le(b, 2))));
    case XdfFormat::kInt32:
      return double(int32_t(uint32_t(le(b, 4))));
    case XdfFormat::kInt64:
      return double(int64_t(le(b, 8)));
    case XdfFormat::kString:
      break;
  }
  return NAN;
}

std::string format_rate(double hz) {
  std::ostringstream o;
  o << hz;
  return o.str();
}

}  // namespace

constexpr EnumNames<XdfFormat, 7> kXdfFormatNames{{{XdfFormat::kFloat32, "float32"},
                                                   {XdfFormat::kDouble64, "double64"},
                                                   {XdfFormat::kInt8, "int8"},
                                                   {XdfFormat::kInt16, "int16"},
                                                   {XdfFormat::kInt32, "int32"},
                                                   {XdfFormat::kInt64, "int64"},
                                                   {XdfFormat::kString, "string"}}};

const char* xdf_format_name(XdfFormat f) { return enum_name(kXdfFormatNames, f); }

std::string XdfStream::describe() const {
  return "id " + std::to_string(id) + " '" + name + "' (type " + (type.empty() ? "none" : type) +
         ", " + std::to_string(channel_count) + " x " + xdf_format_name(format) + ", " +
         (nominal_srate > 0 ? format_rate(nominal_srate) + " Hz" : std::string("irregular")) +
         ", " + std::to_string(samples) + " samples)";
}

const XdfStream* XdfFile::find(uint32_t id) const {
  for (const auto& s : streams) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

XdfFile probe_xdf(const std::string& path) {
  ByteFile f(path);
  XdfFile file;
  file.path = path;
  file.size = f.size();
  char magic[4];
  if (!f.read(magic, 4) || std::memcmp(magic, "XDF:", 4) != 0) {
    throw std::runtime_error("'" + path + "': not an XDF file (it does not start with \"XDF:\")");
  }
  ChunkPlace c;
  c.path = &path;
  int64_t index = 0;
  while (next_chunk(f, c, ++index)) {
    switch (c.tag) {
      case kFileHeader: {
        std::string xml(size_t(c.end - f.pos()), '\0');
        read_in(f, c, xml.data(), xml.size(), "header XML");
        parse_xml(xml, c);
        break;
      }
      case kStreamHeader: {
        XdfStream s;
        s.id = read_stream_id(f, c);
        if (file.find(s.id)) c.fail("a second header for stream " + std::to_string(s.id));
        std::string xml(size_t(c.end - f.pos()), '\0');
        read_in(f, c, xml.data(), xml.size(), "header XML");
        parse_stream_header(s, xml, c);
        file.streams.push_back(std::move(s));
        break;
      }
      case kSamples:
      case kClockOffset:
      case kStreamFooter: {
        const uint32_t id = read_stream_id(f, c);
        auto it = std::find_if(file.streams.begin(), file.streams.end(),
                               [&](const XdfStream& s) { return s.id == id; });
        if (it == file.streams.end())
          c.fail("stream " + std::to_string(id) + " has no StreamHeader before it");
        if (c.tag == kSamples) {
          const uint64_t n = read_varlen(f, c, c.end, "sample count");
          // Each sample takes at least its timestamp byte (and a byte per string channel).
          if (n > uint64_t(c.end - f.pos())) {
            c.fail("claims " + std::to_string(n) + " samples in " +
                   std::to_string(c.end - f.pos()) + " bytes");
          }
          it->samples += int64_t(n);
          ++it->chunks;
        } else if (c.tag == kClockOffset) {
          if (c.end - f.pos() != 16) {
            c.fail("has " + std::to_string(c.end - f.pos()) +
                   " bytes after the stream id, expected 16 (two doubles)");
          }
          unsigned char b[16];
          read_in(f, c, b, 16, "clock offset");
          XdfClockOffset o{le_double(b), le_double(b + 8)};
          if (!std::isfinite(o.collection_time_s) || !std::isfinite(o.offset_s))
            c.fail("clock offset is not finite");
          it->clock_offsets.push_back(o);
        } else {
          it->footer = true;
        }
        break;
      }
      default:
        break;  // Boundary and unknown tags: skipped, as the spec asks of readers
    }
    f.seek(c.end);
  }
  file.chunks = index - 1;
  for (auto& s : file.streams) {
    const auto& o = s.clock_offsets;
    if (o.empty()) continue;
    const auto ranges = xdf_clock_segments(o);
    for (size_t i = 0; i < ranges.size(); ++i) {
      const auto [first, last] = ranges[i];
      XdfStream::ClockSegment seg;
      const auto ab = first == last
                          ? std::make_pair(o[first].offset_s, 0.0)
                          : xdf_clock_fit({o.begin() + long(first), o.begin() + long(last) + 1});
      seg.a = ab.first;
      seg.b = ab.second;
      seg.end_time_s = o[last].collection_time_s;
      seg.next_start_s = i + 1 < ranges.size() ? o[ranges[i + 1].first].collection_time_s : 0.0;
      s.clock_segments.push_back(seg);
    }
  }
  return file;
}

// ---- samples ------------------------------------------------------------------------------

struct XdfSampleReader::State {
  explicit State(const std::string& p) : path(p), file(p) {}
  std::string path;
  ByteFile file;
  XdfStream stream;
  ChunkPlace chunk;
  int64_t chunk_index = 0;
  uint64_t left = 0;  // samples still to decode in the current chunk
  bool started = false, done = false;
  double last_raw_t = 0.0;  // pyxdf's last_timestamp: raw, before the clock correction
  size_t segment = 0;       // the clock segment of the last sample
  std::vector<unsigned char> buf;

  // To the next Samples chunk of this stream; false at the end of the file.
  bool next_samples_chunk() {
    if (started) {
      if (file.pos() != chunk.end) {
        chunk.fail(std::to_string(chunk.end - file.pos()) +
                   " bytes left over after its samples (corrupt?)");
      }
    } else {
      file.seek(4);
      started = true;
    }
    while (next_chunk(file, chunk, ++chunk_index)) {
      if (chunk.tag == kSamples && chunk.end - file.pos() >= 4) {
        const uint32_t id = read_stream_id(file, chunk);
        if (id == stream.id) {
          left = read_varlen(file, chunk, chunk.end, "sample count");
          if (left > 0) return true;
        }
      }
      file.seek(chunk.end);
    }
    return false;
  }
};

XdfSampleReader::XdfSampleReader(const XdfFile& file, uint32_t stream_id)
    : state_(std::make_unique<State>(file.path)) {
  const XdfStream* s = file.find(stream_id);
  if (!s)
    throw std::invalid_argument("'" + file.path + "' has no stream " + std::to_string(stream_id));
  state_->stream = *s;
  state_->chunk.path = &state_->path;
  state_->buf.resize(size_t(std::max(1, value_size(s->format))) * size_t(s->channel_count));
}

XdfSampleReader::~XdfSampleReader() = default;

std::string XdfSampleReader::where() const { return state_->chunk.where(); }

int64_t XdfSampleReader::read(XdfSamples& out, int64_t max_samples) {
  State& st = *state_;
  const XdfStream& s = st.stream;
  const double tdiff = s.nominal_srate > 0 ? 1.0 / s.nominal_srate : 0.0;
  ByteFile& f = st.file;
  int64_t n = 0;
  while (n < max_samples && !st.done) {
    if (st.left == 0 && !st.next_samples_chunk()) {
      st.done = true;
      break;
    }
    unsigned char ts_bytes;
    read_in(f, st.chunk, &ts_bytes, 1, "timestamp length");
    double t;
    if (ts_bytes == 8) {
      unsigned char b[8];
      read_in(f, st.chunk, b, 8, "timestamp");
      t = le_double(b);
      if (!std::isfinite(t))
        st.chunk.fail("timestamp at byte " + std::to_string(f.pos() - 8) + " is not finite");
    } else if (ts_bytes == 0) {
      t = st.last_raw_t + tdiff;
    } else {
      st.chunk.fail("timestamp length " + std::to_string(ts_bytes) + " at byte " +
                    std::to_string(f.pos() - 1) + " (expected 0 or 8)");
    }
    st.last_raw_t = t;
    if (s.clock_segments.empty()) {
      out.t_s.push_back(t);
    } else {
      // pyxdf: a sample moves on to the next segment once it is no nearer this one's end than
      // the next one's start, and never goes back.
      while (st.segment + 1 < s.clock_segments.size() &&
             !(std::fabs(t - s.clock_segments[st.segment].end_time_s) <
               std::fabs(t - s.clock_segments[st.segment].next_start_s))) {
        ++st.segment;
      }
      const XdfStream::ClockSegment& seg = s.clock_segments[st.segment];
      out.t_s.push_back(t + (seg.a + seg.b * t));  // pyxdf: time_stamps += a + b * time_stamps
    }
    if (s.format == XdfFormat::kString) {
      for (int ch = 0; ch < s.channel_count; ++ch) {
        const uint64_t len = read_varlen(f, st.chunk, st.chunk.end, "string length");
        if (len > uint64_t(st.chunk.end - f.pos())) {
          st.chunk.fail("a string of " + std::to_string(len) + " bytes at byte " +
                        std::to_string(f.pos()) + " runs past the chunk's end");
        }
        std::string v(size_t(len), '\0');
        read_in(f, st.chunk, v.data(), v.size(), "string");
        out.strings.push_back(std::move(v));
      }
    } else {
      const int size = value_size(s.format);
      read_in(f, st.chunk, st.buf.data(), st.buf.size(), "sample values");
      for (int ch = 0; ch < s.channel_count; ++ch)
        out.values.push_back(decode_value(s.format, st.buf.data() + ch * size));
    }
    --st.left;
    ++n;
  }
  return n;
}

}  // namespace forearm
