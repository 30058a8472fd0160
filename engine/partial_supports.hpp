// Supports that fix some directions of a master's motion: symmetry planes (for quarter
// models) and rigid diaphragms (the ends of Scordelis-Lo and pinched cylinders). They act as
// projections of the velocities of the masters they hold, after every kick; a model without
// them never calls into this file.
#pragma once

#include <vector>

namespace hmps {

struct Model;
struct State;

enum class PartialKind {
    symmetry,  // plane with unit normal n: u.n = 0 and the director stays in the plane (w || n)
    diaphragm, // rigid in its plane (normal n): u perpendicular to n is 0, u.n and rotation free
};

struct PartialSupportSpec {
    PartialKind kind = PartialKind::symmetry;
    double normal[3] = {1, 0, 0};
    std::vector<int> masters;
};

// Velocity projectors of one master: allowed translation and director-rotation subspaces.
struct Projection {
    int master = -1;
    double translation[9]; // row-major P_r, v <- P_r v
    double rotation[9];    // finite model: w <- P_w w
    double theta[4]; // small model: theta_rate <- P_theta theta_rate (reference tangent frame)
};

// One projection per master held by any spec, the constraints of all specs on it combined.
// Throws std::invalid_argument for an empty selection or a zero normal.
std::vector<Projection> make_projections(const Model& model,
                                         const std::vector<PartialSupportSpec>& specs);

// Projects the velocities of the held masters onto their allowed subspaces.
void project_velocities(const Model& model, State& state);

} // namespace hmps
