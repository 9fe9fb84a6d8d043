// Static props read with assimp (assimp headers stay here; docs/notes.md, "Design rules").
#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "heed/sim/shapes.h"
#include "heed/sim/textures.h"

namespace heed::sim {

void ModelLoadOptions::Validate() const {
  if (!(scale_to_mm > 0) || !std::isfinite(scale_to_mm)) {
    std::ostringstream os;
    os << "ModelLoadOptions.scale_to_mm = " << scale_to_mm << ": expected > 0";
    throw std::invalid_argument(os.str());
  }
}

namespace {

[[noreturn]] void FailFile(const std::string& path, const std::string& what) {
  throw std::runtime_error("heed::sim::LoadStaticModel: " + path + ": " + what);
}

Texture EmbeddedTexture(const aiTexture* t, const std::string& path, const std::string& name) {
  cv::Mat rgb;
  if (t->mHeight == 0) {  // compressed (PNG, JPEG): mWidth bytes
    const cv::Mat bytes(1, static_cast<int>(t->mWidth), CV_8UC1, t->pcData);
    const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    if (bgr.empty()) FailFile(path, "embedded texture " + name + " cannot be decoded");
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  } else {  // raw texels, aiTexel is b, g, r, a
    const cv::Mat bgra(static_cast<int>(t->mHeight), static_cast<int>(t->mWidth), CV_8UC4,
                       t->pcData);
    cv::cvtColor(bgra, rgb, cv::COLOR_BGRA2RGB);
  }
  return std::make_shared<const cv::Mat>(rgb);
}

}  // namespace

std::vector<Mesh> LoadStaticModel(const std::string& path, const ModelLoadOptions& options) {
  options.Validate();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) FailFile(path, "no such file");
  const unsigned flags = aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FlipUVs;
  const aiScene* scene = aiImportFile(path.c_str(), flags);
  if (scene == nullptr)
    FailFile(path, std::string("assimp cannot read it (unsupported format or corrupt): ") +
                       aiGetErrorString());
  struct Release {
    const aiScene* s;
    ~Release() { aiReleaseImport(s); }
  } release{scene};

  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::map<unsigned, Material> materials;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial* am = scene->mMaterials[i];
    Material m;
    aiColor4D c;
    if (aiGetMaterialColor(am, AI_MATKEY_BASE_COLOR, &c) == AI_SUCCESS ||
        aiGetMaterialColor(am, AI_MATKEY_COLOR_DIFFUSE, &c) == AI_SUCCESS)
      m.base_colour_rgb = Eigen::Vector3f(c.r, c.g, c.b);
    aiString tex;
    if (aiGetMaterialTexture(am, aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS ||
        aiGetMaterialTexture(am, aiTextureType_BASE_COLOR, 0, &tex) == AI_SUCCESS) {
      const std::string name = tex.C_Str();
      if (const aiTexture* embedded = scene->GetEmbeddedTexture(name.c_str())) {
        m.texture_rgb = EmbeddedTexture(embedded, path, name);
      } else {
        const std::filesystem::path file = dir / name;
        try {
          m.texture_rgb = LoadImageTexture(file.string());
        } catch (const std::exception& e) {
          FailFile(path, std::string("texture: ") + e.what());
        }
      }
    }
    materials[i] = m;
  }

  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  if (options.y_up_to_z_up) R << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // (x, y, z) -> (x, -z, y)
  const float s = static_cast<float>(options.scale_to_mm);
  std::vector<Mesh> meshes;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am->mNumFaces == 0) continue;
    Mesh m;
    m.material = materials.count(am->mMaterialIndex) ? materials[am->mMaterialIndex] : Material{};
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      m.positions_M_mm.push_back(R * Eigen::Vector3f(p.x, p.y, p.z) * s);
      Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
      if (am->mNormals)
        n = R * Eigen::Vector3f(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z);
      if (!(n.norm() > 1e-12f)) n = Eigen::Vector3f::UnitZ();
      m.normals_M.push_back(n.normalized());
      if (am->mTextureCoords[0])
        m.uvs.push_back({am->mTextureCoords[0][v].x, am->mTextureCoords[0][v].y});
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      m.indices.insert(m.indices.end(), {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    if (m.indices.empty()) continue;
    if (!m.uvs.empty() && m.uvs.size() != m.positions_M_mm.size()) m.uvs.clear();
    if (m.uvs.empty()) m.material.texture_rgb.reset();  // nothing to map it with
    meshes.push_back(std::move(m));
  }
  if (meshes.empty()) FailFile(path, "no triangle meshes in the file");
  return meshes;
}

}  // namespace heed::sim
