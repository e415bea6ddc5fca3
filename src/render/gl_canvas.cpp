// The only file in vipro that talks to OpenGL / OSMesa (through gl_library.hpp: the library is
// loaded when the first canvas is made).

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "gl_library.hpp"
#include "vipro/render/draw.hpp"

namespace vipro::render {

namespace {

const char* vertex_src = R"(#version 330 core
layout(location = 0) in vec2 pos;
layout(location = 1) in vec4 colour;
layout(location = 2) in vec2 local;
layout(location = 3) in vec2 half_size;
layout(location = 4) in float kind;
uniform vec2 viewport;
out vec4 v_colour;
out vec2 v_local;
out vec2 v_half;
flat out int v_kind;
void main() {
  gl_Position = vec4(2.0 * pos.x / viewport.x - 1.0, 1.0 - 2.0 * pos.y / viewport.y, 0.0, 1.0);
  v_colour = colour;
  v_local = local;
  v_half = half_size;
  v_kind = int(kind + 0.5);
}
)";

// coverage = signed distance (px) to the shape's edge, +0.5, clamped: exact box-filter AA for
// straight edges, and a close one for circles
const char* fragment_src = R"(#version 330 core
in vec4 v_colour;
in vec2 v_local;
in vec2 v_half;
flat in int v_kind;
uniform sampler2D atlas;
uniform int shader_aa;
out vec4 frag;
void main() {
  if (v_kind == 2) {
    frag = vec4(v_colour.rgb, v_colour.a * texture(atlas, v_local).r);
    return;
  }
  float d;
  if (v_kind == 0) {
    vec2 e = v_half - abs(v_local);
    d = min(e.x, e.y);
  } else if (v_kind == 1) {
    d = v_half.x - length(v_local);
  } else {
    d = v_half.y - abs(length(v_local) - v_half.x);
  }
  float cov = shader_aa == 1 ? clamp(d + 0.5, 0.0, 1.0) : (d >= 0.0 ? 1.0 : 0.0);
  if (cov <= 0.0) discard;
  frag = vec4(v_colour.rgb, v_colour.a * cov);
}
)";

GLuint compile(GLenum type, const char* src) {
  const GlLibrary& gl = gl_library();
  GLuint s = gl.glCreateShader(type);
  gl.glShaderSource(s, 1, &src, nullptr);
  gl.glCompileShader(s);
  GLint ok = 0;
  gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: shader does not compile: ") + log);
  }
  return s;
}

}  // namespace

struct GlCanvas::Impl {
  OSMesaContext context = nullptr;
  unsigned char dummy[4] = {0, 0, 0, 0};  // OSMesa wants a buffer; drawing goes to framebuffers
  GLuint program = 0, vao = 0, vbo = 0, atlas = 0;
  GLint u_viewport = -1, u_aa = -1;
  GLuint draw_fbo = 0, draw_rb = 0;        // where primitives land (multisampled with msaa)
  GLuint read_fbo = 0, read_rb = 0;        // msaa: the resolved single-sample image
  std::int32_t width = 0, height = 0;
  Antialiasing aa = Antialiasing::shader;
  std::int32_t samples = 0;
  std::size_t vbo_bytes = 0;

  void resize(std::int32_t w, std::int32_t h) {
    if (w == width && h == height) return;
    const GlLibrary& gl = gl_library();
    width = w, height = h;
    auto storage = [&](GLuint& fbo, GLuint& rb, std::int32_t s) {
      if (!fbo) gl.glGenFramebuffers(1, &fbo), gl.glGenRenderbuffers(1, &rb);
      gl.glBindRenderbuffer(GL_RENDERBUFFER, rb);
      if (s > 0)
        gl.glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
      else
        gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
      if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("render: the off-screen framebuffer is incomplete");
    };
    storage(draw_fbo, draw_rb, aa == Antialiasing::msaa ? samples : 0);
    if (aa == Antialiasing::msaa) storage(read_fbo, read_rb, 0);
  }
};

GlCanvas::GlCanvas(Antialiasing aa, std::int32_t samples, const Font& font) : impl_(nullptr) {
  const GlLibrary& gl = gl_library();  // first: if OSMesa is missing, nothing is allocated yet
  impl_ = new Impl();
  Impl& g = *impl_;
  // reproducible images: always Mesa's CPU rasteriser, whatever the machine has
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  const int attrs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                       OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                       OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  g.context = gl.OSMesaCreateContextAttribs(attrs, nullptr);
  if (!g.context) {
    delete impl_;
    throw std::runtime_error("render: OSMesa cannot create an OpenGL 3.3 core context");
  }
  if (!gl.OSMesaMakeCurrent(g.context, g.dummy, GL_UNSIGNED_BYTE, 1, 1)) {
    gl.OSMesaDestroyContext(g.context);
    delete impl_;
    throw std::runtime_error("render: OSMesa cannot make its context current");
  }
  g.aa = aa;
  if (aa == Antialiasing::msaa) {
    GLint max_samples = 0;
    gl.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    g.samples = std::max(1, std::min(samples, static_cast<std::int32_t>(max_samples)));
  }
  samples_ = g.samples;

  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_src), fs = compile(GL_FRAGMENT_SHADER, fragment_src);
  g.program = gl.glCreateProgram();
  gl.glAttachShader(g.program, vs);
  gl.glAttachShader(g.program, fs);
  gl.glLinkProgram(g.program);
  gl.glDeleteShader(vs);
  gl.glDeleteShader(fs);
  g.u_viewport = gl.glGetUniformLocation(g.program, "viewport");
  g.u_aa = gl.glGetUniformLocation(g.program, "shader_aa");

  gl.glGenVertexArrays(1, &g.vao);
  gl.glBindVertexArray(g.vao);
  gl.glGenBuffers(1, &g.vbo);
  gl.glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  auto attr = [&](GLuint index, GLint n, std::size_t offset_floats) {
    gl.glEnableVertexAttribArray(index);
    gl.glVertexAttribPointer(index, n, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offset_floats * sizeof(float)));
  };
  attr(0, 2, 0);
  attr(1, 4, 2);
  attr(2, 2, 6);
  attr(3, 2, 8);
  attr(4, 1, 10);

  gl.glGenTextures(1, &g.atlas);
  gl.glBindTexture(GL_TEXTURE_2D, g.atlas);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const std::vector<std::uint8_t> blank(1, 0);
  const bool tt = font.has_truetype();
  gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, tt ? Font::atlas_size : 1, tt ? Font::atlas_size : 1, 0, GL_RED,
               GL_UNSIGNED_BYTE, tt ? font.atlas().data() : blank.data());
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  if (aa == Antialiasing::msaa) {
    // the shapes' edges are decided in the fragment shader, so it must run per sample for the
    // samples to differ (plain MSAA only smooths triangle edges)
    gl.glEnable(GL_SAMPLE_SHADING);
    gl.glMinSampleShading(1.0f);
  }
  gl.glEnable(GL_BLEND);
  // colour blends over; alpha stays 1 on the opaque background
  gl.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

GlCanvas::~GlCanvas() {
  const GlLibrary& gl = gl_library();
  if (impl_->context) gl.OSMesaDestroyContext(impl_->context);
  delete impl_;
}

void GlCanvas::draw(const DrawList& list, std::int32_t width, std::int32_t height, Rgb bg) {
  const GlLibrary& gl = gl_library();
  Impl& g = *impl_;
  gl.OSMesaMakeCurrent(g.context, g.dummy, GL_UNSIGNED_BYTE, 1, 1);
  g.resize(width, height);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, g.draw_fbo);
  gl.glViewport(0, 0, width, height);
  gl.glClearColor(bg.r, bg.g, bg.b, 1.0f);
  gl.glClear(GL_COLOR_BUFFER_BIT);
  gl.glUseProgram(g.program);
  gl.glUniform2f(g.u_viewport, static_cast<float>(width), static_cast<float>(height));
  gl.glUniform1i(g.u_aa, g.aa == Antialiasing::shader ? 1 : 0);
  gl.glBindVertexArray(g.vao);
  gl.glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  const std::size_t bytes = list.vertices().size() * sizeof(Vertex);
  if (bytes > g.vbo_bytes) {
    g.vbo_bytes = bytes * 2;
    gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.vbo_bytes), nullptr, GL_STREAM_DRAW);
  }
  gl.glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), list.vertices().data());
  gl.glBindTexture(GL_TEXTURE_2D, g.atlas);
  gl.glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(list.vertices().size()));
  if (g.aa == Antialiasing::msaa) {
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, g.draw_fbo);
    gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.read_fbo);
    gl.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
}

void GlCanvas::read_rgb(std::vector<std::uint8_t>& out, bool top_first) {
  const GlLibrary& gl = gl_library();
  Impl& g = *impl_;
  const auto row = static_cast<std::size_t>(g.width) * 3;
  out.resize(row * static_cast<std::size_t>(g.height));
  gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, g.aa == Antialiasing::msaa ? g.read_fbo : g.draw_fbo);
  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glReadPixels(0, 0, g.width, g.height, GL_RGB, GL_UNSIGNED_BYTE, out.data());
  if (top_first)  // GL's row 0 is the bottom one
    for (std::size_t y = 0; y < static_cast<std::size_t>(g.height) / 2; ++y)
      std::swap_ranges(out.begin() + static_cast<std::ptrdiff_t>(y * row),
                       out.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                       out.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(g.height) - 1 - y) * row));
}

}  // namespace vipro::render
