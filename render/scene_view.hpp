// What every drawable needs to know about this frame's camera, in the form shaders take.
#pragma once

#include <glm/glm.hpp>

namespace hmps::render {

struct SceneView {
    glm::mat4 view{1.0f}, projection{1.0f};
    glm::vec3 up_in_view{0.0f, 1.0f, 0.0f}; // world +z seen from the camera
    bool orthographic = false;
    int height = 0; // pixels, for sizes given in pixels
};

} // namespace hmps::render
