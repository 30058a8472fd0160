#include "controls_panel.hpp"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string_view>

namespace hmps::serve {

namespace {

using render::WindowRect;

// A double in the window's ImGui storage (which holds ints, floats and pointers), as two ints
// under the IDs of "<name> low" and "<name> high": a value being dragged or typed is held there
// between frames, since PanelState keeps showing the applied value until the edit is done.
struct StoredDouble {
    ImGuiID low, high;
    explicit StoredDouble(const char* name) {
        char label[64];
        std::snprintf(label, sizeof label, "%s low", name);
        low = ImGui::GetID(label);
        std::snprintf(label, sizeof label, "%s high", name);
        high = ImGui::GetID(label);
    }
    void store(ImGuiStorage& storage, double value) const {
        const auto bits = std::bit_cast<std::uint64_t>(value);
        storage.SetInt(low, static_cast<int>(static_cast<std::uint32_t>(bits)));
        storage.SetInt(high, static_cast<int>(static_cast<std::uint32_t>(bits >> 32)));
    }
    double load(const ImGuiStorage& storage) const {
        const auto lo = static_cast<std::uint32_t>(storage.GetInt(low));
        const auto hi = static_cast<std::uint32_t>(storage.GetInt(high));
        return std::bit_cast<double>(static_cast<std::uint64_t>(hi) << 32 | lo);
    }
};

std::string formatted(const char* format, double value) {
    char text[128];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

class Panel {
  public:
    Panel(const PanelState& state, std::vector<PanelAction>& actions,
          std::map<std::string, WindowRect>* widgets)
        : state_(state), actions_(actions), widgets_(widgets) {}

    void draw();

  private:
    void run_section();
    void reset_row();
    void parameters_section();
    void parameter(int index, const PanelParameter& parameter);
    void render_section();
    void view_section();

    // Publishes the last item's rectangle (clipped to the window) under name when it is visible;
    // frame_width > 0: only the item's first frame_width pixels (a slider's frame, not its label).
    void publish(std::string_view name, float frame_width = 0) const;
    bool button(const char* label, const char* name);
    // A slider holding its value while dragged or typed (Ctrl+click); true once the edit is done
    // (released or entered), with the value in `value`.
    bool number(const char* id, const char* label, const char* name, double min, double max,
                bool logarithmic, double& value);
    void act(PanelAction::Kind kind, std::string key = {}, std::string value = {},
             long long count = 1) {
        actions_.push_back({kind, std::move(key), std::move(value), count});
    }

    const PanelState& state_;
    std::vector<PanelAction>& actions_;
    std::map<std::string, WindowRect>* widgets_;
};

void Panel::publish(std::string_view name, float frame_width) const {
    if (!widgets_ || !ImGui::IsItemVisible()) return;
    const ImRect clip = ImGui::GetCurrentWindow()->InnerClipRect;
    const ImVec2 lo = ImGui::GetItemRectMin();
    ImVec2 hi = ImGui::GetItemRectMax();
    if (frame_width > 0) hi.x = std::min(hi.x, lo.x + frame_width);
    const WindowRect rect{std::max(lo.x, clip.Min.x), std::max(lo.y, clip.Min.y),
                          std::min(hi.x, clip.Max.x), std::min(hi.y, clip.Max.y)};
    if (rect.x1 > rect.x0 && rect.y1 > rect.y0) (*widgets_)[std::string(name)] = rect;
}

bool Panel::button(const char* label, const char* name) {
    const bool pressed = ImGui::Button(label);
    publish(name);
    return pressed;
}

bool Panel::number(const char* id, const char* label, const char* name, double min, double max,
                   bool logarithmic, double& value) {
    ImGui::PushID(id);
    ImGuiStorage& storage = *ImGui::GetStateStorage();
    const ImGuiID editing = ImGui::GetID("editing");
    const StoredDouble held("held");
    double shown = storage.GetBool(editing) ? held.load(storage) : value;
    const float frame_width = ImGui::CalcItemWidth();
    char slider_label[96];
    std::snprintf(slider_label, sizeof slider_label, "%s##slider", label);
    ImGui::SliderScalar(slider_label, ImGuiDataType_Double, &shown, &min, &max, "%.3g",
                        logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
    publish(name, frame_width);
    const bool done = ImGui::IsItemDeactivatedAfterEdit();
    const bool active = ImGui::IsItemActive();
    storage.SetBool(editing, active);
    if (active) held.store(storage, shown);
    ImGui::PopID();
    if (done) value = shown;
    return done;
}

void Panel::draw() {
    ImGuiStorage& storage = *ImGui::GetStateStorage();
    if (state_.ask_reset) storage.SetBool(ImGui::GetID("confirm reset"), true);
    run_section();
    ImGui::Spacing();
    const bool parameters = ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen);
    publish("section_parameters");
    if (parameters) parameters_section();
    const bool display = ImGui::CollapsingHeader("Display");
    publish("section_display");
    if (display) render_section();
    const bool view = ImGui::CollapsingHeader("View and grab");
    publish("section_view");
    if (view) view_section();
}

void Panel::run_section() {
    const bool can_step = !state_.running && !state_.failure;
    ImGui::BeginDisabled(state_.failure);
    if (state_.running) {
        if (button("Pause", "pause")) act(PanelAction::Kind::pause);
    } else if (button("Resume", "resume")) {
        act(PanelAction::Kind::resume);
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!can_step);
    constexpr struct {
        const char* label;
        const char* name;
        long long count;
    } steps[] = {{"Step 1", "step1", 1}, {"10", "step10", 10}, {"100", "step100", 100}};
    for (const auto& step : steps) {
        if (button(step.label, step.name)) act(PanelAction::Kind::step, {}, {}, step.count);
        ImGui::SameLine();
    }
    ImGui::EndDisabled();
    ImGui::NewLine();
    reset_row();

    if (state_.failure)
        ImGui::TextColored(ImVec4(0.85f, 0.1f, 0.1f, 1.0f), "Numerical failure: reset or edit");
    if (state_.end_time > 0)
        ImGui::Text("t = %.4g s of %.4g s", state_.time, state_.end_time);
    else
        ImGui::Text("t = %.4g s", state_.time);
    double speed = state_.time_scale;
    if (number("speed", "speed", "render.time_scale", 0.01, 100.0, true, speed))
        act(PanelAction::Kind::set, "render.time_scale", formatted("%.6g", speed));
    ImGui::Text("achieved %.3g x real time", state_.achieved_speed);

    if (state_.recording) {
        if (button("Stop recording", "stop")) act(PanelAction::Kind::record_stop);
        ImGui::SameLine();
        ImGui::Text("%lld frames, %.2f s", state_.recorded_frames, state_.recorded_seconds);
    } else if (button("Record", "record")) {
        act(PanelAction::Kind::record_start);
    }
    if (button("Save outputs", "save_outputs")) act(PanelAction::Kind::save_outputs);
    ImGui::SameLine();
    if (button("Save VTK", "save_vtk")) act(PanelAction::Kind::save_vtk);
}

// Reset asks first: the run starts again at t = 0.
void Panel::reset_row() {
    ImGuiStorage& storage = *ImGui::GetStateStorage();
    const ImGuiID confirm = ImGui::GetID("confirm reset");
    if (!storage.GetBool(confirm)) {
        if (button("Reset", "reset")) storage.SetBool(confirm, true);
        return;
    }
    ImGui::TextUnformatted("Reset to t = 0?");
    ImGui::SameLine();
    if (button("Yes", "reset_confirm")) {
        act(PanelAction::Kind::reset);
        storage.SetBool(confirm, false);
    }
    ImGui::SameLine();
    if (button("No", "reset_cancel")) storage.SetBool(confirm, false);
}

void Panel::parameters_section() {
    for (std::size_t i = 0; i < state_.parameters.size(); ++i)
        parameter(static_cast<int>(i), state_.parameters[i]);
}

// A live parameter is set when its edit is done; a restart parameter's edit is held until the
// user confirms "Apply and reset" (one at a time: a newer edit replaces it).
void Panel::parameter(int index, const PanelParameter& p) {
    ImGuiStorage& storage = *ImGui::GetStateStorage();
    const ImGuiID pending = ImGui::GetID("pending restart");
    const StoredDouble pending_value("pending value");
    const bool is_pending = storage.GetInt(pending) == index + 1;
    double value = is_pending ? pending_value.load(storage) : p.value;
    char label[96];
    if (p.unit.empty() || p.unit == "-")
        std::snprintf(label, sizeof label, "%s", p.label.c_str());
    else
        std::snprintf(label, sizeof label, "%s [%s]", p.label.c_str(), p.unit.c_str());
    if (number(p.key.c_str(), label, p.key.c_str(), p.min, p.max, p.logarithmic && p.min > 0,
               value)) {
        if (!p.restart) {
            act(PanelAction::Kind::set, p.key, formatted(p.value_format.c_str(), value));
        } else {
            storage.SetInt(pending, index + 1);
            pending_value.store(storage, value);
        }
    }
    if (storage.GetInt(pending) != index + 1) return;
    if (button("Apply and reset", "apply_reset")) {
        act(PanelAction::Kind::set, p.key,
            formatted(p.value_format.c_str(), pending_value.load(storage)));
        storage.SetInt(pending, 0);
    }
    ImGui::SameLine();
    if (button("Cancel", "cancel_reset")) storage.SetInt(pending, 0);
}

void Panel::render_section() {
    const float frame_width = ImGui::CalcItemWidth();
    if (ImGui::BeginCombo("field", state_.field.c_str())) {
        for (const std::string& field : state_.fields) {
            if (ImGui::Selectable(field.c_str(), field == state_.field) && field != state_.field)
                act(PanelAction::Kind::set, "render.field", field);
            if (widgets_) publish("render.field:" + field);
        }
        ImGui::EndCombo();
    }
    publish("render.field", frame_width);

    bool automatic = state_.automatic_range;
    if (ImGui::Checkbox("automatic range", &automatic)) {
        char range[96];
        std::snprintf(range, sizeof range, "[%.6g, %.6g]", state_.range_min, state_.range_max);
        act(PanelAction::Kind::set, "render.range", automatic ? "auto" : range);
    }
    publish("render.range");
    if (!automatic) {
        double lo = state_.range_min, hi = state_.range_max;
        const double span = std::max(std::fabs(lo), std::fabs(hi));
        const double extent = span > 0 ? 10 * span : 1.0;
        const bool lo_done = number("range min", "min", "render.range.min", -extent, hi, false, lo);
        const bool hi_done = number("range max", "max", "render.range.max", lo, extent, false, hi);
        if ((lo_done || hi_done) && hi > lo) {
            char range[96];
            std::snprintf(range, sizeof range, "[%.6g, %.6g]", lo, hi);
            act(PanelAction::Kind::set, "render.range", range);
        }
    }
    double scale = state_.displacement_scale;
    if (number("displacement scale", "drawn x", "render.displacement_scale", 0.1, 1.0e4, true,
               scale))
        act(PanelAction::Kind::set, "render.displacement_scale", formatted("%.6g", scale));
    bool directors = state_.directors;
    if (ImGui::Checkbox("directors", &directors))
        act(PanelAction::Kind::set, "render.directors", directors ? "true" : "false");
    publish("render.directors");
}

void Panel::view_section() {
    if (button("Reset view", "reset_view")) act(PanelAction::Kind::reset_view);
    double stiffness = state_.grab_stiffness;
    if (number("grab stiffness", "grab stiffness", "grab_stiffness", 0.01, 100.0, true, stiffness))
        act(PanelAction::Kind::grab_stiffness, {}, formatted("%.6g", stiffness));
    ImGui::TextDisabled("Shift+drag on the shell grabs it");
}

} // namespace

float draw_controls(const PanelState& state, std::vector<PanelAction>& actions,
                    std::map<std::string, WindowRect>* widgets) {
    const ImGuiIO& io = ImGui::GetIO();
    const float t = ImGui::GetFontSize();
    const float margin = 0.8f * t;
    // A fixed column on the right, so that the camera's band holds still; 18 text heights
    // (a quarter of a 16:9 frame), less in a narrow frame.
    const float width = std::min(18.0f * t, 0.4f * io.DisplaySize.x);
    const float left = io.DisplaySize.x - margin - width;
    ImGui::SetNextWindowPos(ImVec2(left, margin));
    ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y - 2 * margin));
    const ImGuiWindowFlags flags =
        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings;
    if (ImGui::Begin("Controls", nullptr, flags)) {
        // Sliders and combos take 55 % of the width, their labels the rest.
        ImGui::PushItemWidth(0.55f * ImGui::GetContentRegionAvail().x);
        Panel(state, actions, widgets).draw();
        ImGui::PopItemWidth();
    }
    ImGui::End();
    return left;
}

} // namespace hmps::serve
