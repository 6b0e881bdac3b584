// The Renderer: layout and geometry on the CPU (figure_layout, figure_painter), one shader
// program drawing the triangles into a framebuffer object, glReadPixels, libpng. The context,
// program, buffers and glyph atlas are created once and live as long as the Renderer.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <optional>

#include "server/render/draw_list.hpp"
#include "server/render/figure_painter.hpp"
#include "server/render/font_atlas.hpp"
#include "server/render/gl_api.hpp"
#include "server/render/gl_context.hpp"
#include "server/render/png_encoder.hpp"
#include "server/render/renderer.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::render {

namespace {

const char* const kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos;    // px, image coordinates (y down)
layout(location = 1) in vec2 a_local;  // px, along and across the stroke segment
layout(location = 2) in vec4 a_seg;    // length, half width, arc at start, dash length (px)
layout(location = 3) in vec2 a_st;     // atlas coordinates, s < 0 if not a glyph
layout(location = 4) in vec4 a_color;
uniform vec2 u_size;                   // px, the image
out vec2 v_local;
flat out vec4 v_seg;
out vec2 v_st;
flat out vec4 v_color;
void main() {
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
  v_local = a_local;
  v_seg = a_seg;
  v_st = a_st;
  v_color = a_color;
}
)";

const char* const kFillShader = R"(#version 330 core
flat in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; }
)";

// Coverage of a pixel by a stroke of half width w whose centre line is at distance d from the
// pixel centre: a one-pixel box filter, clamp(w + 0.5 - d, 0, 1).
const char* const kStrokeShader = R"(#version 330 core
in vec2 v_local;
flat in vec4 v_seg;
flat in vec4 v_color;
out vec4 frag;
void main() {
  float len = v_seg.x;
  float along = max(max(-v_local.x, v_local.x - len), 0.0);
  float coverage = clamp(v_seg.y + 0.5 - length(vec2(along, v_local.y)), 0.0, 1.0);
  if (v_seg.w > 0.0 && mod(v_seg.z + clamp(v_local.x, 0.0, len), 2.0 * v_seg.w) > v_seg.w) discard;
  if (coverage <= 0.0) discard;
  frag = vec4(v_color.rgb, v_color.a * coverage);
}
)";

const char* const kGlyphShader = R"(#version 330 core
in vec2 v_st;
flat in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 frag;
void main() {
  float coverage = texture(u_atlas, v_st).r;
  if (coverage <= 0.0) discard;
  frag = vec4(v_color.rgb, v_color.a * coverage);
}
)";

class GlRenderer final : public Renderer {
 public:
  GlRenderer(std::unique_ptr<GlContext> context, FontAtlas fonts)
      : context_(std::move(context)), fonts_(std::move(fonts)) {
    context_->make_current();
    gl_ = GlApi::load(*context_);
    try {
      create_objects();
    } catch (...) {
      destroy_objects();
      throw;
    }
  }
  ~GlRenderer() override {
    try {
      context_->make_current();
      destroy_objects();
    } catch (const RenderError&) {
      // The context is going away with everything in it.
    }
  }
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  std::vector<std::uint8_t> render_png(const Figure& figure, const RenderOptions& options) override {
    return render(figure, options).png;
  }

  RenderResult render(const Figure& figure, const RenderOptions& options) override {
    if (busy_.exchange(true)) throw RenderError("a Renderer was called from two threads at once (use one render thread)");
    struct Release {
      std::atomic<bool>& flag;
      ~Release() { flag = false; }
    } release{busy_};
    try {
      return draw(figure, options);
    } catch (const std::bad_alloc&) {
      throw RenderError("out of memory while rendering a " + std::to_string(options.width) + "x" +
                        std::to_string(options.height) + " figure");
    }
  }

  std::string backend() const override { return context_->backend(); }

 private:
  RenderResult draw(const Figure& figure, const RenderOptions& options) {
    RenderResult result;
    fonts_.trim();
    result.layout = layout_figure(figure, options, fonts_);
    const int w = options.width, h = options.height;
    const ThemeStyle& style = theme_style(options.theme);
    paint_figure(figure, result.layout, style, fonts_, list_);

    context_->make_current();
    gl_.GetError();  // a stale error from someone else's call is not ours
    ensure_target(w, h);
    upload_atlas();

    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.Viewport(0, 0, w, h);
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Disable(GL_CULL_FACE);
    gl_.Enable(GL_BLEND);
    gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.ClearColor(style.background.r / 255.0f, style.background.g / 255.0f, style.background.b / 255.0f, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
    for (const Program& p : programs_) {
      gl_.UseProgram(p.id);
      gl_.Uniform2f(p.u_size, static_cast<float>(w), static_cast<float>(h));
      if (p.u_atlas >= 0) gl_.Uniform1i(p.u_atlas, 0);
    }
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, atlas_);
    gl_.BindVertexArray(vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    const std::vector<Vertex>& v = list_.vertices();
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
    for (const DrawBatch& b : list_.batches()) {
      if (b.count == 0) continue;
      gl_.UseProgram(programs_[static_cast<std::size_t>(b.primitive)].id);
      if (b.clipped) {
        gl_.Enable(GL_SCISSOR_TEST);
        gl_.Scissor(b.clip.x0, h - b.clip.y1, std::max(0, b.clip.width()), std::max(0, b.clip.height()));
      } else {
        gl_.Disable(GL_SCISSOR_TEST);
      }
      gl_.DrawArrays(GL_TRIANGLES, static_cast<GLint>(b.first), static_cast<GLsizei>(b.count));
    }
    gl_.Disable(GL_SCISSOR_TEST);

    pixels_.resize(static_cast<std::size_t>(w) * h * 4);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
    check("drawing the figure");
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);

    result.png = encode_png_rgb(pixels_.data(), w, h, /*bottom_up=*/true);
    return result;
  }

  void check(const char* what) {
    const GLenum e = gl_.GetError();
    if (e != GL_NO_ERROR) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "0x%04x", e);
      throw RenderError(backend() + ": GL error " + buf + " while " + what);
    }
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint s = gl_.CreateShader(type);
    gl_.ShaderSource(s, 1, &source, nullptr);
    gl_.CompileShader(s);
    GLint ok = 0;
    gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl_.DeleteShader(s);
      throw RenderError(backend() + ": shader compilation failed: " + log);
    }
    return s;
  }

  GLuint link(const char* fragment_source) {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    GLuint fs = 0;
    try {
      fs = compile(GL_FRAGMENT_SHADER, fragment_source);
    } catch (...) {
      gl_.DeleteShader(vs);
      throw;
    }
    const GLuint program = gl_.CreateProgram();
    gl_.AttachShader(program, vs);
    gl_.AttachShader(program, fs);
    gl_.LinkProgram(program);
    gl_.DeleteShader(vs);
    gl_.DeleteShader(fs);
    GLint ok = 0;
    gl_.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl_.GetProgramInfoLog(program, sizeof log, nullptr, log);
      gl_.DeleteProgram(program);
      throw RenderError(backend() + ": shader link failed: " + log);
    }
    return program;
  }

  void create_objects() {
    // Indexed by Primitive.
    const char* const fragment[] = {kFillShader, kStrokeShader, kGlyphShader};
    for (std::size_t k = 0; k < programs_.size(); ++k) {
      Program& p = programs_[k];
      p.id = link(fragment[k]);
      p.u_size = gl_.GetUniformLocation(p.id, "u_size");
      p.u_atlas = gl_.GetUniformLocation(p.id, "u_atlas");
    }

    gl_.GenVertexArrays(1, &vao_);
    gl_.GenBuffers(1, &vbo_);
    gl_.BindVertexArray(vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    const auto stride = static_cast<GLsizei>(sizeof(Vertex));
    auto attr = [&](GLuint loc, GLint n, GLenum type, GLboolean norm, std::size_t offset) {
      gl_.VertexAttribPointer(loc, n, type, norm, stride, reinterpret_cast<const void*>(offset));
      gl_.EnableVertexAttribArray(loc);
    };
    attr(0, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, x));
    attr(1, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, u));
    attr(2, 4, GL_FLOAT, GL_FALSE, offsetof(Vertex, len));
    attr(3, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, s));
    attr(4, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(Vertex, rgba));

    gl_.GenTextures(1, &atlas_);
    gl_.BindTexture(GL_TEXTURE_2D, atlas_);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, FontAtlas::kSize, FontAtlas::kSize, 0, GL_RED, GL_UNSIGNED_BYTE,
                   fonts_.pixels().data());
    fonts_.take_dirty_rows();

    gl_.GenFramebuffers(1, &fbo_);
    gl_.GenRenderbuffers(1, &color_);
    check("creating the renderer's GL objects");
  }

  void destroy_objects() {
    if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
    if (color_) gl_.DeleteRenderbuffers(1, &color_);
    if (atlas_) gl_.DeleteTextures(1, &atlas_);
    if (vbo_) gl_.DeleteBuffers(1, &vbo_);
    if (vao_) gl_.DeleteVertexArrays(1, &vao_);
    for (Program& p : programs_) {
      if (p.id) gl_.DeleteProgram(p.id);
      p = {};
    }
    fbo_ = color_ = atlas_ = vbo_ = vao_ = 0;
  }

  /// The framebuffer object's colour buffer follows the requested size.
  void ensure_target(int w, int h) {
    if (w == target_w_ && h == target_h_) return;
    gl_.BindRenderbuffer(GL_RENDERBUFFER, color_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    check("sizing the framebuffer");
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      target_w_ = target_h_ = 0;
      throw RenderError(backend() + ": a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer is incomplete");
    }
    target_w_ = w;
    target_h_ = h;
  }

  void upload_atlas() {
    const auto [y0, y1] = fonts_.take_dirty_rows();
    if (y1 <= y0) return;
    gl_.BindTexture(GL_TEXTURE_2D, atlas_);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexSubImage2D(GL_TEXTURE_2D, 0, 0, y0, FontAtlas::kSize, y1 - y0, GL_RED, GL_UNSIGNED_BYTE,
                      fonts_.pixels().data() + static_cast<std::size_t>(y0) * FontAtlas::kSize);
    check("uploading glyphs");
  }

  std::unique_ptr<GlContext> context_;
  FontAtlas fonts_;
  GlApi gl_;
  struct Program {
    GLuint id = 0;
    GLint u_size = -1, u_atlas = -1;
  };
  std::array<Program, 3> programs_{};  // fill, stroke, glyph (Primitive's order)
  GLuint vao_ = 0, vbo_ = 0, atlas_ = 0, fbo_ = 0, color_ = 0;
  int target_w_ = 0, target_h_ = 0;
  DrawList list_;
  std::vector<std::uint8_t> pixels_;
  std::atomic<bool> busy_{false};
};

std::unique_ptr<GlContext> make_context(const std::string& name) {
  if (name == "osmesa") return make_osmesa_context();
  if (name == "egl") return make_egl_context();
  throw RenderError("unknown render back end \"" + name + "\" (osmesa, egl)");
}

}  // namespace

std::unique_ptr<Renderer> make_renderer(const std::string& preferred) {
  std::string first = preferred;
  if (first.empty()) {
    const char* env = std::getenv("HSTSIM_RENDER_BACKEND");
    first = env && *env ? env : "osmesa";
  }
  if (first != "osmesa" && first != "egl") throw RenderError("unknown render back end \"" + first + "\" (osmesa, egl)");
  const std::string second = first == "osmesa" ? "egl" : "osmesa";
  // Fonts first, once: a missing font is not a back end's fault, so it is reported alone.
  std::optional<FontAtlas> fonts;
  fonts.emplace(FontAtlas::dejavu());
  std::string why;
  for (const std::string& name : {first, second}) {
    try {
      if (!fonts) fonts.emplace(FontAtlas::dejavu());  // a failed attempt may have taken them
      return std::make_unique<GlRenderer>(make_context(name), std::move(*fonts));
    } catch (const RenderError& e) {
      fonts.reset();
      why += (why.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw RenderError("no render back end works: " + why);
}

}  // namespace hstsim::render
