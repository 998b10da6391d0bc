#include "shader_cache.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include "visform/core/error.hpp"

namespace visform::render::detail {

namespace {

GLuint compile(GLenum type, const std::string& src) {
  const GLuint s = glCreateShader(type);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw core::Error(std::string("renderer: shader compilation failed: ") + log);
  }
  return s;
}

}  // namespace

void ShaderCache::use(const ShaderVariant& v) {
  auto it = programs_.find(v.key());
  if (it == programs_.end()) {
    const GLuint vs = compile(GL_VERTEX_SHADER, shaderSource(kVertexShader, v));
    const GLuint fs = compile(GL_FRAGMENT_SHADER, shaderSource(kFragmentShader, v));
    Program p;
    p.id = glCreateProgram();
    glAttachShader(p.id, vs);
    glAttachShader(p.id, fs);
    glLinkProgram(p.id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      glDeleteProgram(p.id);
      throw core::Error("renderer: shader program link failed");
    }
    it = programs_.emplace(v.key(), std::move(p)).first;
  }
  current_ = &it->second;
  glUseProgram(current_->id);
}

int ShaderCache::uniform(const char* name) {
  auto it = current_->uniforms.find(name);
  if (it != current_->uniforms.end()) return it->second;
  const GLint loc = glGetUniformLocation(current_->id, name);
  current_->uniforms.emplace(name, loc);
  return loc;
}

void ShaderCache::clear() {
  for (auto& [key, p] : programs_) glDeleteProgram(p.id);
  programs_.clear();
  current_ = nullptr;
}

}  // namespace visform::render::detail
