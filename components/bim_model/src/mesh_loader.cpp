// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/mesh_loader.hpp>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace mpar::bim {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Assimp only warns when an OBJ's material library is missing and then loads it untextured:
// for a BIM model that silently drops the drawings, so check the references first.
void check_obj_material_libraries(const fs::path& obj) {
  std::ifstream in(obj);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword != "mtllib") continue;
    std::string rest;
    std::getline(words, rest);
    const auto first = rest.find_first_not_of(" \t");
    const auto last = rest.find_last_not_of(" \t\r");
    if (first == std::string::npos) continue;
    std::string name = rest.substr(first, last - first + 1);
    std::replace(name.begin(), name.end(), '\\', '/');
    const fs::path mtl = obj.parent_path() / name;
    if (!fs::is_regular_file(mtl)) {
      throw std::runtime_error(obj.string() + ": material library '" + name + "' not found (looked for " +
                               mtl.string() + ")");
    }
  }
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

class SceneReader {
 public:
  SceneReader(const aiScene& scene, fs::path file, const Eigen::Isometry3d& T_world_model, double scale)
      : scene_(scene), file_(std::move(file)), T_world_model_(T_world_model), scale_(scale) {}

  std::vector<render::Mesh> read() {
    visit(*scene_.mRootNode, Eigen::Matrix4d::Identity());
    return std::move(out_);
  }

 private:
  void visit(const aiNode& node, const Eigen::Matrix4d& T_model_parent) {
    const Eigen::Matrix4d T_model_node = T_model_parent * to_eigen(node.mTransformation);
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      if (node.mMeshes[k] >= scene_.mNumMeshes) {
        throw std::runtime_error(file_.string() + ": node '" + node.mName.C_Str() + "' references a missing mesh");
      }
      const aiMesh& mesh = *scene_.mMeshes[node.mMeshes[k]];
      std::string name = node.mName.length > 0 ? node.mName.C_Str() : mesh.mName.C_Str();
      if (node.mNumMeshes > 1) {
        name += "/" + (mesh.mName.length > 0 ? std::string(mesh.mName.C_Str()) : std::to_string(k));
      }
      add_mesh(mesh, name, T_model_node);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], T_model_node);
  }

  void add_mesh(const aiMesh& src, const std::string& name, const Eigen::Matrix4d& T_model_node) {
    std::size_t triangles = 0;
    for (unsigned f = 0; f < src.mNumFaces; ++f) triangles += src.mFaces[f].mNumIndices == 3 ? 1 : 0;
    non_triangles_ += src.mNumFaces > 0 ? src.mNumFaces - triangles : src.mNumVertices;  // a point cloud
    if (triangles == 0) return;  // points and lines carry no surface

    // World = T_world_model * scale * T_model_node; a mirroring node flips the winding back.
    Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
    S.topLeftCorner<3, 3>() *= scale_;
    const Eigen::Matrix4d T_world_node = T_world_model_.matrix() * S * T_model_node;
    const bool mirrored = T_world_node.topLeftCorner<3, 3>().determinant() < 0.0;

    render::Mesh mesh;
    mesh.name = name;
    mesh.positions_m.reserve(src.mNumVertices);
    mesh.uvs.reserve(src.mNumVertices);
    const bool has_uv = src.HasTextureCoords(0);
    for (unsigned v = 0; v < src.mNumVertices; ++v) {
      const aiVector3D& p = src.mVertices[v];
      const Eigen::Vector4d pw = T_world_node * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      if (!pw.allFinite()) {
        throw std::runtime_error(file_.string() + ": mesh '" + name + "' vertex " + std::to_string(v) +
                                 " is not finite");
      }
      mesh.positions_m.push_back(pw.head<3>().cast<float>());
      if (has_uv) {
        const aiVector3D& t = src.mTextureCoords[0][v];
        // Assimp's v grows upwards (OpenGL); render::Mesh's t = 0 is the texture's top row.
        const Eigen::Vector2f uv(t.x, 1.0F - t.y);
        if (!uv.allFinite()) {
          throw std::runtime_error(file_.string() + ": mesh '" + name + "' uv " + std::to_string(v) + " is not finite");
        }
        mesh.uvs.push_back(uv);
      } else {
        mesh.uvs.emplace_back(0.5F, 0.5F);
      }
    }
    mesh.indices.reserve(3 * triangles);
    for (unsigned f = 0; f < src.mNumFaces; ++f) {
      const aiFace& face = src.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned c = 0; c < 3; ++c) {
        if (face.mIndices[c] >= src.mNumVertices) {
          throw std::runtime_error(file_.string() + ": mesh '" + name + "' face " + std::to_string(f) +
                                   " indexes a missing vertex");
        }
      }
      mesh.indices.push_back(face.mIndices[0]);
      mesh.indices.push_back(face.mIndices[mirrored ? 2 : 1]);
      mesh.indices.push_back(face.mIndices[mirrored ? 1 : 2]);
    }
    apply_material(src.mMaterialIndex, mesh);
    out_.push_back(std::move(mesh));
  }

  void apply_material(unsigned index, render::Mesh& mesh) {
    if (index >= scene_.mNumMaterials) return;
    const aiMaterial& mat = *scene_.mMaterials[index];
    const std::string mat_name = mat.GetName().C_Str();
    aiColor4D colour(1.0F, 1.0F, 1.0F, 1.0F);
    if (aiGetMaterialColor(&mat, AI_MATKEY_BASE_COLOR, &colour) == AI_SUCCESS ||
        aiGetMaterialColor(&mat, AI_MATKEY_COLOR_DIFFUSE, &colour) == AI_SUCCESS) {
      const Eigen::Vector3f rgb(colour.r, colour.g, colour.b);
      if (!rgb.allFinite()) {
        throw std::runtime_error(file_.string() + ": material '" + mat_name + "' has a non-finite colour");
      }
      mesh.albedo_rgb = rgb.cwiseMax(0.0F).cwiseMin(1.0F);
    }
    aiString path;
    if (mat.GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS &&
        mat.GetTexture(aiTextureType_BASE_COLOR, 0, &path) != AI_SUCCESS) {
      return;
    }
    mesh.texture_bgr = texture(path.C_Str(), mat_name);
  }

  cv::Mat texture(std::string ref, const std::string& mat_name) {
    std::replace(ref.begin(), ref.end(), '\\', '/');
    const auto cached = textures_.find(ref);
    if (cached != textures_.end()) return cached->second;
    const std::string what = file_.string() + ": material '" + mat_name + "' texture '" + ref + "'";
    cv::Mat bgr;
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(ref.c_str())) {
      if (embedded->mHeight == 0) {  // compressed (PNG/JPEG...) bytes, mWidth of them
        const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8UC1, embedded->pcData);
        bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
      } else {  // raw aiTexel rows (b, g, r, a)
        const cv::Mat bgra(static_cast<int>(embedded->mHeight), static_cast<int>(embedded->mWidth), CV_8UC4,
                           embedded->pcData);
        cv::cvtColor(bgra, bgr, cv::COLOR_BGRA2BGR);
      }
      if (bgr.empty()) throw std::runtime_error(what + " (embedded) cannot be decoded");
    } else {
      const fs::path image = file_.parent_path() / ref;
      if (!fs::is_regular_file(image))
        throw std::runtime_error(what + " not found (looked for " + image.string() + ")");
      bgr = cv::imread(image.string(), cv::IMREAD_COLOR);
      if (bgr.empty()) throw std::runtime_error(what + " cannot be decoded as an image (" + image.string() + ")");
    }
    textures_[ref] = bgr;
    return bgr;
  }

 public:
  std::size_t non_triangles_ = 0;

 private:
  const aiScene& scene_;
  fs::path file_;
  Eigen::Isometry3d T_world_model_;
  double scale_;
  std::vector<render::Mesh> out_;
  std::map<std::string, cv::Mat> textures_;
};

}  // namespace

std::vector<render::Mesh> load_mesh_file(const std::string& path, const Eigen::Isometry3d& T_world_model,
                                         double scale) {
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw std::invalid_argument(path + ": scale must be finite and > 0 (got " + std::to_string(scale) + ")");
  }
  if (!T_world_model.matrix().allFinite()) throw std::invalid_argument(path + ": T_world_model is not finite");
  const fs::path file(path);
  if (!fs::is_regular_file(file)) throw std::runtime_error(path + ": model file does not exist or is not a file");
  if (lower(file.extension().string()) == ".obj") check_obj_material_libraries(file);

  Assimp::Importer importer;
  // Polygons become triangles; primitive types are split so line/point parts never reach the
  // triangle path.
  // (No aiProcess_ValidateDataStructure: it rejects point clouds with a cryptic message; indices,
  // vertices and materials are checked here instead.)
  const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    throw std::runtime_error(path + ": Assimp cannot read the model: " + importer.GetErrorString());
  }
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0) {
    throw std::runtime_error(path + ": the model has no meshes (no faces)");
  }
  // Before vertices are merged: merging folds a NaN vertex silently into a finite neighbour.
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
        throw std::runtime_error(path + ": mesh '" + mesh.mName.C_Str() + "' vertex " + std::to_string(v) +
                                 " is not finite");
      }
    }
  }
  // Shared vertices make triangle adjacency visible (sampling lays one lattice per flat patch).
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw std::runtime_error(path + ": Assimp post-processing failed: " + importer.GetErrorString());
  }
  SceneReader reader(*scene, file, T_world_model, scale);
  std::vector<render::Mesh> meshes = reader.read();
  if (meshes.empty()) {
    throw std::runtime_error(path + ": the model has no triangle faces" +
                             (reader.non_triangles_ > 0
                                  ? " (only " + std::to_string(reader.non_triangles_) + " points/lines)"
                                  : std::string()));
  }
  return meshes;
}

}  // namespace mpar::bim
