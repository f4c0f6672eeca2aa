// The only GL translation unit of pgff. Every GL entry point is fetched with OSMesaGetProcAddress: the
// pgff binary also links libGL (through Open3D), whose glvnd dispatch would route plain gl* calls to a
// GLX context that does not exist. No Open3D header may be included here (its GLEW header clashes).
#include "pgff/render/gl_renderer.h"

// Prototypes only to name the function types (decltype); nothing calls them directly.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "pgff/common/error.h"

namespace pgff::render {

namespace {

constexpr GLenum kProgramPointSize = 0x8642;  // GL_VERTEX_PROGRAM_POINT_SIZE (compatibility profile)
constexpr GLenum kPointSprite = 0x8861;       // GL_POINT_SPRITE: gl_PointCoord in the compatibility profile

// Fragment shapes of the one shader program.
constexpr int kShapeFlat = 0, kShapeDisc = 1, kShapeSquare = 2, kShapeOutlinedDisc = 3;

constexpr const char* kVertexShader = R"(#version 120
attribute vec3 a_position;
attribute vec4 a_color;
attribute float a_size;
uniform mat4 u_mvp;
uniform float u_size_scale;
varying vec4 v_color;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  gl_PointSize = max(a_size * u_size_scale, 1.0);
  v_color = a_color;
}
)";

constexpr const char* kFragmentShader = R"(#version 120
varying vec4 v_color;
uniform int u_shape;
void main() {
  if (u_shape == 1 || u_shape == 3) {
    float r = length(gl_PointCoord - vec2(0.5));
    if (r > 0.5) discard;
    if (u_shape == 3 && r > 0.34) { gl_FragColor = vec4(v_color.rgb * 0.35, v_color.a); return; }
  }
  gl_FragColor = v_color;
}
)";

// GL entry points used here, loaded from OSMesa.
struct GlApi {
// clang-format off
#define PGFF_GL_FUNCTIONS(X)                                                                            \
  X(glViewport) X(glClearColor) X(glClear) X(glEnable) X(glDisable) X(glDrawArrays) X(glLineWidth)      \
  X(glGetString) X(glFinish) X(glDepthFunc) X(glBlendFunc) X(glCreateShader) X(glShaderSource)          \
  X(glCompileShader) X(glGetShaderiv) X(glGetShaderInfoLog) X(glCreateProgram) X(glAttachShader)        \
  X(glBindAttribLocation) X(glLinkProgram) X(glGetProgramiv) X(glGetProgramInfoLog) X(glUseProgram)     \
  X(glGetUniformLocation) X(glUniformMatrix4fv) X(glUniform1f) X(glUniform1i)                           \
  X(glEnableVertexAttribArray) X(glDisableVertexAttribArray) X(glVertexAttribPointer)                   \
  X(glVertexAttrib4f) X(glVertexAttrib1f) X(glDeleteShader) X(glDeleteProgram)
// clang-format on
#define PGFF_GL_MEMBER(name) decltype(&::name) name = nullptr;
  PGFF_GL_FUNCTIONS(PGFF_GL_MEMBER)
#undef PGFF_GL_MEMBER

  void Load() {
#define PGFF_GL_LOAD(name)                                                 \
  name = reinterpret_cast<decltype(&::name)>(OSMesaGetProcAddress(#name)); \
  if (name == nullptr) throw RuntimeError("OSMesa: no entry point " #name);
    PGFF_GL_FUNCTIONS(PGFF_GL_LOAD)
#undef PGFF_GL_LOAD
  }
};

enum Attribute : GLuint { kPosition = 0, kColor = 1, kSize = 2 };

}  // namespace

struct OffscreenRenderer::Impl {
  OSMesaContext context = nullptr;
  int width = 0, height = 0, factor = 1;  // framebuffer size = final size * factor
  std::vector<Rgba8> buffer;
  GlApi gl;
  GLuint program = 0;
  GLint u_mvp = -1, u_size_scale = -1, u_shape = -1;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RuntimeError(fmt::format("OSMesa: cannot bind a {}x{} framebuffer", width, height));
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of `buffer` is the top of the image
  }

  GLuint Compile(GLenum kind, const char* source) {
    const GLuint shader = gl.glCreateShader(kind);
    gl.glShaderSource(shader, 1, &source, nullptr);
    gl.glCompileShader(shader);
    GLint ok = 0;
    gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl.glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
      throw RuntimeError(fmt::format("OSMesa: shader does not compile: {}", log));
    }
    return shader;
  }

  void BuildProgram() {
    const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = gl.glCreateProgram();
    gl.glAttachShader(program, vs);
    gl.glAttachShader(program, fs);
    gl.glBindAttribLocation(program, kPosition, "a_position");
    gl.glBindAttribLocation(program, kColor, "a_color");
    gl.glBindAttribLocation(program, kSize, "a_size");
    gl.glLinkProgram(program);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    GLint ok = 0;
    gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      gl.glGetProgramInfoLog(program, sizeof(log), nullptr, log);
      throw RuntimeError(fmt::format("OSMesa: shader program does not link: {}", log));
    }
    u_mvp = gl.glGetUniformLocation(program, "u_mvp");
    u_size_scale = gl.glGetUniformLocation(program, "u_size_scale");
    u_shape = gl.glGetUniformLocation(program, "u_shape");
  }

  // Binds positions, colours (one per vertex or one for all) and sizes, then draws.
  void Draw(GLenum mode, const std::vector<Eigen::Vector3f>& points, const std::vector<Rgba8>& colors,
            float size, const std::vector<float>& sizes, int shape, bool depth_test) {
    if (points.empty()) return;
    MakeCurrent();
    if (depth_test) {
      gl.glEnable(GL_DEPTH_TEST);
    } else {
      gl.glDisable(GL_DEPTH_TEST);
    }
    gl.glUniform1i(u_shape, shape);
    gl.glEnableVertexAttribArray(kPosition);
    gl.glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), points.data());
    if (colors.size() == points.size()) {
      gl.glEnableVertexAttribArray(kColor);
      gl.glVertexAttribPointer(kColor, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Rgba8), colors.data());
    } else {
      const Rgba8 c = colors.empty() ? Rgba8{0, 0, 0, 255} : colors.front();
      gl.glDisableVertexAttribArray(kColor);
      gl.glVertexAttrib4f(kColor, c.r / 255.f, c.g / 255.f, c.b / 255.f, c.a / 255.f);
    }
    if (sizes.size() == points.size()) {
      gl.glEnableVertexAttribArray(kSize);
      gl.glVertexAttribPointer(kSize, 1, GL_FLOAT, GL_FALSE, sizeof(float), sizes.data());
    } else {
      gl.glDisableVertexAttribArray(kSize);
      gl.glVertexAttrib1f(kSize, size);
    }
    gl.glDrawArrays(mode, 0, static_cast<GLsizei>(points.size()));
    gl.glDisableVertexAttribArray(kPosition);
    gl.glDisableVertexAttribArray(kColor);
    gl.glDisableVertexAttribArray(kSize);
  }
};

OffscreenRenderer::OffscreenRenderer(const RendererOptions& options) : options_(options), impl_(new Impl) {
  PGFF_CHECK(options.width_px > 0 && options.height_px > 0, "renderer size {}x{}", options.width_px,
             options.height_px);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr) throw RuntimeError("OSMesa: cannot create a compatibility-profile context");
  GLint max_w = 0, max_h = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  int factor = std::max(1, options.supersample);
  while (factor > 1 && (options.width_px * factor > max_w || options.height_px * factor > max_h)) --factor;
  if (options.width_px > max_w || options.height_px > max_h) {
    OSMesaDestroyContext(impl_->context);
    throw RuntimeError(fmt::format("OSMesa: {}x{} exceeds the largest framebuffer {}x{}", options.width_px,
                                   options.height_px, max_w, max_h));
  }
  impl_->factor = factor;
  impl_->width = options.width_px * factor;
  impl_->height = options.height_px * factor;
  impl_->buffer.resize(static_cast<std::size_t>(impl_->width) * impl_->height);
  impl_->MakeCurrent();
  impl_->gl.Load();
  impl_->BuildProgram();
  GlApi& gl = impl_->gl;
  gl.glViewport(0, 0, impl_->width, impl_->height);
  gl.glEnable(kProgramPointSize);
  gl.glEnable(kPointSprite);
  gl.glEnable(GL_BLEND);
  gl.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.glDepthFunc(GL_LEQUAL);
  gl.glUseProgram(impl_->program);
  gl.glUniform1f(impl_->u_size_scale, static_cast<float>(factor));
  SetCamera(Camera{});
  Clear();
}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_->context != nullptr) {
    impl_->MakeCurrent();
    impl_->gl.glDeleteProgram(impl_->program);
    OSMesaDestroyContext(impl_->context);
  }
}

std::string OffscreenRenderer::GlDescription() const {
  impl_->MakeCurrent();
  auto str = [this](GLenum name) {
    const GLubyte* s = impl_->gl.glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

void OffscreenRenderer::SetCamera(const Camera& camera) {
  impl_->MakeCurrent();
  const Eigen::Matrix4f mvp = (camera.projection * camera.view).cast<float>();  // column-major, as GL
  impl_->gl.glUniformMatrix4fv(impl_->u_mvp, 1, GL_FALSE, mvp.data());
}

void OffscreenRenderer::Clear() {
  impl_->MakeCurrent();
  const Rgba8 c = options_.background;
  impl_->gl.glClearColor(c.r / 255.f, c.g / 255.f, c.b / 255.f, c.a / 255.f);
  impl_->gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void OffscreenRenderer::DrawPoints(const std::vector<Eigen::Vector3f>& points,
                                   const std::vector<Rgba8>& colors, float size_px,
                                   const std::vector<float>& sizes_px) {
  impl_->Draw(GL_POINTS, points, colors, size_px, sizes_px, kShapeDisc, true);
}

void OffscreenRenderer::DrawLineStrip(const std::vector<Eigen::Vector3f>& points, Rgba8 color,
                                      float width_px) {
  impl_->MakeCurrent();
  impl_->gl.glLineWidth(width_px * static_cast<float>(impl_->factor));
  impl_->Draw(GL_LINE_STRIP, points, {color}, 1.0f, {}, kShapeFlat, false);
}

void OffscreenRenderer::DrawLines(const std::vector<Eigen::Vector3f>& endpoints, Rgba8 color,
                                  float width_px) {
  impl_->MakeCurrent();
  impl_->gl.glLineWidth(width_px * static_cast<float>(impl_->factor));
  impl_->Draw(GL_LINES, endpoints, {color}, 1.0f, {}, kShapeFlat, false);
}

void OffscreenRenderer::DrawMarkers(const std::vector<Eigen::Vector3f>& points, Rgba8 color, float size_px,
                                    MarkerShape shape) {
  impl_->Draw(GL_POINTS, points, {color}, size_px, {},
              shape == MarkerShape::kDisc ? kShapeOutlinedDisc : kShapeSquare, false);
}

Image OffscreenRenderer::Read() const {
  impl_->MakeCurrent();
  impl_->gl.glFinish();
  Image full;
  full.width = impl_->width;
  full.height = impl_->height;
  full.pixels = impl_->buffer;
  return Downsample(full, impl_->factor);
}

}  // namespace pgff::render
