#include "BenchRoofline.h"

#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtk_glew.h"

#include <chrono>
#include <string>
#include <vector>

namespace lamina_bench
{
double Roofline(vtkOpenGLRenderWindow* window, int size, bool array)
{
  window->MakeCurrent();
  window->GetShaderCache()->ReleaseCurrentShader(); // VTK must not think its program is bound
  GLint alignment = 4;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
  const int n = 64, quads = 128;
  std::vector<unsigned short> texels(static_cast<size_t>(n) * n * n);
  for (size_t i = 0; i < texels.size(); ++i)
  {
    texels[i] = static_cast<unsigned short>((i * 2654435761u) >> 16);
  }
  const GLenum target = array ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_3D;
  GLuint tex = 0, fbo = 0, colour = 0, vao = 0;
  glGenTextures(1, &tex);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(target, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(target, 0, GL_R16, n, n, n, 0, GL_RED, GL_UNSIGNED_SHORT, texels.data());
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenTextures(1, &colour);
  glBindTexture(GL_TEXTURE_2D, colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, size, size, 0, GL_RGBA, GL_FLOAT, nullptr);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
  glBindTexture(target, tex);
  const char* vs = "#version 150\nout vec2 uv;\nvoid main(){ vec2 p = vec2((gl_VertexID & 1) * "
                   "2 - 1, (gl_VertexID >> 1) * 2 - 1); uv = 0.5 * p + 0.5; gl_Position = "
                   "vec4(p, 0.0, 1.0); }\n";
  const std::string fs = std::string("#version 150\nin vec2 uv;\nout vec4 colour;\nuniform ") +
    (array ? "sampler2DArray" : "sampler3D") +
    " volume;\nuniform float r;\nvoid main(){ float s = texture(volume, vec3(uv, " +
    (array ? "r * 64.0" : "r") + ")).r; colour = vec4(s, s, s, s) * 0.01; }\n";
  auto compile = [](GLenum type, const char* source)
  {
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    return shader;
  };
  GLuint program = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs.c_str());
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "volume"), 0);
  const GLint rLocation = glGetUniformLocation(program, "r");
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glViewport(0, 0, size, size);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glFinish();
  const auto t0 = std::chrono::steady_clock::now();
  for (int q = 0; q < quads; ++q)
  {
    glUniform1f(rLocation, (q + 0.5f) / quads);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glFinish();
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vao);
  glUseProgram(0);
  glDeleteProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &colour);
  glDeleteTextures(1, &tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  // VTK tracks some of this state itself: tell it to forget what it cached.
  window->GetState()->ResetGLActiveTexture();
  window->GetState()->ResetFramebufferBindings();
  window->GetState()->ResetGLViewportState();
  window->GetState()->ResetGLBlendFuncState();
  window->GetState()->ResetEnumState(GL_BLEND);
  window->GetState()->ResetEnumState(GL_DEPTH_TEST);
  window->GetState()->ResetEnumState(GL_SCISSOR_TEST);
  return seconds / (static_cast<double>(quads) * size * size);
}
}
