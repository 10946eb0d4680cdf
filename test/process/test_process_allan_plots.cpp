// forearm-allan's PNG plots as a user gets them (--plots on, scripts/allan_plots.py with
// matplotlib): every plot docs/allan.md promises, of a small simulated static record with a
// temperature ramp, is a PNG of the size the script asks for, not blank, and draws the data in
// the colours it plots them with (matplotlib's default line colours, red and yellow in drift.png).
#include "noise/noise_processes.hpp"
#include "support/png_read.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

using namespace forearm;
using namespace forearm::test;

namespace {

struct Rgb {
  int r, g, b;
};
// matplotlib's first three cycle colours (C0 blue, C1 orange, C2 green) and drift.png's "r", "y".
constexpr Rgb kC0{0x1f, 0x77, 0xb4}, kC1{0xff, 0x7f, 0x0e}, kC2{0x2c, 0xa0, 0x2c};
constexpr Rgb kRed{255, 0, 0}, kYellow{191, 191, 0};

// Size and pixels of a PNG, read once from its header and once decoded.
struct Plot {
  bool signature_ok = false;
  int ihdr_width = 0, ihdr_height = 0;
  PngImage image;
};

Plot load(const std::string& path) {
  Plot p;
  std::ifstream f(path, std::ios::binary);
  unsigned char h[24] = {};
  f.read(reinterpret_cast<char*>(h), sizeof h);
  if (f.gcount() != sizeof h) return p;
  p.signature_ok = std::string(reinterpret_cast<char*>(h), 8) == "\x89PNG\r\n\x1a\n" &&
                   std::string(reinterpret_cast<char*>(h) + 12, 4) == "IHDR";
  auto be32 = [&](int at) {
    return int(h[at]) << 24 | int(h[at + 1]) << 16 | int(h[at + 2]) << 8 | int(h[at + 3]);
  };
  p.ihdr_width = be32(16);
  p.ihdr_height = be32(20);
  p.image = read_png(path);
  return p;
}

// Pixels of colour c (within 3 per channel, for the PNG's rounding) in columns [x0, x1), and
// the width of the column range they cover.
struct ColourCount {
  int64_t pixels = 0;
  int x_span = 0;
};
ColourCount count(const PngImage& im, Rgb c, int x0, int x1, int y0 = 0, int y1 = -1) {
  ColourCount n;
  int lo = x1, hi = x0 - 1;
  if (y1 < 0) y1 = im.height;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = &im.rgba[(size_t(y) * im.width + x) * 4];
      if (std::abs(p[0] - c.r) <= 3 && std::abs(p[1] - c.g) <= 3 && std::abs(p[2] - c.b) <= 3) {
        ++n.pixels;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  n.x_span = hi >= lo ? hi - lo + 1 : 0;
  return n;
}

// Not blank: many colours, and neither almost all white nor almost all ink.
void expect_not_blank(const PngImage& im, const std::string& name) {
  std::set<uint32_t> colours;
  int64_t ink = 0;
  for (size_t i = 0; i < im.rgba.size(); i += 4) {
    const unsigned char* p = &im.rgba[i];
    colours.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
    ink += p[0] < 200 || p[1] < 200 || p[2] < 200;
  }
  const double share = double(ink) / double(size_t(im.width) * im.height);
  EXPECT_GT(colours.size(), 50u) << name;
  EXPECT_GT(share, 0.005) << name;
  EXPECT_LT(share, 0.7) << name;
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(ProcessAllanPlots, EveryPromisedPngShowsTheData) {
  TempDir dir("allan-plots");
  // 3 min of a static six-axis record at 100 Hz: white noise on a bias, twice as strong on y as
  // on x and on z as on y (so the three ADEV lines lie apart), the gyro bias following a
  // temperature ramp of 20 -> 25 °C (so temperature.png has curves to draw).
  constexpr double kRate = 100.0;
  constexpr int kN = 18000;
  NoiseRng rng = make_noise_rng(5);
  {
    std::FILE* f = std::fopen((dir.path() + "/static.csv").c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "t,ax,ay,az,gx,gy,gz,temp_c\n");
    for (int i = 0; i < kN; ++i) {
      const double temp = 20.0 + 5.0 * i / kN;
      double v[6];
      for (int a = 0; a < 3; ++a) v[a] = (a == 2 ? 9.81 : 0.0) + 0.01 * (1 << a) * next_normal(rng);
      for (int a = 0; a < 3; ++a)
        v[3 + a] = 0.01 + 1e-4 * (temp - 20.0) * (a + 1) + 0.005 * (1 << a) * next_normal(rng);
      std::fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4f\n", i / kRate, v[0], v[1], v[2],
                   v[3], v[4], v[5], temp);
    }
    std::fclose(f);
  }
  const std::string out = dir.path() + "/out";
  const CommandResult r = run_command({bin("forearm-allan"), dir.path() + "/static.csv", "--out",
                                       out, "--taus", "octave", "--plots", "on"},
                                      CommandOptions{120.0, {}, {}});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("plots: adev.png, drift.png, position.png, temperature.png"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(nlohmann::json::parse(read(out + "/noise.json"))["plots"],
            "adev.png, drift.png, position.png, temperature.png");

  // The sizes scripts/allan_plots.py gives each figure: figsize (inches) × dpi.
  struct Expected {
    std::string name;
    int width, height;
  };
  const Expected expected[] = {{"adev.png", 14 * 110, 5 * 110},
                               {"drift.png", 18 * 90, int(4.2 * 3 * 90 + 0.5)},
                               {"position.png", 7 * 100, 6 * 100},
                               {"temperature.png", 7 * 100, 5 * 100}};
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.name);
    const Plot p = load(out + "/" + e.name);
    ASSERT_TRUE(p.signature_ok);
    EXPECT_EQ(p.ihdr_width, e.width);
    EXPECT_EQ(p.ihdr_height, e.height);
    EXPECT_EQ(p.image.width, p.ihdr_width);
    EXPECT_EQ(p.image.height, p.ihdr_height);
    expect_not_blank(p.image, e.name);
  }

  // adev.png: gyro on the left, accelerometer on the right, each with its x, y, z ADEV lines in
  // C0, C1, C2 drawn across most of the τ axis.
  {
    const PngImage im = load(out + "/adev.png").image;
    const int half = im.width / 2;
    for (int side = 0; side < 2; ++side) {
      for (const Rgb& c : {kC0, kC1, kC2}) {
        const ColourCount n = count(im, c, side * half, (side + 1) * half);
        EXPECT_GT(n.pixels, 100) << "side " << side << " colour " << c.r << "," << c.g << ","
                                 << c.b;
        EXPECT_GT(n.x_span, half / 2) << "side " << side;
      }
    }
  }
  // drift.png: observed (red) and predicted (yellow) spreads in every row of subplots.
  {
    const PngImage im = load(out + "/drift.png").image;
    EXPECT_GT(count(im, kRed, 0, im.width).pixels, 300);
    EXPECT_GT(count(im, kYellow, 0, im.width).pixels, 300);
    const int rows = 3;  // angle, velocity, position: figure height 4.2 in per row
    for (int r = 0; r < rows; ++r) {
      const int y0 = r * im.height / rows, y1 = (r + 1) * im.height / rows;
      EXPECT_GT(count(im, kRed, 0, im.width, y0, y1).pixels, 100) << "row " << r;
      EXPECT_GT(count(im, kYellow, 0, im.width, y0, y1).pixels, 100) << "row " << r;
    }
  }
  // position.png: three error paths; temperature.png: a bias curve per axis.
  for (const char* name : {"position.png", "temperature.png"}) {
    const PngImage im = load(out + "/" + name).image;
    for (const Rgb& c : {kC0, kC1, kC2})
      EXPECT_GT(count(im, c, 0, im.width).pixels, 30) << name << " " << c.r;
  }
}

}  // namespace
