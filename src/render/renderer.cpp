#include "cutaway/render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <string>
#include <vector>

#include "cutaway/error.h"

namespace cutaway::render {

namespace {

const char* kGeometryVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColor;
layout(location = 3) in vec2 aUv;
uniform mat4 uView;
uniform mat4 uProj;
out vec3 vNormal;
out vec3 vPos;
out vec4 vColor;
out vec2 vUv;
void main() {
  vUv = aUv;
  vec4 p = uView * vec4(aPos, 1.0);
  vPos = p.xyz;
  vNormal = mat3(uView) * aNormal;
  vColor = aColor;
  gl_Position = uProj * p;
}
)";

const char* kGeometryFs = R"(#version 330 core
in vec3 vNormal;
in vec3 vPos;
in vec4 vColor;
in vec2 vUv;
uniform vec4 uColor;
uniform int uToon;
uniform int uTextured;
uniform sampler2D uTex;
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outNormalDepth;
void main() {
  vec3 n = normalize(vNormal);
  vec3 v = normalize(-vPos);
  bool back = !gl_FrontFacing;
  if (back) n = -n;  // inside walls seen through openings
  vec3 l = normalize(vec3(-0.35, 0.45, 0.82));  // near the view direction, so faces turned to the viewer (caps) are lit
  float d = max(dot(n, l), 0.0);
  if (uToon == 1) d = d < 0.25 ? 0.3 : (d < 0.7 ? 0.7 : 1.0);
  float hemi = mix(0.36, 0.5, 0.5 + 0.5 * n.y);
  float spec = uToon == 1 ? 0.0 : pow(max(dot(n, normalize(l + v)), 0.0), 48.0) * 0.22;
  float rim = uToon == 1 ? 0.0 : pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  vec3 base = uColor.rgb * (uTextured == 1 ? texture(uTex, vUv).rgb : vColor.rgb);
  vec3 c = base * (hemi + 0.62 * d) + vec3(spec + rim);
  if (back) c *= 0.7;
  outColor = vec4(c, 1.0);
  outNormalDepth = vec4(n, -vPos.z);
}
)";

const char* kCompositeVs = R"(#version 330 core
out vec2 vUv;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  vUv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// Resolves the supersampled buffers to the output: background, shading, and lines where depth
// has a kink (second difference) or the normal turns sharply.
const char* kCompositeFs = R"(#version 330 core
in vec2 vUv;
uniform sampler2D uColorTex;
uniform sampler2D uNormalDepthTex;
uniform sampler2D uGhostTex;
uniform int uGhost;
uniform int uSuper;
uniform float uRadius;
uniform float uCreaseCos;
uniform int uLines;
uniform vec4 uBgTop;
uniform vec4 uBgBottom;
uniform vec2 uOutSize;
out vec4 outColor;

ivec2 gSize;  // the buffers' size, set once per pixel in main()

vec4 nd(ivec2 p) { return texelFetch(uNormalDepthTex, clamp(p, ivec2(0), gSize - 1), 0); }

// Silhouettes of the hidden (deactivated) solid: where its coverage or depth jumps.
float ghostEdge(ivec2 p) {
  ivec2 size = textureSize(uGhostTex, 0);
  int r = int(max(1.0, uRadius));
  float c = texelFetch(uGhostTex, clamp(p, ivec2(0), size - 1), 0).w;
  ivec2 dirs[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
  for (int k = 0; k < 4; ++k) {
    float a = texelFetch(uGhostTex, clamp(p + dirs[k] * r, ivec2(0), size - 1), 0).w;
    float b = texelFetch(uGhostTex, clamp(p - dirs[k] * r, ivec2(0), size - 1), 0).w;
    if ((c > 0.0) != (a > 0.0) || (c > 0.0) != (b > 0.0)) return 1.0;
    if (c > 0.0 && abs(a + b - 2.0 * c) > 0.015 * c) return 1.0;
  }
  return 0.0;
}

float edgeAt(ivec2 p) {
  vec4 c = nd(p);
  int r = int(max(1.0, uRadius));
  float e = 0.0;
  ivec2 dirs[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
  vec3 cc = texelFetch(uColorTex, p, 0).rgb;
  for (int k = 0; k < 4; ++k) {
    vec4 a = nd(p + dirs[k] * r);
    vec4 b = nd(p - dirs[k] * r);
    bool ca = c.w > 0.0, aa = a.w > 0.0, ba = b.w > 0.0;
    if (ca != aa || ca != ba) { e = 1.0; break; }
    if (!ca) continue;
    float lap = abs(a.w + b.w - 2.0 * c.w);
    if (lap > 0.015 * c.w) { e = 1.0; break; }
    if (dot(a.xyz, c.xyz) < uCreaseCos || dot(b.xyz, c.xyz) < uCreaseCos) e = max(e, 0.85);
    // Outlines between differently colored regions (a vessel section inside a cap).
    if (length(texelFetch(uColorTex, clamp(p + dirs[k] * r, ivec2(0), gSize - 1), 0).rgb - cc) > 0.3) e = max(e, 0.7);
  }
  return e;
}

void main() {
  gSize = textureSize(uNormalDepthTex, 0);
  ivec2 base = ivec2(floor(gl_FragCoord.xy)) * uSuper;
  vec3 acc = vec3(0.0);
  for (int j = 0; j < uSuper; ++j)
    for (int i = 0; i < uSuper; ++i) {
      ivec2 p = base + ivec2(i, j);
      vec4 c = nd(p);
      vec3 col;
      if (c.w > 0.0) col = texelFetch(uColorTex, p, 0).rgb;
      else col = mix(uBgBottom.rgb, uBgTop.rgb, gl_FragCoord.y / uOutSize.y);
      if (uLines == 1) col = mix(col, vec3(0.08, 0.08, 0.1), edgeAt(p));
      if (uGhost == 1) {
        // Broken lines (a checker of dashes, so lines at any angle break), where the hidden
        // solid's outline is not already on the visible surface.
        vec4 g = texelFetch(uGhostTex, clamp(p, ivec2(0), textureSize(uGhostTex, 0) - 1), 0);
        bool onVisible = c.w > 0.0 && abs(g.w - c.w) < 0.01 * c.w;
        int cell = 7 * uSuper;
        float dash = float(((p.x / cell) + (p.y / cell)) % 2);
        if (!onVisible && dash > 0.0) col = mix(col, vec3(0.2, 0.2, 0.25), 0.75 * ghostEdge(p));
      }
      acc += col;
    }
  outColor = vec4(acc / float(uSuper * uSuper), 1.0);
}
)";

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw Error(ErrorCode::Internal, std::string("shader compile failed: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw Error(ErrorCode::Internal, std::string("shader link failed: ") + log);
  }
  return p;
}

void setMat(GLuint prog, const char* name, const Mat4& m) {
  Eigen::Matrix4f f = m.cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(prog, name), 1, GL_FALSE, f.data());  // column-major, as GL wants
}

void setColor(GLuint prog, const char* name, const Color& c) { glUniform4f(glGetUniformLocation(prog, name), c.r, c.g, c.b, c.a); }

}  // namespace

struct Renderer::Impl {
  struct GpuMesh {
    const geometry::Mesh* source = nullptr;  // identity of the uploaded surface
    std::shared_ptr<const geometry::Mesh> keepAlive;
    GLuint vao = 0, vbo = 0;
    GLsizei indexCount = 0;
    Color color;  // what was baked into the vertices
    std::vector<Color> groupColors;
    std::vector<std::shared_ptr<const io::Image>> images;  // identity of the group textures
    struct Draw {
      GLint first;
      GLsizei count;
      GLuint texture;  // 0: vertex colors
    };
    std::vector<Draw> draws;
    std::vector<GLuint> textures;
  };
  GLuint geometryProgram = 0, compositeProgram = 0, emptyVao = 0;
  GLuint fbo = 0, colorTex = 0, normalTex = 0, depthRb = 0;
  GLuint ghostFbo = 0, ghostColorTex = 0, ghostTex = 0, ghostDepthRb = 0;
  int fboW = 0, fboH = 0;
  std::vector<GpuMesh> meshes;
  std::vector<GpuMesh> ghosts;  // whole solids of regions with deactivated parts

  void release(GpuMesh& m) {
    if (!m.textures.empty()) glDeleteTextures(GLsizei(m.textures.size()), m.textures.data());
    m.textures.clear();
    glDeleteBuffers(1, &m.vbo);
    glDeleteVertexArrays(1, &m.vao);
  }

  GpuMesh upload(const model::Region& r) {
    const auto& mesh = *r.surface;
    // Per-corner normals: average the normals of the faces around a vertex that lie within a
    // crease angle of this face, so boxes keep hard edges and smooth surfaces stay smooth.
    const double creaseCos = std::cos(40.0 * M_PI / 180.0);
    const std::size_t nt = mesh.triangles.size();
    std::vector<Vec3> faceN(nt);
    std::vector<std::vector<std::uint32_t>> around(mesh.positions.size());
    for (std::size_t t = 0; t < nt; ++t) {
      const auto& tri = mesh.triangles[t];
      faceN[t] = (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
      for (auto v : tri) around[v].push_back(std::uint32_t(t));
    }
    // Untextured triangles first, then those of each textured group: one draw call each.
    auto textureOf = [&](std::size_t t) -> int {
      if (mesh.groups.empty()) return -1;
      for (std::size_t k = 0; k < r.groupTextures.size(); ++k)
        if (r.groupTextures[k].group == mesh.groups[t] && r.groupTextures[k].image) return int(k);
      return -1;
    };
    std::vector<std::uint32_t> order(nt);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return textureOf(a) < textureOf(b); });
    std::vector<float> data;
    data.reserve(nt * 36);
    for (std::uint32_t t : order) {
      const Vec3 self = faceN[t].normalized();
      const int tex = textureOf(t);
      for (auto v : mesh.triangles[t]) {
        Vec3 n = Vec3::Zero();
        for (auto o : around[v])
          if (faceN[o].normalized().dot(self) >= creaseCos) n += faceN[o];
        n = n.norm() > 0 ? Vec3(n.normalized()) : self;
        const auto& p = mesh.positions[v];
        // Bake material (or group) color times vertex color into the vertex.
        const Color vc = mesh.colors.empty() ? Color{} : mesh.colors[v];
        const Color& base = !mesh.groups.empty() && mesh.groups[t] < r.groupColors.size() ? r.groupColors[mesh.groups[t]] : r.material.color;
        const Color c{vc.r * base.r, vc.g * base.g, vc.b * base.b, vc.a * base.a};
        Eigen::Vector2f uv(0, 0);
        if (tex >= 0) {
          uv = r.groupTextures[std::size_t(tex)].uv(p);
        }
        const float vtx[12] = {float(p.x()), float(p.y()), float(p.z()), float(n.x()), float(n.y()), float(n.z()), c.r, c.g, c.b, c.a, uv.x(), uv.y()};
        data.insert(data.end(), vtx, vtx + 12);
      }
    }
    GpuMesh g;
    g.source = r.surface.get();
    g.keepAlive = r.surface;
    g.color = r.material.color;
    g.groupColors = r.groupColors;
    g.indexCount = GLsizei(nt * 3);
    for (const auto& gt : r.groupTextures) g.images.push_back(gt.image);
    for (std::size_t i = 0; i < order.size();) {
      const int tex = textureOf(order[i]);
      std::size_t j = i;
      while (j < order.size() && textureOf(order[j]) == tex) ++j;
      GLuint texture = 0;
      if (tex >= 0) {
        const io::Image& img = *r.groupTextures[std::size_t(tex)].image;
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_2D, texture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, img.width, img.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        g.textures.push_back(texture);
      }
      g.draws.push_back({GLint(i * 3), GLsizei((j - i) * 3), texture});
      i = j;
    }
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    const GLsizei stride = 12 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(10 * sizeof(float)));
    glBindVertexArray(0);
    return g;
  }

  void releaseFbos() {
    for (GLuint* f : {&fbo, &ghostFbo}) glDeleteFramebuffers(1, f);
    for (GLuint* t : {&colorTex, &normalTex, &ghostColorTex, &ghostTex}) glDeleteTextures(1, t);
    for (GLuint* r : {&depthRb, &ghostDepthRb}) glDeleteRenderbuffers(1, r);
    fbo = ghostFbo = 0;
  }

  // A color + normal/depth target with its own depth buffer.
  void makeTarget(int w, int h, GLuint& target, GLuint& color, GLuint& normal, GLuint& depth) {
    glGenFramebuffers(1, &target);
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    auto makeTex = [&](GLuint& tex, GLint internal, GLenum format, GLenum type, GLenum attachment) {
      glGenTextures(1, &tex);
      glBindTexture(GL_TEXTURE_2D, tex);
      glTexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, type, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, tex, 0);
    };
    makeTex(color, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_COLOR_ATTACHMENT0);
    makeTex(normal, GL_RGBA32F, GL_RGBA, GL_FLOAT, GL_COLOR_ATTACHMENT1);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error(ErrorCode::Unsupported, "offscreen framebuffer is incomplete on this OpenGL driver");
  }

  void ensureFbo(int w, int h) {
    if (fbo && fboW == w && fboH == h) return;
    if (fbo) releaseFbos();
    fboW = w;
    fboH = h;
    makeTarget(w, h, fbo, colorTex, normalTex, depthRb);
    makeTarget(w, h, ghostFbo, ghostColorTex, ghostTex, ghostDepthRb);
  }
};

Renderer::Renderer() : mImpl(std::make_unique<Impl>()) {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!version) throw Error(ErrorCode::Unsupported, "no current OpenGL context");
  if (epoxy_gl_version() < 33)
    throw Error(ErrorCode::Unsupported, std::string("OpenGL 3.3 is required, the context offers ") + version);
  mImpl->geometryProgram = link(kGeometryVs, kGeometryFs);
  mImpl->compositeProgram = link(kCompositeVs, kCompositeFs);
  glGenVertexArrays(1, &mImpl->emptyVao);
}

Renderer::~Renderer() {
  for (auto& m : mImpl->meshes) mImpl->release(m);
  for (auto& m : mImpl->ghosts) mImpl->release(m);
  if (mImpl->fbo) mImpl->releaseFbos();
  glDeleteVertexArrays(1, &mImpl->emptyVao);
  glDeleteProgram(mImpl->geometryProgram);
  glDeleteProgram(mImpl->compositeProgram);
}

void Renderer::setModel(const model::Model& model) {
  std::vector<Impl::GpuMesh> next;
  for (const auto& r : model.regions()) {
    if (!r.visible || r.deactivated || !r.surface || r.surface->empty()) continue;
    auto it = std::find_if(mImpl->meshes.begin(), mImpl->meshes.end(), [&](const Impl::GpuMesh& g) {
      if (g.source != r.surface.get() || !(g.color == r.material.color) || g.groupColors != r.groupColors) return false;
      if (g.images.size() != r.groupTextures.size()) return false;
      for (std::size_t k = 0; k < g.images.size(); ++k)
        if (g.images[k] != r.groupTextures[k].image) return false;
      return true;
    });
    if (it != mImpl->meshes.end()) {
      next.push_back(*it);
      it->source = nullptr;  // moved; do not release below
      it->vao = it->vbo = 0;
      it->textures.clear();
    } else {
      next.push_back(mImpl->upload(r));
    }
  }
  for (auto& m : mImpl->meshes)
    if (m.vao) mImpl->release(m);
  mImpl->meshes = std::move(next);
  // Ghosts change only with deactivation; re-upload them when they do.
  std::vector<Impl::GpuMesh> ghosts;
  for (const auto& r : model.regions()) {
    const auto ghostSurface = r.derived.get<model::GhostSurface>();
    if (!r.visible || r.deactivated || !ghostSurface || ghostSurface->mesh.empty()) continue;
    auto it = std::find_if(mImpl->ghosts.begin(), mImpl->ghosts.end(), [&](const Impl::GpuMesh& g) { return g.source == &ghostSurface->mesh; });
    if (it != mImpl->ghosts.end()) {
      ghosts.push_back(*it);
      it->source = nullptr;
      it->vao = it->vbo = 0;
      it->textures.clear();
    } else {
      model::Region ghost = r;
      ghost.surface = std::shared_ptr<const geometry::Mesh>(ghostSurface, &ghostSurface->mesh);
      ghost.groupColors.clear();
      ghost.groupTextures.clear();
      ghosts.push_back(mImpl->upload(ghost));
    }
  }
  for (auto& m : mImpl->ghosts)
    if (m.vao) mImpl->release(m);
  mImpl->ghosts = std::move(ghosts);
}

void Renderer::draw(const geometry::Camera& camera, const RenderOptions& options, unsigned targetFbo) {
  camera.validate();
  const int ss = std::clamp(options.supersample, 1, 4);
  const int w = camera.width * ss, h = camera.height * ss;
  mImpl->ensureFbo(w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, mImpl->fbo);
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  glClearBufferfv(GL_COLOR, 1, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  GLuint gp = mImpl->geometryProgram;
  glUseProgram(gp);
  setMat(gp, "uView", camera.viewMatrix());
  setMat(gp, "uProj", camera.projectionMatrix());
  glUniform1i(glGetUniformLocation(gp, "uToon"), options.toon ? 1 : 0);
  setColor(gp, "uColor", Color{1, 1, 1, 1});  // colors are baked into the vertices
  glUniform1i(glGetUniformLocation(gp, "uTex"), 3);
  glActiveTexture(GL_TEXTURE3);
  for (const auto& m : mImpl->meshes) {
    glBindVertexArray(m.vao);
    for (const auto& d : m.draws) {
      glUniform1i(glGetUniformLocation(gp, "uTextured"), d.texture ? 1 : 0);
      glBindTexture(GL_TEXTURE_2D, d.texture);
      glDrawArrays(GL_TRIANGLES, d.first, d.count);
    }
  }
  glUniform1i(glGetUniformLocation(gp, "uTextured"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(0);
  const bool ghosts = !mImpl->ghosts.empty() && options.silhouettes;
  if (ghosts) {
    glBindFramebuffer(GL_FRAMEBUFFER, mImpl->ghostFbo);
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, zero);
    glClear(GL_DEPTH_BUFFER_BIT);
    for (const auto& m : mImpl->ghosts) {
      glBindVertexArray(m.vao);
      glDrawArrays(GL_TRIANGLES, 0, m.indexCount);
    }
    glBindVertexArray(0);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, targetFbo);
  glViewport(0, 0, camera.width, camera.height);
  glDisable(GL_DEPTH_TEST);
  GLuint cp = mImpl->compositeProgram;
  glUseProgram(cp);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, mImpl->colorTex);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, mImpl->normalTex);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, mImpl->ghostTex);
  glUniform1i(glGetUniformLocation(cp, "uColorTex"), 0);
  glUniform1i(glGetUniformLocation(cp, "uNormalDepthTex"), 1);
  glUniform1i(glGetUniformLocation(cp, "uGhostTex"), 2);
  glUniform1i(glGetUniformLocation(cp, "uGhost"), ghosts ? 1 : 0);
  glUniform1i(glGetUniformLocation(cp, "uSuper"), ss);
  glUniform1f(glGetUniformLocation(cp, "uRadius"), std::clamp(options.lineWidthPx, 0.5f, 8.0f) * float(ss) * 0.5f);
  glUniform1f(glGetUniformLocation(cp, "uCreaseCos"), std::cos(options.creaseAngleDeg * float(M_PI) / 180.0f));
  glUniform1i(glGetUniformLocation(cp, "uLines"), options.silhouettes ? 1 : 0);
  setColor(cp, "uBgTop", options.backgroundTop);
  setColor(cp, "uBgBottom", options.backgroundBottom);
  glUniform2f(glGetUniformLocation(cp, "uOutSize"), float(camera.width), float(camera.height));
  glBindVertexArray(mImpl->emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
}

io::Image Renderer::renderImage(const geometry::Camera& camera, const RenderOptions& options) {
  camera.validate();
  GLuint fbo = 0, tex = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, camera.width, camera.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
  draw(camera, options, fbo);
  io::Image img(camera.width, camera.height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rows(img.rgba.size());
  glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  // GL's rows run bottom to top.
  const std::size_t stride = std::size_t(camera.width) * 4;
  for (int y = 0; y < camera.height; ++y)
    std::copy_n(rows.data() + std::size_t(camera.height - 1 - y) * stride, stride, img.rgba.data() + std::size_t(y) * stride);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteTextures(1, &tex);
  glDeleteFramebuffers(1, &fbo);
  return img;
}

}  // namespace cutaway::render
