// OSMesa renderer (see renderer.h). GL calls go to libOSMesa, which exports the GL 4.5 core
// functions (docs/notes.md: GL_GLEXT_PROTOTYPES + -lOSMesa, never libGL).
#include "heed/sim/renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace heed::sim {

namespace {

[[noreturn]] void FailField(const std::string& where, const std::string& field, double value,
                            const std::string& expected) {
  std::ostringstream os;
  os << where << "." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos_M;
layout(location = 1) in vec3 a_nrm_M;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_X_CM;
uniform mat4 u_proj;
out vec3 v_pos_C;
out vec3 v_nrm_C;
out vec2 v_uv;
void main() {
  vec4 p = u_X_CM * vec4(a_pos_M, 1.0);
  v_pos_C = p.xyz;
  v_nrm_C = mat3(u_X_CM) * a_nrm_M;
  v_uv = a_uv;
  gl_Position = u_proj * p;
}
)";

// What the per-pixel (kShadeFragmentShader) and the per-vertex (kLitVertexShader) lighting
// share, placed after each one's uniforms (u_id among them): the shadow spheres' visibility of a
// light at a point in C, and Blinn-Phong's highlight.
const char* kLightingGlsl = R"(
#ifdef SHADOWS
uniform vec4 u_sphere[SHADOWS];  // centre in C (mm), radius
uniform uint u_sphere_skip[SHADOWS];
// How much of a light arriving at pos_C along unit l from distance maxt no sphere blocks: 0
// where the ray passes within 0.8 radii of a centre, 1 beyond 1.1 radii, smooth between.
float Visible(vec3 pos_C, vec3 l, float maxt) {
  float v = 1.0;
  for (int i = 0; i < SHADOWS; ++i) {
    vec3 oc = u_sphere[i].xyz - pos_C;
    float t = dot(oc, l);
    float d = sqrt(max(dot(oc, oc) - t * t, 0.0));
    float r = u_sphere[i].w;
    bool between = t > 0.0 && t < maxt && u_sphere_skip[i] != u_id;
    v *= between ? smoothstep(0.8 * r, 1.1 * r, d) : 1.0;
  }
  return v;
}
#endif
// Blinn-Phong's specular term, exponent 32, of a light along unit l: five squarings.
float Highlight(vec3 n, vec3 l, vec3 view) {
  float s = max(dot(n, normalize(l + view)), 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  return s;
}
)";

// Compiled per (TEXTURED, LIGHTS) on first use. LIGHTS lists the frame's lights by kind, e.g.
// "POINT(0) DIRECTIONAL(1)", so each light's code is straight-line: llvmpipe runs both sides of
// a branch and every iteration of a loop over a uniform count (that loop made the shader ten
// times slower than a constant one). The specular power is five squarings, not pow() (exp2 and
// log2 in llvmpipe). With back-face culling, the empty furnished room went 1.7 -> 1.4 ms a view.
const std::string kShadeFragmentShader = R"(
in vec3 v_pos_C;
in vec3 v_nrm_C;
in vec2 v_uv;
uniform vec3 u_base;
uniform sampler2D u_tex;
uniform float u_specular;
uniform vec3 u_ambient;
uniform vec4 u_light_pos[8];
uniform vec3 u_light_rgb[8];
uniform float u_light_inv_range2[8];
uniform uint u_id;
)" + std::string(kLightingGlsl) + R"(
#ifdef SHADOWS
#define VIS(l, maxt) Visible(v_pos_C, l, maxt)
#else
#define VIS(l, maxt) 1.0
#endif
layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_z;
layout(location = 2) out uint o_id;
// Lambert + Blinn-Phong (exponent 32) of one light arriving along unit l.
vec3 Shine(vec3 l, float att, vec3 rgb, vec3 n, vec3 view, vec3 albedo) {
  float lambert = max(dot(n, l), 0.0);
  float s = Highlight(n, l, view);
  return rgb * att * (albedo * lambert + vec3(lambert > 0.0 ? u_specular * s : 0.0));
}
#define DIRECTIONAL(i) c += Shine(u_light_pos[i].xyz, VIS(u_light_pos[i].xyz, 1e9), \
                                  u_light_rgb[i], n, view, albedo);
#define POINT(i) { \
    vec3 d = u_light_pos[i].xyz - v_pos_C; \
    float il = inversesqrt(dot(d, d)); \
    c += Shine(d * il, VIS(d * il, 1.0 / il), u_light_rgb[i], n, view, albedo); }
#define POINT_FALLOFF(i) { \
    vec3 d = u_light_pos[i].xyz - v_pos_C; \
    float dd = dot(d, d); \
    float il = inversesqrt(dd); \
    c += Shine(d * il, VIS(d * il, 1.0 / il) * (1.0 / (1.0 + dd * u_light_inv_range2[i])), \
               u_light_rgb[i], n, view, albedo); }
void main() {
  vec3 n = normalize(v_nrm_C);
  vec3 view = normalize(-v_pos_C);
  if (dot(n, view) < 0.0) n = -n;  // two-sided surfaces
  vec3 albedo = u_base;
#ifdef TEXTURED
  albedo *= texture(u_tex, v_uv).rgb;
#endif
  vec3 c = u_ambient * albedo;
  LIGHTS
  o_colour = vec4(c, 1.0);
  o_z = v_pos_C.z;
  o_id = u_id;
}
)";

// Per-vertex lighting (RendererConfig::vertex_lighting_dynamic): the same ambient + Lambert +
// Blinn-Phong terms and shadow spheres as kShadeFragmentShader, evaluated at the vertices with
// the vertex normal and split into what multiplies the albedo (ambient + diffuse) and what adds
// to it (specular); the fragment shader multiplies the interpolated light by its own albedo
// (the texture per pixel). On the people's triangles of about 2 px the image barely changes and
// each fragment saves the lights' code (sim/README.md, Speed). Which side is lit follows the
// triangle's facing, not the vertex normal: a front face's vertices on a silhouette may face
// away from the camera, and turning their normals would light them from the wrong side.
// TWO_SIDED (double-sided materials) lights both sides and the fragment takes the one seen.
// gl_Position and the camera-frame z are computed as in kVertexShader (the same depth, ids).
const std::string kLitVertexShader = R"(
layout(location = 0) in vec3 a_pos_M;
layout(location = 1) in vec3 a_nrm_M;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_X_CM;
uniform mat4 u_proj;
uniform float u_specular;
uniform vec3 u_ambient;
uniform vec4 u_light_pos[8];
uniform vec3 u_light_rgb[8];
uniform float u_light_inv_range2[8];
uniform uint u_id;
out vec3 v_diffuse;
out vec3 v_specular;
#ifdef TWO_SIDED
out vec3 v_diffuse_back;
out vec3 v_specular_back;
#endif
out float v_z_C;
out vec2 v_uv;
)" + std::string(kLightingGlsl) + R"(
#ifdef SHADOWS
#define VIS(l, maxt) Visible(pos_C, l, maxt)
#else
#define VIS(l, maxt) 1.0
#endif
void Shine(vec3 l, float att, vec3 rgb, vec3 n, vec3 view, inout vec3 dif, inout vec3 spe) {
  float lambert = max(dot(n, l), 0.0);
  float s = Highlight(n, l, view);
  dif += rgb * (att * lambert);
  spe += rgb * (att * (lambert > 0.0 ? u_specular * s : 0.0));
}
#define DIRECTIONAL(i) Shine(u_light_pos[i].xyz, VIS(u_light_pos[i].xyz, 1e9), u_light_rgb[i], \
                             n, view, dif, spe);
#define POINT(i) { \
    vec3 d = u_light_pos[i].xyz - pos_C; \
    float il = inversesqrt(dot(d, d)); \
    Shine(d * il, VIS(d * il, 1.0 / il), u_light_rgb[i], n, view, dif, spe); }
#define POINT_FALLOFF(i) { \
    vec3 d = u_light_pos[i].xyz - pos_C; \
    float dd = dot(d, d); \
    float il = inversesqrt(dd); \
    Shine(d * il, VIS(d * il, 1.0 / il) * (1.0 / (1.0 + dd * u_light_inv_range2[i])), \
          u_light_rgb[i], n, view, dif, spe); }
void main() {
  vec4 p = u_X_CM * vec4(a_pos_M, 1.0);
  vec3 pos_C = p.xyz;
  vec3 n = normalize(mat3(u_X_CM) * a_nrm_M);
  vec3 view = normalize(-pos_C);
  vec3 dif = u_ambient;
  vec3 spe = vec3(0.0);
  LIGHTS
  v_diffuse = dif;
  v_specular = spe;
#ifdef TWO_SIDED
  n = -n;
  dif = u_ambient;
  spe = vec3(0.0);
  LIGHTS
  v_diffuse_back = dif;
  v_specular_back = spe;
#endif
  v_z_C = p.z;
  v_uv = a_uv;
  gl_Position = u_proj * p;
}
)";

const char* kLitFragmentShader = R"(
in vec3 v_diffuse;
in vec3 v_specular;
#ifdef TWO_SIDED
in vec3 v_diffuse_back;
in vec3 v_specular_back;
#endif
in float v_z_C;
in vec2 v_uv;
uniform vec3 u_base;
uniform sampler2D u_tex;
uniform uint u_id;
layout(location = 0) out vec4 o_colour;
layout(location = 1) out float o_z;
layout(location = 2) out uint o_id;
void main() {
  vec3 albedo = u_base;
#ifdef TEXTURED
  albedo *= texture(u_tex, v_uv).rgb;
#endif
#ifdef TWO_SIDED
  // The side seen: a front face (counter-clockwise outside, DrawRange sets the winding also for
  // draws that are not culled) shows the normals' side, a back face the other.
  o_colour = gl_FrontFacing ? vec4(albedo * v_diffuse + v_specular, 1.0)
                            : vec4(albedo * v_diffuse_back + v_specular_back, 1.0);
#else
  o_colour = vec4(albedo * v_diffuse + v_specular, 1.0);
#endif
  o_z = v_z_C;
  o_id = u_id;
}
)";

const char* kIdFragmentShader = R"(#version 330 core
uniform uint u_id;
layout(location = 2) out uint o_id;
void main() { o_id = u_id; }
)";

GLuint Compile(GLenum type, const char* source, const char* prefix = "") {
  GLuint s = glCreateShader(type);
  const char* sources[2] = {prefix, source};
  glShaderSource(s, 2, sources, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof(log) - 1, nullptr, log);
    throw std::runtime_error(std::string("heed::sim::Renderer: shader compile failed: ") + log);
  }
  return s;
}

GLuint Link(const char* vs, const char* fs, const char* fs_prefix = "",
            const char* vs_prefix = "") {
  GLuint v = Compile(GL_VERTEX_SHADER, vs, vs_prefix),
         f = Compile(GL_FRAGMENT_SHADER, fs, fs_prefix);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(p, sizeof(log) - 1, nullptr, log);
    throw std::runtime_error(std::string("heed::sim::Renderer: shader link failed: ") + log);
  }
  return p;
}

void ValidateMesh(const Mesh& mesh, bool check_indices = true) {
  const size_t n = mesh.positions_M_mm.size();
  if (mesh.normals_M.size() != n)
    FailField("Mesh", "normals_M.size()", static_cast<double>(mesh.normals_M.size()),
              "one normal per position (" + std::to_string(n) + ")");
  if (!mesh.uvs.empty() && mesh.uvs.size() != n)
    FailField("Mesh", "uvs.size()", static_cast<double>(mesh.uvs.size()),
              "0 or one per position (" + std::to_string(n) + ")");
  if (mesh.indices.size() % 3 != 0)
    FailField("Mesh", "indices.size()", static_cast<double>(mesh.indices.size()),
              "a multiple of 3");
  std::uint32_t max_index = 0;  // one pass without a branch (skinned meshes come every frame)
  if (check_indices)
    for (std::uint32_t i : mesh.indices) max_index = std::max(max_index, i);
  if (!mesh.indices.empty() && max_index >= n)
    FailField("Mesh", "indices[]", max_index, "< " + std::to_string(n) + " (the vertex count)");
  const auto& tex = mesh.material.texture_rgb;
  if (tex && (tex->empty() || tex->type() != CV_8UC3))
    FailField("Mesh", "material.texture_rgb type", tex->empty() ? -1 : tex->type(),
              "a non-empty CV_8UC3 RGB image");
}

// Camera-frame projection from the pinhole model: pixel centres at integer (u, v), window
// x = u + 0.5 and window y = v + 0.5. GL's window row 0 is then the image's top row, so
// glReadPixels (bottom-up) returns the image top-down and no flip is needed. (The mirror this
// makes in window space only swaps the facing of triangles: DrawQueue culls accordingly.)
Eigen::Matrix4f Projection(const CameraModel& c, double near_mm, double far_mm) {
  const double W = c.width_px, H = c.height_px, n = near_mm, f = far_mm;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx_px / W;
  P(0, 2) = 2.0 * (c.cx_px + 0.5) / W - 1.0;
  P(1, 1) = 2.0 * c.fy_px / H;
  P(1, 2) = 2.0 * (c.cy_px + 0.5) / H - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P.cast<float>();
}

// A bounding sphere (centre in M, radius) for draw ordering.
struct Sphere {
  Eigen::Vector3d centre_M = Eigen::Vector3d::Zero();
  double radius = 0.0;
};
Sphere Bound(const Mesh& mesh) {
  Sphere s;
  if (mesh.positions_M_mm.empty()) return s;
  Eigen::Vector3f lo = mesh.positions_M_mm[0], hi = lo;
  for (const auto& p : mesh.positions_M_mm) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  s.centre_M = (0.5f * (lo + hi)).cast<double>();
  s.radius = 0.5 * (hi - lo).cast<double>().norm();
  return s;
}

// The view's frustum as planes through the camera centre (pixel edges u = -0.5, W - 0.5 and
// v = -0.5, H - 0.5, as in Projection) plus near and far, in the camera frame.
struct Frustum {
  Eigen::Vector3d side[4];  // unit inward normals
  double near_mm, far_mm;
  Frustum(const CameraModel& c, double n, double f) : near_mm(n), far_mm(f) {
    side[0] = Eigen::Vector3d(c.fx_px, 0, c.cx_px + 0.5).normalized();
    side[1] = Eigen::Vector3d(-c.fx_px, 0, c.width_px - 0.5 - c.cx_px).normalized();
    side[2] = Eigen::Vector3d(0, c.fy_px, c.cy_px + 0.5).normalized();
    side[3] = Eigen::Vector3d(0, -c.fy_px, c.height_px - 0.5 - c.cy_px).normalized();
  }
  // True if a sphere (centre in the camera frame) lies wholly outside.
  bool Outside(const Eigen::Vector3d& c_C, double r) const {
    if (c_C.z() + r < near_mm || c_C.z() - r > far_mm) return true;
    for (const Eigen::Vector3d& n : side)
      if (n.dot(c_C) < -r) return true;
    return false;
  }
};

struct GpuMesh {
  GLuint vao = 0;
  GLuint vbo[3] = {0, 0, 0};
  GLuint ebo = 0;
  GLsizei index_count = 0;
  size_t capacity[4] = {0, 0, 0, 0};  // bytes allocated in vbo[0..2], ebo
  // Dynamic meshes: the indices in ebo and the vertex count they were checked against (a
  // skinned mesh's triangles stay the same from frame to frame: not checked and sent again).
  std::vector<std::uint32_t> indices;
  size_t vertices = 0;
};

// Uploads into a buffer, reusing its storage when the data fits (new storage means fresh pages,
// and page faults are expensive on virtual machines).
void BufferInto(GLenum target, GLuint buffer, size_t bytes, const void* data, GLenum usage,
                size_t* capacity) {
  glBindBuffer(target, buffer);
  if (bytes <= *capacity && usage != GL_STATIC_DRAW) {
    glBufferSubData(target, 0, static_cast<GLsizeiptr>(bytes), data);
  } else {
    glBufferData(target, static_cast<GLsizeiptr>(bytes), data, usage);
    *capacity = bytes;
  }
}

void UploadInto(const Mesh& mesh, GpuMesh* g, GLenum usage, bool indices = true) {
  if (g->vao == 0) {
    glGenVertexArrays(1, &g->vao);
    glGenBuffers(3, g->vbo);
    glGenBuffers(1, &g->ebo);
  }
  glBindVertexArray(g->vao);
  const size_t n = mesh.positions_M_mm.size();
  BufferInto(GL_ARRAY_BUFFER, g->vbo[0], n * sizeof(Eigen::Vector3f), mesh.positions_M_mm.data(),
             usage, &g->capacity[0]);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glEnableVertexAttribArray(0);
  BufferInto(GL_ARRAY_BUFFER, g->vbo[1], n * sizeof(Eigen::Vector3f), mesh.normals_M.data(), usage,
             &g->capacity[1]);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
  glEnableVertexAttribArray(1);
  if (!mesh.uvs.empty()) {
    BufferInto(GL_ARRAY_BUFFER, g->vbo[2], n * sizeof(Eigen::Vector2f), mesh.uvs.data(), usage,
               &g->capacity[2]);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector2f), nullptr);
    glEnableVertexAttribArray(2);
  } else {
    glDisableVertexAttribArray(2);
    glVertexAttrib2f(2, 0.0f, 0.0f);
  }
  if (indices)
    BufferInto(GL_ELEMENT_ARRAY_BUFFER, g->ebo, mesh.indices.size() * sizeof(std::uint32_t),
               mesh.indices.data(), usage, &g->capacity[3]);
  g->index_count = static_cast<GLsizei>(mesh.indices.size());
  glBindVertexArray(0);
}

void FreeGpuMesh(GpuMesh* g) {
  if (g->vao == 0) return;
  glDeleteVertexArrays(1, &g->vao);
  glDeleteBuffers(3, g->vbo);
  glDeleteBuffers(1, &g->ebo);
  *g = GpuMesh{};
}

}  // namespace

void Light::Validate() const {
  if (kind == Kind::kPoint && !Finite(position_W_mm))
    FailField("Light", "position_W_mm", position_W_mm.norm(), "finite coordinates");
  if (kind == Kind::kDirectional && (!Finite(direction_W) || direction_W.norm() < 1e-9))
    FailField("Light", "direction_W", direction_W.norm(), "a finite, non-zero direction");
  for (int i = 0; i < 3; ++i)
    if (!(colour_rgb[i] >= 0.0f) || !std::isfinite(colour_rgb[i]))
      FailField("Light", "colour_rgb[" + std::to_string(i) + "]", colour_rgb[i], ">= 0");
  if (!(intensity >= 0.0f) || !std::isfinite(intensity))
    FailField("Light", "intensity", intensity, ">= 0");
  if (!(range_mm >= 0.0) || !std::isfinite(range_mm))
    FailField("Light", "range_mm", range_mm, ">= 0 (0 = no attenuation)");
}

void Lighting::Validate() const {
  for (int i = 0; i < 3; ++i)
    if (!(ambient_rgb[i] >= 0.0f) || !std::isfinite(ambient_rgb[i]))
      FailField("Lighting", "ambient_rgb[" + std::to_string(i) + "]", ambient_rgb[i], ">= 0");
  if (lights.size() > static_cast<size_t>(Renderer::kMaxLights))
    FailField("Lighting", "lights.size()", static_cast<double>(lights.size()),
              "at most " + std::to_string(Renderer::kMaxLights));
  for (const Light& l : lights) l.Validate();
  if (shadow_spheres.size() > static_cast<size_t>(Renderer::kMaxShadowSpheres))
    FailField("Lighting", "shadow_spheres.size()", static_cast<double>(shadow_spheres.size()),
              "at most " + std::to_string(Renderer::kMaxShadowSpheres));
  for (const ShadowSphere& s : shadow_spheres) {
    if (!(s.radius_mm > 0) || !s.centre_W_mm.allFinite())
      FailField("Lighting", "shadow_spheres[].radius_mm", s.radius_mm, "> 0 with a finite centre");
  }
}

void RendererConfig::Validate() const {
  if (!(near_mm > 0.0) || !std::isfinite(near_mm))
    FailField("RendererConfig", "near_mm", near_mm, "> 0");
  if (!(far_mm > near_mm) || !std::isfinite(far_mm))
    FailField("RendererConfig", "far_mm", far_mm, "finite and > near_mm");
  for (int i = 0; i < 3; ++i)
    if (!(background_rgb[i] >= 0.0f && background_rgb[i] <= 1.0f))
      FailField("RendererConfig", "background_rgb[" + std::to_string(i) + "]", background_rgb[i],
                "0..1");
}

struct Renderer::Impl {
  RendererConfig config;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> dummy_buffer;  // OSMesa's own framebuffer; we draw into fbo
  GLuint vao_empty = 0;
  GLuint fbo = 0;
  GLuint rb[4] = {0, 0, 0, 0};  // colour RGBA8, z R32F, id R32UI, depth 24
  int fbo_w = 0, fbo_h = 0;
  struct ShadeProgram {
    GLuint prog = 0;
    GLint X_CM, proj, base, tex, specular, ambient, light_pos, light_rgb, light_inv_range2, id;
    GLint sphere = -1, sphere_skip = -1;
  };
  // Key: "T" or "U" (textured or not) + the LIGHTS list.
  std::map<std::string, ShadeProgram> shade;
  static std::string LightsMacro(const Lighting& lighting) {
    std::string m;
    for (size_t i = 0; i < lighting.lights.size(); ++i) {
      const Light& l = lighting.lights[i];
      m += l.kind == Light::Kind::kDirectional ? "DIRECTIONAL("
           : l.range_mm > 0                    ? "POINT_FALLOFF("
                                               : "POINT(";
      m += std::to_string(i) + ") ";
    }
    return m;
  }
  // `vertex_lit`: the lights (and shadow spheres) per vertex (kLitVertexShader).
  // `two_sided`: with vertex_lit, both sides lit (a double-sided material).
  const ShadeProgram& Shade(bool textured, const std::string& lights, int spheres,
                            bool vertex_lit = false, bool two_sided = false) {
    std::string key = textured ? "T" : "U";
    key += lights;
    if (spheres > 0) key += 'S' + std::to_string(spheres);
    if (vertex_lit) key += two_sided ? "VD" : "V";
    auto it = shade.find(key);
    if (it != shade.end()) return it->second;
    ShadeProgram sp;
    std::string prefix = "#version 330 core\n";
    if (textured) prefix += "#define TEXTURED 1\n";
    if (vertex_lit && two_sided) prefix += "#define TWO_SIDED 1\n";
    if (spheres > 0) prefix += "#define SHADOWS " + std::to_string(spheres) + "\n";
    prefix += "#define LIGHTS " + lights + "\n";
    sp.prog = vertex_lit ? Link(kLitVertexShader.c_str(), kLitFragmentShader, prefix.c_str(),
                                prefix.c_str())
                         : Link(kVertexShader, kShadeFragmentShader.c_str(), prefix.c_str());
    const GLuint p = sp.prog;
    sp.X_CM = glGetUniformLocation(p, "u_X_CM");
    sp.proj = glGetUniformLocation(p, "u_proj");
    sp.base = glGetUniformLocation(p, "u_base");
    sp.tex = glGetUniformLocation(p, "u_tex");
    sp.specular = glGetUniformLocation(p, "u_specular");
    sp.ambient = glGetUniformLocation(p, "u_ambient");
    sp.light_pos = glGetUniformLocation(p, "u_light_pos");
    sp.light_rgb = glGetUniformLocation(p, "u_light_rgb");
    sp.light_inv_range2 = glGetUniformLocation(p, "u_light_inv_range2");
    sp.id = glGetUniformLocation(p, "u_id");
    if (spheres > 0) {
      sp.sphere = glGetUniformLocation(p, "u_sphere");
      sp.sphere_skip = glGetUniformLocation(p, "u_sphere_skip");
    }
    return shade.emplace(key, sp).first->second;
  }
  GLuint id_prog = 0;
  struct {
    GLint X_CM, proj, id;
  } uid{};

  struct StaticEntry {
    std::weak_ptr<const Mesh> mesh;
    GpuMesh gpu;
    Sphere bound;
  };
  std::map<const Mesh*, StaticEntry> statics;
  struct TexEntry {
    std::weak_ptr<const cv::Mat> image;
    GLuint tex = 0;
  };
  std::map<const cv::Mat*, TexEntry> textures;
  std::vector<GpuMesh> dynamic_pool;
  size_t dynamic_used = 0;
  std::int64_t dynamic_bytes = 0;

  struct Draw {
    GLuint vao;
    GLsizei index_count;
    Eigen::Vector3f base;
    float specular;
    GLuint tex;
    Eigen::Isometry3d X_WM;
    std::uint32_t id;
    std::shared_ptr<const Mesh> keep;  // static meshes stay alive while queued
    Sphere bound;
    bool cull;        // !material.double_sided: skip back faces
    bool vertex_lit;  // the lights per vertex (a dynamic mesh, vertex_lighting_dynamic)
  };
  std::vector<std::pair<double, size_t>> order;  // per view: draw order
  int culled_draws = 0;                          // per view: draws outside the frustum
  // Per view: [receives shadows][textured]; without shadow spheres both rows are the same.
  const ShadeProgram* programs[2][2] = {{nullptr, nullptr}, {nullptr, nullptr}};
  // The same with the lights per vertex, for vertex-lit draws, [receives][textured][two-sided]
  // (set when a frame has one).
  const ShadeProgram* lit_programs[2][2][2] = {};
  bool any_vertex_lit = false;  // per frame: a queued draw is vertex-lit
  std::vector<Draw> draws;
  Lighting lighting;
  cv::Mat count_buffer;  // CountUnoccludedPixels' readback, reused
  cv::Mat rgba_buffer;   // colour readback in the attachment's own layout, reused

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(ctx, dummy_buffer.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw std::runtime_error("heed::sim::Renderer: OSMesaMakeCurrent failed");
  }

  void EnsureFbo(int w, int h) {
    if (w <= fbo_w && h <= fbo_h) return;
    fbo_w = std::max(w, fbo_w);
    fbo_h = std::max(h, fbo_h);
    if (fbo == 0) {
      glGenFramebuffers(1, &fbo);
      glGenRenderbuffers(4, rb);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    const GLenum formats[4] = {GL_RGBA8, GL_R32F, GL_R32UI, GL_DEPTH_COMPONENT24};
    const GLenum attach[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                              GL_DEPTH_ATTACHMENT};
    for (int i = 0; i < 4; ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, rb[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], fbo_w, fbo_h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attach[i], GL_RENDERBUFFER, rb[i]);
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream os;
      os << "heed::sim::Renderer: framebuffer " << fbo_w << "x" << fbo_h << " incomplete (status 0x"
         << std::hex << status << ")";
      throw std::runtime_error(os.str());
    }
  }

  GLuint Texture(const std::shared_ptr<const cv::Mat>& image) {
    if (!image) return 0;
    auto it = textures.find(image.get());
    if (it != textures.end()) {
      auto alive = it->second.image.lock();
      if (alive && alive.get() == image.get()) return it->second.tex;
      glDeleteTextures(1, &it->second.tex);
      textures.erase(it);
    }
    cv::Mat rgb = image->isContinuous() ? *image : image->clone();
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 of the image goes to t = 0, so uv (0, 0) is the image's top-left (mesh.h).
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, rgb.cols, rgb.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 rgb.data);
    glGenerateMipmap(GL_TEXTURE_2D);
    // Bilinear within the nearest mip level: trilinear doubled llvmpipe's texture cost.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    textures[image.get()] = TexEntry{image, tex};
    return tex;
  }

  // The view being drawn (SetupView): its camera and uniforms, which the static tail's key
  // repeats.
  Eigen::Isometry3d view_X_CW = Eigen::Isometry3d::Identity();
  bool view_shading = true;
  float pos[4 * kMaxLights], rgb[3 * kMaxLights], inv_r2[kMaxLights];
  float sph[4 * kMaxShadowSpheres];
  GLuint skip[kMaxShadowSpheres];
  std::string view_lights;

  // Draws the queue into the bound FBO, all of it or only `only_id` (> 0) with the id program.
  void DrawQueue(const CameraModel& camera, const Eigen::Isometry3d& X_WC, std::uint32_t only_id) {
    SetupView(camera, X_WC, only_id);
    DrawRange(0, order.size());
  }

  // Sets the programs' uniforms for a view and puts the draws in their order (`order`).
  void SetupView(const CameraModel& camera, const Eigen::Isometry3d& X_WC, std::uint32_t only_id) {
    const Eigen::Matrix4f P = Projection(camera, config.near_mm, config.far_mm);
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    view_X_CW = X_CW;
    const bool shading = only_id == 0;
    view_shading = shading;
    if (shading) {
      const int nl = static_cast<int>(lighting.lights.size());
      std::fill(std::begin(pos), std::end(pos), 0.0f);
      std::fill(std::begin(rgb), std::end(rgb), 0.0f);
      std::fill(std::begin(inv_r2), std::end(inv_r2), 0.0f);
      for (int i = 0; i < nl; ++i) {
        const Light& l = lighting.lights[i];
        Eigen::Vector3d p;
        if (l.kind == Light::Kind::kPoint) {
          p = X_CW * l.position_W_mm;
          pos[4 * i + 3] = 1.0f;
        } else {
          p = -(X_CW.linear() * l.direction_W.normalized());  // towards the light
          pos[4 * i + 3] = 0.0f;
        }
        for (int k = 0; k < 3; ++k) {
          pos[4 * i + k] = static_cast<float>(p[k]);
          rgb[3 * i + k] = l.colour_rgb[k] * l.intensity;
        }
        inv_r2[i] = l.range_mm > 0 ? static_cast<float>(1.0 / (l.range_mm * l.range_mm)) : 0.0f;
      }
      view_lights = LightsMacro(lighting);
      const std::string& lights = view_lights;
      const int ns = static_cast<int>(lighting.shadow_spheres.size());
      std::fill(std::begin(sph), std::end(sph), 0.0f);
      std::fill(std::begin(skip), std::end(skip), GLuint{0});
      for (int i = 0; i < ns; ++i) {
        const ShadowSphere& sp = lighting.shadow_spheres[i];
        const Eigen::Vector3d c = X_CW * sp.centre_W_mm;
        for (int k = 0; k < 3; ++k) sph[4 * i + k] = static_cast<float>(c[k]);
        sph[4 * i + 3] = static_cast<float>(sp.radius_mm);
        skip[i] = sp.skip_id;
      }
      // Only draws from shadow_receivers_from_id up take the shadowing programs (the shading
      // of the rest, e.g. the room's full-screen surfaces, costs as before).
      programs[0][0] = &Shade(false, lights, 0);
      programs[0][1] = &Shade(true, lights, 0);
      programs[1][0] = &Shade(false, lights, ns);
      programs[1][1] = &Shade(true, lights, ns);
      // The vertex-lit programs are compiled and set only when the frame has such a draw.
      const ShadeProgram* all[12] = {programs[0][0], programs[0][1], programs[1][0],
                                     programs[1][1]};
      for (int k = 0; k < 8; ++k) {
        const int receives = k >> 2, textured = (k >> 1) & 1, two_sided = k & 1;
        all[4 + k] = lit_programs[receives][textured][two_sided] =
            any_vertex_lit ? &Shade(textured, lights, receives ? ns : 0, true, two_sided) : nullptr;
      }
      for (const ShadeProgram* spp : all) {
        if (spp == nullptr) continue;
        const ShadeProgram& sp = *spp;
        glUseProgram(sp.prog);
        glUniformMatrix4fv(sp.proj, 1, GL_FALSE, P.data());
        glUniform3fv(sp.ambient, 1, lighting.ambient_rgb.data());
        glUniform4fv(sp.light_pos, kMaxLights, pos);
        glUniform3fv(sp.light_rgb, kMaxLights, rgb);
        glUniform1fv(sp.light_inv_range2, kMaxLights, inv_r2);
        if (ns > 0) {
          glUniform4fv(sp.sphere, ns, sph);
          glUniform1uiv(sp.sphere_skip, ns, skip);
        }
        glUniform1i(sp.tex, 0);
      }
      glActiveTexture(GL_TEXTURE0);
    } else {
      glUseProgram(id_prog);
      glUniformMatrix4fv(uid.proj, 1, GL_FALSE, P.data());
    }
    // Front to back, so that the early depth test spares hidden fragments (shading dominates
    // llvmpipe's cost): objects by the distance of their bounding sphere's centre, and the
    // room-sized shells (floor, walls: radius > 1.5 m), which rarely hide one another, last.
    // The order changes only the work, not the image (depth test GL_LESS).
    // Draws whose bounding sphere lies wholly outside the view are skipped (they would add no
    // pixel, only vertex work); the others keep their order.
    order.clear();
    culled_draws = 0;
    const Frustum frustum(camera, config.near_mm, config.far_mm);
    for (size_t i = 0; i < draws.size(); ++i) {
      const Draw& d = draws[i];
      if (d.index_count == 0 || (!shading && d.id != only_id)) continue;
      const Eigen::Vector3d c_C = X_CW * (d.X_WM * d.bound.centre_M);
      if (frustum.Outside(c_C, d.bound.radius)) {
        ++culled_draws;
        continue;
      }
      order.emplace_back((d.bound.radius > 1500.0 ? 1e9 : 0.0) + c_C.norm(), i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }

  // Draws order[begin, end) of the view SetupView prepared.
  void DrawRange(size_t begin, size_t end) {
    const Eigen::Isometry3d& X_CW = view_X_CW;
    const bool shading = view_shading;
    GLuint current = shading ? 0 : id_prog;
    int cull_state = -1;     // GL_CULL_FACE: 0 = off, 1 = on
    GLenum front_state = 0;  // glFrontFace
    for (size_t o = begin; o < end; ++o) {
      const Draw& d = draws[order[o].second];
      const Eigen::Matrix4f X_CM = (X_CW * d.X_WM).matrix().cast<float>();
      // Projection() mirrors window space, so counter-clockwise outside faces arrive clockwise;
      // a mirroring pose (negative determinant) flips them back. The winding matters to culled
      // draws and to the vertex-lit ones (gl_FrontFacing picks the side lit).
      if (d.cull || d.vertex_lit) {
        const GLenum front = X_CM.topLeftCorner<3, 3>().determinant() < 0 ? GL_CCW : GL_CW;
        if (front != front_state) glFrontFace(front_state = front);
      }
      if (int{d.cull} != cull_state) {
        if (d.cull)
          glEnable(GL_CULL_FACE);
        else
          glDisable(GL_CULL_FACE);
        cull_state = d.cull;
      }
      if (shading) {
        const bool receives = d.id >= lighting.shadow_receivers_from_id;
        const ShadeProgram& sp = d.vertex_lit ? *lit_programs[receives][d.tex != 0][!d.cull]
                                              : *programs[receives][d.tex != 0];
        if (current != sp.prog) glUseProgram(current = sp.prog);
        glUniformMatrix4fv(sp.X_CM, 1, GL_FALSE, X_CM.data());
        glUniform1ui(sp.id, d.id);
        glUniform3fv(sp.base, 1, d.base.data());
        glUniform1f(sp.specular, d.specular);
        if (d.tex != 0) glBindTexture(GL_TEXTURE_2D, d.tex);
      } else {
        glUniformMatrix4fv(uid.X_CM, 1, GL_FALSE, X_CM.data());
        glUniform1ui(uid.id, d.id);
      }
      glBindVertexArray(d.vao);
      glDrawElements(GL_TRIANGLES, d.index_count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(vao_empty);
  }

  // Binds and clears the attachments a view writes: colour (shade), and z + ids (shade_all or
  // !shade); attachments nobody reads are not written (each costs a store per fragment).
  void Prepare(int w, int h, bool shade, bool shade_all = true) {
    Bind(w, h, shade, shade_all);
    Clear(shade, shade_all);
  }
  void Bind(int w, int h, bool shade, bool shade_all) {
    EnsureFbo(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    const bool z_ids = !shade || shade_all;
    const GLenum none = GL_NONE;
    const GLenum bufs[3] = {shade ? GLenum{GL_COLOR_ATTACHMENT0} : none,
                            shade && z_ids ? GLenum{GL_COLOR_ATTACHMENT1} : none,
                            z_ids ? GLenum{GL_COLOR_ATTACHMENT2} : none};
    glDrawBuffers(3, bufs);
    glViewport(0, 0, w, h);
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 0, w, h);
  }
  void Clear(bool shade, bool shade_all) {
    const bool z_ids = !shade || shade_all;
    const float bg[4] = {config.background_rgb[0], config.background_rgb[1],
                         config.background_rgb[2], 1.0f};
    const float zero_f[4] = {0, 0, 0, 0};
    const GLuint zero_u[4] = {0, 0, 0, 0};
    const float one = 1.0f;
    if (shade) glClearBufferfv(GL_COLOR, 0, bg);
    if (shade && z_ids) glClearBufferfv(GL_COLOR, 1, zero_f);
    if (z_ids) glClearBufferuiv(GL_COLOR, 2, zero_u);
    glClearBufferfv(GL_DEPTH, 0, &one);
  }

  // The static tail (RendererConfig::reuse_static_tail). In the draw order (front to back,
  // GL_LESS) a pixel shows the nearest fragment, and of equally near ones the first drawn. The
  // tail T is the longest run of static draws at the end of the order; the rest H comes before
  // it. Drawn alone, T leaves per pixel its winner's colour, z, id and depth d; drawing H on top
  // of that with d + 1 in the depth buffer (24-bit steps; where T drew nothing the clear value
  // stays) lets an H fragment at depth e win exactly when e <= d: e < d as before, and on a tie
  // H wins, as it did when drawn first. So the view's bytes are those of drawing everything.
  // A view whose key (size, outputs, camera, the lights' uniforms, and every tail draw: mesh,
  // pose, material, id) matches a kept tail starts from its copy; a key seen in the view before
  // (the camera did not move) is kept, others are drawn in full (a moving camera pays nothing).
  struct TailCache {
    std::vector<std::uint64_t> key;
    std::vector<std::weak_ptr<const Mesh>> meshes;
    GLuint rb[3] = {0, 0, 0};  // colour, z, ids as the tail left them
    GLuint depth = 0;          // texture: the tail's depth + 1 where it drew
    int w = 0, h = 0;
    std::uint64_t used = 0;
  };
  TailCache tails[2];
  std::vector<std::uint64_t> seen[2];  // keys of the last views drawn in full
  int seen_next = 0;
  std::uint64_t view_count = 0;
  std::int64_t tail_hits = 0, tails_kept = 0;
  bool tail_disabled = false;  // the depth round trip did not give the bits back
  std::vector<std::uint64_t> key_buffer;
  std::vector<GLuint> depth_words, depth_check;

  static void Put(std::vector<std::uint64_t>* k, const void* data, size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, b + i, std::min<size_t>(8, bytes - i));
      k->push_back(w);
    }
  }

  // Where the static tail begins in `order` (order.size(): no tail).
  size_t TailBegin() const {
    size_t t = order.size();
    while (t > 0 && draws[order[t - 1].second].keep) --t;
    return t;
  }

  void TailKey(const CameraModel& camera, bool z_ids, size_t tail, std::vector<std::uint64_t>* k) {
    k->clear();
    const std::int64_t head[4] = {camera.width_px, camera.height_px, z_ids ? 1 : 0,
                                  static_cast<std::int64_t>(order.size() - tail)};
    Put(k, head, sizeof(head));
    const double cam[4] = {camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px};
    Put(k, cam, sizeof(cam));
    Put(k, view_X_CW.matrix().data(), 16 * sizeof(double));
    Put(k, lighting.ambient_rgb.data(), 3 * sizeof(float));
    Put(k, pos, sizeof(pos));
    Put(k, rgb, sizeof(rgb));
    Put(k, inv_r2, sizeof(inv_r2));
    Put(k, view_lights.data(), view_lights.size());
    bool receives_any = false;
    for (size_t o = tail; o < order.size(); ++o) {
      const Draw& d = draws[order[o].second];
      const bool receives = d.id >= lighting.shadow_receivers_from_id;
      receives_any |= receives;
      const std::uint64_t ident[5] = {
          reinterpret_cast<std::uintptr_t>(d.keep.get()), d.vao,
          static_cast<std::uint64_t>(d.index_count),
          (std::uint64_t{d.id} << 8) | (d.cull ? 2u : 0u) | (receives ? 1u : 0u), d.tex};
      Put(k, ident, sizeof(ident));
      Put(k, d.base.data(), 3 * sizeof(float));
      Put(k, &d.specular, sizeof(float));
      Put(k, d.X_WM.matrix().data(), 16 * sizeof(double));
    }
    if (receives_any && !lighting.shadow_spheres.empty()) {
      Put(k, sph, sizeof(sph));
      Put(k, skip, sizeof(skip));
    }
  }

  TailCache* FindTail(const std::vector<std::uint64_t>& key, size_t tail) {
    for (TailCache& c : tails) {
      if (c.key != key) continue;
      bool alive = true;  // a freed mesh's address may have been reused
      for (size_t o = tail, i = 0; o < order.size(); ++o, ++i)
        alive = alive && c.meshes[i].lock() == draws[order[o].second].keep;
      if (alive) return &c;
    }
    return nullptr;
  }

  // Copies the w x h region of the attachments the view writes between the FBO and a tail.
  void CopyTail(const TailCache& c, bool to_fbo, bool z_ids) {
    for (int i = 0; i < 3; ++i) {
      if (i > 0 && !z_ids) break;
      const GLuint src = to_fbo ? c.rb[i] : rb[i], dst = to_fbo ? rb[i] : c.rb[i];
      glCopyImageSubData(src, GL_RENDERBUFFER, 0, 0, 0, 0, dst, GL_RENDERBUFFER, 0, 0, 0, 0, c.w,
                         c.h, 1);
    }
  }

  // Keeps the FBO's content (the tail drawn alone) in the least recently used slot, with the
  // depth raised by one step where the tail drew, and puts that depth into the FBO.
  TailCache* KeepTail(const std::vector<std::uint64_t>& key, size_t tail, int w, int h,
                      bool z_ids) {
    TailCache& c = tails[0].used <= tails[1].used ? tails[0] : tails[1];
    if (c.w != w || c.h != h) {
      if (c.depth == 0) {
        glGenRenderbuffers(3, c.rb);
        glGenTextures(1, &c.depth);
      }
      const GLenum formats[3] = {GL_RGBA8, GL_R32F, GL_R32UI};
      for (int i = 0; i < 3; ++i) {
        glBindRenderbuffer(GL_RENDERBUFFER, c.rb[i]);
        glRenderbufferStorage(GL_RENDERBUFFER, formats[i], w, h);
      }
      glBindTexture(GL_TEXTURE_2D, c.depth);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, w, h, 0, GL_DEPTH_COMPONENT,
                   GL_UNSIGNED_INT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      c.w = w, c.h = h;
    }
    c.key = key;
    c.meshes.clear();
    for (size_t o = tail; o < order.size(); ++o) c.meshes.push_back(draws[order[o].second].keep);
    CopyTail(c, false, z_ids);
    // Depth as 32-bit words (the 24 bits in the high ones): + 1 step where the tail drew.
    depth_words.resize(static_cast<size_t>(w) * h);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, depth_words.data());
    for (GLuint& u : depth_words) {
      const GLuint z = u >> 8;
      if (z < 0xFFFFFFu) u = ((z + 1) << 8) | ((z + 1) >> 16);
    }
    glBindTexture(GL_TEXTURE_2D, c.depth);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT,
                    depth_words.data());
    if (tails_kept == 0) {
      // Once: the texture holds exactly those 24 bits (else the tail is never used).
      depth_check.resize(depth_words.size());
      glGetTexImage(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, depth_check.data());
      for (size_t i = 0; i < depth_words.size() && !tail_disabled; ++i)
        tail_disabled = (depth_words[i] >> 8) != (depth_check[i] >> 8);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    ++tails_kept;
    if (tail_disabled) {
      c.key.clear();
      return nullptr;
    }
    return &c;
  }

  void RestoreDepth(const TailCache& c) {
    glCopyImageSubData(c.depth, GL_TEXTURE_2D, 0, 0, 0, 0, rb[3], GL_RENDERBUFFER, 0, 0, 0, 0, c.w,
                       c.h, 1);
  }

  // Draws a shaded view into the FBO (SetupView done), from a kept tail when it can.
  void DrawShadedView(const CameraModel& camera, bool z_ids) {
    const int w = camera.width_px, h = camera.height_px;
    const size_t tail = config.reuse_static_tail && !tail_disabled ? TailBegin() : order.size();
    if (tail == order.size()) {
      Prepare(w, h, true, z_ids);
      DrawRange(0, order.size());
      return;
    }
    ++view_count;
    TailKey(camera, z_ids, tail, &key_buffer);
    if (TailCache* c = FindTail(key_buffer, tail)) {
      ++tail_hits;
      c->used = view_count;
      Bind(w, h, true, z_ids);
      CopyTail(*c, true, z_ids);
      RestoreDepth(*c);
      DrawRange(0, tail);
      return;
    }
    const bool again = seen[0] == key_buffer || seen[1] == key_buffer;
    if (!again) {
      seen[seen_next].swap(key_buffer);
      seen_next ^= 1;
      Prepare(w, h, true, z_ids);
      DrawRange(0, order.size());
      return;
    }
    Prepare(w, h, true, z_ids);
    DrawRange(tail, order.size());
    TailCache* c = KeepTail(key_buffer, tail, w, h, z_ids);
    if (c == nullptr) {  // not kept: draw it all again in order
      Prepare(w, h, true, z_ids);
      DrawRange(0, order.size());
      return;
    }
    c->used = view_count;
    RestoreDepth(*c);
    DrawRange(0, tail);
  }

  // Output images are reused once the caller has let go of them (refcount back to 1), so that a
  // steady stream of frames allocates no fresh pages.
  cv::Mat out_pool[3][2];  // [colour, depth, ids][left/right use alternately]
  cv::Mat Output(int slot, int h, int w, int cv_type) {
    for (cv::Mat& m : out_pool[slot]) {
      if (!m.empty() && m.u != nullptr && m.u->refcount == 1 && m.rows == h && m.cols == w &&
          m.type() == cv_type)
        return m;
    }
    cv::Mat fresh(h, w, cv_type);
    // Keep it for later reuse in the pool's least useful place.
    cv::Mat& spot = (out_pool[slot][0].empty() || out_pool[slot][0].u->refcount == 1)
                        ? out_pool[slot][0]
                        : out_pool[slot][1];
    spot = fresh;
    return fresh;
  }

  // Reads one attachment's w x h region; rows come top-down (see Projection).
  cv::Mat Read(int slot, GLenum attachment, int w, int h, int cv_type, GLenum format, GLenum type) {
    glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    cv::Mat out = Output(slot, h, w, cv_type);
    glReadPixels(0, 0, w, h, format, type, out.data);
    return out;
  }
};

Renderer::Renderer(const RendererConfig& config) : impl_(std::make_unique<Impl>()) {
  config.Validate();
  impl_->config = config;
  // Determinism and a writable shader cache (docs/notes.md); the user's settings win.
  setenv("LP_NUM_THREADS", "0", 0);
  if (std::getenv("MESA_SHADER_CACHE_DIR") == nullptr) {
    std::string dir = config.shader_cache_dir;
    if (dir.empty()) {
      std::error_code ec;
      dir = (std::filesystem::temp_directory_path(ec) / "heed-mesa-cache").string();
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 0);
  }
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->ctx == nullptr)
    throw std::runtime_error(
        "heed::sim::Renderer: OSMesaCreateContextAttribs (core profile 3.3) failed: is Mesa's "
        "libOSMesa (libosmesa6) installed, and is libGL kept out of this binary?");
  impl_->dummy_buffer.assign(16 * 16 * 4, 0);
  impl_->MakeCurrent();
  const GLubyte* version = glGetString(GL_VERSION);
  if (version == nullptr) {
    OSMesaDestroyContext(impl_->ctx);
    impl_->ctx = nullptr;
    throw std::runtime_error(
        "heed::sim::Renderer: GL_VERSION is NULL: GL calls do not reach OSMesa (libGL linked?)");
  }
  glGenVertexArrays(1, &impl_->vao_empty);
  glBindVertexArray(impl_->vao_empty);  // a core context needs a bound VAO
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // per draw: Material::double_sided
  glCullFace(GL_BACK);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  impl_->Shade(false, "", 0);  // compiles now, so a broken shader fails at construction
  impl_->id_prog = Link(kVertexShader, kIdFragmentShader);
  impl_->uid.X_CM = glGetUniformLocation(impl_->id_prog, "u_X_CM");
  impl_->uid.proj = glGetUniformLocation(impl_->id_prog, "u_proj");
  impl_->uid.id = glGetUniformLocation(impl_->id_prog, "u_id");
  impl_->EnsureFbo(320, 240);
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    std::ostringstream os;
    os << "heed::sim::Renderer: GL error 0x" << std::hex << err << " during set-up";
    throw std::runtime_error(os.str());
  }
}

Renderer::~Renderer() {
  if (impl_->ctx == nullptr) return;
  try {
    impl_->MakeCurrent();
  } catch (...) {
    OSMesaDestroyContext(impl_->ctx);
    return;
  }
  for (auto& [key, e] : impl_->statics) FreeGpuMesh(&e.gpu);
  for (auto& g : impl_->dynamic_pool) FreeGpuMesh(&g);
  for (auto& [key, t] : impl_->textures) glDeleteTextures(1, &t.tex);
  if (impl_->fbo) {
    glDeleteFramebuffers(1, &impl_->fbo);
    glDeleteRenderbuffers(4, impl_->rb);
  }
  for (auto& c : impl_->tails) {
    if (c.depth == 0) continue;
    glDeleteRenderbuffers(3, c.rb);
    glDeleteTextures(1, &c.depth);
  }
  for (const auto& [key, sp] : impl_->shade) glDeleteProgram(sp.prog);
  glDeleteProgram(impl_->id_prog);
  glDeleteVertexArrays(1, &impl_->vao_empty);
  OSMesaDestroyContext(impl_->ctx);
}

std::string Renderer::GlDescription() const {
  impl_->MakeCurrent();
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(v ? v : "?") + " / " + (r ? r : "?");
}

void Renderer::BeginFrame(const Lighting& lighting) {
  lighting.Validate();
  impl_->MakeCurrent();
  impl_->lighting = lighting;
  impl_->draws.clear();
  impl_->any_vertex_lit = false;
  impl_->dynamic_used = 0;
  // Free GPU copies of static meshes and textures whose owners are gone.
  for (auto it = impl_->statics.begin(); it != impl_->statics.end();) {
    if (it->second.mesh.expired()) {
      FreeGpuMesh(&it->second.gpu);
      it = impl_->statics.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = impl_->textures.begin(); it != impl_->textures.end();) {
    if (it->second.image.expired()) {
      glDeleteTextures(1, &it->second.tex);
      it = impl_->textures.erase(it);
    } else {
      ++it;
    }
  }
}

void Renderer::DrawStatic(const std::shared_ptr<const Mesh>& mesh_M, const Eigen::Isometry3d& X_WM,
                          std::uint32_t instance_id) {
  if (!mesh_M) throw std::invalid_argument("Renderer::DrawStatic: mesh_M is null");
  impl_->MakeCurrent();
  auto it = impl_->statics.find(mesh_M.get());
  if (it != impl_->statics.end() && it->second.mesh.lock().get() != mesh_M.get()) {
    FreeGpuMesh(&it->second.gpu);  // the address was reused by a new mesh
    impl_->statics.erase(it);
    it = impl_->statics.end();
  }
  if (it == impl_->statics.end()) {
    ValidateMesh(*mesh_M);
    Impl::StaticEntry e;
    e.mesh = mesh_M;
    e.bound = Bound(*mesh_M);
    UploadInto(*mesh_M, &e.gpu, GL_STATIC_DRAW);
    it = impl_->statics.emplace(mesh_M.get(), e).first;
  }
  const Material& m = mesh_M->material;
  impl_->draws.push_back(Impl::Draw{it->second.gpu.vao, it->second.gpu.index_count,
                                    m.base_colour_rgb, m.specular, impl_->Texture(m.texture_rgb),
                                    X_WM, instance_id, mesh_M, it->second.bound, !m.double_sided,
                                    false});
}

void Renderer::DrawDynamic(const Mesh& mesh_M, const Eigen::Isometry3d& X_WM,
                           std::uint32_t instance_id) {
  if (mesh_M.indices.empty()) return;  // e.g. a hidden prop
  if (impl_->dynamic_used == impl_->dynamic_pool.size()) impl_->dynamic_pool.emplace_back();
  GpuMesh& g = impl_->dynamic_pool[impl_->dynamic_used];
  const bool same_indices =
      g.vao != 0 && g.vertices == mesh_M.positions_M_mm.size() && g.indices == mesh_M.indices;
  ValidateMesh(mesh_M, !same_indices);
  impl_->MakeCurrent();
  ++impl_->dynamic_used;
  UploadInto(mesh_M, &g, GL_STREAM_DRAW, !same_indices);
  if (!same_indices) {
    g.indices = mesh_M.indices;
    g.vertices = mesh_M.positions_M_mm.size();
  }
  impl_->dynamic_bytes += static_cast<std::int64_t>(
      mesh_M.positions_M_mm.size() * (2 * sizeof(Eigen::Vector3f)) +
      mesh_M.uvs.size() * sizeof(Eigen::Vector2f) + (same_indices ? 0 : mesh_M.indices.size() * 4));
  const Material& m = mesh_M.material;
  const bool lit = impl_->config.vertex_lighting_dynamic;
  impl_->any_vertex_lit |= lit;
  impl_->draws.push_back(Impl::Draw{g.vao, g.index_count, m.base_colour_rgb, m.specular,
                                    impl_->Texture(m.texture_rgb), X_WM, instance_id, nullptr,
                                    Bound(mesh_M), !m.double_sided, lit});
}

RenderedView Renderer::Render(const CameraModel& camera, const Eigen::Isometry3d& X_WC,
                              const ViewOutputs& outputs) {
  camera.Validate();
  impl_->MakeCurrent();
  const int w = camera.width_px, h = camera.height_px;
  impl_->SetupView(camera, X_WC, 0);
  impl_->DrawShadedView(camera, outputs.depth || outputs.ids);
  RenderedView view;
  if (outputs.colour) {
    // RGBA is the attachment's layout (a plain copy); Mesa's GL_BGR packing took five times as
    // long as this read plus OpenCV's conversion (measured).
    impl_->rgba_buffer.create(h, w, CV_8UC4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, impl_->rgba_buffer.data);
    view.bgr = impl_->Output(0, h, w, CV_8UC3);
    cv::cvtColor(impl_->rgba_buffer, view.bgr, cv::COLOR_RGBA2BGR);
  }
  if (outputs.depth)
    view.depth_mm = impl_->Read(1, GL_COLOR_ATTACHMENT1, w, h, CV_32F, GL_RED, GL_FLOAT);
  if (outputs.ids)
    view.ids = impl_->Read(2, GL_COLOR_ATTACHMENT2, w, h, CV_32S, GL_RED_INTEGER, GL_UNSIGNED_INT);
  return view;
}

int Renderer::CountUnoccludedPixels(const CameraModel& camera, const Eigen::Isometry3d& X_WC,
                                    std::uint32_t instance_id) {
  if (instance_id == 0) return 0;
  // A sub-window camera (ground truth): its principal point may lie outside it.
  if (camera.width_px < 1 || camera.height_px < 1 || camera.width_px > 4096 ||
      camera.height_px > 4096 || !(camera.fx_px > 0) || !(camera.fy_px > 0))
    FailField("Renderer::CountUnoccludedPixels", "camera.width_px", camera.width_px,
              "a window of 1..4096 px with positive focal lengths");
  impl_->MakeCurrent();
  const int w = camera.width_px, h = camera.height_px;
  impl_->Prepare(w, h, false);
  impl_->DrawQueue(camera, X_WC, instance_id);
  impl_->count_buffer.create(h, w, CV_32S);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, impl_->count_buffer.data);
  int n = 0;
  const auto want = static_cast<std::int32_t>(instance_id);
  for (int r = 0; r < h; ++r) {
    const std::int32_t* p = impl_->count_buffer.ptr<std::int32_t>(r);
    for (int c = 0; c < w; ++c) n += p[c] == want;
  }
  return n;
}

int Renderer::CachedStaticMeshes() const { return static_cast<int>(impl_->statics.size()); }
int Renderer::CachedTextures() const { return static_cast<int>(impl_->textures.size()); }
std::int64_t Renderer::DynamicBytesUploaded() const { return impl_->dynamic_bytes; }
int Renderer::LastViewCulledDraws() const { return impl_->culled_draws; }
std::int64_t Renderer::StaticTailHits() const { return impl_->tail_hits; }
std::int64_t Renderer::StaticTailsKept() const { return impl_->tails_kept; }

}  // namespace heed::sim
