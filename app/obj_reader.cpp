#include "obj_reader.hpp"

#include "errors.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hmps {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what,
                       const std::string& allowed) {
    throw InputError(path + ":" + std::to_string(line) + ": " + what + "; allowed: " + allowed);
}

bool parse_number(const std::string& token, double& value) {
    char* end = nullptr;
    errno = 0;
    value = std::strtod(token.c_str(), &end);
    return !token.empty() && end == token.c_str() + token.size() && errno == 0 &&
           std::isfinite(value);
}

// The vertex index of one face corner ("i", "i/t", "i//n", "i/t/n"), 0-based; -1 when bad.
long long corner_vertex(const std::string& token, long long vertices) {
    const std::string index = token.substr(0, token.find('/'));
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(index.c_str(), &end, 10);
    if (index.empty() || end != index.c_str() + index.size() || errno != 0) return -1;
    if (value > 0 && value <= vertices) return value - 1;
    if (value < 0 && -value <= vertices) return vertices + value;
    return -1;
}

} // namespace

ObjMesh parse_obj(const std::string& text, const std::string& path) {
    ObjMesh mesh;
    std::istringstream lines(text);
    std::string line;
    std::size_t number = 0;
    while (std::getline(lines, line)) {
        ++number;
        line = line.substr(0, line.find('#'));
        std::istringstream tokens(line);
        std::string keyword;
        if (!(tokens >> keyword)) continue;
        std::vector<std::string> fields;
        for (std::string token; tokens >> token;)
            fields.push_back(token);
        if (keyword == "v") {
            // An optional fourth (weight) component is allowed by the format and ignored.
            double xyz[3];
            const bool ok = (fields.size() == 3 || fields.size() == 4) &&
                            parse_number(fields[0], xyz[0]) && parse_number(fields[1], xyz[1]) &&
                            parse_number(fields[2], xyz[2]);
            if (!ok)
                fail(path, number, "v: expected 3 finite coordinates, got \"" + line + "\"",
                     "v x y z");
            mesh.vertices.insert(mesh.vertices.end(), xyz, xyz + 3);
        } else if (keyword == "f") {
            if (fields.size() < 3)
                fail(path, number,
                     "f: a face needs at least 3 corners, got " + std::to_string(fields.size()),
                     "f i j k ... (i, i/t, i//n or i/t/n)");
            const long long vertices = static_cast<long long>(mesh.vertices.size() / 3);
            std::vector<int> corners;
            for (const std::string& field : fields) {
                const long long vertex = corner_vertex(field, vertices);
                if (vertex < 0)
                    fail(path, number,
                         "f: \"" + field + "\" is not the index of a vertex defined above (" +
                             std::to_string(vertices) + " so far)",
                         "1.." + std::to_string(vertices) + " or -1..-" + std::to_string(vertices) +
                             ", as i, i/t, i//n or i/t/n");
                corners.push_back(static_cast<int>(vertex));
            }
            for (std::size_t k = 1; k + 1 < corners.size(); ++k)
                mesh.triangles.insert(mesh.triangles.end(),
                                      {corners[0], corners[k], corners[k + 1]});
        } else if (keyword != "vt" && keyword != "vn" && keyword != "vp" && keyword != "o" &&
                   keyword != "g" && keyword != "s" && keyword != "usemtl" && keyword != "mtllib" &&
                   keyword != "l") {
            fail(path, number, "unknown statement \"" + keyword + "\"",
                 "v, f (used); vt, vn, vp, o, g, s, usemtl, mtllib, l (skipped)");
        }
    }
    if (mesh.triangles.empty())
        throw InputError(path + ": the mesh has no faces; allowed: an OBJ file with f lines");
    return mesh;
}

ObjMesh read_obj(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code error;
    if (!fs::exists(path, error)) throw InputError(path + ": cannot read mesh file: no such file");
    if (fs::is_directory(path, error))
        throw InputError(path + ": cannot read mesh file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    if (!in || in.bad())
        throw InputError(path + ": cannot read mesh file: " + std::strerror(errno));
    return parse_obj(content.str(), path);
}

} // namespace hmps
