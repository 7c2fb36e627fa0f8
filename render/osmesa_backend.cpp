#include "render/osmesa_backend.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace tpgx::render {
namespace {

// Vertices in pixel coordinates (origin at the bottom-left, as GL's window), colours 0..255.
struct VertexBuffer {
  std::vector<float> xy;
  std::vector<std::uint8_t> rgba;
  void add(double x, double y, Rgba c) {
    xy.push_back(static_cast<float>(x));
    xy.push_back(static_cast<float>(y));
    rgba.insert(rgba.end(), {c.r, c.g, c.b, c.a});
  }
  void clear() {
    xy.clear();
    rgba.clear();
  }
  bool empty() const { return xy.empty(); }
};

class OsMesaBackend final : public RasterBackend {
 public:
  OsMesaBackend() {
    setenv("LP_NUM_THREADS", "0", 0);  // one rasteriser thread: the same pixels on every run
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!context_) throw std::runtime_error("OSMesa could not create an RGBA context");
  }
  ~OsMesaBackend() override { OSMesaDestroyContext(context_); }
  OsMesaBackend(const OsMesaBackend&) = delete;
  OsMesaBackend& operator=(const OsMesaBackend&) = delete;

  const char* name() const override { return "osmesa"; }

  void draw(const Scene& scene, Image& out) override {
    const int w = scene.view.width, h = scene.view.height;
    buffer_.resize(static_cast<std::size_t>(w) * h * 4);
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, w, h))
      throw std::runtime_error("OSMesa could not bind a " + std::to_string(w) + "x" +
                               std::to_string(h) + " buffer");
    view_ = scene.view;
    scale_ = view_.pixels_per_metre();
    setup(scene.background);
    for (const Shape& shape : scene.shapes) std::visit([this](const auto& s) { add(s); }, shape);
    flush_triangles();
    glFinish();
    if (glGetError() != GL_NO_ERROR)
      throw std::runtime_error("OpenGL reported an error while drawing");
    copy_out(out, w, h);
  }

 private:
  double px(double x) const { return (x - view_.min.x) * scale_; }
  double py(double y) const { return (y - view_.min.y) * scale_; }

  void setup(Rgba background) {
    glViewport(0, 0, view_.width, view_.height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, view_.width, 0, view_.height, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    for (GLenum cap : {GL_DEPTH_TEST, GL_LINE_SMOOTH, GL_POLYGON_SMOOTH, GL_DITHER, GL_CULL_FACE})
      glDisable(cap);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(background.r / 255.f, background.g / 255.f, background.b / 255.f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
  }

  // Consecutive discs and boxes share one triangle batch; a line batch flushes it first, so the
  // scene's order is kept.
  void add(const Disc& d) {
    const double r = d.radius * scale_, cx = px(d.centre.x), cy = py(d.centre.y);
    const int segments = std::clamp(static_cast<int>(std::ceil(2 * M_PI * r / 3)), 12, 128);
    for (int i = 0; i < segments; ++i) {
      const double a0 = 2 * M_PI * i / segments, a1 = 2 * M_PI * (i + 1) / segments;
      triangles_.add(cx, cy, d.colour);
      triangles_.add(cx + r * std::cos(a0), cy + r * std::sin(a0), d.colour);
      triangles_.add(cx + r * std::cos(a1), cy + r * std::sin(a1), d.colour);
    }
  }
  void add(const Box& b) {
    const double x0 = px(b.min.x), y0 = py(b.min.y), x1 = px(b.max.x), y1 = py(b.max.y);
    for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}})
      triangles_.add(x, y, b.colour);
  }
  void add(const LineBatch& batch) {
    flush_triangles();
    lines_.clear();
    for (const LineSegment& s : batch.segments) {
      lines_.add(px(s.from.x), py(s.from.y), s.colour);
      lines_.add(px(s.to.x), py(s.to.y), s.colour);
    }
    glLineWidth(batch.width_px);
    submit(GL_LINES, lines_);
  }

  void flush_triangles() {
    submit(GL_TRIANGLES, triangles_);
    triangles_.clear();
  }
  static void submit(GLenum mode, const VertexBuffer& v) {
    if (v.empty()) return;
    glVertexPointer(2, GL_FLOAT, 0, v.xy.data());
    glColorPointer(4, GL_UNSIGNED_BYTE, 0, v.rgba.data());
    glDrawArrays(mode, 0, static_cast<GLsizei>(v.xy.size() / 2));
  }

  // OSMesa's rows run bottom-up; the image's run top-down. The picture is opaque.
  void copy_out(Image& out, int w, int h) const {
    out.width = w;
    out.height = h;
    out.rgba.resize(buffer_.size());
    const std::size_t row = static_cast<std::size_t>(w) * 4;
    for (int y = 0; y < h; ++y)
      std::memcpy(out.rgba.data() + row * y, buffer_.data() + row * (h - 1 - y), row);
    for (std::size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 255;
  }

  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  Viewport view_;
  double scale_ = 1;
  VertexBuffer triangles_, lines_;
};

}  // namespace

std::unique_ptr<RasterBackend> make_osmesa_backend() { return std::make_unique<OsMesaBackend>(); }

}  // namespace tpgx::render
