#include "visform/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>

#include "egl_context.hpp"
#include "marker_textures.hpp"
#include "scene_mesh.hpp"
#include "sensor_effects.hpp"
#include "shader_cache.hpp"
#include "visform/core/error.hpp"
#include "visform/markers/codebook.hpp"
#include "visform/markers/face_image.hpp"


namespace visform::render {

namespace {

constexpr float kInkBlack = 0.05F;  // matte black ink reflects ~5 % of what white paper does
constexpr float kFloorJoint = 2.0F / 64.0F;  // joint width, fraction of a tile (2 px of 64)

}  // namespace

struct Renderer::Impl {
  RendererConfig config;
  detail::EglContext egl;
  detail::ShaderCache shaders;
  GLuint vao = 0;
  GLuint vbo = 0;
  GLuint bgVbo = 0;
  struct Target {
    GLuint fbo = 0;
    GLuint colour = 0;
    GLuint depth = 0;
  };
  // Per pixel format (0 mono: GL_R8, about 1 ms a frame cheaper on llvmpipe
  // than RGBA8; 1 rgb: GL_RGBA8): the multisampled target drawn into, if
  // any, and the single-sample one read back.
  struct Targets {
    Target ms;
    Target out;
  };
  std::array<Targets, 2> targets;
  bool multisample = false;
  int lastTarget = 0;
  cv::Rect readRect;  // the last render's window (the whole image without one)
  std::map<markers::Family, std::unique_ptr<detail::MarkerTextures>> markerTex;
  CameraSpec lastCamera;
  bool hasLast = false;

  explicit Impl(const RendererConfig& c) : config(c) {
    if (c.width <= 0 || c.height <= 0) {
      throw core::InputError("RendererConfig: width and height must be positive");
    }
    egl.makeCurrent();
    try {
      init();
    } catch (...) {
      egl.release();
      throw;
    }
    egl.release();
  }

  ~Impl() {
    try {
      egl.makeCurrent();
    } catch (const core::Error&) {
      return;  // context lost: nothing we can free
    }
    markerTex.clear();
    for (Targets& t : targets) {
      for (Target* x : {&t.ms, &t.out}) {
        glDeleteFramebuffers(1, &x->fbo);
        glDeleteRenderbuffers(1, &x->colour);
        glDeleteRenderbuffers(1, &x->depth);
      }
    }
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &bgVbo);
    glDeleteVertexArrays(1, &vao);
    shaders.clear();
    egl.release();
  }

  GLint uniform(const char* name) { return shaders.uniform(name); }
  void use(const detail::ShaderVariant& v) { shaders.use(v); }

  void init() {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &bgVbo);
    const float bg[] = {-1, -1, 0, 3, -1, 0, -1, 3, 0};  // one triangle covering the screen
    glBindBuffer(GL_ARRAY_BUFFER, bgVbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof bg, bg, GL_STATIC_DRAW);

    GLint maxSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    const int samples = std::min(config.samples, static_cast<int>(maxSamples));
    multisample = samples > 1;
    auto makeTarget = [&](Target& t, GLenum format, int s) {
      glGenFramebuffers(1, &t.fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
      glGenRenderbuffers(1, &t.colour);
      glBindRenderbuffer(GL_RENDERBUFFER, t.colour);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, format, config.width, config.height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour);
      glGenRenderbuffers(1, &t.depth);
      glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, config.width,
                                       config.height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw core::Error("renderer: framebuffer incomplete (" + std::to_string(config.width) +
                          "x" + std::to_string(config.height) + ", " + std::to_string(s) +
                          " samples)");
      }
    };
    for (int i = 0; i < 2; ++i) {
      const GLenum format = i == 0 ? GL_R8 : GL_RGBA8;
      makeTarget(targets[i].out, format, 0);
      if (multisample) makeTarget(targets[i].ms, format, samples);
    }


    // The effect-free variants now, so shader errors surface here and the
    // first frame is not slow; effect variants compile on first use.
    for (bool mono : {true, false}) {
      for (int kind : {detail::kKindPlain, detail::kKindFloor, detail::kKindMarker}) {
        use(detail::ShaderVariant{kind, false, false, mono});
      }
    }
    if (glGetError() != GL_NO_ERROR) throw core::Error("renderer: OpenGL error during setup");
  }

  detail::MarkerTextures& texturesOf(markers::Family family) {
    auto& slot = markerTex[family];
    if (!slot) slot = std::make_unique<detail::MarkerTextures>(family, config.marker_px_per_cell);
    return *slot;
  }

  void bindVertexLayout(GLuint buffer, bool full) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    if (!full) {
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
      for (GLuint a = 1; a < 3; ++a) glDisableVertexAttribArray(a);
      glVertexAttrib3f(1, 0.0F, 0.0F, 0.0F);
      return;
    }
    const auto stride = static_cast<GLsizei>(sizeof(detail::Vertex));
    auto offset = [](std::size_t o) { return reinterpret_cast<const void*>(o); };
    for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, offset(offsetof(detail::Vertex, pos)));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, offset(offsetof(detail::Vertex, uv)));
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                          offset(offsetof(detail::Vertex, colour)));
  }

  void draw(const Scene& scene, const CameraSpec& cam, const Effects& fx, cv::Mat& out) {
    const Eigen::Vector3d origin = cam.world_from_camera.translation();
    const detail::Mesh mesh = detail::buildMesh(
        scene, cam, origin,
        [this](const detail::MarkerKey& k) { return texturesOf(k.family).layerOf(k); });

    // View: camera from (world − origin), i.e. only the rotation part.
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.topLeftCorner<3, 3>() = cam.world_from_camera.linear().transpose();
    const Eigen::Matrix4f viewProj =
        (glProjection(cam.intrinsics, config.width, config.height, cam.near_clip, cam.far_clip) *
         view)
            .cast<float>();

    const bool mono = cam.format == PixelFormat::Mono8;
    lastTarget = mono ? 0 : 1;
    const Targets& tg = targets[static_cast<std::size_t>(lastTarget)];
    glBindFramebuffer(GL_FRAMEBUFFER, multisample ? tg.ms.fbo : tg.out.fbo);
    glViewport(0, 0, config.width, config.height);
    glBindVertexArray(vao);
    glActiveTexture(GL_TEXTURE0);

    const bool fog = fx.fog_density > 0.0;
    const bool gradient = fx.gradient.x() != 0.0 || fx.gradient.y() != 0.0;
    const bool lighting = fx.gain != 1.0 || fx.offset != 0.0 || gradient;
    auto useVariant = [&](int kind) {
      use(detail::ShaderVariant{kind, fog, lighting, mono});
      glUniformMatrix4fv(uniform("uViewProj"), 1, GL_FALSE, viewProj.data());
      if (fog) {
        glUniform1f(uniform("uFogDensity"), static_cast<float>(fx.fog_density));
        glUniform1f(uniform("uFogGrey"), static_cast<float>(fx.fog_grey));
      }
      if (lighting) {
        glUniform1f(uniform("uGain"), static_cast<float>(fx.gain));
        glUniform1f(uniform("uOffset"), static_cast<float>(fx.offset / 255.0));
        glUniform2f(uniform("uGradient"), static_cast<float>(fx.gradient.x() / 255.0),
                    static_cast<float>(fx.gradient.y() / 255.0));
        glUniform2f(uniform("uCentre"), 0.5F * (config.width - 1), 0.5F * (config.height - 1));
      }
      if (kind == detail::kKindMarker) glUniform1i(uniform("uTex"), 0);
      if (kind == detail::kKindFloor) glUniform1f(uniform("uJoint"), kFloorJoint);
      if (kind == detail::kKindMarker) glUniform1f(uniform("uInkBlack"), kInkBlack);
    };

    // Background: a clear to its final colour (fog at infinite distance leaves
    // fog_grey; gain and offset applied here), or with a gradient a full-screen
    // pass through the shader, which costs a frame's worth of fragments.
    Eigen::Vector3d bg = fog ? Eigen::Vector3d::Constant(fx.fog_grey) : scene.background;
    bg = (fx.gain * bg).array() + fx.offset / 255.0;
    if (mono) bg = Eigen::Vector3d::Constant(bg.y());
    bg = bg.cwiseMax(0.0).cwiseMin(1.0);
    glClearColor(static_cast<float>(bg.x()), static_cast<float>(bg.y()), static_cast<float>(bg.z()),
                 1.0F);
    glClearDepth(1.0);
    // A window: the scissor keeps clear, draws and blit inside it. Window
    // rows are image rows (the projection mirrors v, see below), so the
    // image's rectangle is the window's as it is.
    const cv::Rect full(0, 0, config.width, config.height);
    const cv::Rect win = cam.window ? (*cam.window & full) : full;
    readRect = win.empty() ? full : win;
    const bool scissor = readRect != full;
    if (scissor) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(readRect.x, readRect.y, readRect.width, readRect.height);
    }
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (gradient) {
      glDisable(GL_CULL_FACE);
      glDisable(GL_DEPTH_TEST);
      glDepthMask(GL_FALSE);
      useVariant(detail::kKindBackground);
      bindVertexLayout(bgVbo, false);
      glVertexAttrib3f(2, static_cast<float>(scene.background.x()),
                       static_cast<float>(scene.background.y()),
                       static_cast<float>(scene.background.z()));
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    // Every solid is closed and its triangles are counter-clockwise seen from
    // outside (scene_mesh); the projection maps image rows top-down onto
    // window rows bottom-up, a mirror, so front faces are clockwise on screen.
    // Culling also keeps markers on back-facing panels, pulled forward by the
    // polygon offset, from bleeding through at grazing seams.
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CW);
    if (!mesh.vertices.empty()) {
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glBufferData(GL_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(detail::Vertex)),
                   mesh.vertices.data(), GL_STREAM_DRAW);
      bindVertexLayout(vbo, true);
      int kind = -1;
      for (const detail::Draw& d : mesh.draws) {
        if (d.count == 0) continue;
        const int want = d.kind == detail::DrawKind::Plain   ? detail::kKindPlain
                         : d.kind == detail::DrawKind::Floor ? detail::kKindFloor
                                                             : detail::kKindMarker;
        if (want != kind) {
          useVariant(want);
          kind = want;
        }
        if (d.kind == detail::DrawKind::Marker) {
          glBindTexture(GL_TEXTURE_2D_ARRAY, texturesOf(d.family).texture());
          // The marker lies on its panel's plane: pull it forward in depth.
          glEnable(GL_POLYGON_OFFSET_FILL);
          glPolygonOffset(-1.0F, -4.0F);
        }
        glDrawArrays(GL_TRIANGLES, d.first, d.count);
        glDisable(GL_POLYGON_OFFSET_FILL);
      }
    }

    if (multisample) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, tg.ms.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, tg.out.fbo);
      glBlitFramebuffer(0, 0, config.width, config.height, 0, 0, config.width, config.height,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, tg.out.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    // Read into `out` itself when it fits (it may wrap a message's buffer):
    // rows packed (alignment 1), so it must be continuous.
    const int type = mono ? CV_8UC1 : CV_8UC3;
    if (out.rows != readRect.height || out.cols != readRect.width || out.type() != type ||
        !out.isContinuous())
      out = cv::Mat(readRect.height, readRect.width, type);
    glReadPixels(readRect.x, readRect.y, readRect.width, readRect.height, mono ? GL_RED : GL_RGB,
                 GL_UNSIGNED_BYTE, out.data);
    if (scissor) glDisable(GL_SCISSOR_TEST);
    const GLenum err = glGetError();
    if (err != GL_NO_ERROR) {
      throw core::Error("renderer: OpenGL error 0x" + std::to_string(err) + " while rendering");
    }
    lastCamera = cam;
    hasLast = true;
  }

  cv::Mat depth() {
    if (!hasLast) throw core::Error("Renderer::lastDepth: nothing rendered yet");
    const Targets& tg = targets[static_cast<std::size_t>(lastTarget)];
    if (multisample) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, tg.ms.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, tg.out.fbo);
      glBlitFramebuffer(0, 0, config.width, config.height, 0, 0, config.width, config.height,
                        GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, tg.out.fbo);
    cv::Mat d(readRect.height, readRect.width, CV_32FC1);
    glReadPixels(readRect.x, readRect.y, readRect.width, readRect.height, GL_DEPTH_COMPONENT,
                 GL_FLOAT, d.data);
    const double n = lastCamera.near_clip;
    const double f = lastCamera.far_clip;
    for (int y = 0; y < d.rows; ++y) {
      float* row = d.ptr<float>(y);
      for (int x = 0; x < d.cols; ++x) {
        if (row[x] >= 1.0F) {
          row[x] = std::numeric_limits<float>::infinity();
        } else {
          const double ndc = 2.0 * row[x] - 1.0;  // inverse of glProjection's depth row
          row[x] = static_cast<float>(2.0 * f * n / ((f + n) - ndc * (f - n)));
        }
      }
    }
    return d;
  }
};

Renderer::Renderer(const RendererConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RendererConfig& Renderer::config() const { return impl_->config; }

std::string Renderer::glRenderer() const {
  impl_->egl.makeCurrent();
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  std::string out = s != nullptr ? s : "unknown";
  impl_->egl.release();
  return out;
}

cv::Mat Renderer::render(const Scene& scene, const CameraSpec& camera) {
  core::Rng unused(0);
  return render(scene, camera, Effects{}, unused);
}

cv::Mat Renderer::render(const Scene& scene, const CameraSpec& camera, const Effects& effects,
                         core::Rng& rng) {
  cv::Mat img;
  renderInto(scene, camera, effects, rng, img);
  return img;
}

void Renderer::renderInto(const Scene& scene, const CameraSpec& camera, const Effects& effects,
                          core::Rng& rng, cv::Mat& out) {
  impl_->egl.makeCurrent();
  try {
    impl_->draw(scene, camera, effects, out);
  } catch (...) {
    impl_->egl.release();
    throw;
  }
  impl_->egl.release();
  applySensorEffects(out, effects, rng);  // in place
}

cv::Mat Renderer::lastDepth() {
  impl_->egl.makeCurrent();
  cv::Mat d;
  try {
    d = impl_->depth();
  } catch (...) {
    impl_->egl.release();
    throw;
  }
  impl_->egl.release();
  return d;
}

}  // namespace visform::render
