#include "self_contact.hpp"

#include "model.hpp"
#include "state.hpp"
#include "vec3.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace hmps {

namespace {

// Grid cell of a coordinate; clamped so that a runaway (or non-finite) position still maps to
// a valid cell instead of overflowing the integer.
int cell_index(double coordinate, double inverse_cell) {
    double c = std::floor(coordinate * inverse_cell);
    if (!(c > -1.0e9)) c = -1.0e9;
    if (!(c < 1.0e9)) c = 1.0e9;
    return static_cast<int>(c);
}

int bucket_of(const int cell[3], int buckets) {
    const unsigned h = static_cast<unsigned>(cell[0]) * 73856093u ^
                       static_cast<unsigned>(cell[1]) * 19349663u ^
                       static_cast<unsigned>(cell[2]) * 83492791u;
    return static_cast<int>(h & static_cast<unsigned>(buckets - 1));
}

// Lists of masters that never interact: stencil partners and reference neighbours.
void build_exclusions(const Model& model, SelfContactModel& out) {
    const int n = model.masters;
    std::vector<std::vector<int>> excluded(n);
    for (int s = 0; s < model.slaves; ++s)
        for (int a = model.stencil_offset[s]; a < model.stencil_offset[s + 1]; ++a)
            for (int b = model.stencil_offset[s]; b < model.stencil_offset[s + 1]; ++b)
                if (a != b) excluded[model.stencil_master[a]].push_back(model.stencil_master[b]);

    const double reach = 1.5 * out.distance, inverse_cell = 1.0 / reach;
    const double* X = model.reference_position.data();
    std::map<std::array<int, 3>, std::vector<int>> grid;
    for (int i = 0; i < n; ++i)
        grid[{cell_index(X[3 * i], inverse_cell), cell_index(X[3 * i + 1], inverse_cell),
              cell_index(X[3 * i + 2], inverse_cell)}]
            .push_back(i);
    for (const auto& [cell, members] : grid)
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const auto other = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
                    if (other == grid.end()) continue;
                    for (int i : members)
                        for (int j : other->second) {
                            const double d[3] = {X[3 * i] - X[3 * j], X[3 * i + 1] - X[3 * j + 1],
                                                 X[3 * i + 2] - X[3 * j + 2]};
                            if (i != j && vec3::dot(d, d) < reach * reach) excluded[i].push_back(j);
                        }
                }

    out.exclusion_offset.assign(1, 0);
    for (std::vector<int>& list : excluded) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
        out.exclusion_master.insert(out.exclusion_master.end(), list.begin(), list.end());
        out.exclusion_offset.push_back(static_cast<int>(out.exclusion_master.size()));
    }
}

} // namespace

SelfContactModel make_self_contact_model(const Model& model, const SelfContactSettings& settings,
                                         double default_stiffness) {
    SelfContactModel out;
    if (!settings.enabled) return out;
    out.enabled = true;
    out.distance =
        settings.distance > 0.0 ? settings.distance : std::max(model.thickness, model.spacing);
    out.stiffness = settings.stiffness > 0.0 ? settings.stiffness : default_stiffness;
    out.area.resize(model.masters);
    for (int i = 0; i < model.masters; ++i)
        out.area[i] = model.mass[i] / (model.material.density * model.thickness);
    build_exclusions(model, out);
    // At least two buckets per master keeps the chains short; a power of two masks cheaply.
    out.buckets = 1;
    while (out.buckets < 2 * model.masters)
        out.buckets *= 2;
    return out;
}

void allocate_self_contact_buffers(const Model& model, State& state) {
    state.hash_cell.assign(3 * model.masters, 0);
    state.hash_bucket.assign(model.masters, 0);
    state.hash_start.assign(model.contact.self.buckets + 1, 0);
    state.hash_master.assign(model.masters, 0);
    state.contact_list_offset.assign(model.masters + 1, 0);
    state.contact_anchor.assign(3 * model.masters, 0.0);
    state.contact_list_reach = 0.0;
}

namespace {

// The skin of the candidate lists, as a fraction of the contact distance: a larger skin
// rebuilds less often but keeps more pairs that do not touch.
constexpr double skin_fraction = 1.0;

// Whether some master has moved more than half the skin since the lists were built.
bool moved_half_skin(const Model& model, const State& state) {
    const double half_skin = 0.5 * skin_fraction * model.contact.self.distance;
    const double* x = state.position.data();
    const double* anchor = state.contact_anchor.data();
    bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved)
    for (int i = 0; i < model.masters; ++i) {
        const double d[3] = {x[3 * i] - anchor[3 * i], x[3 * i + 1] - anchor[3 * i + 1],
                             x[3 * i + 2] - anchor[3 * i + 2]};
        moved = moved || !(vec3::dot(d, d) <= half_skin * half_skin);
    }
    return moved;
}

// Partners of master i within reach at the current positions (hashed in cells of twice the
// reach), not excluded, into out (or only counted when out is null); returns their number.
int find_partners(const Model& model, const State& state, int i, double reach, int* out) {
    const SelfContactModel& sc = model.contact.self;
    const double inverse_cell = 0.5 / reach;
    const double* x = &state.position[3 * i];
    const int* home = &state.hash_cell[3 * i];
    const int* excluded_begin = sc.exclusion_master.data() + sc.exclusion_offset[i];
    const int* excluded_end = sc.exclusion_master.data() + sc.exclusion_offset[i + 1];
    // The ball of radius reach about the master lies in the 2 x 2 x 2 cells on the side of
    // its cell's centre where it sits.
    int low[3];
    for (int k = 0; k < 3; ++k)
        low[k] = home[k] - (x[k] * inverse_cell - home[k] < 0.5 ? 1 : 0);
    int found = 0;
    for (int dz = 0; dz <= 1; ++dz)
        for (int dy = 0; dy <= 1; ++dy)
            for (int dx = 0; dx <= 1; ++dx) {
                const int cell[3] = {low[0] + dx, low[1] + dy, low[2] + dz};
                const int b = bucket_of(cell, sc.buckets);
                for (int q = state.hash_start[b]; q < state.hash_start[b + 1]; ++q) {
                    const int j = state.hash_master[q];
                    const int* other = &state.hash_cell[3 * j];
                    if (j == i || other[0] != cell[0] || other[1] != cell[1] || other[2] != cell[2])
                        continue;
                    const double* y = &state.position[3 * j];
                    const double diff[3] = {x[0] - y[0], x[1] - y[1], x[2] - y[2]};
                    if (!(vec3::dot(diff, diff) < reach * reach) ||
                        std::binary_search(excluded_begin, excluded_end, j))
                        continue;
                    if (out) out[found] = j;
                    ++found;
                }
            }
    if (out) std::sort(out, out + found);
    return found;
}

// Rebuilds the candidate lists at the current positions: partners within the contact
// distance plus the skin. A pair farther apart than that cannot come within the distance
// before one of its masters has moved half the skin.
void build_contact_lists(const Model& model, State& state, double reach) {
    const SelfContactModel& sc = model.contact.self;
    const int n = model.masters, buckets = sc.buckets;
    const double inverse_cell = 0.5 / reach;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
        int* cell = &state.hash_cell[3 * i];
        for (int k = 0; k < 3; ++k)
            cell[k] = cell_index(state.position[3 * i + k], inverse_cell);
        state.hash_bucket[i] = bucket_of(cell, buckets);
    }
    // Counting sort by bucket in master order: the same hash for any thread count.
    std::vector<int>& start = state.hash_start;
    std::fill(start.begin(), start.end(), 0);
    for (int i = 0; i < n; ++i)
        ++start[state.hash_bucket[i] + 1];
    for (int b = 0; b < buckets; ++b)
        start[b + 1] += start[b];
    for (int i = 0; i < n; ++i)
        state.hash_master[start[state.hash_bucket[i]]++] = i;
    for (int b = buckets; b > 0; --b) // the fill moved each start to its bucket's end
        start[b] = start[b - 1];
    start[0] = 0;

    std::vector<int>& offset = state.contact_list_offset;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
        offset[i + 1] = find_partners(model, state, i, reach, nullptr);
    offset[0] = 0;
    for (int i = 0; i < n; ++i)
        offset[i + 1] += offset[i];
    state.contact_list.resize(offset[n]); // grows only when more pairs are near than before
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
        find_partners(model, state, i, reach, state.contact_list.data() + offset[i]);
    std::copy(state.position.begin(), state.position.end(), state.contact_anchor.begin());
    state.contact_list_reach = reach;
    ++state.contact_list_builds;
}

} // namespace

void add_self_contact_forces(const Model& model, State& state) {
    const SelfContactModel& sc = model.contact.self;
    const double reach = (1.0 + skin_fraction) * sc.distance;
    if (state.contact_list_reach != reach || moved_half_skin(model, state))
        build_contact_lists(model, state, reach);
    const double d = sc.distance;
    // Each pair is evaluated from both sides, each master summing its partners in index
    // order, so no two threads write the same master.
#pragma omp parallel for schedule(static)
    for (int i = 0; i < model.masters; ++i) {
        const double* x = &state.position[3 * i];
        double f[3] = {0, 0, 0}, energy = 0.0;
        bool touching = false;
        for (int q = state.contact_list_offset[i]; q < state.contact_list_offset[i + 1]; ++q) {
            const int j = state.contact_list[q];
            const double* y = &state.position[3 * j];
            const double diff[3] = {x[0] - y[0], x[1] - y[1], x[2] - y[2]};
            const double r2 = vec3::dot(diff, diff);
            if (!(r2 < d * d)) continue;
            touching = true;
            const double r = std::sqrt(r2), gap = d - r;
            const double k = sc.stiffness * std::min(sc.area[i], sc.area[j]);
            energy += 0.25 * k * gap * gap; // half of the pair's 1/2 k gap^2
            if (r > 0.0)
                for (int a = 0; a < 3; ++a)
                    f[a] += k * gap * diff[a] / r;
        }
        if (!touching) continue; // untouched, as without self-contact (see contact.cpp)
        for (int a = 0; a < 3; ++a)
            state.force[3 * i + a] += f[a];
        state.contact_energy[i] += energy;
    }
}

double self_contact_frequency_squared(const Model& model) {
    return 4.0 * model.contact.self.stiffness / (model.material.density * model.thickness);
}

} // namespace hmps
