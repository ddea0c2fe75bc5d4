#include "assets/MeshImport.h"

#include <Eigen/Geometry>

#include <array>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace auvplan::assets
{
namespace
{
using environment::TriangleMesh;
using environment::Vec3;

/// Welds vertices that sit at exactly the same position (STL stores every face's corners
/// apart; a solid needs them shared).
class Welder
{
public:
    explicit Welder(TriangleMesh &mesh)
      : mesh_(mesh)
    {
    }
    int add(const Vec3 &p)
    {
        const std::array<double, 3> key{p.x(), p.y(), p.z()};
        const auto [it, inserted] = index_.emplace(key, static_cast<int>(mesh_.vertices.size()));
        if (inserted)
            mesh_.vertices.push_back(p);
        return it->second;
    }

private:
    TriangleMesh &mesh_;
    std::map<std::array<double, 3>, int> index_;
};

void collect(const aiScene &scene, const aiNode &node, const aiMatrix4x4 &parent, Welder &welder, TriangleMesh &mesh,
             bool &notFinite)
{
    const aiMatrix4x4 transform = parent * node.mTransformation;
    for (unsigned m = 0; m < node.mNumMeshes; ++m)
    {
        const aiMesh &part = *scene.mMeshes[node.mMeshes[m]];
        for (unsigned f = 0; f < part.mNumFaces; ++f)
        {
            const aiFace &face = part.mFaces[f];
            if (face.mNumIndices != 3)
                continue; // points and lines (aiProcess_Triangulate made the rest triangles)
            std::array<int, 3> triangle{};
            for (unsigned c = 0; c < 3; ++c)
            {
                const aiVector3D v = transform * part.mVertices[face.mIndices[c]];
                const Vec3 p(v.x, v.y, v.z);
                if (!p.allFinite())
                {
                    notFinite = true; // (a NaN would break the welder's ordering)
                    return;
                }
                triangle[c] = welder.add(p);
            }
            if (triangle[0] != triangle[1] && triangle[1] != triangle[2] && triangle[0] != triangle[2])
                mesh.triangles.push_back(triangle);
        }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
    {
        collect(scene, *node.mChildren[c], transform, welder, mesh, notFinite);
        if (notFinite)
            return;
    }
}
} // namespace

std::string assetFileProblem(const std::string &path)
{
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        return "'" + path + "' is not a regular file";
    if (const auto bytes = std::filesystem::file_size(path, ec); !ec && bytes > kMaxAssetBytes)
        return "'" + path + "' is " + std::to_string(bytes) + " bytes, larger than the " +
               std::to_string(kMaxAssetBytes) + " byte limit";
    return {};
}

MeshImport importMesh(const std::string &path)
{
    MeshImport result;
    {
        if (result.error = assetFileProblem(path); !result.error.empty())
            return result;
        std::ifstream probe(path, std::ios::binary);
        if (!probe)
        {
            result.error = "cannot read '" + path + "': " + std::strerror(errno);
            return result;
        }
        if (probe.peek() == std::ifstream::traits_type::eof())
        {
            result.error = "'" + path + "' is empty";
            return result;
        }
    }
    Assimp::Importer importer;
    const aiScene *scene =
        importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
    if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    {
        const std::string why = importer.GetErrorString();
        result.error = "cannot read '" + path + "' as a mesh" + (why.empty() ? std::string() : ": " + why);
        return result;
    }
    TriangleMesh mesh;
    Welder welder(mesh);
    bool notFinite = false;
    collect(*scene, *scene->mRootNode, aiMatrix4x4(), welder, mesh, notFinite);
    if (notFinite)
    {
        result.error = "'" + path + "' has a vertex that is not finite";
        return result;
    }
    if (mesh.triangles.empty())
    {
        result.error = "'" + path + "' has no triangles";
        return result;
    }
    result.mesh = std::move(mesh);
    return result;
}

bool writeBinaryStl(const environment::TriangleMesh &mesh, const std::string &path, std::string &error)
{
    std::ofstream out(path, std::ios::binary);
    if (!out)
    {
        error = "cannot write '" + path + "': " + std::strerror(errno);
        return false;
    }
    char header[80] = "auvplan binary STL";
    out.write(header, sizeof header);
    const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
    out.write(reinterpret_cast<const char *>(&count), sizeof count);
    for (const auto &t : mesh.triangles)
    {
        const Vec3 &a = mesh.vertices[static_cast<std::size_t>(t[0])];
        const Vec3 &b = mesh.vertices[static_cast<std::size_t>(t[1])];
        const Vec3 &c = mesh.vertices[static_cast<std::size_t>(t[2])];
        const Vec3 n = (b - a).cross(c - a).normalized();
        float values[12];
        for (int k = 0; k < 3; ++k)
        {
            values[k] = static_cast<float>(n[k]);
            values[3 + k] = static_cast<float>(a[k]);
            values[6 + k] = static_cast<float>(b[k]);
            values[9 + k] = static_cast<float>(c[k]);
        }
        out.write(reinterpret_cast<const char *>(values), sizeof values);
        const std::uint16_t attributes = 0;
        out.write(reinterpret_cast<const char *>(&attributes), sizeof attributes);
    }
    if (!out)
    {
        error = "cannot write '" + path + "'";
        return false;
    }
    return true;
}

} // namespace auvplan::assets
