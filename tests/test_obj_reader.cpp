// The OBJ reader: vertices, faces in every corner form, fan triangulation, negative indices,
// and errors that name the file and line.
#include "app_test_support.hpp"

#include "app/errors.hpp"
#include "app/obj_reader.hpp"

#include <catch2/catch.hpp>

using namespace hmps;
using namespace hmps::test;
using Catch::Matchers::Contains;

TEST_CASE("an OBJ file reads into vertices and fan triangles", "[scene][obj]") {
    const ObjMesh mesh = parse_obj("# square and a triangle\nmtllib a.mtl\no thing\n"
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\nv 2 0.5 0.25\n"
                                   "vt 0 0\nvn 0 0 1\ns off\n"
                                   "f 1/1/1 2/1/1 3/1/1 4/1/1\nf 2//1 5//1 -3\n",
                                   "m.obj");
    REQUIRE(mesh.vertices.size() == 15);
    CHECK(mesh.vertices[14] == 0.25);
    CHECK(mesh.triangles == std::vector<int>{0, 1, 2, 0, 2, 3, 1, 4, 2});
}

TEST_CASE("OBJ errors name the file and line", "[scene][obj][errors]") {
    const auto message = [](const std::string& text) {
        try {
            parse_obj(text, "m.obj");
        } catch (const InputError& error) {
            return std::string(error.what());
        }
        FAIL("no InputError");
        return std::string();
    };
    CHECK_THAT(message("v 0 0\n"), Contains("m.obj:1: v: expected 3") && Contains("allowed"));
    CHECK_THAT(message("v 0 0 x\n"), Contains("m.obj:1:"));
    CHECK_THAT(message("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 0\n"),
               Contains("m.obj:5: f: \"0\"") && Contains("1..3"));
    CHECK_THAT(message("v 0 0 0\nv 1 0 0\nf 1 2\n"), Contains("m.obj:3:") && Contains("3 corners"));
    CHECK_THAT(message("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"), Contains("m.obj:4:"));
    CHECK_THAT(message("v 0 0 0\ncurv 1 2\n"), Contains("m.obj:2: unknown statement \"curv\""));
    CHECK_THAT(message("v 0 0 0\n"), Contains("m.obj: the mesh has no faces"));
    ScratchDirectory directory;
    CHECK_THROWS_WITH(read_obj(directory.file("none.obj")),
                      Contains(directory.file("none.obj")) && Contains("no such file"));
}
