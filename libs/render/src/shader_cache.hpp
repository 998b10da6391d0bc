#pragma once
// The renderer's shader programs, one per ShaderVariant, compiled on first
// use. Requires the owning context to be current.

#include <map>
#include <string>

#include "shaders.hpp"

namespace visform::render::detail {

class ShaderCache {
 public:
  ShaderCache() = default;
  ShaderCache(const ShaderCache&) = delete;
  ShaderCache& operator=(const ShaderCache&) = delete;

  // Compiles `v` the first time (throws core::Error with the GLSL log on
  // failure) and makes it the current program.
  void use(const ShaderVariant& v);
  // Location of a uniform of the current program (cached).
  int uniform(const char* name);
  // Deletes every program (call with the context current, before it goes).
  void clear();

 private:
  struct Program {
    unsigned int id = 0;
    std::map<std::string, int> uniforms;
  };
  std::map<int, Program> programs_;  // by ShaderVariant::key()
  Program* current_ = nullptr;
};

}  // namespace visform::render::detail
