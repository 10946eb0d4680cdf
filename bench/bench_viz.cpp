// Frame time of the participant's scenes rendered headless (OSMesa, llvmpipe): the prosthesis
// scene (target: median ≤ 8 ms at 640 × 480) and the cursor scene for reference. One
// frame = scene build + draw + glFinish, as forearm-viz counts it; the set-point changes every
// frame so nothing is cached. Prints median, p90 and max per scene, and writes JSON with --out.

#include "viz/scenes/cursor_scene.hpp"
#include "viz/gl/osmesa_surface.hpp"
#include "viz/scenes/prosthesis_scene.hpp"
#include "viz/gl/renderer2d.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <vector>

namespace {

using namespace forearm;
using namespace forearm::viz;

struct Figures {
  double median_ms, p90_ms, max_ms;
};

Figures time_frames(int frames, const std::function<void(int)>& frame, const GlFunctions& gl) {
  for (int i = 0; i < 20; ++i) frame(i);  // warm-up: shader compile, first uploads
  gl.Finish();
  std::vector<double> ms;
  ms.reserve(frames);
  for (int i = 0; i < frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    frame(i);
    gl.Finish();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[ms.size() * 9 / 10], ms.back()};
}

// A set-point moving on a circle of 45°, one step per frame.
Vec2 moving_phi(int i) {
  const double a = 0.05 * i;
  return Vec2(deg_to_rad(45 * std::cos(a)), deg_to_rad(45 * std::sin(a)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Frame time of forearm-viz's scenes, headless (OSMesa)", "bench_viz"};
  int width = 640, height = 480, frames = 300;
  std::string out;
  app.add_option("--width", width)->capture_default_str();
  app.add_option("--height", height)->capture_default_str();
  app.add_option("--frames", frames, "timed frames per scene")->capture_default_str();
  app.add_option("--out", out, "write the figures as JSON here");
  CLI11_PARSE(app, argc, argv);

  auto surface = make_osmesa_surface(width, height);
  const GlFunctions& gl = surface->gl();
  Renderer2D renderer(gl);
  ProsthesisScene prosthesis(gl);
  Batch2D batch;
  std::printf("%s\n", gl_description(gl).c_str());

  ProsthesisSceneState ps;
  ps.status_detail = "prosthesis run 1 trial 3/20: running 3.2 s";
  const Figures p = time_frames(
      frames,
      [&](int i) {
        ps.phi_rad = moving_phi(i);
        prosthesis.draw_3d(ps, width, height);
        batch.clear();
        build_prosthesis_overlay(ps, width, height, batch);
        renderer.draw_overlay(batch, width, height);
      },
      gl);
  const std::size_t triangles = prosthesis.model().socket.triangle_count() +
                                prosthesis.model().rotator.triangle_count() +
                                2 * prosthesis.model().hand.triangle_count();

  CursorSceneState cs;
  cs.status_detail = "cursor run 1 trial 3/30: running 3.2 s";
  const Figures c = time_frames(
      frames,
      [&](int i) {
        cs.cursor_rad = moving_phi(i);
        batch.clear();
        build_cursor_scene(cs, width, height, batch);
        renderer.draw_frame(batch, width, height, kCursorBackgroundColour);
      },
      gl);

  std::printf(
      "prosthesis %dx%d (%zu triangles incl. target): median %.2f ms, p90 %.2f ms, max "
      "%.2f ms (target <= 8 ms)\n",
      width, height, triangles, p.median_ms, p.p90_ms, p.max_ms);
  std::printf("cursor     %dx%d: median %.2f ms, p90 %.2f ms, max %.2f ms\n", width, height,
              c.median_ms, c.p90_ms, c.max_ms);
  if (!out.empty()) {
    std::ofstream f(out);
    f << fmt::format(
        "{{\"renderer\": \"{}\", \"width\": {}, \"height\": {}, \"frames\": {},\n"
        " \"prosthesis\": {{\"median_ms\": {:.3f}, \"p90_ms\": {:.3f}, \"max_ms\": {:.3f}, "
        "\"triangles\": {}}},\n"
        " \"cursor\": {{\"median_ms\": {:.3f}, \"p90_ms\": {:.3f}, \"max_ms\": {:.3f}}}}}\n",
        gl_description(gl), width, height, frames, p.median_ms, p.p90_ms, p.max_ms, triangles,
        c.median_ms, c.p90_ms, c.max_ms);
  }
  return 0;
}
