// The XDF reader (streams/xdf_file, streams/xdf_record) on files that test/support/xdf_writer
// writes from known samples: every numeric format and string, every length-field width, timestamps
// present and deduced, clock offsets, unknown chunks; the same file read by pyxdf (the maintained
// reader) gives the same timestamps and values; a file cut at any byte is an error naming the file
// and the byte (or, cut between chunks, a shorter whole file), never a crash; stream selection,
// unit conversion and device profiles.

#include "common/quaternion.hpp"
#include "streams/xdf_file.hpp"
#include "streams/xdf_record.hpp"
#include "support/lsl_scope.hpp"
#include "support/run_command.hpp"
#include "support/xdf_writer.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

using namespace forearm;
using forearm::test::TempDir;
using forearm::test::XdfStreamSpec;
using forearm::test::XdfWriter;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

XdfSamples read_all(const XdfFile& file, uint32_t id) {
  XdfSampleReader r(file, id);
  XdfSamples out;
  while (r.read(out, 7) > 0) {}
  return out;
}

const std::vector<std::pair<std::string, std::string>> kImuChannels = {
    {"gx", "deg/s"}, {"gy", "deg/s"}, {"gz", "deg/s"}, {"ax", "g"}, {"ay", "g"}, {"az", "g"}};

XdfStreamSpec imu_spec(uint32_t id, const std::string& name, const std::string& format) {
  XdfStreamSpec s;
  s.id = id;
  s.name = name;
  s.type = "IMU";
  s.source_id = name + "-serial";
  s.format = format;
  s.channels = 6;
  s.srate = 100.0;
  s.labels_units = kImuChannels;
  return s;
}

// Raw timestamps as the spec defines them: stamped ones as written, the others the previous
// plus 1/srate.
std::vector<double> spec_times(const std::vector<double>& t, const std::vector<bool>& stamped,
                               double srate, double& last) {
  std::vector<double> out;
  for (size_t k = 0; k < t.size(); ++k) {
    last = stamped[k] ? t[k] : last + 1.0 / srate;
    out.push_back(last);
  }
  return out;
}

// pyxdf's load_xdf of the file (default clock synchronisation, no dejittering) compared with
// forearm's reader, stream by stream; returns the largest timestamp difference.
double expect_same_as_pyxdf(const std::string& path, const std::string& dir) {
  const std::string script = dir + "/dump.py";
  std::ofstream(script) << "import json, sys\nimport pyxdf\n"
                           "streams, _ = pyxdf.load_xdf(sys.argv[1], dejitter_timestamps=False)\n"
                           "out = {}\n"
                           "for s in streams:\n"
                           "    ts = s['time_series']\n"
                           "    v = ts if isinstance(ts, list) else ts.astype(float).tolist()\n"
                           "    out[str(s['info']['stream_id'])] = {'t': [float(x) for x in "
                           "s['time_stamps']], 'v': v}\n"
                           "print(json.dumps(out))\n";
  const auto r = forearm::test::run_command({forearm::test::venv_python(), script, path});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return INFINITY;
  const auto py = nlohmann::json::parse(r.out);
  const XdfFile file = probe_xdf(path);
  EXPECT_EQ(py.size(), file.streams.size());
  double worst_dt = 0;
  for (const auto& s : file.streams) {
    const auto& p = py.at(std::to_string(s.id));
    const XdfSamples mine = read_all(file, s.id);
    EXPECT_EQ(mine.t_s.size(), p["t"].size()) << s.name;
    if (mine.t_s.size() != p["t"].size()) return INFINITY;
    for (size_t k = 0; k < mine.t_s.size(); ++k) {
      const double dt = std::fabs(mine.t_s[k] - p["t"][k].get<double>());
      worst_dt = std::max(worst_dt, dt);
      EXPECT_LT(dt, 1e-9) << s.name << " sample " << k;
      for (int ch = 0; ch < s.channel_count; ++ch) {
        if (s.format == XdfFormat::kString) {
          EXPECT_EQ(mine.strings[k * size_t(s.channel_count) + size_t(ch)],
                    p["v"][k][ch].get<std::string>());
        } else {
          EXPECT_EQ(mine.values[k * size_t(s.channel_count) + size_t(ch)],
                    p["v"][k][ch].get<double>())
              << s.name << " sample " << k << " channel " << ch;
        }
      }
    }
  }
  return worst_dt;
}

XdfStreamSpec marker_spec(uint32_t id) {
  XdfStreamSpec m;
  m.id = id;
  m.name = "Markers";
  m.type = "Markers";
  m.format = "string";
  m.channels = 1;
  m.srate = 0;
  return m;
}

}  // namespace

TEST(XdfFile, EveryFormatAndLengthFieldReadsBack) {
  TempDir dir("xdf");
  const std::string path = dir.path() + "/all.xdf";
  const char* formats[] = {"float32", "double64", "int8", "int16", "int32", "int64"};
  std::vector<std::vector<double>> values(6), times(6);
  const double a = 0.0125, b = -3e-6;  // the true clock offset line of stream 1
  {
    XdfWriter w(path);
    std::vector<XdfStreamSpec> specs;
    for (int f = 0; f < 6; ++f) {
      XdfStreamSpec s;
      s.id = uint32_t(10 + f);
      s.name = std::string("S_") + formats[f];
      s.type = "Test";
      s.format = formats[f];
      s.channels = 3;
      s.srate = 50.0;
      w.stream_header(s);
      specs.push_back(s);
    }
    XdfStreamSpec marks;
    marks.id = 99;
    marks.name = "Markers";
    marks.type = "Markers";
    marks.format = "string";
    marks.channels = 2;
    marks.srate = 0;
    w.stream_header(marks);
    w.boundary();
    w.raw_chunk(77, "an unknown chunk type, to be skipped");
    const int length_bytes[] = {0, 1, 4, 8};
    for (int chunk = 0; chunk < 4; ++chunk) {
      for (int f = 0; f < 6; ++f) {
        w.set_length_bytes(length_bytes[(chunk + f) % 4] == 1 ? 0 : length_bytes[(chunk + f) % 4]);
        std::vector<double> t, v;
        std::vector<bool> stamped;
        for (int k = 0; k < 5; ++k) {
          const int i = chunk * 5 + k;
          t.push_back(1000.0 + i * 0.02);
          stamped.push_back(k == 0 || (f == 1 && k == 3));  // the rest: deduced from the rate
          for (int ch = 0; ch < 3; ++ch) {
            const double x = f == 0   ? 0.1 * i - ch * 1.25  // stored as float32, compared widened
                             : f == 1 ? 1.0 / 3.0 + i * 1e-9 + ch
                             : f == 2 ? -100 + 9 * i + ch
                             : f == 3 ? -30000 + 3001 * i + ch
                             : f == 4 ? -2000000000 + 200000003.0 * i + ch
                                      : -4.5e15 + 4.5e14 * i + ch;
            v.push_back(f == 0 ? double(float(x)) : x);
          }
        }
        w.samples(specs[size_t(f)], t, stamped, v);
        double last = times[size_t(f)].empty() ? 0.0 : times[size_t(f)].back();
        for (double x : spec_times(t, stamped, 50.0, last)) times[size_t(f)].push_back(x);
        values[size_t(f)].insert(values[size_t(f)].end(), v.begin(), v.end());
      }
      w.set_length_bytes(chunk % 2 ? 8 : 4);
      w.string_samples(marks, {1000.05 + chunk},
                       {"trial " + std::to_string(chunk), chunk == 1 ? "" : "über"});
      w.set_length_bytes(0);
      w.clock_offset(10, 1000.0 + chunk * 5.0, a + b * (1000.0 + chunk * 5.0));
    }
    for (const auto& s : specs) w.footer(s.id, 1000, 1000.4, 20);
  }
  const XdfFile file = probe_xdf(path);
  ASSERT_EQ(file.streams.size(), 7u);
  for (int f = 0; f < 6; ++f) {
    const XdfStream& s = file.streams[size_t(f)];
    EXPECT_EQ(s.id, uint32_t(10 + f));
    EXPECT_EQ(s.name, std::string("S_") + formats[f]);
    EXPECT_STREQ(xdf_format_name(s.format), formats[f]);
    EXPECT_EQ(s.channel_count, 3);
    EXPECT_EQ(s.samples, 20);
    EXPECT_EQ(s.chunks, 4);
    EXPECT_TRUE(s.footer);
    const XdfSamples got = read_all(file, s.id);
    ASSERT_EQ(got.t_s.size(), 20u) << formats[f];
    ASSERT_EQ(got.values, values[size_t(f)]) << formats[f];
    for (size_t k = 0; k < 20; ++k) {
      const double raw = times[size_t(f)][k];
      if (f == 0) {
        EXPECT_NEAR(got.t_s[k], raw + a + b * raw, 1e-9) << k;  // clock-corrected
      } else {
        EXPECT_EQ(got.t_s[k], raw) << formats[f] << " sample " << k;
      }
    }
  }
  const XdfStream& m = file.streams[6];
  EXPECT_EQ(m.format, XdfFormat::kString);
  const XdfSamples marks = read_all(file, 99);
  ASSERT_EQ(marks.strings.size(), 8u);
  EXPECT_EQ(marks.strings[0], "trial 0");
  EXPECT_EQ(marks.strings[1], "über");
  EXPECT_EQ(marks.strings[3], "");
  EXPECT_EQ(marks.t_s[1], 1001.05);
}

TEST(XdfFile, ClockFitIsTheLineThroughExactOffsets) {
  std::vector<XdfClockOffset> o;
  for (int i = 0; i < 50; ++i) o.push_back({5000.0 + 5.0 * i, -0.25 + 2e-6 * (5000.0 + 5.0 * i)});
  const auto [a, b] = xdf_clock_fit(o);
  EXPECT_NEAR(a, -0.25, 1e-9);
  EXPECT_NEAR(b, 2e-6, 1e-12);
  EXPECT_EQ(xdf_clock_fit({{10.0, 0.5}}), std::make_pair(0.5, 0.0));  // one offset: a constant
  EXPECT_EQ(xdf_clock_fit({}), std::make_pair(0.0, 0.0));
}

// The independent check: pyxdf (the maintained XDF reader, in the project venv) reads the file
// the test wrote, with its default clock synchronisation and without dejittering, and gives the
// timestamps and values forearm's reader gives.
TEST(XdfFile, AgreesWithPyxdf) {
  TempDir dir("xdf-pyxdf");
  const std::string path = dir.path() + "/lab.xdf";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  {
    XdfWriter w(path);
    const XdfStreamSpec imu = imu_spec(1, "ArmIMU", "float32");
    const XdfStreamSpec ref = imu_spec(2, "RefIMU", "double64");
    XdfStreamSpec emg;
    emg.id = 3;
    emg.name = "EMG";
    emg.type = "EMG";
    emg.format = "int16";
    emg.channels = 2;
    emg.srate = 250;
    XdfStreamSpec marks;
    marks.id = 4;
    marks.name = "Markers";
    marks.type = "Markers";
    marks.format = "string";
    marks.channels = 1;
    marks.srate = 0;
    for (const XdfStreamSpec* s :
         std::initializer_list<const XdfStreamSpec*>{&imu, &ref, &emg, &marks})
      w.stream_header(*s);
    for (int chunk = 0; chunk < 40; ++chunk) {
      for (const XdfStreamSpec* s : std::initializer_list<const XdfStreamSpec*>{&imu, &ref}) {
        std::vector<double> t, v;
        std::vector<bool> stamped;
        for (int k = 0; k < 25; ++k) {
          const int i = chunk * 25 + k;
          t.push_back(3000.0 + i * 0.01 + (s == &ref ? 0.003 : 0.0) + 2e-5 * noise(rng));
          stamped.push_back(s == &ref || k % 5 == 0);
          for (int ch = 0; ch < 6; ++ch)
            v.push_back(ch < 3 ? 10 * noise(rng) : (ch == 5 ? 1.0 : 0.0) + 0.01 * noise(rng));
        }
        w.samples(*s, t, stamped, v);
      }
      std::vector<double> te, ve;
      for (int k = 0; k < 62; ++k) {
        te.push_back(3000.0 + (chunk * 62 + k) / 250.0);
        ve.push_back(std::round(3000 * noise(rng)));
        ve.push_back(std::round(3000 * noise(rng)));
      }
      w.samples(emg, te, std::vector<bool>(te.size(), true), ve);
      if (chunk % 8 == 0)
        w.string_samples(marks, {3000.0 + chunk * 0.25}, {"block " + std::to_string(chunk / 8)});
      if (chunk % 2 == 0) {
        const double tc = 3000.0 + chunk * 0.25;
        // Offsets with measurement noise and one outlier (a delayed reply), as LabRecorder records
        // them.
        const double outlier = chunk == 14 ? 4e-3 : 0.0;
        w.clock_offset(1, tc, -0.0421 + 1.5e-6 * tc + 3e-5 * noise(rng) + outlier);
        w.clock_offset(2, tc, 0.0137 - 4e-7 * tc + 3e-5 * noise(rng));
        w.clock_offset(3, tc, 0.002);
      }
    }
    w.footer(1, 3000, 3010, 1000);
  }
  const double worst_dt = expect_same_as_pyxdf(path, dir.path());
  EXPECT_EQ(probe_xdf(path).streams.size(), 4u);
  std::printf("largest timestamp difference to pyxdf: %.3g s\n", worst_dt);
  // The fit is pyxdf's robust one: a least-squares line through the offsets, outlier and all,
  // would be this far off.
  const XdfFile f = probe_xdf(path);
  std::vector<XdfClockOffset> o = f.streams[0].clock_offsets;
  double n = double(o.size()), st = 0, sv = 0, stt = 0, stv = 0;
  for (const auto& x : o) {
    st += x.collection_time_s;
    sv += x.offset_s;
    stt += x.collection_time_s * x.collection_time_s;
    stv += x.collection_time_s * x.offset_s;
  }
  const double b_ls = (n * stv - st * sv) / (n * stt - st * st), a_ls = (sv - b_ls * st) / n;
  const double t = 3005.0;
  EXPECT_GT(std::fabs((a_ls + b_ls * t) -
                      (f.streams[0].clock_segments[0].a + f.streams[0].clock_segments[0].b * t)),
            5e-5);
}

// A clock reset (the streaming computer restarted: its clock starts again near zero) is split
// where pyxdf splits it, and each part is mapped with its own offsets.
TEST(XdfFile, ClockResetIsSegmentedAsPyxdfDoes) {
  TempDir dir("xdf-reset");
  const std::string path = dir.path() + "/reset.xdf";
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  const XdfStreamSpec imu = imu_spec(1, "ArmIMU", "double64");
  {
    XdfWriter w(path);
    w.stream_header(imu);
    w.stream_header(marker_spec(2));
    for (int part = 0; part < 2; ++part) {
      const double t0 = part == 0 ? 3000.0 : 20.0, offset = part == 0 ? -2000.0 : 990.5;
      for (int c = 0; c < 20; ++c) {
        std::vector<double> t, v;
        for (int k = 0; k < 50; ++k) {
          t.push_back(t0 + (c * 50 + k) * 0.01);
          for (int ch = 0; ch < 6; ++ch) v.push_back(noise(rng));
        }
        w.samples(imu, t, std::vector<bool>(t.size(), true), v);
        const double tc = t0 + c * 0.5;
        w.clock_offset(1, tc, offset + 1e-6 * tc + 2e-5 * noise(rng));
      }
      w.string_samples(marker_spec(2), {t0 + 1}, {"part " + std::to_string(part)});
    }
  }
  const XdfFile f = probe_xdf(path);
  ASSERT_EQ(f.streams[0].clock_segments.size(), 2u);
  const XdfSamples s = read_all(f, 1);
  EXPECT_NEAR(s.t_s.front(), 1000.0 + 3e-3, 1e-3);
  EXPECT_NEAR(s.t_s.back(), 29.99 + 990.5, 1e-3);
  EXPECT_LT(expect_same_as_pyxdf(path, dir.path()), 1e-9);
}

TEST(XdfFile, CutAtAnyByteIsAnErrorNamingTheByteOrAShorterWholeFile) {
  TempDir dir("xdf-cut");
  const std::string whole = dir.path() + "/whole.xdf";
  std::vector<int64_t> ends;
  {
    XdfWriter w(whole);
    const XdfStreamSpec imu = imu_spec(1, "ArmIMU", "float32");
    XdfStreamSpec marks;
    marks.id = 2;
    marks.name = "Markers";
    marks.type = "Markers";
    marks.format = "string";
    marks.channels = 1;
    marks.srate = 0;
    w.stream_header(imu);
    w.stream_header(marks);
    for (int chunk = 0; chunk < 2; ++chunk) {
      std::vector<double> t, v;
      for (int k = 0; k < 3; ++k) {
        t.push_back(10.0 + (chunk * 3 + k) * 0.01);
        for (int ch = 0; ch < 6; ++ch) v.push_back(ch + k);
      }
      w.samples(imu, t, {true, false, true}, v);
      w.clock_offset(1, 10.0 + chunk, 0.001);
    }
    w.string_samples(marks, {10.02}, {"go"});
    w.boundary();
    w.footer(1, 10, 10.05, 6);
    ends = w.chunk_ends();
  }
  const std::string bytes = read_bytes(whole);
  const std::string cut = dir.path() + "/cut.xdf";
  int errors = 0, whole_files = 0;
  for (size_t len = 0; len < bytes.size(); ++len) {
    write_bytes(cut, bytes.substr(0, len));
    const bool at_chunk_end = std::find(ends.begin(), ends.end(), int64_t(len)) != ends.end();
    std::string error;
    try {
      const XdfFile f = probe_xdf(cut);
      for (const auto& s : f.streams) read_all(f, s.id);
      RecordReadSettings rs;
      XdfStreamSettings xdf;
      rs.reject_gaps = false;
      const RecordInfo info = probe_xdf_record(cut, rs, xdf);
      stream_xdf_record(info, rs, xdf, [](const double*, int64_t, int64_t) {});
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    if (!at_chunk_end) {
      ASSERT_FALSE(error.empty()) << "cut at byte " << len << " read as a whole file";
      EXPECT_NE(error.find("'" + cut + "'"), std::string::npos) << error;
      EXPECT_TRUE(len < 4 ? error.find("not an XDF file") != std::string::npos
                          : error.find("at byte") != std::string::npos)
          << len << ": " << error;
      ++errors;
    } else {
      // A file cut between chunks is whole; the IMU layer may still refuse it for want of samples.
      ++whole_files;
      if (!error.empty()) {
        EXPECT_NE(error.find("'" + cut + "'"), std::string::npos) << error;
      }
    }
  }
  EXPECT_EQ(whole_files, int(ends.size()) - 1);  // every chunk end but the file's own
  EXPECT_GT(errors, 500);
}

TEST(XdfFile, CorruptFieldsNameTheChunkAndTheByte) {
  TempDir dir("xdf-corrupt");
  const std::string path = dir.path() + "/c.xdf";
  const XdfStreamSpec imu = imu_spec(1, "ArmIMU", "double64");
  int64_t samples_chunk = 0;
  {
    XdfWriter w(path);
    w.stream_header(imu);
    samples_chunk = w.chunk_ends().back();
    w.samples(imu, {1.0, 1.01}, {true, true}, std::vector<double>(12, 0.5));
  }
  const std::string bytes = read_bytes(path);
  auto error_of = [&](const std::string& b) {
    write_bytes(path, b);
    try {
      const XdfFile f = probe_xdf(path);
      for (const auto& s : f.streams) read_all(f, s.id);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // The chunk: [1][len][3,0][id x4][1][2 samples] then sample 1's timestamp-length byte.
  std::string b = bytes;
  b[size_t(samples_chunk) + 1 + 1 + 2 + 4 + 2] = 3;
  std::string e = error_of(b);
  EXPECT_NE(e.find("chunk 3 (Samples, stream 1) at byte " + std::to_string(samples_chunk)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("timestamp length 3"), std::string::npos) << e;
  b = bytes;
  b[size_t(samples_chunk)] = 2;  // a length field of 2 bytes
  e = error_of(b);
  EXPECT_NE(e.find("length field of 2 bytes (expected 1, 4 or 8)"), std::string::npos) << e;
  b = bytes;
  b[size_t(samples_chunk) + 1 + 1 + 2 + 4 + 1] = 1;  // one sample claimed, two present
  e = error_of(b);
  EXPECT_NE(e.find("left over"), std::string::npos) << e;
  b = bytes;
  b.replace(b.find("<channel_count>6"), 16, "<channel_count>x");
  e = error_of(b);
  EXPECT_NE(e.find("channel_count 'x'"), std::string::npos) << e;
  b = bytes;
  b.replace(b.find("</name>"), 7, "</nom>>");
  e = error_of(b);
  EXPECT_NE(e.find("not well-formed"), std::string::npos) << e;
  EXPECT_NE(error_of("XDX:" + bytes.substr(4)).find("not an XDF file"), std::string::npos);
}

TEST(XdfRecord, ImuChannelsByLabelAreConvertedToSi) {
  TempDir dir("xdf-record");
  const std::string path = dir.path() + "/r.xdf";
  XdfStreamSpec s = imu_spec(5, "ArmIMU", "float32");
  // Channels in another order, with a temperature and an unrelated channel.
  s.channels = 8;
  s.labels_units = {{"AX", "g"},     {"ay", "g"},     {"az", "g"},     {"temp_c", "degC"},
                    {"gx", "deg/s"}, {"gy", "deg/s"}, {"gz", "deg/s"}, {"battery", "V"}};
  std::vector<double> t, v;
  for (int i = 0; i < 50; ++i) {
    t.push_back(20.0 + i * 0.01);
    const double row[8] = {0.01 * i, -0.5, 1.0, 31.5, 90.0, -45.0 + i, 0.125, 3.7};
    for (double x : row) v.push_back(double(float(x)));
  }
  {
    XdfWriter w(path);
    w.stream_header(s);
    w.samples(s, t, std::vector<bool>(t.size(), true), v);
  }
  RecordReadSettings rs;
  XdfStreamSettings xdf;
  const RecordInfo info = probe_xdf_record(path, rs, xdf);
  EXPECT_EQ(info.format, RecordFormat::kXdf);
  EXPECT_EQ(info.rows, 50);
  EXPECT_NEAR(info.rate_hz, 100.0, 1e-6);
  EXPECT_TRUE(info.present[kColTemp]);
  EXPECT_EQ(info.device_id, "ArmIMU-serial");
  std::vector<double> rows;
  stream_xdf_record(info, rs, xdf, [&](const double* r, int64_t n, int64_t) {
    rows.insert(rows.end(), r, r + n * kRecordCols);
  });
  ASSERT_EQ(rows.size(), 50u * kRecordCols);
  const double d2r = kPi / 180.0;
  for (int i = 0; i < 50; ++i) {
    const double* r = rows.data() + i * kRecordCols;
    const double* x = v.data() + i * 8;
    EXPECT_EQ(r[kColTime], t[size_t(i)]);
    EXPECT_DOUBLE_EQ(r[kColAx], x[0] * kStandardGravity);
    EXPECT_DOUBLE_EQ(r[kColAz], x[2] * kStandardGravity);
    EXPECT_DOUBLE_EQ(r[kColGx], x[4] * d2r);
    EXPECT_DOUBLE_EQ(r[kColGy], x[5] * d2r);
    EXPECT_EQ(r[kColTemp], 31.5);
  }
}

TEST(XdfRecord, MissingOrAmbiguousStreamsAreListed) {
  TempDir dir("xdf-pick");
  const std::string two = dir.path() + "/two.xdf", none = dir.path() + "/none.xdf";
  {
    XdfWriter w(two);
    w.stream_header(imu_spec(1, "ArmIMU", "float32"));
    w.stream_header(imu_spec(2, "RefIMU", "double64"));
  }
  {
    XdfWriter w(none);
    XdfStreamSpec m;
    m.id = 7;
    m.name = "Markers";
    m.type = "Markers";
    m.format = "string";
    m.channels = 1;
    m.srate = 0;
    w.stream_header(m);
  }
  const XdfFile f2 = probe_xdf(two);
  try {
    select_xdf_stream(f2, "");
    FAIL() << "two IMU streams picked silently";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("2 streams match type=IMU"), std::string::npos) << m;
    EXPECT_NE(m.find("id 1 'ArmIMU' (type IMU, 6 x float32, 100 Hz"), std::string::npos) << m;
    EXPECT_NE(m.find("id 2 'RefIMU'"), std::string::npos) << m;
    EXPECT_NE(m.find("--xdf-stream name="), std::string::npos) << m;
  }
  EXPECT_EQ(select_xdf_stream(f2, "name=refimu").id, 2u);
  EXPECT_EQ(select_xdf_stream(f2, "id=1").name, "ArmIMU");
  EXPECT_EQ(select_xdf_stream(f2, "source_id=ArmIMU-serial").id, 1u);
  EXPECT_THROW(select_xdf_stream(f2, "label=x"), std::invalid_argument);
  try {
    select_xdf_stream(probe_xdf(none), "");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no stream matches type=IMU (the default)"), std::string::npos) << m;
    EXPECT_NE(m.find("id 7 'Markers' (type Markers, 1 x string, irregular, 0 samples)"),
              std::string::npos)
        << m;
  }
  RecordReadSettings rs;
  XdfStreamSettings xdf;
  xdf.stream = "name=Markers";
  try {
    probe_xdf_record(none, rs, xdf);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds strings (markers)"), std::string::npos) << e.what();
  }
}

TEST(XdfRecord, StreamWithoutMetadataIsReadThroughADeviceProfile) {
  TempDir dir("xdf-profile");
  const std::string path = dir.path() + "/bare.xdf";
  XdfStreamSpec s = imu_spec(1, "Shimmer", "double64");
  s.labels_units.clear();
  std::vector<double> t, v;
  for (int i = 0; i < 10; ++i) {
    t.push_back(1.0 + i * 0.01);
    for (double x : {1.0, 2.0, 3.0, 0.1, 0.2, 0.3}) v.push_back(x);
  }
  {
    XdfWriter w(path);
    w.stream_header(s);
    w.samples(s, t, std::vector<bool>(t.size(), true), v);
  }
  RecordReadSettings rs;
  XdfStreamSettings xdf;
  try {
    probe_xdf_record(path, rs, xdf);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'" + path + "': stream 'Shimmer': no channel labelled 'gx'"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("--device-profile"), std::string::npos) << m;
  }
  // Accelerometer first (m/s^2), then the gyro in deg/s; the device's y and z point the other way.
  xdf.device_profile = dir.path() + "/shimmer.json";
  std::ofstream(xdf.device_profile)
      << R"({"format": "forearm-device-profile", "version": 1, "name": "test",
    "imu": {"channels": {"ax": 0, "ay": 1, "az": 2, "gx": 3, "gy": 4, "gz": 5},
            "gyro_unit": "deg/s", "accel_unit": "m/s^2", "axes": ["x", "-y", "-z"]}})";
  const RecordInfo info = probe_xdf_record(path, rs, xdf);
  std::vector<double> rows;
  stream_xdf_record(info, rs, xdf, [&](const double* r, int64_t n, int64_t) {
    rows.insert(rows.end(), r, r + n * kRecordCols);
  });
  ASSERT_EQ(rows.size(), 10u * kRecordCols);
  EXPECT_DOUBLE_EQ(rows[kColAx], 1.0);
  EXPECT_DOUBLE_EQ(rows[kColAy], -2.0);
  EXPECT_DOUBLE_EQ(rows[kColAz], -3.0);
  EXPECT_DOUBLE_EQ(rows[kColGx], 0.1 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(rows[kColGz], -0.3 * kPi / 180.0);
  EXPECT_FALSE(info.present[kColTemp]);
}
