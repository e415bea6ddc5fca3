#include "gl_library.hpp"

#include <dlfcn.h>

#include <stdexcept>
#include <string>
#include <type_traits>

namespace vipro::render {

namespace {

// the Debian 12 soname first (libosmesa6), then the development link
constexpr const char* library_names[] = {"libOSMesa.so.8", "libOSMesa.so"};

void* open_library() {
  std::string why;
  for (const char* name : library_names) {
    // RTLD_LOCAL: Mesa's and LLVM's symbols stay out of the process's global namespace
    if (void* handle = dlopen(name, RTLD_NOW | RTLD_LOCAL)) return handle;
    const char* error = dlerror();
    why = error ? error : name;
  }
  throw std::runtime_error("render: cannot load OSMesa (libOSMesa.so.8, package libosmesa6): " + why);
}

GlLibrary load() {
  void* handle = open_library();  // kept open for the life of the process, as a linked library is
  GlLibrary gl;
  auto resolve = [&](auto& pointer, const char* name) {
    void* symbol = dlsym(handle, name);
    if (!symbol) throw std::runtime_error(std::string("render: libOSMesa has no ") + name);
    pointer = reinterpret_cast<std::remove_reference_t<decltype(pointer)>>(symbol);
  };
#define VIPRO_GL_RESOLVE(name) resolve(gl.name, #name);
  VIPRO_GL_ENTRY_POINTS(VIPRO_GL_RESOLVE)
#undef VIPRO_GL_RESOLVE
  return gl;
}

}  // namespace

const GlLibrary& gl_library() {
  static const GlLibrary loaded = load();
  return loaded;
}

}  // namespace vipro::render
