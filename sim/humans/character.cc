// Character: assimp loading, skeletal animation (sampling, blending, head look) and CPU
// linear-blend skinning (character.h).

#include "heed/sim/humans/character.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "text.h"

namespace heed::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Affine = Eigen::Affine3d;
using Mat34f = Eigen::Matrix<float, 3, 4>;

using internal::Lower;
bool Has(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }
bool EndsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
bool IsRight(const std::string& n) {
  return Has(n, "right") || EndsWith(n, "_r") || EndsWith(n, ".r") || Has(n, "_r_") ||
         n.rfind("r_", 0) == 0;
}
bool IsLeft(const std::string& n) {
  return Has(n, "left") || EndsWith(n, "_l") || EndsWith(n, ".l") || Has(n, "_l_") ||
         n.rfind("l_", 0) == 0;
}

using internal::Num;

Affine ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) e(r, c) = m[r][c];
  }
  Affine a;
  a.matrix() = e;
  return a;
}

Vec3 AxisVector(FileAxis a) {
  switch (a) {
    case FileAxis::kPosX:
      return Vec3::UnitX();
    case FileAxis::kNegX:
      return -Vec3::UnitX();
    case FileAxis::kPosY:
      return Vec3::UnitY();
    case FileAxis::kNegY:
      return -Vec3::UnitY();
    case FileAxis::kPosZ:
      return Vec3::UnitZ();
    case FileAxis::kNegZ:
      return -Vec3::UnitZ();
    case FileAxis::kAuto:
      break;
  }
  return Vec3::Zero();
}

// Rotation of polar decomposition (drops scale).
Eigen::Matrix3d RotationOf(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

template <typename T>
bool MetaNumber(const aiScene* sc, const char* key, double* out) {
  T v{};
  if (sc->mMetaData && sc->mMetaData->Get(key, v)) {
    *out = static_cast<double>(v);
    return true;
  }
  return false;
}
bool Meta(const aiScene* sc, const char* key, double* out) {
  return MetaNumber<double>(sc, key, out) || MetaNumber<float>(sc, key, out) ||
         MetaNumber<int32_t>(sc, key, out) || MetaNumber<uint64_t>(sc, key, out);
}

}  // namespace

// ---- Data --------------------------------------------------------------------------------------

struct Character::Impl {
  struct Node {
    std::string name;
    int parent = -1;
    Affine bind_local = Affine::Identity();
    Vec3 t = Vec3::Zero(), s = Vec3::Ones();
    Quat r = Quat::Identity();
  };
  struct Channel {
    std::vector<double> tp, tr, ts;  // key times (ticks)
    std::vector<Vec3> p, s;
    std::vector<Quat> r;
  };
  struct Clip {
    std::string name;
    double ticks_per_s = 25.0, duration_s = 0.0;
    std::map<int, Channel> channels;  // by node index
  };
  struct Influence {
    int node = 0;
    Affine offset = Affine::Identity();
  };
  struct Skin {                             // one output mesh
    std::vector<Eigen::Vector3f> pos, nrm;  // file (scene) frame
    std::vector<std::uint32_t> start;       // CSR over vertices: [start[v], start[v+1])
    std::vector<std::uint32_t> inf;         // indices into influences
    std::vector<float> w;
  };

  std::string path;
  std::vector<Node> nodes;  // depth-first, parents before children
  std::vector<Clip> clips;
  std::vector<Influence> influences;
  std::vector<Skin> skins;
  std::vector<Mesh> bind_M;
  std::vector<MeshPart> parts;
  std::vector<std::string> mesh_names;
  bool has_skeleton = false;
  std::vector<bool> is_bone;         // per node: referenced by a mesh's bone
  Affine X_MS = Affine::Identity();  // scene -> M (mm)
  Eigen::Matrix3d R_MS = Eigen::Matrix3d::Identity();
  double bind_height_mm = 0;
  int head = -1, torso = -1, hand_r = -1;
  std::vector<Affine> bind_global;  // scene frame
  // Keypoints in the head node's frame (or in M if there is no head node).
  Vec3 kp_centre, kp_eye_l, kp_eye_r, kp_mouth, kp_chin, kp_crown, kp_palm;
  bool palm_in_hand_frame = false;  // kp_palm in the hand node's frame (else its origin)
  double head_w = 0, head_h = 0, head_d = 0;
  Eigen::Matrix3d Rb_head_M = Eigen::Matrix3d::Identity(), Rb_torso_M = Eigen::Matrix3d::Identity();

  const Clip& FindClip(const std::string& name) const;
  void Locals(const CharacterPose& pose, std::vector<Affine>* locals) const;
  void Globals(const CharacterPose& pose, std::vector<Affine>* globals) const;
  HeadKeypoints Keypoints(const std::vector<Affine>& g) const;
};

namespace {

template <typename K, typename V>
V Sample(const std::vector<double>& t, const std::vector<V>& v, double tick, const V& fallback,
         K lerp) {
  if (v.empty()) return fallback;
  if (v.size() == 1 || tick <= t.front()) return v.front();
  if (tick >= t.back()) return v.back();
  const std::size_t i = std::upper_bound(t.begin(), t.end(), tick) - t.begin();
  const double span = t[i] - t[i - 1];
  const double f = span > 0 ? (tick - t[i - 1]) / span : 0.0;
  return lerp(v[i - 1], v[i], f);
}

Vec3 LerpV(const Vec3& a, const Vec3& b, double f) { return a + f * (b - a); }
Quat SlerpQ(const Quat& a, const Quat& b, double f) { return a.slerp(f, b).normalized(); }

}  // namespace

const Character::Impl::Clip& Character::Impl::FindClip(const std::string& name) const {
  for (const Clip& c : clips) {
    if (c.name == name) return c;
  }
  std::string have;
  for (const Clip& c : clips) have += (have.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("Character '" + path + "': no clip '" + name +
                              "' (clips: " + (have.empty() ? "none" : have) + ")");
}

// Local transforms of all nodes: the weighted blend of the clips' samples (linear for position
// and scale, normalised quaternion average for rotation), the bind pose where nothing animates.
void Character::Impl::Locals(const CharacterPose& pose, std::vector<Affine>* locals) const {
  locals->resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) (*locals)[i] = nodes[i].bind_local;
  double total = 0;
  for (const ClipSample& s : pose.clips) {
    if (!(s.weight >= 0) || !std::isfinite(s.weight)) {
      throw std::invalid_argument("ClipSample.weight: must be finite and >= 0, got " +
                                  Num(s.weight) + " (clip '" + s.clip + "')");
    }
    if (!std::isfinite(s.time_s)) {
      throw std::invalid_argument("ClipSample.time_s: must be finite (clip '" + s.clip + "')");
    }
    FindClip(s.clip);
    total += s.weight;
  }
  if (total <= 0) return;
  struct Acc {
    Vec3 t = Vec3::Zero(), s = Vec3::Zero();
    Eigen::Vector4d q = Eigen::Vector4d::Zero();
    bool any = false;
  };
  std::vector<Acc> acc(nodes.size());
  // Every node animated by any active clip takes part; others keep their bind matrix.
  for (const ClipSample& s : pose.clips) {
    if (s.weight <= 0) continue;
    for (const auto& [node, ch] : FindClip(s.clip).channels) acc[node].any = true;
  }
  for (const ClipSample& s : pose.clips) {
    if (s.weight <= 0) continue;
    const Clip& c = FindClip(s.clip);
    const double w = s.weight / total;
    double t_s = s.time_s;
    if (c.duration_s > 0) {
      t_s = s.loop ? t_s - c.duration_s * std::floor(t_s / c.duration_s)
                   : std::clamp(t_s, 0.0, c.duration_s);
    } else {
      t_s = 0;
    }
    const double tick = t_s * c.ticks_per_s;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!acc[i].any) continue;
      const Node& n = nodes[i];
      Vec3 t = n.t, sc = n.s;
      Quat r = n.r;
      const auto it = c.channels.find(static_cast<int>(i));
      if (it != c.channels.end()) {
        const Channel& ch = it->second;
        t = Sample(ch.tp, ch.p, tick, n.t, LerpV);
        sc = Sample(ch.ts, ch.s, tick, n.s, LerpV);
        r = Sample(ch.tr, ch.r, tick, n.r, SlerpQ);
      }
      Acc& a = acc[i];
      a.t += w * t;
      a.s += w * sc;
      Eigen::Vector4d q = r.coeffs();
      if (q.dot(a.q) < 0) q = -q;  // same hemisphere as the running sum
      a.q += w * q;
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Acc& a = acc[i];
    if (!a.any) continue;
    Quat q;
    q.coeffs() = a.q.norm() > 1e-12 ? Eigen::Vector4d(a.q.normalized()) : nodes[i].r.coeffs();
    Affine l = Affine::Identity();
    l.translate(a.t);
    l.rotate(q);
    l.scale(a.s);
    (*locals)[i] = l;
  }
}

// Global transforms (scene frame), with the head look applied at the head node.
void Character::Impl::Globals(const CharacterPose& pose, std::vector<Affine>* g) const {
  const HeadLook& look = pose.look;
  if (!std::isfinite(look.yaw_rad) || !std::isfinite(look.pitch_rad) ||
      !(look.weight >= 0 && look.weight <= 1)) {
    throw std::invalid_argument(
        "HeadLook: yaw_rad and pitch_rad must be finite and weight in "
        "[0, 1], got weight " +
        Num(look.weight));
  }
  std::vector<Affine> locals;
  Locals(pose, &locals);
  g->resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    (*g)[i] = nodes[i].parent < 0 ? locals[i] : (*g)[nodes[i].parent] * locals[i];
    if (static_cast<int>(i) != head || look.weight <= 0 || torso < 0) continue;
    // The head's orientation relative to the torso, in the torso's bind axes (character.h).
    const Eigen::Matrix3d R_torso_M = R_MS * RotationOf((*g)[torso].linear());
    const Eigen::Matrix3d R_clip_M = R_MS * RotationOf((*g)[i].linear());
    const Eigen::Matrix3d R_look = (Eigen::AngleAxisd(look.yaw_rad, Vec3::UnitZ()) *
                                    Eigen::AngleAxisd(look.pitch_rad, Vec3::UnitY()))
                                       .toRotationMatrix();
    const Eigen::Matrix3d R_target_M = R_torso_M * Rb_torso_M.transpose() * R_look * Rb_head_M;
    const Quat q_new = Quat(R_clip_M).slerp(look.weight, Quat(R_target_M));
    const Eigen::Matrix3d delta_M = q_new.toRotationMatrix() * R_clip_M.transpose();
    (*g)[i].linear() = R_MS.transpose() * delta_M * R_MS * (*g)[i].linear();
  }
}

HeadKeypoints Character::Impl::Keypoints(const std::vector<Affine>& g) const {
  HeadKeypoints k;
  const Affine X = head >= 0 ? Affine(X_MS * g[head]) : Affine::Identity();
  k.head_centre_M_mm = X * kp_centre;
  k.left_eye_M_mm = X * kp_eye_l;
  k.right_eye_M_mm = X * kp_eye_r;
  k.mouth_M_mm = X * kp_mouth;
  k.chin_M_mm = X * kp_chin;
  k.crown_M_mm = X * kp_crown;
  if (head >= 0) {
    const Eigen::Matrix3d R = R_MS * RotationOf(g[head].linear()) * Rb_head_M.transpose();
    k.face_forward_M = R * Vec3::UnitX();
    k.face_up_M = R * Vec3::UnitZ();
  }
  k.head_width_mm = head_w;
  k.head_height_mm = head_h;
  k.head_depth_mm = head_d;
  if (hand_r >= 0) {
    k.hand_right_M_mm = X_MS * g[hand_r] * (palm_in_hand_frame ? kp_palm : Vec3::Zero());
  } else {
    k.hand_right_M_mm = kp_palm;
  }
  return k;
}

// ---- Loading -----------------------------------------------------------------------------------

void CharacterLoadOptions::Validate() const {
  if (!(scale_to_mm >= 0) || !std::isfinite(scale_to_mm)) {
    throw std::invalid_argument(
        "CharacterLoadOptions.scale_to_mm: must be >= 0 (0 = automatic), "
        "got " +
        Num(scale_to_mm));
  }
  if (!(target_height_mm >= 0) || !std::isfinite(target_height_mm)) {
    throw std::invalid_argument(
        "CharacterLoadOptions.target_height_mm: must be >= 0 (0 = keep), "
        "got " +
        Num(target_height_mm));
  }
  const Vec3 u = AxisVector(up_axis), f = AxisVector(forward_axis);
  if (up_axis != FileAxis::kAuto && forward_axis != FileAxis::kAuto && std::abs(u.dot(f)) > 0.5) {
    throw std::invalid_argument(
        "CharacterLoadOptions.up_axis/forward_axis: must be different "
        "axes");
  }
}

namespace {

cv::Mat DecodeEmbedded(const aiTexture* t, const std::string& model, const std::string& name) {
  cv::Mat rgb;
  if (t->mHeight == 0) {  // compressed (PNG, JPEG...): mWidth bytes
    const cv::Mat raw(1, static_cast<int>(t->mWidth), CV_8UC1, const_cast<aiTexel*>(t->pcData));
    const cv::Mat bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      throw std::runtime_error("Character '" + model + "': cannot decode the embedded texture '" +
                               name + "' (format hint '" + t->achFormatHint + "')");
    }
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  } else {  // raw ARGB8888 texels (aiTexel is b, g, r, a)
    rgb.create(static_cast<int>(t->mHeight), static_cast<int>(t->mWidth), CV_8UC3);
    for (unsigned y = 0; y < t->mHeight; ++y) {
      for (unsigned x = 0; x < t->mWidth; ++x) {
        const aiTexel& p = t->pcData[y * t->mWidth + x];
        rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(p.r, p.g, p.b);
      }
    }
  }
  return rgb;
}

}  // namespace

namespace {

namespace fs = std::filesystem;
using NodeIndex = std::map<std::string, int>;             // first node of a name
using Instances = std::vector<std::pair<int, unsigned>>;  // (node, mesh)

// The file, read by assimp; every way it can fail names the path and what is wrong.
const aiScene* ReadScene(Assimp::Importer& importer, const std::string& path,
                         const std::string& ext) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw std::runtime_error("Character::Load: cannot open '" + path + "': no such file");
  }
  if (fs::is_directory(path, ec)) {
    throw std::runtime_error("Character::Load: '" + path + "' is a directory, not a model file");
  }
  if (!std::ifstream(path, std::ios::binary)) {
    throw std::runtime_error("Character::Load: cannot read '" + path + "' (permission denied?)");
  }
  if (ext.empty() || !importer.IsExtensionSupported(ext)) {
    std::string list;
    importer.GetExtensionList(list);
    throw std::runtime_error("Character::Load: '" + path + "': unsupported format '" + ext +
                             "' (assimp reads " + list + ")");
  }
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* sc = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType | aiProcess_FlipUVs | aiProcess_ValidateDataStructure);
  if (!sc || !sc->mRootNode || (sc->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw std::runtime_error("Character::Load: assimp could not read '" + path +
                             "': " + importer.GetErrorString());
  }
  return sc;
}

// Nodes, depth first; returns which meshes each instantiates.
Instances ReadNodes(const aiScene* sc, Character::Impl& m, NodeIndex* node_by_name) {
  Instances instances;
  std::vector<std::pair<const aiNode*, int>> stack = {{sc->mRootNode, -1}};
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    Character::Impl::Node node;
    node.name = n->mName.C_Str();
    node.parent = parent;
    node.bind_local = ToEigen(n->mTransformation);
    aiVector3D s, p;
    aiQuaternion r;
    n->mTransformation.Decompose(s, r, p);
    node.t = Vec3(p.x, p.y, p.z);
    node.s = Vec3(s.x, s.y, s.z);
    node.r = Quat(r.w, r.x, r.y, r.z).normalized();
    const int index = static_cast<int>(m.nodes.size());
    m.nodes.push_back(node);
    node_by_name->emplace(node.name, index);
    for (unsigned i = 0; i < n->mNumMeshes; ++i) instances.push_back({index, n->mMeshes[i]});
    for (unsigned c = n->mNumChildren; c-- > 0;) stack.push_back({n->mChildren[c], index});
  }
  m.bind_global.resize(m.nodes.size());
  m.is_bone.assign(m.nodes.size(), false);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    m.bind_global[i] = m.nodes[i].parent < 0
                           ? m.nodes[i].bind_local
                           : m.bind_global[m.nodes[i].parent] * m.nodes[i].bind_local;
  }
  return instances;
}

// Skinning influences (a node and its offset matrix), shared by every mesh that uses one.
class InfluenceTable {
 public:
  explicit InfluenceTable(Character::Impl& m) : m_(m) {}
  int Get(int node, const Affine& offset) {
    std::ostringstream key;
    key.precision(9);
    key << offset.matrix();
    const auto k = std::make_pair(node, key.str());
    const auto it = index_.find(k);
    if (it != index_.end()) return it->second;
    m_.influences.push_back({node, offset});
    const int i = static_cast<int>(m_.influences.size() - 1);
    index_.emplace(k, i);
    return i;
  }

 private:
  Character::Impl& m_;
  std::map<std::pair<int, std::string>, int> index_;  // (node, offset key) -> index
};

// One mesh's vertices in the scene frame, its uvs and triangles, and its skinning weights
// (bones, or the mesh's node).
Character::Impl::Skin ReadSkin(const aiMesh* am, int node, const NodeIndex& node_by_name,
                               const std::string& path, Character::Impl& m,
                               InfluenceTable& influences, Mesh* mesh) {
  Character::Impl::Skin skin;
  skin.pos.resize(am->mNumVertices);
  skin.nrm.resize(am->mNumVertices);
  for (unsigned v = 0; v < am->mNumVertices; ++v) {
    skin.pos[v] = Eigen::Vector3f(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    skin.nrm[v] = am->mNormals
                      ? Eigen::Vector3f(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z)
                      : Eigen::Vector3f::UnitZ();
  }
  if (am->mTextureCoords[0]) {
    mesh->uvs.resize(am->mNumVertices);
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      mesh->uvs[v] = Eigen::Vector2f(am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y);
    }
  }
  for (unsigned f = 0; f < am->mNumFaces; ++f) {
    const aiFace& face = am->mFaces[f];
    if (face.mNumIndices != 3) continue;
    mesh->indices.insert(mesh->indices.end(), face.mIndices, face.mIndices + 3);
  }
  // Weights per vertex (any number), normalised; unweighted vertices follow the mesh's node.
  std::vector<std::vector<std::pair<int, float>>> per_vertex(am->mNumVertices);
  for (unsigned b = 0; b < am->mNumBones; ++b) {
    const aiBone* bone = am->mBones[b];
    const auto it = node_by_name.find(bone->mName.C_Str());
    if (it == node_by_name.end()) {
      throw std::runtime_error("Character::Load: '" + path + "': bone '" + bone->mName.C_Str() +
                               "' of mesh '" + am->mName.C_Str() + "' has no node");
    }
    m.has_skeleton = true;
    m.is_bone[it->second] = true;
    const int inf = influences.Get(it->second, ToEigen(bone->mOffsetMatrix));
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const aiVertexWeight& vw = bone->mWeights[k];
      if (vw.mWeight > 0 && vw.mVertexId < am->mNumVertices) {
        per_vertex[vw.mVertexId].push_back({inf, vw.mWeight});
      }
    }
  }
  int rigid = -1;  // created only if some vertex needs it
  skin.start.push_back(0);
  for (auto& list : per_vertex) {
    float total = 0;
    for (const auto& [i, w] : list) total += w;
    if (total <= 0) {
      if (rigid < 0) rigid = influences.Get(node, Affine::Identity());
      list = {{rigid, 1.0f}};
      total = 1;
    }
    for (const auto& [i, w] : list) {
      skin.inf.push_back(static_cast<std::uint32_t>(i));
      skin.w.push_back(w / total);
    }
    skin.start.push_back(static_cast<std::uint32_t>(skin.inf.size()));
  }
  return skin;
}

// Material: base colour and texture (decoded once per material).
void ReadMaterial(const aiScene* sc, const aiMesh* am, const std::string& path,
                  std::map<unsigned, std::shared_ptr<const cv::Mat>>* textures, Mesh* mesh) {
  if (am->mMaterialIndex >= sc->mNumMaterials) return;
  const aiMaterial* mat = sc->mMaterials[am->mMaterialIndex];
  aiColor4D c;
  if (mat->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS ||
      mat->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
    mesh->material.base_colour_rgb = Eigen::Vector3f(c.r, c.g, c.b);
  }
  // glTF's doubleSided (assimp's TWOSIDED; false by glTF's default): cull back faces only
  // when the file says so, as glTF asks. Formats without the key stay double-sided.
  int two_sided = 1;
  if (mat->Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS)
    mesh->material.double_sided = two_sided != 0;
  aiString tex;
  if (mat->GetTexture(aiTextureType_BASE_COLOR, 0, &tex) != AI_SUCCESS &&
      mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) != AI_SUCCESS) {
    return;
  }
  auto& cached = (*textures)[am->mMaterialIndex];
  if (!cached) {
    const std::string name = tex.C_Str();
    if (const aiTexture* et = sc->GetEmbeddedTexture(tex.C_Str())) {
      cached = std::make_shared<const cv::Mat>(DecodeEmbedded(et, path, name));
    } else {
      const fs::path file = fs::path(path).parent_path() / name;
      const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
      if (bgr.empty()) {
        throw std::runtime_error("Character::Load: '" + path + "': cannot read texture '" +
                                 file.string() + "' (missing or not an image)");
      }
      cv::Mat rgb;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      cached = std::make_shared<const cv::Mat>(std::move(rgb));
    }
  }
  mesh->material.texture_rgb = cached;
}

// Meshes: every triangle mesh a node instantiates, as a skin and a bind mesh. Returns the
// source mesh of each.
std::vector<const aiMesh*> ReadMeshes(const aiScene* sc, const Instances& instances,
                                      const NodeIndex& node_by_name, const std::string& path,
                                      Character::Impl& m) {
  InfluenceTable influences(m);
  std::map<unsigned, std::shared_ptr<const cv::Mat>> textures;  // by material index
  std::vector<const aiMesh*> src_meshes;
  for (const auto& [node, mi] : instances) {
    const aiMesh* am = sc->mMeshes[mi];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am->mNumVertices == 0) continue;
    Mesh mesh;
    Character::Impl::Skin skin = ReadSkin(am, node, node_by_name, path, m, influences, &mesh);
    ReadMaterial(sc, am, path, &textures, &mesh);
    m.skins.push_back(std::move(skin));
    m.bind_M.push_back(std::move(mesh));
    src_meshes.push_back(am);
  }
  if (m.skins.empty()) {
    throw std::runtime_error("Character::Load: '" + path + "' has no triangle meshes");
  }
  return src_meshes;
}

// Special joints: head, right hand, torso.
void FindJoints(const CharacterLoadOptions& opt, const NodeIndex& node_by_name,
                const std::string& path, Character::Impl& m) {
  const std::vector<bool>& bone_used = m.is_bone;
  auto find = [&](const std::string& explicit_name, const char* what,
                  const std::function<bool(const std::string&)>& match) {
    if (!explicit_name.empty()) {
      const auto it = node_by_name.find(explicit_name);
      if (it == node_by_name.end()) {
        throw std::invalid_argument("CharacterLoadOptions." + std::string(what) + ": no joint '" +
                                    explicit_name + "' in '" + path + "'");
      }
      return it->second;
    }
    // A skeleton's joints are its bones; in a model without bones, any node.
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      const std::string n = Lower(m.nodes[i].name);
      if (Has(n, "kp_") || !match(n)) continue;
      if (bone_used[i] || !m.has_skeleton) return static_cast<int>(i);
    }
    return -1;
  };
  m.head = find(opt.head_joint, "head_joint", [](const std::string& n) {
    return Has(n, "head") && !Has(n, "end") && !Has(n, "top") && !Has(n, "nub");
  });
  if (m.head < 0 && opt.head_joint.empty()) {
    // No "head" joint (e.g. BCN_Epileptic.X): the deepest "neck" bone carries the head.
    int depth_best = -1;
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      if (!bone_used[i] || !Has(Lower(m.nodes[i].name), "neck")) continue;
      int depth = 0;
      for (int p = m.nodes[i].parent; p >= 0; p = m.nodes[p].parent) ++depth;
      if (depth > depth_best) depth_best = depth, m.head = static_cast<int>(i);
    }
  }
  m.hand_r = find(opt.right_hand_joint, "right_hand_joint",
                  [](const std::string& n) { return Has(n, "hand") && IsRight(n); });
  if (m.head >= 0) {
    m.torso = m.nodes[m.head].parent;
    while (m.torso >= 0 && Has(Lower(m.nodes[m.torso].name), "neck")) {
      m.torso = m.nodes[m.torso].parent;
    }
  }
}

bool IsGltf(const std::string& ext) { return ext == ".gltf" || ext == ".glb" || ext == ".vrm"; }

// File axes -> M: x forward, y left (= up x forward), z up. Sets m.R_MS.
void OrientFileAxes(const aiScene* sc, const std::string& ext, const CharacterLoadOptions& opt,
                    const std::string& path, Character::Impl& m) {
  Vec3 up = AxisVector(opt.up_axis), fwd = AxisVector(opt.forward_axis);
  const bool gltf = IsGltf(ext);
  double axis = 0, sign = 1;
  if (up.isZero()) {
    up = Vec3::UnitY();
    if (!gltf && Meta(sc, "UpAxis", &axis) && axis >= 0 && axis <= 2) {
      if (!Meta(sc, "UpAxisSign", &sign)) sign = 1;
      up = Vec3::Unit(static_cast<int>(axis)) * (sign < 0 ? -1.0 : 1.0);
    }
  }
  if (fwd.isZero()) {
    fwd = Vec3::UnitZ();
    if (!gltf && Meta(sc, "FrontAxis", &axis) && axis >= 0 && axis <= 2) {
      if (!Meta(sc, "FrontAxisSign", &sign)) sign = 1;
      fwd = Vec3::Unit(static_cast<int>(axis)) * (sign < 0 ? -1.0 : 1.0);
    }
    if (std::abs(fwd.dot(up)) > 0.5) fwd = up.unitOrthogonal();
  }
  if (std::abs(fwd.dot(up)) > 0.5) {
    throw std::invalid_argument(
        "CharacterLoadOptions.up_axis/forward_axis: must be different "
        "axes for '" +
        path + "'");
  }
  m.R_MS.row(0) = fwd.transpose();
  m.R_MS.row(1) = up.cross(fwd).transpose();
  m.R_MS.row(2) = up.transpose();
}

// File units -> mm: the option, else what the format says.
double FileScaleToMm(const aiScene* sc, const std::string& ext, const CharacterLoadOptions& opt) {
  double scale = opt.scale_to_mm;
  if (scale <= 0) {
    double unit = 0;
    if (IsGltf(ext) || ext == ".dae" || ext == ".zae") {
      scale = 1000.0;  // metres (assimp applies COLLADA's <unit>)
    } else if (ext == ".fbx") {
      scale = Meta(sc, "UnitScaleFactor", &unit) && unit > 0 ? 10.0 * unit : 10.0;  // cm
    } else {
      scale = 1.0;
    }
  }
  return scale;
}

// Rest-pose vertices in the scene frame: skinned with the nodes' own transforms (what Pose()
// gives for an empty pose; for consistent files this is the bind pose).
std::vector<std::vector<Vec3>> RestVerticesS(const Character::Impl& m) {
  std::vector<std::vector<Vec3>> rest_S(m.skins.size());
  std::vector<Affine> K(m.influences.size());
  for (std::size_t i = 0; i < K.size(); ++i) {
    K[i] = m.bind_global[m.influences[i].node] * m.influences[i].offset;
  }
  for (std::size_t k = 0; k < m.skins.size(); ++k) {
    const Character::Impl::Skin& s = m.skins[k];
    rest_S[k].resize(s.pos.size());
    for (std::size_t v = 0; v < s.pos.size(); ++v) {
      Vec3 p = Vec3::Zero();
      for (std::uint32_t i = s.start[v]; i < s.start[v + 1]; ++i) {
        p += s.w[i] * (K[s.inf[i]] * s.pos[v].cast<double>());
      }
      rest_S[k][v] = p;
    }
  }
  return rest_S;
}

// Where the model stands in M: scaled (to target_height_mm when asked) and put on the floor
// between its feet. Sets m.X_MS and m.bind_height_mm.
struct Placement {
  Eigen::AlignedBox3d box;  // the rest pose, scaled and rotated into M, before the offset
  Vec3 offset = Vec3::Zero();
};
Placement Place(const CharacterLoadOptions& opt, const std::string& path, double scale,
                Character::Impl& m) {
  const std::vector<std::vector<Vec3>> rest_S = RestVerticesS(m);
  auto bind_vertices = [&](double s) {
    Eigen::AlignedBox3d box;
    const Eigen::Matrix3d R = s * m.R_MS;
    for (const auto& mesh : rest_S) {
      for (const Vec3& p : mesh) box.extend(R * p);
    }
    return box;
  };
  Placement place;
  Eigen::AlignedBox3d& box = place.box;
  box = bind_vertices(scale);
  if (opt.target_height_mm > 0) {
    const double h = box.sizes().z();
    if (!(h > 0)) {
      throw std::runtime_error("Character::Load: '" + path + "' is flat; cannot scale it to " +
                               "target_height_mm");
    }
    scale *= opt.target_height_mm / h;
    box = bind_vertices(scale);
  }
  if (opt.place_on_floor) {
    int foot_l = -1, foot_r = -1;
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      const std::string n = Lower(m.nodes[i].name);
      if (!(Has(n, "foot") || Has(n, "ankle")) || Has(n, "kp_")) continue;
      if (IsLeft(n) && foot_l < 0) foot_l = static_cast<int>(i);
      if (IsRight(n) && foot_r < 0) foot_r = static_cast<int>(i);
    }
    Vec3 c = box.center();
    if (foot_l >= 0 && foot_r >= 0) {
      const Affine X = Affine(Eigen::Scaling(scale) * m.R_MS);
      c = 0.5 * (X * m.bind_global[foot_l].translation() + X * m.bind_global[foot_r].translation());
    }
    place.offset = Vec3(-c.x(), -c.y(), -box.min().z());
  }
  m.X_MS = Eigen::Translation3d(place.offset) * Affine(Eigen::Scaling(scale) * m.R_MS);
  m.bind_height_mm = box.max().z() + place.offset.z();
  return place;
}

// Parts: props by name; head if >= 90 % of the weight is on the head's subtree. Returns the
// mesh that is the head (-1: none).
int AssignParts(const std::vector<const aiMesh*>& src_meshes, Character::Impl& m) {
  std::vector<bool> in_head(m.nodes.size(), false);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    in_head[i] =
        static_cast<int>(i) == m.head || (m.nodes[i].parent >= 0 && in_head[m.nodes[i].parent]);
  }
  int head_mesh = -1;
  for (std::size_t k = 0; k < m.skins.size(); ++k) {
    const std::string name = Lower(src_meshes[k]->mName.C_Str());
    double on_head = 0, total = 0;
    for (std::size_t i = 0; i < m.skins[k].inf.size(); ++i) {
      total += m.skins[k].w[i];
      if (in_head[m.influences[m.skins[k].inf[i]].node]) on_head += m.skins[k].w[i];
    }
    MeshPart part = MeshPart::kBody;
    if (Has(name, "glass") || Has(name, "prop")) {
      part = MeshPart::kProp;
    } else if (m.head >= 0 && total > 0 && on_head >= 0.9 * total) {
      part = MeshPart::kHead;
      if (head_mesh < 0 || (Has(name, "head") && !Has(name, "hair"))) {
        if (head_mesh < 0 || !Has(Lower(src_meshes[head_mesh]->mName.C_Str()), "head")) {
          head_mesh = static_cast<int>(k);
        }
      }
    }
    m.parts.push_back(part);
    m.mesh_names.push_back(src_meshes[k]->mName.C_Str());
  }
  return head_mesh;
}

// Head keypoints: "kp_*" nodes (the generator writes them), else from the head's bind box; the
// palm likewise.
void FindKeypoints(const NodeIndex& node_by_name, int head_mesh, const Placement& place,
                   Character::Impl& m) {
  const Affine X_MH = m.head >= 0 ? Affine(m.X_MS * m.bind_global[m.head]) : Affine::Identity();
  if (m.head >= 0) {
    m.Rb_head_M = m.R_MS * RotationOf(m.bind_global[m.head].linear());
    if (m.torso >= 0) m.Rb_torso_M = m.R_MS * RotationOf(m.bind_global[m.torso].linear());
  }
  Eigen::AlignedBox3d head_box;
  if (head_mesh >= 0) {
    for (const auto& p : m.bind_M[head_mesh].positions_M_mm) head_box.extend(p.cast<double>());
  } else {
    // No head mesh: the top 13 % of the body.
    const double top = m.bind_height_mm;
    for (const Mesh& mesh : m.bind_M) {
      for (const auto& p : mesh.positions_M_mm) {
        if (p.z() >= 0.87 * top) head_box.extend(p.cast<double>());
      }
    }
  }
  m.head_w = head_box.sizes().y();
  m.head_h = head_box.sizes().z();
  m.head_d = head_box.sizes().x();
  const Vec3 c = head_box.center();
  Vec3 centre = c, eye_l = c + Vec3(0.45 * m.head_d, 0.2 * m.head_w, 0.05 * m.head_h),
       eye_r = c + Vec3(0.45 * m.head_d, -0.2 * m.head_w, 0.05 * m.head_h),
       mouth = c + Vec3(0.42 * m.head_d, 0, -0.25 * m.head_h),
       chin = c + Vec3(0.3 * m.head_d, 0, -0.48 * m.head_h), crown = c + Vec3(0, 0, 0.5 * m.head_h);
  auto kp = [&](const char* name, Vec3* out) {
    const auto it = node_by_name.find(name);
    if (it == node_by_name.end()) return false;
    *out = m.X_MS * m.bind_global[it->second].translation();
    return true;
  };
  kp("kp_head_centre", &centre);
  kp("kp_left_eye", &eye_l);
  kp("kp_right_eye", &eye_r);
  kp("kp_mouth", &mouth);
  kp("kp_chin", &chin);
  kp("kp_crown", &crown);
  const Affine X_HM = X_MH.inverse();
  m.kp_centre = X_HM * centre;
  m.kp_eye_l = X_HM * eye_l;
  m.kp_eye_r = X_HM * eye_r;
  m.kp_mouth = X_HM * mouth;
  m.kp_chin = X_HM * chin;
  m.kp_crown = X_HM * crown;
  Vec3 palm;
  const Eigen::AlignedBox3d& box = place.box;
  if (m.hand_r >= 0 && kp("kp_hand_r_palm", &palm)) {
    m.kp_palm = Affine(m.X_MS * m.bind_global[m.hand_r]).inverse() * palm;
    m.palm_in_hand_frame = true;
  } else if (m.hand_r < 0) {
    m.kp_palm =
        Vec3(box.center().x() + place.offset.x(), -0.25 * box.sizes().y(), 0.45 * m.bind_height_mm);
  }
}

// Clips: every animation's channels on the nodes it names, under unique names.
void ReadClips(const aiScene* sc, const NodeIndex& node_by_name, Character::Impl& m) {
  for (unsigned a = 0; a < sc->mNumAnimations; ++a) {
    const aiAnimation* an = sc->mAnimations[a];
    Character::Impl::Clip clip;
    clip.name = an->mName.length ? an->mName.C_Str() : "clip" + std::to_string(a);
    clip.ticks_per_s = an->mTicksPerSecond > 0 ? an->mTicksPerSecond : 25.0;
    clip.duration_s = an->mDuration / clip.ticks_per_s;
    for (unsigned c2 = 0; c2 < an->mNumChannels; ++c2) {
      const aiNodeAnim* na = an->mChannels[c2];
      const auto it = node_by_name.find(na->mNodeName.C_Str());
      if (it == node_by_name.end()) continue;  // animates nothing we have
      Character::Impl::Channel ch;
      for (unsigned k = 0; k < na->mNumPositionKeys; ++k) {
        const auto& key = na->mPositionKeys[k];
        ch.tp.push_back(key.mTime);
        ch.p.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
      }
      for (unsigned k = 0; k < na->mNumRotationKeys; ++k) {
        const auto& key = na->mRotationKeys[k];
        ch.tr.push_back(key.mTime);
        ch.r.push_back(Quat(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z).normalized());
      }
      for (unsigned k = 0; k < na->mNumScalingKeys; ++k) {
        const auto& key = na->mScalingKeys[k];
        ch.ts.push_back(key.mTime);
        ch.s.emplace_back(key.mValue.x, key.mValue.y, key.mValue.z);
      }
      clip.channels[it->second] = std::move(ch);
    }
    // Unique names (a file may repeat one).
    std::string base = clip.name;
    for (int n = 2;
         std::any_of(m.clips.begin(), m.clips.end(),
                     [&](const Character::Impl::Clip& c3) { return c3.name == clip.name; });
         ++n) {
      clip.name = base + "#" + std::to_string(n);
    }
    m.clips.push_back(std::move(clip));
  }
}

}  // namespace

// Loading is a pipeline of stages over the assimp scene, each filling part of Impl: the scene,
// nodes, meshes (skins, materials), special joints, file axes and scale, placement in M, parts,
// the bind meshes (the rest pose posed once), keypoints, clips.
std::unique_ptr<Character> Character::Load(const std::string& path,
                                           const CharacterLoadOptions& opt) {
  opt.Validate();
  const std::string ext = Lower(fs::path(path).extension().string());
  Assimp::Importer importer;
  const aiScene* sc = ReadScene(importer, path, ext);
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.path = path;

  NodeIndex node_by_name;
  const Instances instances = ReadNodes(sc, m, &node_by_name);
  const std::vector<const aiMesh*> src_meshes = ReadMeshes(sc, instances, node_by_name, path, m);
  FindJoints(opt, node_by_name, path, m);
  OrientFileAxes(sc, ext, opt, path, m);
  const Placement place = Place(opt, path, FileScaleToMm(sc, ext, opt), m);
  const int head_mesh = AssignParts(src_meshes, m);

  // Bind meshes: the rest pose in M.
  {
    std::vector<Mesh> rest;
    Impl& mi = m;
    Character probe(std::move(impl));
    probe.Pose(CharacterPose{}, &rest, nullptr);
    impl = std::move(probe.impl_);
    for (std::size_t k = 0; k < rest.size(); ++k) {
      mi.bind_M[k].positions_M_mm = std::move(rest[k].positions_M_mm);
      mi.bind_M[k].normals_M = std::move(rest[k].normals_M);
    }
  }

  FindKeypoints(node_by_name, head_mesh, place, m);
  ReadClips(sc, node_by_name, m);
  return std::unique_ptr<Character>(new Character(std::move(impl)));
}

// ---- Queries and posing -------------------------------------------------------------------------

Character::Character(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Character::~Character() = default;

const std::string& Character::Path() const { return impl_->path; }

std::vector<std::string> Character::ClipNames() const {
  std::vector<std::string> names;
  for (const auto& c : impl_->clips) names.push_back(c.name);
  return names;
}

bool Character::HasClip(const std::string& clip) const {
  return std::any_of(impl_->clips.begin(), impl_->clips.end(),
                     [&](const Impl::Clip& c) { return c.name == clip; });
}

double Character::ClipDurationS(const std::string& clip) const {
  return impl_->FindClip(clip).duration_s;
}

bool Character::HasSkeleton() const { return impl_->has_skeleton; }

std::vector<std::string> Character::JointNames() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < impl_->nodes.size(); ++i) {
    if (impl_->is_bone[i]) names.push_back(impl_->nodes[i].name);
  }
  return names;
}

double Character::BindHeightMm() const { return impl_->bind_height_mm; }
const std::vector<MeshPart>& Character::MeshParts() const { return impl_->parts; }
const std::vector<Mesh>& Character::BindMeshes() const { return impl_->bind_M; }
const std::vector<std::string>& Character::MeshNames() const { return impl_->mesh_names; }

void Character::Pose(const CharacterPose& pose, std::vector<Mesh>* meshes_M,
                     HeadKeypoints* head) const {
  const Impl& m = *impl_;
  std::vector<Affine> g;
  m.Globals(pose, &g);
  if (head) *head = m.Keypoints(g);
  if (!meshes_M) return;

  // Skinning matrices: M <- scene <- joint <- bind (offset).
  std::vector<Mat34f> K(m.influences.size());
  for (std::size_t i = 0; i < m.influences.size(); ++i) {
    const Affine k = m.X_MS * g[m.influences[i].node] * m.influences[i].offset;
    K[i] = k.matrix().topRows<3>().cast<float>();
  }
  meshes_M->resize(m.skins.size());
  for (std::size_t k = 0; k < m.skins.size(); ++k) {
    const Impl::Skin& s = m.skins[k];
    const Mesh& bind = m.bind_M[k];
    Mesh& out = (*meshes_M)[k];
    const bool hidden = m.parts[k] == MeshPart::kProp && !pose.show_glass;
    if (hidden) {
      out.indices.clear();
    } else if (out.indices.size() != bind.indices.size()) {
      out.indices = bind.indices;
    }
    if (out.uvs.size() != bind.uvs.size()) out.uvs = bind.uvs;
    out.material = bind.material;
    out.positions_M_mm.resize(s.pos.size());
    out.normals_M.resize(s.pos.size());
    // Linear-blend skinning: p = sum_i w_i K_i p0, n = normalise(sum_i w_i R_i n0).
    for (std::size_t v = 0; v < s.pos.size(); ++v) {
      Mat34f blend = Mat34f::Zero();
      for (std::uint32_t i = s.start[v]; i < s.start[v + 1]; ++i) blend += s.w[i] * K[s.inf[i]];
      out.positions_M_mm[v] = blend.leftCols<3>() * s.pos[v] + blend.col(3);
      const Eigen::Vector3f n = blend.leftCols<3>() * s.nrm[v];
      const float len = n.norm();
      out.normals_M[v] = len > 1e-20f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
    }
  }
}

HeadLook Character::LookAt(const CharacterPose& pose, const Eigen::Vector3d& p_MoT_M_mm,
                           double weight) const {
  const Impl& m = *impl_;
  HeadLook look;
  look.weight = std::clamp(weight, 0.0, 1.0);
  if (m.head < 0 || m.torso < 0) return look;
  CharacterPose base = pose;
  base.look = HeadLook{};
  std::vector<Affine> g;
  m.Globals(base, &g);
  const HeadKeypoints k = m.Keypoints(g);
  const Eigen::Matrix3d R_torso_M = m.R_MS * RotationOf(g[m.torso].linear());
  // Direction to the target in the torso's bind axes.
  const Vec3 d = m.Rb_torso_M * R_torso_M.transpose() * (p_MoT_M_mm - k.head_centre_M_mm);
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  look.yaw_rad = std::clamp(std::atan2(d.y(), d.x()), -80 * kDeg, 80 * kDeg);
  look.pitch_rad = std::clamp(std::atan2(-d.z(), std::hypot(d.x(), d.y())), -60 * kDeg, 60 * kDeg);
  return look;
}

}  // namespace heed::sim
