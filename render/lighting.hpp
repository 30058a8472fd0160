// The lighting every shaded object shares, as GLSL source to prepend to a fragment shader:
// a sky/ground hemisphere for soft fill, a warm key light above the viewer's left shoulder and
// a cool fill from the right, fixed to the camera so that the shell is lit however the camera
// orbits. Shading is done in linear light, colours come and go as display values.
#pragma once

namespace hmps::render {

inline constexpr const char* lighting_glsl = R"(
uniform vec3 up_in_view;

// Gamma 2 rather than sRGB's 2.2: a square and a square root instead of two pow() per channel
// per fragment, which llvmpipe evaluates slowly; the difference does not show.
vec3 to_linear(vec3 c) { return c * c; }
vec3 to_display(vec3 c) { return sqrt(c); }

// n: unit normal facing the viewer, to_eye: unit vector to the eye, both in view space.
// highlight: strength of the key light's specular highlight, 0 for a matte surface.
vec3 shade_with(vec3 albedo, vec3 n, vec3 to_eye, float highlight) {
    const vec3 key_direction = normalize(vec3(-0.55, 0.35, 0.75));
    const vec3 fill_direction = normalize(vec3(0.75, -0.15, 0.45));
    vec3 base = to_linear(albedo);
    float sky = 0.5 + 0.5 * dot(n, up_in_view);
    vec3 ambient = mix(vec3(0.26, 0.25, 0.24), vec3(0.40, 0.43, 0.48), sky);
    float key = max(dot(n, key_direction), 0.0);
    float fill = max(dot(n, fill_direction), 0.0);
    // Blinn-Phong highlight with exponent 32, by repeated squaring.
    float h = max(dot(n, normalize(key_direction + to_eye)), 0.0);
    h *= h; h *= h; h *= h; h *= h; h *= h;
    vec3 light = ambient + key * vec3(0.95, 0.92, 0.86) + fill * vec3(0.22, 0.24, 0.28);
    return to_display(base * light + vec3(highlight * h));
}

vec3 shade(vec3 albedo, vec3 n, vec3 to_eye) { return shade_with(albedo, n, to_eye, 0.25); }
)";

} // namespace hmps::render
