#include "cutaway/render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/geometry/plane.h"
#include "cutaway/model/particles.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/color_grid.h"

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
out vec3 vWorld;
void main() {
  vUv = aUv;
  vWorld = aPos;
  vec4 p = uView * vec4(aPos, 1.0);
  vPos = p.xyz;
  vNormal = mat3(uView) * aNormal;
  vColor = aColor;
  gl_Position = uProj * p;
}
)";

// The lighting every opaque surface gets: hemisphere, a key light near the view direction,
// specular and rim (none of those two in toon mode, where the key light is banded).
const char* kShading = R"(
uniform int uToon;
vec3 shade(vec3 n, vec3 v, vec3 base) {
  vec3 l = normalize(vec3(-0.35, 0.45, 0.82));  // near the view direction, so faces turned to the viewer (caps) are lit
  float d = max(dot(n, l), 0.0);
  if (uToon == 1) d = d < 0.25 ? 0.3 : (d < 0.7 ? 0.7 : 1.0);
  float hemi = mix(0.36, 0.5, 0.5 + 0.5 * n.y);
  float spec = uToon == 1 ? 0.0 : pow(max(dot(n, normalize(l + v)), 0.0), 48.0) * 0.22;
  float rim = uToon == 1 ? 0.0 : pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  return base * (hemi + 0.62 * d) + vec3(spec + rim);
}
)";

const char* kGeometryFsMain = R"(
in vec3 vNormal;
in vec3 vPos;
in vec4 vColor;
in vec2 vUv;
in vec3 vWorld;
uniform vec4 uColor;
uniform int uTextured;
uniform sampler2D uTex;
uniform int uSolid;  // 1: the base color is the solid texture's voxel at the world position
uniform sampler3D uSolidTex;
uniform vec3 uSolidScale;  // world to texture coordinates: vWorld * uSolidScale + uSolidOffset
uniform vec3 uSolidOffset;
uniform int uPeel;  // 1: a peeled layer (kPeel's test)
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outNormalDepth;
void main() {
  // Sampled before the peel's discard: mipmapped lookups need the neighbours' derivatives.
  vec3 base = uColor.rgb * (uTextured == 1 ? texture(uTex, vUv).rgb
                             : uSolid == 1 ? texture(uSolidTex, vWorld * uSolidScale + uSolidOffset).rgb : vColor.rgb);
  if (clipped(vWorld) || (uPeel == 1 && !behindLayerInFront(-vPos.z))) discard;
  vec3 n = normalize(vNormal);
  vec3 v = normalize(-vPos);
  bool back = !gl_FrontFacing;
  if (back) n = -n;  // inside walls seen through openings
  vec3 c = shade(n, v, base);
  if (back) c *= 0.7;
  outColor = vec4(c, 1.0);
  outNormalDepth = uPeel == 1 ? vec4(-vPos.z) : vec4(n, -vPos.z);  // a peeled layer keeps the depth only (R32F)
}
)";

// Depth peeling (the hidden layers): a layer keeps only fragments more than uPeelGap behind
// the layer in front, whose eye depth is channel uPrevChannel of uPrevDepth (0: nothing there).
const char* kPeel = R"(
uniform sampler2D uPrevDepth;
uniform int uPrevChannel;
uniform float uPeelGap;
bool behindLayerInFront(float depth) {
  float prev = texelFetch(uPrevDepth, ivec2(gl_FragCoord.xy), 0)[uPrevChannel];
  return prev > 0.0 && depth > prev + uPeelGap;
}
)";

// Clip planes (RenderOptions::clipPlanes): a fragment is removed where it lies on the positive
// side of every plane by more than uClipTol.
const char* kClip = R"(
uniform vec4 uClip[3];
uniform int uClipCount;
uniform float uClipTol;
bool clipped(vec3 w) {
  if (uClipCount == 0) return false;
  for (int i = 0; i < uClipCount; ++i)
    if (dot(uClip[i].xyz, w) + uClip[i].w <= uClipTol) return false;
  return true;
}
)";

// A peeled layer's depth alone (hidden lines without X-ray), no shading.
const char* kPeelFsMain = R"(
in vec3 vPos;
in vec3 vWorld;
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outNormalDepth;
void main() {
  if (clipped(vWorld) || !behindLayerInFront(-vPos.z)) discard;
  outColor = vec4(0.0);
  outNormalDepth = vec4(-vPos.z);
}
)";

// Color particles. Their sample points sit in a buffer texture, two RGBA32UI texels each
// (PointRecord): position and radius; softness, flags and RGBA8 color. A draw is instanced in
// batches: each glyph is a quad (4 vertices of an index pattern, from gl_VertexID), glyph g of
// instance n shows point uFirst + n * uPerInstance + g, so 100k points take a few instances,
// not 100k (llvmpipe pays for every instance and every triangle, however small).
const char* kParticleCommon = R"(
uniform usamplerBuffer uPoints;
uniform int uCount;        // points in uPoints
uniform int uPerInstance;  // glyphs an instance draws
uniform int uFirst;        // the point of the first instance's first glyph
const int kFirst = 1, kLast = 2;  // flags: first point of its particle, last point
struct Point {
  vec3 p;
  float r;
  float softness;
  int flags;
  vec4 color;
};
Point fetchPoint(int i) {
  uvec4 a = texelFetch(uPoints, 2 * i), c = texelFetch(uPoints, 2 * i + 1);
  Point pt;
  pt.p = uintBitsToFloat(a.xyz);
  pt.r = uintBitsToFloat(a.w);
  pt.softness = uintBitsToFloat(c.x);
  pt.flags = int(c.y);
  pt.color = vec4(uvec4(c.z & 255u, (c.z >> 8) & 255u, (c.z >> 16) & 255u, c.z >> 24)) / 255.0;
  return pt;
}
// The quad's corner (-1 or 1 in x and y) of a glyph vertex.
vec2 cornerOf(int vertex) { return vec2(float(vertex & 1), float((vertex >> 1) & 1)) * 2.0 - 1.0; }
)";

// Opaque capsules: the glyph of point i is the capsule from it to point i + 1 of the same
// particle (a sphere for a one-point particle; nothing for a last point), ray-cast in the
// fragment shader. Its quad is the rectangle along the capsule's axis around the circles that
// hold its end spheres' projections (the capsule is the spheres' convex hull), in image-plane
// coordinates (x / -z, y / -z in perspective, x, y in orthographic), which map affinely to NDC.
const char* kCapsuleMain = R"(
uniform mat4 uView;
uniform mat4 uProj;
uniform mat4 uProjInv;
noperspective out vec4 vNear;  // the view ray through the pixel: its points on the near and far
noperspective out vec4 vFar;   // planes, homogeneous (linear across the screen)
flat out vec3 vA;
flat out vec3 vB;
flat out float vR;
flat out vec4 vColor;
bool perspective() { return uProj[2][3] != 0.0; }
// The circle (center, radius) around the projection of sphere (c, r): a perspective sphere
// projects to an ellipse whose major axis is radial, seen between angles theta -+ alpha from
// the view axis. False when the sphere reaches behind the eye.
bool sphereCircle(vec3 c, float r, out vec2 center, out float radius) {
  if (!perspective()) {
    center = c.xy;
    radius = r;
    return true;
  }
  float d = length(c);
  if (d <= r || -c.z <= 0.0) return false;
  float theta = acos(clamp(-c.z / d, -1.0, 1.0)), alpha = asin(r / d);
  if (theta + alpha >= 1.55) return false;
  float t1 = tan(theta + alpha), t0 = tan(theta - alpha);
  vec2 radial = length(c.xy) > 1e-12 * d ? normalize(c.xy) : vec2(1.0, 0.0);
  center = radial * 0.5 * (t1 + t0);
  radius = 0.5 * (t1 - t0) * 1.001;
  return true;
}
vec2 imageToNdc(vec2 q) {
  vec4 p = uProj * vec4(q, -1.0, 1.0);
  return p.xy / p.w;
}
void main() {
  int i = uFirst + gl_InstanceID * uPerInstance + gl_VertexID / 4;
  vec2 corner = cornerOf(gl_VertexID % 4);
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  vA = vB = vec3(0.0);
  vR = 0.0;
  vColor = vNear = vFar = vec4(0.0);
  if (i >= uCount) return;
  Point pt = fetchPoint(i);
  if ((pt.flags & kLast) != 0 && (pt.flags & kFirst) == 0) return;
  vec3 a = (uView * vec4(pt.p, 1.0)).xyz;
  vec3 b = (pt.flags & kLast) != 0 ? a : (uView * vec4(fetchPoint(i + 1).p, 1.0)).xyz;
  vec2 ca, cb;
  float ra, rb;
  if (!sphereCircle(a, pt.r, ca, ra) || !sphereCircle(b, pt.r, cb, rb)) return;
  vec2 e = length(cb - ca) > 1e-12 ? normalize(cb - ca) : vec2(1.0, 0.0), f = vec2(-e.y, e.x);
  vec2 lo = min(vec2(dot(ca, e), dot(ca, f)) - ra, vec2(dot(cb, e), dot(cb, f)) - rb);
  vec2 hi = max(vec2(dot(ca, e), dot(ca, f)) + ra, vec2(dot(cb, e), dot(cb, f)) + rb);
  vec2 ef = mix(lo, hi, 0.5 * corner + 0.5);
  vA = a;
  vB = b;
  vR = pt.r;
  vColor = pt.color;
  vec2 ndc = imageToNdc(ef.x * e + ef.y * f);
  vNear = uProjInv * vec4(ndc, -1.0, 1.0);
  vFar = uProjInv * vec4(ndc, 1.0, 1.0);
  gl_Position = vec4(ndc, 0.0, 1.0);  // the depth comes from the fragment shader
}
)";

// The capsule seen through this pixel: its nearest point's shading, normal and depth, as
// kGeometryFsMain writes them for surfaces (so outlines and occlusion treat both alike).
const char* kCapsuleFsMain = R"(
noperspective in vec4 vNear;
noperspective in vec4 vFar;
flat in vec3 vA;
flat in vec3 vB;
flat in float vR;
flat in vec4 vColor;
uniform mat4 uProj;
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outNormalDepth;
// Ray parameter of the first hit of o + t d (|d| = 1) with the capsule, or -1.
float hitCapsule(vec3 o, vec3 d, vec3 a, vec3 b, float r) {
  vec3 ba = b - a, oa = o - a;
  float baba = dot(ba, ba), bard = dot(ba, d), baoa = dot(ba, oa), rdoa = dot(d, oa), oaoa = dot(oa, oa);
  if (baba > 1e-12 * r * r) {
    float qa = baba - bard * bard, qb = baba * rdoa - baoa * bard, qc = baba * oaoa - baoa * baoa - r * r * baba;
    float h = qb * qb - qa * qc;
    if (h < 0.0) return -1.0;
    float t = (-qb - sqrt(h)) / qa;
    float y = baoa + t * bard;
    if (y > 0.0 && y < baba) return t;
    oa = y <= 0.0 ? oa : o - b;  // the cap on that side
  }
  float hb = dot(d, oa), hc = dot(oa, oa) - r * r, h = hb * hb - hc;
  return h < 0.0 ? -1.0 : -hb - sqrt(h);
}
void main() {
  vec3 o = vNear.xyz / vNear.w, d = normalize(vFar.xyz / vFar.w - o);
  // Start the ray just before the capsule, for float precision.
  float reach = 0.5 * length(vB - vA) + vR;
  float t0 = max(dot(0.5 * (vA + vB) - o, d) - 2.0 * reach, 0.0);
  o += t0 * d;
  float t = hitCapsule(o, d, vA, vB, vR);
  if (t < 0.0) discard;
  vec3 p = o + t * d;
  vec3 ba = vB - vA;
  float s = dot(ba, ba) > 0.0 ? clamp(dot(p - vA, ba) / dot(ba, ba), 0.0, 1.0) : 0.0;
  vec3 n = normalize(p - vA - s * ba);
  outColor = vec4(shade(n, normalize(-p), vColor.rgb), 1.0);
  outNormalDepth = vec4(n, -p.z);
  float z = uProj[2][2] * p.z + uProj[3][2], w = uProj[2][3] * p.z + uProj[3][3];  // clip z and w of p
  if (z < -w) discard;  // before the near plane, where a mesh would be clipped
  gl_FragDepth = 0.5 * z / w + 0.5;
}
)";

// Camera-facing brush strokes, as the bake draws them: the glyph of point i covers the segment
// from it to point i + 1 of the same particle (a disc for a one-point particle; nothing for a
// last point), a quad in the view plane around the segment's view-space xy, a radius wider on
// every side, at its ends' depths (a planar quad, so vAt interpolates exactly). In pass 0 only
// the glyphs with an opaque core (the quad shrunk to just around it), in pass 1 only those with
// a translucent rim.
const char* kBillboardMain = R"(
uniform mat4 uView;
uniform mat4 uProj;
uniform int uPass;
out vec2 vAt;               // the fragment's view-space xy
flat out vec4 vSegment;     // the segment's ends' view-space xy: a, b
flat out vec4 vNeighbours;  // the start of the previous segment (xy), the end of the next (zw)
flat out ivec2 vHas;        // whether there is a previous segment, a next segment
flat out vec4 vColor;
flat out vec2 vShape;       // radius, softness
vec3 viewOf(int i) { return (uView * vec4(fetchPoint(i).p, 1.0)).xyz; }
void main() {
  int i = uFirst + gl_InstanceID * uPerInstance + gl_VertexID / 4;
  vec2 corner = cornerOf(gl_VertexID % 4);
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  vAt = vec2(0.0);
  vSegment = vNeighbours = vColor = vec4(0.0);
  vHas = ivec2(0);
  vShape = vec2(1.0, 0.0);
  if (i >= uCount) return;
  Point pt = fetchPoint(i);
  bool last = (pt.flags & kLast) != 0;
  if (last && (pt.flags & kFirst) == 0) return;
  bool core = pt.softness < 1.0 && pt.color.a >= 0.999, rim = pt.softness > 0.0 || pt.color.a < 0.999;
  if (!(uPass == 0 ? core : rim)) return;
  Point q = last ? pt : fetchPoint(i + 1);
  vec3 a = (uView * vec4(pt.p, 1.0)).xyz, b = (uView * vec4(q.p, 1.0)).xyz;
  // Only translucent pixels care which segment draws them: the neighbours in pass 1 only.
  if (uPass == 1) vHas = ivec2((pt.flags & kFirst) == 0 ? 1 : 0, (q.flags & kLast) == 0 ? 1 : 0);
  vNeighbours = vec4(vHas.x == 1 ? viewOf(i - 1).xy : a.xy, vHas.y == 1 ? viewOf(i + 2).xy : b.xy);
  vSegment = vec4(a.xy, b.xy);
  vColor = pt.color;
  vShape = vec2(pt.r, pt.softness);
  float reach = uPass == 0 ? min(1.0, 1.02 * (1.0 - pt.softness)) : 1.0;  // the core's, in radii
  vec2 e = length(b.xy - a.xy) > 1e-12 ? normalize(b.xy - a.xy) : vec2(1.0, 0.0), f = vec2(-e.y, e.x);
  vec3 end = corner.x < 0.0 ? a : b;
  vAt = end.xy + (corner.x * e + corner.y * f) * reach * pt.r;
  gl_Position = uProj * vec4(vAt, end.z, 1.0);
}
)";

constexpr int kGlyphsPerInstance = 16384;  // quads: 65536 vertices, 16-bit indices

std::string geometryFs() { return std::string("#version 330 core\n") + kShading + kPeel + kClip + kGeometryFsMain; }
std::string peelFs() { return std::string("#version 330 core\n") + kPeel + kClip + kPeelFsMain; }
std::string capsuleVs() { return std::string("#version 330 core\n") + kParticleCommon + kCapsuleMain; }
std::string capsuleFs() { return std::string("#version 330 core\n") + kShading + kCapsuleFsMain; }
std::string billboardVs() { return std::string("#version 330 core\n") + kParticleCommon + kBillboardMain; }

// Opaque out to (1 - softness) of the radius from the segment, then linear to 0 at the radius
// (the bake's brushCoverage). A pixel is drawn by its particle's nearest segment only, as the
// bake draws each voxel of a stroke once, so soft rims do not add up where segments meet.
// Pass 0 draws the opaque cores (writing depth), pass 1 blends the rest over them,
// premultiplied.
const char* kBillboardFs = R"(#version 330 core
in vec2 vAt;
flat in vec4 vSegment;
flat in vec4 vNeighbours;
flat in ivec2 vHas;
flat in vec4 vColor;
flat in vec2 vShape;
uniform int uPass;
layout(location = 0) out vec4 outColor;
float segmentDistance(vec2 p, vec2 a, vec2 b) {
  vec2 ab = b - a;
  float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-30), 0.0, 1.0);
  return length(p - a - t * ab);
}
void main() {
  float own = segmentDistance(vAt, vSegment.xy, vSegment.zw);
  if (vHas.x == 1 && segmentDistance(vAt, vNeighbours.xy, vSegment.xy) < own) discard;
  if (vHas.y == 1 && segmentDistance(vAt, vSegment.zw, vNeighbours.zw) <= own) discard;
  float d = own / vShape.x;
  float hard = 1.0 - clamp(vShape.y, 0.0, 1.0);
  float a = d <= hard ? 1.0 : (d >= 1.0 ? 0.0 : (1.0 - d) / (1.0 - hard));
  a *= vColor.a;
  bool opaque = a >= 0.999;
  if (a <= 0.0 || opaque != (uPass == 0)) discard;
  outColor = vec4(vColor.rgb * a, a);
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
// Compiled once per combination of the features a frame uses (CompositeFeatures: the defines
// below), so a software renderer runs only the code the frame needs: llvmpipe executes both
// sides of every branch its SIMD lanes do not all skip, and a uniform-driven shader cost it
// 100 ms a 1280 x 800 frame against 40 for a pass that only copies.
const char* kCompositeFs = R"(
in vec2 vUv;
uniform sampler2D uColorTex;
uniform sampler2D uNormalDepthTex;
uniform sampler2D uGhostTex;
const int uGhost = GHOST;
// The peeled layers behind the visible surface: eye depth (.r, 0 where none) and shaded color.
const int uLayers = LAYERS;  // 0..3
uniform sampler2D uLayerDepth1;
uniform sampler2D uLayerDepth2;
uniform sampler2D uLayerDepth3;
uniform sampler2D uLayerColor1;
uniform sampler2D uLayerColor2;
uniform sampler2D uLayerColor3;
const int uHiddenLines = HIDDEN_LINES;  // 1: the layers' silhouettes as broken lines
uniform float uXray;       // each surface's opacity in the X-ray view; 1: opaque
uniform sampler2D uParticleTex;  // premultiplied color particles, over everything else
const int uParticles = PARTICLES;
const int uSuper = SUPER;
uniform float uRadius;
uniform float uCreaseCos;
const int uLines = LINES;
uniform vec4 uBgTop;
uniform vec4 uBgBottom;
uniform vec2 uOutSize;
out vec4 outColor;

ivec2 gSize;  // the buffers' size, set once per pixel in main()

vec4 nd(ivec2 p) { return texelFetch(uNormalDepthTex, clamp(p, ivec2(0), gSize - 1), 0); }

// Outlines in a layer of depth (channel ch of tex: 0 where nothing is): where its coverage or
// its depth jumps. The hidden (deactivated) solid and the peeled layers.
float layerEdge(sampler2D tex, int ch, ivec2 p) {
  ivec2 size = textureSize(tex, 0);
  int r = int(max(1.0, uRadius));
  float c = texelFetch(tex, clamp(p, ivec2(0), size - 1), 0)[ch];
  ivec2 dirs[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
  for (int k = 0; k < 4; ++k) {
    float a = texelFetch(tex, clamp(p + dirs[k] * r, ivec2(0), size - 1), 0)[ch];
    float b = texelFetch(tex, clamp(p - dirs[k] * r, ivec2(0), size - 1), 0)[ch];
    if ((c > 0.0) != (a > 0.0) || (c > 0.0) != (b > 0.0)) return 1.0;
    if (c > 0.0 && abs(a + b - 2.0 * c) > 0.015 * c) return 1.0;
  }
  return 0.0;
}

// Broken lines: a checker of dashes, so lines at any angle break.
bool dashOn(ivec2 p) {
  int cell = 7 * uSuper;
  return ((p.x / cell) + (p.y / cell)) % 2 == 1;
}

float layerDepth(int k, ivec2 p) {
  if (k == 1) return texelFetch(uLayerDepth1, p, 0).r;
  if (k == 2) return texelFetch(uLayerDepth2, p, 0).r;
  return texelFetch(uLayerDepth3, p, 0).r;
}
vec3 layerColor(int k, ivec2 p) {
  if (k == 1) return texelFetch(uLayerColor1, p, 0).rgb;
  if (k == 2) return texelFetch(uLayerColor2, p, 0).rgb;
  return texelFetch(uLayerColor3, p, 0).rgb;
}
// The strongest outline of the peeled layers at p.
float hiddenEdge(ivec2 p) {
  float e = 0.0;
  if (uLayers >= 1) e = max(e, layerEdge(uLayerDepth1, 0, p));
  if (uLayers >= 2) e = max(e, layerEdge(uLayerDepth2, 0, p));
  if (uLayers >= 3) e = max(e, layerEdge(uLayerDepth3, 0, p));
  return e;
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
      vec3 background = mix(uBgBottom.rgb, uBgTop.rgb, gl_FragCoord.y / uOutSize.y);
      vec3 col;
      if (XRAY == 1 && c.w > 0.0) {
        // X-ray: every surface lets (1 - uXray) of what is behind it through, front to back.
        col = uXray * texelFetch(uColorTex, p, 0).rgb;
        float through = 1.0 - uXray;
        for (int k = 1; k <= uLayers; ++k)
          if (layerDepth(k, p) > 0.0) {
            col += through * uXray * layerColor(k, p);
            through *= 1.0 - uXray;
          }
        col += through * background;
      } else if (c.w > 0.0) {
        col = texelFetch(uColorTex, p, 0).rgb;
      } else {
        col = background;
      }
      float visibleEdge = uLines == 1 ? edgeAt(p) : 0.0;
      col = mix(col, vec3(0.08, 0.08, 0.1), visibleEdge);
      // Hidden silhouettes, broken, where no visible line is drawn already.
      if (uHiddenLines == 1 && c.w > 0.0 && visibleEdge == 0.0 && dashOn(p)) col = mix(col, vec3(0.2, 0.2, 0.25), 0.75 * hiddenEdge(p));
      if (uGhost == 1) {
        // Broken lines where the hidden solid's outline is not already on the visible surface.
        vec4 g = texelFetch(uGhostTex, clamp(p, ivec2(0), textureSize(uGhostTex, 0) - 1), 0);
        bool onVisible = c.w > 0.0 && abs(g.w - c.w) < 0.01 * c.w;
        if (!onVisible && dashOn(p)) col = mix(col, vec3(0.2, 0.2, 0.25), 0.75 * layerEdge(uGhostTex, 3, p));
      }
      if (uParticles == 1) {
        vec4 q = texelFetch(uParticleTex, p, 0);
        col = col * (1.0 - q.a) + q.rgb;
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

// A color grid's voxels, dense, x fastest (what glTexImage3D takes).
std::vector<std::uint32_t> denseVoxels(const volume::ColorGrid& g) {
  const volume::Index3 d = g.dims();
  const std::size_t sx = std::size_t(d.x()), sxy = sx * std::size_t(d.y());
  std::vector<std::uint32_t> out(sxy * std::size_t(d.z()));
  constexpr int n = volume::ColorGrid::kBrickSize;
  for (std::size_t b = 0; b < g.brickCount(); ++b) {
    const volume::Index3 lo = g.brickCoord(b) * n;
    const auto* data = g.brickData(b);
    for (int k = lo.z(); k < std::min(d.z(), lo.z() + n); ++k)
      for (int j = lo.y(); j < std::min(d.y(), lo.y() + n); ++j) {
        std::uint32_t* row = out.data() + sxy * std::size_t(k) + sx * std::size_t(j);
        for (int i = lo.x(); i < std::min(d.x(), lo.x() + n); ++i)
          row[i] = data ? (*data)[std::size_t(volume::ColorGrid::voxelOffset(i, j, k))] : g.brickValue(b);
      }
  }
  return out;
}

// One particle sample point as kParticleCommon's fetchPoint() reads it.
struct PointRecord {
  float position[3];
  float radius;
  float softness;
  std::uint32_t flags;  // kFirstPoint, kLastPoint
  std::uint32_t color;  // RGBA8, r in the low byte
  std::uint32_t unused;
};
static_assert(sizeof(PointRecord) == 32);
constexpr std::uint32_t kFirstPoint = 1, kLastPoint = 2;

// plane_cut's triangle groups (docs/document-format.md): 0 the outer surface, 1 the cavity
// walls, kFirstCapGroup + p the cap on plane p (the renderer reads them without the cut module).
constexpr std::uint32_t kFirstCapGroup = 2;

// The plane of each group past the walls (index group - kFirstCapGroup) that is a plane_cut's
// cap, with its unit normal toward the removed side: a cap is counter-clockwise seen from there
// (docs/cut.md), so the sum of its triangles' area vectors points there. A group whose
// triangles do not all lie within `tolerance` of one plane (an imported mesh's own groups, one
// per OBJ object) is no cap: nullopt.
std::vector<std::optional<geometry::Plane>> capGroupPlanes(const geometry::Mesh& mesh, double tolerance) {
  if (mesh.groups.size() != mesh.triangles.size()) return {};
  struct Sum {
    Vec3 area = Vec3::Zero(), moment = Vec3::Zero();  // sums of area vectors, of area-weighted centroids
    double weight = 0;
  };
  std::vector<Sum> sums;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups[t] < kFirstCapGroup) continue;
    const std::size_t g = mesh.groups[t] - kFirstCapGroup;
    if (g >= sums.size()) sums.resize(g + 1);
    const auto& tri = mesh.triangles[t];
    const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
    const Vec3 n = (b - a).cross(c - a);
    sums[g].area += n;
    sums[g].moment += n.norm() * (a + b + c) / 3.0;
    sums[g].weight += n.norm();
  }
  std::vector<std::optional<geometry::Plane>> planes(sums.size());
  for (std::size_t g = 0; g < sums.size(); ++g) {
    const double norm = sums[g].area.norm();
    if (!(norm > 0) || !(sums[g].weight > 0)) continue;
    const Vec3 n = sums[g].area / norm;
    planes[g] = geometry::Plane{n, -n.dot(sums[g].moment / sums[g].weight)};
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups[t] < kFirstCapGroup) continue;
    auto& plane = planes[mesh.groups[t] - kFirstCapGroup];
    for (const auto v : mesh.triangles[t])
      if (plane && !(std::abs(plane->normal.dot(mesh.positions[v]) + plane->offset) <= tolerance)) plane.reset();
  }
  return planes;
}

// The planes of the caps on a surface (capGroupPlanes without the groups that are no cap).
std::vector<geometry::Plane> capPlanes(const geometry::Mesh& mesh, double tolerance) {
  std::vector<geometry::Plane> caps;
  for (const auto& p : capGroupPlanes(mesh, tolerance))
    if (p) caps.push_back(*p);
  return caps;
}

// The part of a region its particles are drawn in: outside all of its deactivated parts and
// not cut away by a plane_cut. A ScreenMask's part is what projects through its camera onto its
// side of the end-extended stroke (strictly; the boundary stays shown), as
// sketch::cutScreenRegion removes it; a cut removes the intersection of the removed sides of
// its cap planes (docs/cut.md), found from the region's surface (capPlanes).
class ShownPart {
 public:
  ShownPart(const std::vector<model::ScreenMask>& masks, const geometry::Mesh* surface) {
    for (const auto& m : masks) {
      std::vector<Vec2> line;
      try {
        line = geometry::extendToScreenEdges(m.stroke, m.camera).points();
      } catch (const Error&) {
        continue;  // a stroke Stroke::validate refuses is no line: it hides nothing
      }
      mMasks.push_back(Mask{m.camera.projectionMatrix() * m.camera.viewMatrix(), double(m.camera.width), double(m.camera.height), std::move(line),
                            m.side >= 0 ? 1.0 : -1.0});
    }
    if (surface && !surface->empty()) {
      const geometry::Box3 box = surface->bounds();
      const double size = (box.hi - box.lo).norm();
      mCuts = capPlanes(*surface, 1e-6 * size);
      mCutTolerance = 1e-9 * size;
    }
  }
  // Whether nothing is hidden.
  bool whole() const { return mMasks.empty() && mCuts.empty(); }
  bool contains(const Vec3& x) const {
    for (const Mask& m : mMasks) {
      const Eigen::Vector4d q = m.viewProj * x.homogeneous();
      const Vec2 screen((q.x() / q.w() + 1.0) * 0.5 * m.width, (1.0 - q.y() / q.w()) * 0.5 * m.height);  // as Camera::project
      if (m.side * geometry::leftDistance(m.line, screen) > 0) return false;
    }
    if (mCuts.empty()) return true;
    return !std::all_of(mCuts.begin(), mCuts.end(), [&](const geometry::Plane& p) { return p.normal.dot(x) + p.offset > mCutTolerance; });
  }

 private:
  struct Mask {
    Mat4 viewProj;
    double width, height;
    std::vector<Vec2> line;  // the end-extended stroke
    double side;
  };
  std::vector<Mask> mMasks;
  std::vector<geometry::Plane> mCuts;  // unit normals
  double mCutTolerance = 0;
};

bool sameMasks(const std::vector<model::ScreenMask>& a, const std::vector<model::ScreenMask>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const model::ScreenMask& x, const model::ScreenMask& y) {
    return x.side == y.side && x.camera == y.camera && x.stroke.closed() == y.stroke.closed() && x.stroke.points() == y.stroke.points();
  });
}

// The sample points of a particle set that lie in the shown part, as PointRecords, particle
// after particle; ends[i] is the end of particle i's records. Each run of consecutive shown
// points of a particle is a chain of its own (kFirstPoint to kLastPoint), so a stroke that
// crosses into a hidden part ends at its last shown point.
std::vector<PointRecord> shownRecords(const model::ParticleSet& set, const ShownPart& part, std::vector<std::size_t>& ends) {
  const std::size_t n = set.particles.size();
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = set.particles[i].example;
    offset[i + 1] = offset[i] + (e < set.shapes.size() ? set.shapes[e].points.size() : 0);
  }
  std::vector<PointRecord> all(offset[n]);
  std::vector<std::uint8_t> keep(offset[n], 1);
  parallelFor(
      n,
      [&](std::size_t i) {
        const std::size_t first = offset[i], count = offset[i + 1] - first;
        if (count == 0) return;
        const model::Particle& p = set.particles[i];
        const auto& shape = set.shapes[p.example];
        const Eigen::Matrix3d rot = p.rotation.toRotationMatrix();
        const std::uint32_t color = volume::packColor(p.color);
        for (std::size_t k = 0; k < count; ++k) {
          const Vec3 w = p.position + p.scale * (rot * shape.points[k]);  // as ParticleSet::worldPoints
          if (!part.whole()) keep[first + k] = part.contains(w);
          all[first + k] = PointRecord{{float(w.x()), float(w.y()), float(w.z())}, float(0.5 * shape.width), float(shape.softness), 0, color, 0};
        }
        for (std::size_t k = 0; k < count; ++k)
          all[first + k].flags = (k == 0 || !keep[first + k - 1] ? kFirstPoint : 0) | (k + 1 == count || !keep[first + k + 1] ? kLastPoint : 0);
      },
      256);
  std::vector<PointRecord> out;
  out.reserve(all.size());
  ends.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = offset[i]; k < offset[i + 1]; ++k)
      if (keep[k]) out.push_back(all[k]);
    ends[i] = out.size();
  }
  return out;
}

// The particle draws' index pattern: kGlyphsPerInstance quads.
std::vector<std::uint16_t> quadPattern() {
  std::vector<std::uint16_t> idx;
  for (int g = 0; g < kGlyphsPerInstance; ++g) {
    const int b = 4 * g;
    for (int v : {b, b + 1, b + 3, b, b + 3, b + 2}) idx.push_back(std::uint16_t(v));
  }
  return idx;
}

}  // namespace

struct Renderer::Impl {
  struct GpuMesh {
    const geometry::Mesh* source = nullptr;  // identity of the uploaded surface
    std::shared_ptr<const geometry::Mesh> keepAlive;
    GLuint vao = 0, vbo = 0, ebo = 0;  // vertices (a corner each where normals, colors or uv differ) and triangles' indices
    GLsizei indexCount = 0;
    Color color;  // what was baked into the vertices
    std::vector<Color> groupColors;
    std::vector<std::shared_ptr<const io::Image>> images;  // identity of the group textures
    struct Draw {
      GLint first;  // the first index
      GLsizei count;
      GLuint texture;  // 0: vertex colors
    };
    std::vector<Draw> draws;
    std::vector<GLuint> textures;
    int solid = -1;  // index into solids of the region's solid texture, or -1 (set by each setModel)
    bool capsOnly = false;  // every triangle on a cut plane (a dragged cut's caps, cut::addCaps)
    geometry::Box3 bounds;
  };
  // A region's solid texture as a 3D texture, nearest filtering, the background beyond it.
  struct GpuSolid {
    std::shared_ptr<const volume::SolidTexture> source;  // identity (and keeps the address unique)
    GLuint texture = 0;
    Eigen::Vector3f scale = Eigen::Vector3f::Zero(), offset = Eigen::Vector3f::Zero();  // world to texture coordinates
  };
  // The sample points (PointRecords) of a particle set that lie in the shown part of its region
  // (ShownPart of the region's surface and deactivated parts, the cache's key with the set) in
  // buffer textures: one, unless the driver's buffer texture size makes it more (split between
  // particles).
  struct GpuParticles {
    std::shared_ptr<const model::ParticleSet> source;
    std::shared_ptr<const geometry::Mesh> surface;
    std::vector<model::ScreenMask> masks;
    struct Chunk {
      GLuint buffer = 0, texture = 0;
      GLsizei points = 0;
    };
    std::vector<Chunk> chunks;
    bool shows(const std::shared_ptr<const model::ParticleSet>& set, const model::Region& r) const {
      return source == set && surface == r.surface && sameMasks(masks, r.deactivatedParts);
    }
  };
  GLuint geometryProgram = 0, peelProgram = 0, capsuleProgram = 0, billboardProgram = 0, emptyVao = 0;
  // The composite programs made so far, by their features (compositeProgram()).
  std::vector<std::pair<std::string, GLuint>> compositePrograms;
  GLuint compositeProgram(int super, bool lines, bool ghosts, bool particles, int layers, bool hiddenLines, bool xray) {
    const std::string defines = "#version 330 core\n#define SUPER " + std::to_string(super) + "\n#define LINES " + std::to_string(int(lines)) +
                                "\n#define GHOST " + std::to_string(int(ghosts)) + "\n#define PARTICLES " + std::to_string(int(particles)) +
                                "\n#define LAYERS " + std::to_string(layers) + "\n#define HIDDEN_LINES " + std::to_string(int(hiddenLines)) +
                                "\n#define XRAY " + std::to_string(int(xray)) + "\n";
    for (const auto& [key, program] : compositePrograms)
      if (key == defines) return program;
    compositePrograms.emplace_back(defines, link(kCompositeVs, (defines + kCompositeFs).c_str()));
    return compositePrograms.back().second;
  }
  GLuint fbo = 0, colorTex = 0, normalTex = 0, depthRb = 0;
  GLuint ghostFbo = 0, ghostColorTex = 0, ghostTex = 0, ghostDepthRb = 0;
  GLuint particleFbo = 0, particleTex = 0;  // billboards, over the main depth buffer
  // The peeled layers behind the visible surface (made when first asked for): color and eye depth.
  static constexpr int kMaxLayers = 3;
  GLuint peelFbo[kMaxLayers] = {}, peelColorTex[kMaxLayers] = {}, peelDepthTex[kMaxLayers] = {}, peelDepthRb[kMaxLayers] = {};
  double sceneSize = 1;  // the diagonal of the shown surfaces' bounds
  GLuint quadVao = 0, quadEbo = 0;  // the particle draws' index pattern
  int fboW = 0, fboH = 0;
  std::vector<GpuMesh> meshes;
  std::vector<GpuMesh> ghosts;  // whole solids of regions with deactivated parts
  std::vector<GpuSolid> solids;
  std::vector<GpuParticles> particleSets;  // of the visible regions
  UploadCounts counts;

  void release(GpuMesh& m) {
    if (!m.textures.empty()) glDeleteTextures(GLsizei(m.textures.size()), m.textures.data());
    m.textures.clear();
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ebo);
    glDeleteVertexArrays(1, &m.vao);
  }
  void release(GpuSolid& s) {
    glDeleteTextures(1, &s.texture);
    s.texture = 0;
  }
  void release(GpuParticles& p) {
    for (auto& c : p.chunks) {
      glDeleteTextures(1, &c.texture);
      glDeleteBuffers(1, &c.buffer);
    }
    p.chunks.clear();
  }

  GpuSolid uploadSolid(std::shared_ptr<const volume::SolidTexture> solid) {
    const volume::ColorGrid& g = solid->grid;
    const volume::Index3 d = g.dims();
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    if (d.maxCoeff() > maxSize)
      throw Error(ErrorCode::Unsupported, "solid texture of " + std::to_string(d.maxCoeff()) + " voxels along an axis exceeds this OpenGL driver's 3D texture size " +
                                              std::to_string(maxSize));
    const std::vector<std::uint32_t> voxels = denseVoxels(g);
    GpuSolid s;
    s.source = std::move(solid);
    glGenTextures(1, &s.texture);
    glBindTexture(GL_TEXTURE_3D, s.texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, d.x(), d.y(), d.z(), 0, GL_RGBA, GL_UNSIGNED_INT_8_8_8_8_REV, voxels.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAX_LEVEL, 0);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_BORDER);
    const Color bg = volume::unpackColor(g.background());
    const float border[4] = {bg.r, bg.g, bg.b, bg.a};
    glTexParameterfv(GL_TEXTURE_3D, GL_TEXTURE_BORDER_COLOR, border);
    glBindTexture(GL_TEXTURE_3D, 0);
    // Voxel (i, j, k) has its center at origin + voxelSize * (i, j, k) and covers texture
    // coordinates [i, i + 1) / dims: nearest filtering then picks the voxel SolidTexture::sample does.
    const auto& t = g.transform();
    for (int a = 0; a < 3; ++a) {
      s.scale[a] = float(1.0 / (t.voxelSize * d[a]));
      s.offset[a] = float((0.5 - t.origin[a] / t.voxelSize) / d[a]);
    }
    ++counts.solidTextures;
    return s;
  }

  GpuParticles uploadParticles(std::shared_ptr<const model::ParticleSet> set, const model::Region& region) {
    GLint maxTexels = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
    const std::size_t perChunk = std::max<std::size_t>(1, std::size_t(maxTexels) / 2);
    GpuParticles g;
    g.source = std::move(set);
    g.surface = region.surface;
    g.masks = region.deactivatedParts;
    std::vector<std::size_t> ends;
    const std::vector<PointRecord> records = shownRecords(*g.source, ShownPart(g.masks, g.surface.get()), ends);
    auto upload = [&](std::size_t begin, std::size_t end) {
      if (begin == end) return;
      GpuParticles::Chunk c;
      glGenBuffers(1, &c.buffer);
      glBindBuffer(GL_TEXTURE_BUFFER, c.buffer);
      glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr((end - begin) * sizeof(PointRecord)), records.data() + begin, GL_STATIC_DRAW);
      glGenTextures(1, &c.texture);
      glBindTexture(GL_TEXTURE_BUFFER, c.texture);
      glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32UI, c.buffer);
      glBindTexture(GL_TEXTURE_BUFFER, 0);
      glBindBuffer(GL_TEXTURE_BUFFER, 0);
      c.points = GLsizei(end - begin);
      g.chunks.push_back(c);
    };
    std::size_t begin = 0, end = 0;  // the chunk being filled
    for (const std::size_t next : ends) {
      if (next - begin > perChunk && end > begin) {
        upload(begin, end);
        begin = end;
      }
      end = next;
    }
    upload(begin, end);
    ++counts.particleSets;
    return g;
  }

  // The index pattern the particle draws share (the vertices come from gl_VertexID).
  void makeQuadPattern() {
    const std::vector<std::uint16_t> quads = quadPattern();
    glGenVertexArrays(1, &quadVao);
    glBindVertexArray(quadVao);
    glGenBuffers(1, &quadEbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, quadEbo);  // part of the vertex array
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(quads.size() * sizeof(std::uint16_t)), quads.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
  }

  // Draws a quad glyph for every particle point with `program` (current).
  void drawParticleBatches(GLuint program) {
    constexpr int perInstance = kGlyphsPerInstance, indicesPerGlyph = 6;
    glBindVertexArray(quadVao);
    glUniform1i(glGetUniformLocation(program, "uPoints"), 6);
    glUniform1i(glGetUniformLocation(program, "uPerInstance"), perInstance);
    const GLint count = glGetUniformLocation(program, "uCount"), first = glGetUniformLocation(program, "uFirst");
    glActiveTexture(GL_TEXTURE6);
    for (const auto& p : particleSets)
      for (const auto& c : p.chunks) {
        glBindTexture(GL_TEXTURE_BUFFER, c.texture);
        glUniform1i(count, c.points);
        const GLsizei full = c.points / perInstance, rest = c.points % perInstance;
        glUniform1i(first, 0);
        if (full > 0) glDrawElementsInstanced(GL_TRIANGLES, perInstance * indicesPerGlyph, GL_UNSIGNED_SHORT, nullptr, full);
        glUniform1i(first, full * perInstance);
        if (rest > 0) glDrawElements(GL_TRIANGLES, rest * indicesPerGlyph, GL_UNSIGNED_SHORT, nullptr);
      }
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(0);
  }

  // Moves the cached entry that `same` accepts from `cache` to `next` (making it with `upload()`
  // when there is none) and returns its index in `next`.
  template <class Gpu, class Same, class Upload>
  static int reuseOrUpload(std::vector<Gpu>& cache, std::vector<Gpu>& next, Same same, Upload upload) {
    for (std::size_t k = 0; k < next.size(); ++k)
      if (same(next[k])) return int(k);
    auto it = std::find_if(cache.begin(), cache.end(), same);
    if (it != cache.end()) {
      next.push_back(std::move(*it));
      *it = Gpu{};  // moved: nothing left to release
    } else {
      next.push_back(upload());
    }
    return int(next.size() - 1);
  }

  // Replaces `cache` by `next`, releasing what was not carried over.
  template <class Gpu>
  void replaceCache(std::vector<Gpu>& cache, std::vector<Gpu>&& next) {
    for (auto& g : cache)
      if (g.source) release(g);
    cache = std::move(next);
  }

  GpuMesh upload(const model::Region& r) {
    const auto& mesh = *r.surface;
    // Per-corner normals: average the normals of the faces around a vertex that lie within a
    // crease angle of this face, so boxes keep hard edges and smooth surfaces stay smooth. A
    // cap (a plane_cut group) is flat: its corners take only its own faces, or a wall meeting it
    // at a shallow angle tilts the normals of the long cap triangles reaching the rim (a dark
    // wedge across a cap seen square-on, #17 item 12).
    const double creaseCos = std::cos(40.0 * M_PI / 180.0);
    const std::size_t nt = mesh.triangles.size(), nv = mesh.positions.size();
    std::vector<Vec3> faceN(nt), faceUnit(nt);
    // The triangles around each vertex (offsets into one list).
    std::vector<std::uint32_t> aroundStart(nv + 1, 0), around(nt * 3);
    for (std::size_t t = 0; t < nt; ++t) {
      const auto& tri = mesh.triangles[t];
      faceN[t] = (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
      faceUnit[t] = faceN[t].normalized();
      for (auto v : tri) ++aroundStart[v + 1];
    }
    for (std::size_t v = 0; v < nv; ++v) aroundStart[v + 1] += aroundStart[v];
    {
      std::vector<std::uint32_t> fill(aroundStart.begin(), aroundStart.end() - 1);
      for (std::size_t t = 0; t < nt; ++t)
        for (auto v : mesh.triangles[t]) around[fill[v]++] = std::uint32_t(t);
    }
    const geometry::Box3 box = mesh.bounds();
    const std::vector<std::optional<geometry::Plane>> caps = capGroupPlanes(mesh, 1e-6 * (box.hi - box.lo).norm());
    auto isCap = [&](std::size_t t) {
      return !caps.empty() && mesh.groups[t] >= kFirstCapGroup && mesh.groups[t] - kFirstCapGroup < caps.size() && caps[mesh.groups[t] - kFirstCapGroup];
    };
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
    // Corners with the same vertex and the same attributes share one GPU vertex (a smooth
    // surface's corners all do), so the vertex stage runs once per vertex, not per corner.
    constexpr std::uint32_t kNone = ~std::uint32_t(0);
    constexpr int kFloats = 12;
    std::vector<float> data;
    data.reserve(nv * kFloats * 5 / 4);
    std::vector<std::uint32_t> indices, firstOf(nv, kNone), nextOf;
    indices.reserve(nt * 3);
    nextOf.reserve(nv * 5 / 4);
    for (std::uint32_t t : order) {
      const Vec3& self = faceUnit[t];
      const int tex = textureOf(t);
      for (auto v : mesh.triangles[t]) {
        Vec3 n = Vec3::Zero();
        const bool cap = isCap(t);
        for (std::uint32_t k = aroundStart[v]; k < aroundStart[v + 1]; ++k) {
          const std::uint32_t o = around[k];
          if (cap ? mesh.groups[o] != mesh.groups[t] : isCap(o)) continue;
          if (faceUnit[o].dot(self) >= creaseCos) n += faceN[o];
        }
        n = n.norm() > 0 ? Vec3(n.normalized()) : self;
        const auto& p = mesh.positions[v];
        // Bake material (or group) color times vertex color into the vertex.
        const Color vc = mesh.colors.empty() ? Color{} : mesh.colors[v];
        const Color& base = !mesh.groups.empty() && mesh.groups[t] < r.groupColors.size() ? r.groupColors[mesh.groups[t]] : r.material.color;
        const Color c{vc.r * base.r, vc.g * base.g, vc.b * base.b, vc.a * base.a};
        Eigen::Vector2f uv(0, 0);
        if (tex >= 0) uv = r.groupTextures[std::size_t(tex)].uvOf(mesh, v);
        const float vtx[kFloats] = {float(p.x()), float(p.y()), float(p.z()), float(n.x()), float(n.y()), float(n.z()), c.r, c.g, c.b, c.a, uv.x(), uv.y()};
        std::uint32_t id = firstOf[v];
        while (id != kNone && !std::equal(vtx, vtx + kFloats, data.data() + std::size_t(id) * kFloats)) id = nextOf[id];
        if (id == kNone) {
          id = std::uint32_t(nextOf.size());
          nextOf.push_back(firstOf[v]);
          firstOf[v] = id;
          data.insert(data.end(), vtx, vtx + kFloats);
        }
        indices.push_back(id);
      }
    }
    GpuMesh g;
    g.capsOnly = nt > 0;
    for (std::size_t t = 0; t < nt && g.capsOnly; ++t) g.capsOnly = isCap(t);
    g.source = r.surface.get();
    g.keepAlive = r.surface;
    g.bounds = box;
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
    glGenBuffers(1, &g.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);  // part of the vertex array
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
    const GLsizei stride = kFloats * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(10 * sizeof(float)));
    glBindVertexArray(0);
    ++counts.surfaces;
    return g;
  }

  void releaseFbos() {
    for (GLuint* f : {&fbo, &ghostFbo, &particleFbo}) glDeleteFramebuffers(1, f);
    for (GLuint* t : {&colorTex, &normalTex, &ghostColorTex, &ghostTex, &particleTex}) glDeleteTextures(1, t);
    for (GLuint* r : {&depthRb, &ghostDepthRb}) glDeleteRenderbuffers(1, r);
    fbo = ghostFbo = particleFbo = 0;
    for (int k = 0; k < kMaxLayers; ++k) {
      if (!peelFbo[k]) continue;
      glDeleteFramebuffers(1, &peelFbo[k]);
      glDeleteTextures(1, &peelColorTex[k]);
      glDeleteTextures(1, &peelDepthTex[k]);
      glDeleteRenderbuffers(1, &peelDepthRb[k]);
      peelFbo[k] = 0;
    }
  }

  // A color + normal/depth target with its own depth buffer (`depthOnly`: the second
  // attachment holds the eye depth alone, R32F).
  void makeTarget(int w, int h, GLuint& target, GLuint& color, GLuint& normal, GLuint& depth, bool depthOnly = false) {
    glGenFramebuffers(1, &target);
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    makeTex(w, h, color, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_COLOR_ATTACHMENT0);
    if (depthOnly) makeTex(w, h, normal, GL_R32F, GL_RED, GL_FLOAT, GL_COLOR_ATTACHMENT1);
    else makeTex(w, h, normal, GL_RGBA32F, GL_RGBA, GL_FLOAT, GL_COLOR_ATTACHMENT1);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    checkTarget();
  }

  // A w x h texture, nearest filtering, attached to the bound framebuffer.
  static void makeTex(int w, int h, GLuint& tex, GLint internal, GLenum format, GLenum type, GLenum attachment) {
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, tex, 0);
  }

  static void checkTarget() {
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
    // Billboards: their own color, the surfaces' depth (tested, so surfaces in front hide them).
    glGenFramebuffers(1, &particleFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, particleFbo);
    makeTex(w, h, particleTex, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_COLOR_ATTACHMENT0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthRb);
    checkTarget();
  }

  void setCamera(GLuint program, const geometry::Camera& camera) {
    glUseProgram(program);
    setMat(program, "uView", camera.viewMatrix());
    setMat(program, "uProj", camera.projectionMatrix());
  }

  void drawSurfaces(const geometry::Camera& camera, const RenderOptions& options, GLuint program);
  void setClipPlanes(GLuint program, const std::vector<geometry::Plane>& planes) const;
  void setClipTolerance(GLuint program, const GpuMesh& mesh) const;
  void drawParticleMeshes(const geometry::Camera& camera, const RenderOptions& options);
  void drawGhosts();
  void drawBillboards(const geometry::Camera& camera);
  void peelLayers(const geometry::Camera& camera, const RenderOptions& options, int layers);
  void composite(const geometry::Camera& camera, const RenderOptions& options, int ss, bool ghosts, bool billboards, int layers,
                 unsigned targetFbo);
};

void Renderer::Impl::setClipPlanes(GLuint program, const std::vector<geometry::Plane>& planes) const {
  if (planes.size() > 3) throw Error(ErrorCode::InvalidArgument, "at most 3 clip planes, got " + std::to_string(planes.size()));
  float clip[12] = {};
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const double len = planes[k].normal.norm();
    if (!(len > 0) || !std::isfinite(planes[k].offset)) throw Error(ErrorCode::InvalidArgument, "clip plane " + std::to_string(k + 1) + " has no direction");
    for (int c = 0; c < 3; ++c) clip[4 * k + std::size_t(c)] = float(planes[k].normal[c] / len);
    clip[4 * k + 3] = float(planes[k].offset / len);
  }
  glUniform4fv(glGetUniformLocation(program, "uClip"), 3, clip);
  glUniform1i(glGetUniformLocation(program, "uClipCount"), int(planes.size()));
}

// Caps on the clip planes are kept a hair beyond them; every other surface is clipped a hair
// before them, so that none of it pokes through a cap it nearly touches (a vessel grazing the
// plane would z-fight with the organ's cap).
void Renderer::Impl::setClipTolerance(GLuint program, const GpuMesh& mesh) const {
  glUniform1f(glGetUniformLocation(program, "uClipTol"), float((mesh.capsOnly ? 1e-5 : -1e-5) * sceneSize));
}

void Renderer::Impl::drawSurfaces(const geometry::Camera& camera, const RenderOptions& options, GLuint gp) {
  setCamera(gp, camera);
  glUniform1i(glGetUniformLocation(gp, "uToon"), options.toon ? 1 : 0);
  setColor(gp, "uColor", Color{1, 1, 1, 1});  // colors are baked into the vertices
  glUniform1i(glGetUniformLocation(gp, "uTex"), 3);
  glUniform1i(glGetUniformLocation(gp, "uSolidTex"), 5);
  setClipPlanes(gp, options.clipPlanes);
  for (const auto& m : meshes) {
    if (!options.clipPlanes.empty()) setClipTolerance(gp, m);
    const GpuSolid* solid = m.solid >= 0 ? &solids[std::size_t(m.solid)] : nullptr;
    glUniform1i(glGetUniformLocation(gp, "uSolid"), solid ? 1 : 0);
    if (solid) {
      glActiveTexture(GL_TEXTURE5);
      glBindTexture(GL_TEXTURE_3D, solid->texture);
      glUniform3fv(glGetUniformLocation(gp, "uSolidScale"), 1, solid->scale.data());
      glUniform3fv(glGetUniformLocation(gp, "uSolidOffset"), 1, solid->offset.data());
    }
    glActiveTexture(GL_TEXTURE3);
    glBindVertexArray(m.vao);
    for (const auto& d : m.draws) {
      glUniform1i(glGetUniformLocation(gp, "uTextured"), d.texture ? 1 : 0);
      glBindTexture(GL_TEXTURE_2D, d.texture);
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, reinterpret_cast<void*>(std::size_t(d.first) * sizeof(std::uint32_t)));
    }
  }
  glUniform1i(glGetUniformLocation(gp, "uTextured"), 0);
  glUniform1i(glGetUniformLocation(gp, "uSolid"), 0);
  glActiveTexture(GL_TEXTURE5);
  glBindTexture(GL_TEXTURE_3D, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(0);
}

// Opaque capsules into the surfaces' buffers: shaded, outlined and depth-tested like them.
void Renderer::Impl::drawParticleMeshes(const geometry::Camera& camera, const RenderOptions& options) {
  GLuint cp = capsuleProgram;
  setCamera(cp, camera);
  const Eigen::Matrix4f projInv = camera.projectionMatrix().cast<float>().inverse();
  glUniformMatrix4fv(glGetUniformLocation(cp, "uProjInv"), 1, GL_FALSE, projInv.data());
  glUniform1i(glGetUniformLocation(cp, "uToon"), options.toon ? 1 : 0);
  drawParticleBatches(cp);
}

void Renderer::Impl::drawGhosts() {
  glBindFramebuffer(GL_FRAMEBUFFER, ghostFbo);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  glClearBufferfv(GL_COLOR, 1, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(geometryProgram);  // its camera and uniforms are still those of drawSurfaces()
  for (const auto& m : ghosts) {
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
}

// Billboards over the surfaces' depth: first the opaque cores (writing depth, so nearer cores
// hide farther ones whatever their order), then the soft rims blended over them without
// writing depth. The surfaces' depth hides particles behind a surface.
void Renderer::Impl::drawBillboards(const geometry::Camera& camera) {
  glBindFramebuffer(GL_FRAMEBUFFER, particleFbo);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  GLuint bp = billboardProgram;
  setCamera(bp, camera);
  for (int pass = 0; pass < 2; ++pass) {
    glUniform1i(glGetUniformLocation(bp, "uPass"), pass);
    glDepthMask(pass == 0 ? GL_TRUE : GL_FALSE);
    if (pass == 1) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    }
    drawParticleBatches(bp);
  }
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

// Depth peeling: layer k holds the nearest surfaces behind layer k - 1 (layer 0 the visible
// one, drawn by drawSurfaces into the main target), each more than a small gap behind it.
void Renderer::Impl::peelLayers(const geometry::Camera& camera, const RenderOptions& options, int layers) {
  // X-ray shows the layers' colors: the shading program, told to peel; else depth alone.
  const bool shade = options.xray < 1.0f;
  const GLuint program = shade ? geometryProgram : peelProgram;
  glUseProgram(program);
  glUniform1i(glGetUniformLocation(program, "uPeel"), 1);
  glUniform1i(glGetUniformLocation(program, "uPrevDepth"), 7);
  glUniform1f(glGetUniformLocation(program, "uPeelGap"), float(2e-3 * sceneSize));
  const float zero[4] = {0, 0, 0, 0};
  for (int k = 0; k < layers; ++k) {
    if (!peelFbo[k]) {
      try {
        makeTarget(fboW, fboH, peelFbo[k], peelColorTex[k], peelDepthTex[k], peelDepthRb[k], true);
      } catch (const Error&) {
        glDeleteFramebuffers(1, &peelFbo[k]);
        glDeleteTextures(1, &peelColorTex[k]);
        glDeleteTextures(1, &peelDepthTex[k]);
        glDeleteRenderbuffers(1, &peelDepthRb[k]);
        peelFbo[k] = 0;
        throw;
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, peelFbo[k]);
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, zero);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(program);
    glUniform1i(glGetUniformLocation(program, "uPrevChannel"), k == 0 ? 3 : 0);
    glActiveTexture(GL_TEXTURE7);
    glBindTexture(GL_TEXTURE_2D, k == 0 ? normalTex : peelDepthTex[k - 1]);
    drawSurfaces(camera, options, program);
  }
  glUseProgram(geometryProgram);
  glUniform1i(glGetUniformLocation(geometryProgram, "uPeel"), 0);
  glActiveTexture(GL_TEXTURE7);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
}

void Renderer::Impl::composite(const geometry::Camera& camera, const RenderOptions& options, int ss, bool ghostLines, bool billboards,
                               int layers, unsigned targetFbo) {
  glBindFramebuffer(GL_FRAMEBUFFER, targetFbo);
  glViewport(0, 0, camera.width, camera.height);
  glDisable(GL_DEPTH_TEST);
  const bool hiddenLines = layers > 0 && options.hiddenLines && options.silhouettes, xray = layers > 0 && options.xray < 1.0f;
  GLuint cp = compositeProgram(ss, options.silhouettes, ghostLines, billboards, layers, hiddenLines, xray);
  glUseProgram(cp);
  const GLuint inputs[4] = {colorTex, normalTex, ghostTex, particleTex};
  for (int k = 0; k < 4; ++k) {
    glActiveTexture(GLenum(GL_TEXTURE0 + k));
    glBindTexture(GL_TEXTURE_2D, inputs[k]);
  }
  glUniform1i(glGetUniformLocation(cp, "uColorTex"), 0);
  glUniform1i(glGetUniformLocation(cp, "uNormalDepthTex"), 1);
  glUniform1i(glGetUniformLocation(cp, "uGhostTex"), 2);
  glUniform1i(glGetUniformLocation(cp, "uParticleTex"), 3);
  // Peeled layers on units 4 to 9; units of layers not drawn get layer 0's, never sampled.
  const char* depthNames[kMaxLayers] = {"uLayerDepth1", "uLayerDepth2", "uLayerDepth3"};
  const char* colorNames[kMaxLayers] = {"uLayerColor1", "uLayerColor2", "uLayerColor3"};
  for (int k = 0; k < kMaxLayers; ++k) {
    const int from = k < layers ? k : 0;
    glActiveTexture(GLenum(GL_TEXTURE4 + 2 * k));
    glBindTexture(GL_TEXTURE_2D, layers > 0 ? peelDepthTex[from] : 0);
    glUniform1i(glGetUniformLocation(cp, depthNames[k]), 4 + 2 * k);
    glActiveTexture(GLenum(GL_TEXTURE5 + 2 * k));
    glBindTexture(GL_TEXTURE_2D, layers > 0 ? peelColorTex[from] : 0);
    glUniform1i(glGetUniformLocation(cp, colorNames[k]), 5 + 2 * k);
  }
  glUniform1f(glGetUniformLocation(cp, "uXray"), std::clamp(options.xray, 0.05f, 1.0f));
  glUniform1f(glGetUniformLocation(cp, "uRadius"), std::clamp(options.lineWidthPx, 0.5f, 8.0f) * float(ss) * 0.5f);
  glUniform1f(glGetUniformLocation(cp, "uCreaseCos"), std::cos(options.creaseAngleDeg * float(M_PI) / 180.0f));
  setColor(cp, "uBgTop", options.backgroundTop);
  setColor(cp, "uBgBottom", options.backgroundBottom);
  glUniform2f(glGetUniformLocation(cp, "uOutSize"), float(camera.width), float(camera.height));
  glBindVertexArray(emptyVao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  for (int unit = 4; unit < 4 + 2 * kMaxLayers; ++unit) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glActiveTexture(GL_TEXTURE0);
}

Renderer::Renderer() : mImpl(std::make_unique<Impl>()) {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!version) throw Error(ErrorCode::Unsupported, "no current OpenGL context");
  if (epoxy_gl_version() < 33)
    throw Error(ErrorCode::Unsupported, std::string("OpenGL 3.3 is required, the context offers ") + version);
  mImpl->geometryProgram = link(kGeometryVs, geometryFs().c_str());
  mImpl->peelProgram = link(kGeometryVs, peelFs().c_str());
  mImpl->compositeProgram(1, true, false, false, 0, false, false);  // Studio's first frame; compile errors show at once
  mImpl->capsuleProgram = link(capsuleVs().c_str(), capsuleFs().c_str());
  mImpl->billboardProgram = link(billboardVs().c_str(), kBillboardFs);
  glGenVertexArrays(1, &mImpl->emptyVao);
  mImpl->makeQuadPattern();
  glUseProgram(mImpl->geometryProgram);
  glUniform1i(glGetUniformLocation(mImpl->geometryProgram, "uPrevDepth"), 7);  // a unit of its own: never the target's textures
  glUseProgram(0);
}

Renderer::~Renderer() {
  for (auto& m : mImpl->meshes) mImpl->release(m);
  for (auto& m : mImpl->ghosts) mImpl->release(m);
  for (auto& s : mImpl->solids) mImpl->release(s);
  for (auto& p : mImpl->particleSets) mImpl->release(p);
  if (mImpl->fbo) mImpl->releaseFbos();
  glDeleteBuffers(1, &mImpl->quadEbo);
  for (GLuint* v : {&mImpl->emptyVao, &mImpl->quadVao}) glDeleteVertexArrays(1, v);
  for (GLuint p : {mImpl->geometryProgram, mImpl->peelProgram, mImpl->capsuleProgram, mImpl->billboardProgram}) glDeleteProgram(p);
  for (const auto& c : mImpl->compositePrograms) glDeleteProgram(c.second);
}

void Renderer::setModel(const model::Model& model) {
  std::vector<Impl::GpuMesh> next;
  std::vector<Impl::GpuSolid> solids;
  std::vector<Impl::GpuParticles> particleSets;
  for (const auto& r : model.regions()) {
    if (!r.visible || r.deactivated) continue;
    if (const auto set = r.derived.get<model::ParticleSet>())
      Impl::reuseOrUpload(
          mImpl->particleSets, particleSets, [&](const Impl::GpuParticles& g) { return g.shows(set, r); },
          [&] { return mImpl->uploadParticles(set, r); });
    if (!r.surface || r.surface->empty()) continue;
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
      it->vao = it->vbo = it->ebo = 0;
      it->textures.clear();
    } else {
      next.push_back(mImpl->upload(r));
    }
    const auto solid = r.derived.get<volume::SolidTexture>();
    next.back().solid = solid ? Impl::reuseOrUpload(
                                    mImpl->solids, solids, [&](const Impl::GpuSolid& g) { return g.source == solid; },
                                    [&] { return mImpl->uploadSolid(solid); })
                              : -1;
  }
  for (auto& m : mImpl->meshes)
    if (m.vao) mImpl->release(m);
  mImpl->meshes = std::move(next);
  geometry::Box3 box;
  for (const auto& m : mImpl->meshes) box.extend(m.bounds);
  mImpl->sceneSize = mImpl->meshes.empty() ? 1.0 : (box.hi - box.lo).norm();
  mImpl->replaceCache(mImpl->solids, std::move(solids));
  mImpl->replaceCache(mImpl->particleSets, std::move(particleSets));
  // Ghosts change only with deactivation; re-upload them when they do.
  std::vector<Impl::GpuMesh> ghosts;
  for (const auto& r : model.regions()) {
    const auto ghostSurface = r.derived.get<model::GhostSurface>();
    if (!r.visible || r.deactivated || !ghostSurface || ghostSurface->mesh.empty()) continue;
    auto it = std::find_if(mImpl->ghosts.begin(), mImpl->ghosts.end(), [&](const Impl::GpuMesh& g) { return g.source == &ghostSurface->mesh; });
    if (it != mImpl->ghosts.end()) {
      ghosts.push_back(*it);
      it->source = nullptr;
      it->vao = it->vbo = it->ebo = 0;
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
  glDisable(GL_BLEND);
  const float zero[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, zero);
  glClearBufferfv(GL_COLOR, 1, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(mImpl->geometryProgram);
  glUniform1i(glGetUniformLocation(mImpl->geometryProgram, "uPeel"), 0);  // also after a peel that threw
  mImpl->drawSurfaces(camera, options, mImpl->geometryProgram);
  const bool anyParticles = std::any_of(mImpl->particleSets.begin(), mImpl->particleSets.end(), [](const auto& p) { return !p.chunks.empty(); });
  if (anyParticles && options.particles == ParticleDisplay::Meshes) mImpl->drawParticleMeshes(camera, options);
  const bool billboards = anyParticles && options.particles == ParticleDisplay::Billboards;
  if (billboards) mImpl->drawBillboards(camera);
  const bool ghosts = !mImpl->ghosts.empty() && options.silhouettes;
  if (ghosts) {
    mImpl->setCamera(mImpl->geometryProgram, camera);
    mImpl->drawGhosts();
  }
  const bool peel = !mImpl->meshes.empty() && ((options.hiddenLines && options.silhouettes) || options.xray < 1.0f);
  const int layers = peel ? std::clamp(options.hiddenLayers, 1, int(Impl::kMaxLayers)) : 0;
  if (layers > 0) mImpl->peelLayers(camera, options, layers);
  mImpl->composite(camera, options, ss, ghosts, billboards, layers, targetFbo);
}

UploadCounts Renderer::uploads() const { return mImpl->counts; }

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
