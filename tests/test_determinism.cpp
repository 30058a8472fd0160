// Determinism, the Box2D way: a hash of the raw bits of the state after a fixed number of steps
// of shipped scenes, on 1, 2, 3, 4 and 7 threads, against committed constants. Each scene is
// built as `hmps run` builds it (load_scene, build_setup) and stepped as Run steps it (engine
// advance() in chunks up to the next check, the probes watched), so the bits hashed are the
// bits users get.
//
// The constants are the results. A change that alters them alters every run's output: update
// them only knowingly, after checking that the change is meant to change the physics' bits
// (a failure names each new value), and say so in the commit message. A refactor must leave
// them as they are.
#include "app/scene.hpp"
#include "app/scene_setup.hpp"
#include "engine/forces.hpp"
#include "engine/integrator.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

using namespace hmps;

namespace {

// 64-bit FNV-1a over bytes.
class Fnv1a {
  public:
    void add_bytes(const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) {
            hash_ ^= bytes[i];
            hash_ *= 0x100000001b3ULL;
        }
    }
    template <class T> void add(const std::vector<T>& values) {
        const std::uint64_t size = values.size(); // so that a moved boundary changes the hash
        add_bytes(&size, sizeof size);
        add_bytes(values.data(), values.size() * sizeof(T));
    }
    template <class T> void add_value(T value) { add_bytes(&value, sizeof value); }
    std::uint64_t value() const { return hash_; }

  private:
    std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// The stepping state's raw bits: what a later step, an output or a checkpoint depends on.
std::uint64_t state_hash(const State& state) {
    Fnv1a hash;
    hash.add_value(state.time);
    hash.add_value(state.step);
    hash.add(state.position);
    hash.add(state.velocity);
    hash.add(state.director);
    hash.add(state.angular_velocity);
    hash.add(state.theta);
    hash.add(state.theta_rate);
    hash.add_value(state.external_work);
    hash.add_value(state.dissipated);
    return hash.value();
}

struct DeterminismScene {
    const char* file; // under scenes/
    std::vector<std::string> overrides;
    long long steps;
    std::uint64_t expected;
};

// Builds the scene on the current thread count and steps it as Run does.
State run_scene(const DeterminismScene& spec) {
    const Scene scene =
        load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/" + spec.file, spec.overrides);
    Setup setup = build_setup(scene);
    std::vector<int> watched;
    for (const Probe& probe : setup.probes)
        watched.push_back(probe.master);
    const long long chunk = std::min(scene.check_interval, 64);
    std::vector<double> watched_positions(3 * watched.size() * static_cast<std::size_t>(chunk));
    State& state = setup.state;
    while (state.step < spec.steps) {
        const long long count = std::min(chunk, spec.steps - state.step);
        advance(setup.model, state, setup.dt, count, watched, watched_positions);
    }
    return std::move(setup.state);
}

const DeterminismScene scenes[] = {
    // Small rotations, a clamp, the bare kernel in one parallel region.
    {"cantilever.toml", {}, 200, 0x758733455a56a9ebULL},
    // Finite rotations, no supports, rotary inertia scaling, a random start.
    {"free_plate.toml", {}, 400, 0x205a0ae18def9b6cULL},
    // Finite rotations, gravity, mass and strain-rate damping, friction and self-contact: the
    // sheet falls on a rod (the sphere made a cylinder) and its two halves swing into each
    // other under it (at step ~600) before they reach the ground.
    {"cloth_drape.toml",
     {"shell.spacing=0.0625", "obstacle[0].type=cylinder", "obstacle[0].center=[0, 0, 0.6]",
      "obstacle[0].axis=[0, 1, 0]", "obstacle[0].radius=0.03", "obstacle[0].length=2"},
     700,
     0xc246bf700da10957ULL},
    // A cylindrical shell: gravity, two diaphragms (partial supports), damping from t = 0.
    {"curved_roof.toml", {"shell.spacing=2.5", "damping.start=0"}, 300, 0xe8d761f17e027599ULL},
    // A hemisphere with a clamped opening and a ramped point load on a box of masters.
    {"hemisphere_ring.toml", {"shell.spacing=0.2"}, 300, 0x6f8eff9687099a13ULL},
};

} // namespace

TEST_CASE("the state after N steps of shipped scenes has the committed bits on 1 to 7 threads",
          "[determinism]") {
    const int previous = omp_get_max_threads();
    for (const DeterminismScene& spec : scenes) {
        for (int threads : {1, 2, 3, 4, 7}) {
            omp_set_num_threads(threads);
            const std::uint64_t hash = state_hash(run_scene(spec));
            INFO(spec.file << " on " << threads << " threads: hash 0x" << std::hex << hash
                           << ", committed 0x" << spec.expected);
            CHECK(hash == spec.expected);
        }
    }
    omp_set_num_threads(previous);
}

TEST_CASE("the cloth determinism case meets the rod and itself", "[determinism]") {
    // The cloth's constant covers contact only if each kind acts within its steps: the
    // contact energy with and without self-contact, every 10 steps.
    const DeterminismScene& cloth = scenes[2];
    const Scene scene =
        load_scene(std::string(HMPS_SOURCE_DIR) + "/scenes/" + cloth.file, cloth.overrides);
    Setup setup = build_setup(scene);
    Model without_self = setup.model;
    without_self.contact.self.enabled = false;
    const auto contact_energy = [](const Model& model, State state) {
        compute_forces(model, state);
        double sum = 0.0;
        for (double e : state.contact_energy)
            sum += e;
        return sum;
    };
    double most_obstacle = 0.0, most_self = 0.0;
    while (setup.state.step < cloth.steps) {
        advance(setup.model, setup.state, setup.dt, 10);
        const double obstacles = contact_energy(without_self, setup.state);
        most_obstacle = std::max(most_obstacle, obstacles);
        most_self = std::max(most_self, contact_energy(setup.model, setup.state) - obstacles);
    }
    INFO("largest contact energy: obstacles " << most_obstacle << " J, self " << most_self << " J");
    CHECK(most_obstacle > 0.0);
    CHECK(most_self > 0.0);
}
