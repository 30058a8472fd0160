// Self-contact of a shell (cloth): masters closer than a contact distance that are not
// stencil neighbours repel through a penalty potential. Candidates come from a spatial hash
// rebuilt every step in preallocated buffers. A model without it never calls into this file.
#pragma once

namespace hmps {

struct Model;
struct State;

struct SelfContactSettings {
    bool enabled = false;
    double distance = 0.0;  // m: masters closer than this repel (0: automatic from h and spacing)
    double stiffness = 0.0; // N/m^3 per reference area (0: the obstacle contact stiffness)
};

} // namespace hmps
