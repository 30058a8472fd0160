// Wavefront OBJ triangle meshes: `v x y z` vertices and `f` faces (`i`, `i/t`, `i//n`, `i/t/n`
// corners, negative indices counting back from the last vertex), polygons split into a fan of
// triangles. Texture coordinates, normals, groups and materials are skipped.
#pragma once

#include <string>
#include <vector>

namespace hmps {

struct ObjMesh {
    std::vector<double> vertices; // 3 per vertex
    std::vector<int> triangles;   // 3 vertex indices (0-based) per triangle
};

// Throws InputError: "PATH: cannot read ..." or "PATH:LINE: what is wrong; allowed: ...".
ObjMesh read_obj(const std::string& path);
// The same for the text of a file, named path in messages.
ObjMesh parse_obj(const std::string& text, const std::string& path);

} // namespace hmps
