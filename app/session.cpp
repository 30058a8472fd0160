#include "session.hpp"

#include "errors.hpp"
#include "interrupt.hpp"
#include "output.hpp"
#include "scene_setup.hpp"
#include "vtk_output.hpp"

#include "engine/diagnostics.hpp"
#include "engine/solid_diagnostics.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace hmps {
namespace {

bool changes_only_the_picture(const std::string& key) {
    return key.starts_with("render.") || key.starts_with("camera.");
}

std::string key_of(const std::string& override_text) {
    const std::string key = override_text.substr(0, override_text.find('='));
    const std::size_t first = key.find_first_not_of(" \t");
    return first == std::string::npos ? ""
                                      : key.substr(first, key.find_last_not_of(" \t") + 1 - first);
}

std::size_t column_index(const Timeseries& timeseries, const std::string& name) {
    const auto found = std::find(timeseries.columns.begin(), timeseries.columns.end(), name);
    return static_cast<std::size_t>(found - timeseries.columns.begin());
}

// One timeseries column as floats for the overlay's plots.
std::vector<float> column_values(const Timeseries& timeseries, const std::string& name) {
    const std::size_t column = column_index(timeseries, name);
    std::vector<float> values;
    if (column == timeseries.columns.size()) return values;
    values.reserve(timeseries.rows());
    for (std::size_t row = 0; row < timeseries.rows(); ++row)
        values.push_back(static_cast<float>(timeseries.row(row)[column]));
    return values;
}

} // namespace

Session::Session(std::string scene_file, std::vector<std::string> overrides,
                 std::optional<double> until)
    : scene_file_(std::move(scene_file)), overrides_(std::move(overrides)), until_(until),
      scene_(load_scene(scene_file_, overrides_)) {
    build_run();
}

Session::~Session() = default;

void Session::build_run() {
    RunSettings settings;
    settings.output_interval =
        scene_.output_interval > 0.0 ? scene_.output_interval : end_time() / 500.0;
    settings.check_interval = scene_.check_interval;
    settings.energy_growth = scene_.energy_growth;
    settings.safety = scene_.safety;
    if (scene_.solid) {
        SolidSetup setup = build_solid_setup(scene_);
        settings.dt = setup.dt;
        lattice_ = {};
        dt_stable_ = setup.dt_stable;
        run_.reset();
        solid_run_ = std::make_unique<SolidRun>(std::move(setup.model), std::move(setup.state),
                                                std::move(setup.probes), settings);
    } else {
        Setup setup = build_setup(scene_);
        settings.dt = setup.dt;
        lattice_ = setup.lattice;
        dt_stable_ = setup.dt_stable;
        solid_run_.reset();
        run_ = std::make_unique<Run>(std::move(setup.model), std::move(setup.state),
                                     std::move(setup.probes), settings);
    }
    failure_.clear();
    stepping_seconds_ = 0.0;
    running_ = false;
}

const Run& Session::run() const {
    if (!run_) throw std::logic_error("Session::run(): " + scene_.file + " is a [solid] scene");
    return *run_;
}

const SolidRun& Session::solid_run() const {
    if (!solid_run_)
        throw std::logic_error("Session::solid_run(): " + scene_.file + " is a [shell] scene");
    return *solid_run_;
}

double Session::time() const {
    return solid_run_ ? solid_run_->state().time : run_->state().time;
}

long long Session::steps() const {
    return solid_run_ ? solid_run_->state().step : run_->state().step;
}

const RunSettings& Session::settings() const {
    return solid_run_ ? solid_run_->settings() : run_->settings();
}

const Timeseries& Session::timeseries() const {
    return solid_run_ ? solid_run_->timeseries() : run_->timeseries();
}

const std::vector<Probe>& Session::probes() const {
    return solid_run_ ? solid_run_->probes() : run_->probes();
}

// advance_run takes the Run or the SolidRun.
template <class Advance> void Session::advance(Advance advance_run) {
    if (!failure_.empty()) throw NumericalFailure(failure_);
    const auto start = std::chrono::steady_clock::now();
    try {
        if (solid_run_)
            advance_run(*solid_run_);
        else
            advance_run(*run_);
    } catch (const NumericalFailure& failure) {
        failure_ = failure.what();
    }
    stepping_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!failure_.empty()) throw NumericalFailure(failure_);
}

void Session::tick(double wall_seconds) {
    if (!running_ || wall_seconds <= 0.0) return;
    advance_to(time() + wall_seconds * scene_.render.time_scale);
}

void Session::step(long long count) {
    advance([count](auto& run) { run.advance_steps(count); });
}

void Session::advance_to(double time) {
    advance([time](auto& run) { run.advance_to(time); });
}

void Session::check() {
    advance([](auto& run) { run.check(); });
}

void Session::reset() {
    build_run();
}

void Session::set_parameter(const std::string& key, const std::string& value) {
    const std::string assignment = key + "=" + value;
    // A key set again replaces its earlier override, so the list stays one entry per key.
    std::vector<std::string> overrides;
    for (const std::string& existing : overrides_)
        if (key_of(existing) != key_of(assignment)) overrides.push_back(existing);
    overrides.push_back(assignment);
    Scene scene = load_scene(scene_file_, overrides);
    overrides_ = std::move(overrides);
    const std::string changed = key_of(assignment);
    // The view a front end chose with set_camera() survives every other change.
    if (!changed.starts_with("camera.")) scene.render.camera = scene_.render.camera;
    if (changes_only_the_picture(changed)) {
        scene_.render = scene.render;
        return;
    }
    scene_ = std::move(scene);
    reset();
}

render::FrameInfo Session::frame_info() const {
    const Timeseries& timeseries = this->timeseries();
    render::FrameInfo info;
    info.scene = scene_.name;
    info.time = time();
    info.step = steps();
    if (solid_run_) {
        const SolidEnergies e = solid_energies(solid_run_->model(), solid_run_->state());
        info.solid = true;
        info.energies.kinetic_translational = e.kinetic;
        info.energies.membrane = e.strain; // shown as the strain energy (FrameInfo::solid)
        info.energy_error = solid_run_->energy_error(e);
    } else {
        info.energies = energies(run_->model(), state());
        info.energy_error = run_->energy_error(info.energies);
    }
    info.steps_per_second =
        stepping_seconds_ > 0.0 ? static_cast<double>(steps()) / stepping_seconds_ : 0.0;
    for (const Probe& probe : probes())
        info.probe_masters.push_back(probe.master);
    // The sampled timeseries, not the per-step history: a few hundred points plot as well.
    info.probe_history_time = column_values(timeseries, "time");
    if (!probes().empty())
        info.probe_history_uz = column_values(timeseries, probes().front().name + "_uz");
    info.energy_error_history = column_values(timeseries, "energy_rel_error");
    return info;
}

render::Image Session::frame() {
    const RenderSettings& settings = scene_.render;
    if (!renderer_) {
        context_ = render::make_osmesa_context();
        renderer_ = std::make_unique<render::Renderer>(*context_, settings.width, settings.height);
        if (settings.draw.samples > renderer_->max_samples())
            throw InputError(scene_.file +
                             ": render.samples: " + std::to_string(settings.draw.samples) +
                             " is more than this OpenGL supports; allowed: 1.." +
                             std::to_string(renderer_->max_samples()));
    } else if (renderer_->width() != settings.width || renderer_->height() != settings.height) {
        renderer_->resize(settings.width, settings.height);
    }
    const render::FrameInfo info = frame_info();
    if (solid_run_)
        return renderer_->draw(solid_run_->model(), solid_run_->state(), settings.draw,
                               settings.camera, &info);
    return renderer_->draw(run_->model(), state(), settings.draw, settings.camera, &info);
}

RunSummary Session::summary() const {
    RunFacts facts;
    facts.lattice = lattice_;
    facts.dt_stable = dt_stable_;
    facts.end_time = end_time();
    facts.wall_s = stepping_seconds_;
    facts.threads = omp_get_max_threads();
    facts.failure = failure_;
    facts.interrupted = interrupt_requested();
    return solid_run_ ? summarize_run(scene_, *solid_run_, facts)
                      : summarize_run(scene_, *run_, facts);
}

void Session::write_run_outputs(const std::filesystem::path& directory) const {
    hmps::write_run_outputs(directory, timeseries(), summary());
}

std::string Session::vtk_text() const {
    return solid_run_ ? vtk_unstructured_grid(solid_run_->model(), solid_run_->state())
                      : vtk_polydata(run_->model(), run_->state());
}

const char* Session::vtk_extension() const {
    return solid_run_ ? vtk_unstructured_extension : vtk_polydata_extension;
}

} // namespace hmps
