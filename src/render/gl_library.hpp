// OSMesa and the OpenGL entry points gl_canvas.cpp calls, looked up in libOSMesa when the first
// canvas is made. vipro does not link libOSMesa: it pulls in LLVM, whose ~400 000 relocations and
// static constructors cost every process ~80 ms of CPU before main (perf stat on `vipro
// --version`), although most runs, sweeps and checks never draw a frame.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glcorearb.h>

namespace vipro::render {

// every function gl_canvas.cpp calls, by its C name
#define VIPRO_GL_ENTRY_POINTS(X)                                                                   \
  X(OSMesaCreateContextAttribs) X(OSMesaDestroyContext) X(OSMesaMakeCurrent)                       \
  X(glAttachShader) X(glBindBuffer) X(glBindFramebuffer) X(glBindRenderbuffer) X(glBindTexture)    \
  X(glBindVertexArray) X(glBlendFuncSeparate) X(glBlitFramebuffer) X(glBufferData)                 \
  X(glBufferSubData) X(glCheckFramebufferStatus) X(glClear) X(glClearColor) X(glCompileShader)     \
  X(glCreateProgram) X(glCreateShader) X(glDeleteShader) X(glDrawArrays) X(glEnable)               \
  X(glEnableVertexAttribArray) X(glFramebufferRenderbuffer) X(glGenBuffers) X(glGenFramebuffers)   \
  X(glGenRenderbuffers) X(glGenTextures) X(glGenVertexArrays) X(glGetIntegerv)                     \
  X(glGetShaderInfoLog) X(glGetShaderiv) X(glGetUniformLocation) X(glLinkProgram)                  \
  X(glMinSampleShading) X(glPixelStorei) X(glReadPixels) X(glRenderbufferStorage)                  \
  X(glRenderbufferStorageMultisample) X(glShaderSource) X(glTexImage2D) X(glTexParameteri)         \
  X(glUniform1i) X(glUniform2f) X(glUseProgram) X(glVertexAttribPointer) X(glViewport)

// the loaded library's functions, each member named as the C function it points to
struct GlLibrary {
#define VIPRO_GL_POINTER(name) decltype(&::name) name = nullptr;
  VIPRO_GL_ENTRY_POINTS(VIPRO_GL_POINTER)
#undef VIPRO_GL_POINTER
};

// loads libOSMesa and resolves every entry point the first time it is called (thread-safe);
// throws std::runtime_error naming the library or the missing function
const GlLibrary& gl_library();

}  // namespace vipro::render
