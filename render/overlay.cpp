#include "overlay.hpp"

#include "quantity_text.hpp"

#include <imgui.h>

#include <cfloat>
#include <cstdio>
#include <vector>

namespace hmps::render {

namespace {

void energy_row(const char* label, double joules) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextUnformatted(label);
    ImGui::TableSetColumnIndex(1);
    const ShortText value = format_quantity(joules, "J");
    // Right-aligned, so that the digits line up.
    ImGui::SetCursorPosX(ImGui::GetCursorPosX() + ImGui::GetColumnWidth() -
                         ImGui::CalcTextSize(value.c_str()).x);
    ImGui::TextUnformatted(value.c_str());
}

void plot(const char* id, const char* label, const std::vector<float>& values, const char* latest,
          float width, float height) {
    ImGui::TextUnformatted(label);
    if (values.empty()) {
        ImGui::TextDisabled("no samples yet");
        return;
    }
    ImGui::PlotLines(id, values.data(), static_cast<int>(values.size()), 0, latest, FLT_MAX,
                     FLT_MAX, ImVec2(width, height));
}

// The compact panel's lines: the scene, then time and step, then the energy error.
void draw_compact(const FrameInfo& info, double displacement_scale) {
    ImGui::TextUnformatted(info.scene.empty() ? "hmps" : info.scene.c_str());
    char line[96];
    std::snprintf(line, sizeof line, "t = %.3f s  step %lld", info.time, info.step);
    ImGui::TextUnformatted(line);
    if (displacement_scale != 1.0)
        std::snprintf(line, sizeof line, "error %.1e  drawn x %g", info.energy_error,
                      displacement_scale);
    else
        std::snprintf(line, sizeof line, "energy error %.1e", info.energy_error);
    ImGui::TextUnformatted(line);
}

} // namespace

OverlayLayout overlay_layout(int frame_height, float text_height) {
    return full_panel_lines * text_height <= 0.75f * static_cast<float>(frame_height)
               ? OverlayLayout::full
               : OverlayLayout::compact;
}

float draw_overlay(const FrameInfo& info, OverlayLayout layout, float text_height,
                   double displacement_scale) {
    const float t = text_height;
    ImGui::SetNextWindowPos(ImVec2(0.8f * t, 0.8f * t));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoInputs |
                                   ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav |
                                   ImGuiWindowFlags_NoFocusOnAppearing;
    if (!ImGui::Begin("hmps overlay", nullptr, flags)) {
        ImGui::End();
        return 0.0f;
    }
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowSize().x;
    if (layout == OverlayLayout::compact) {
        draw_compact(info, displacement_scale);
        ImGui::End();
        return right;
    }
    ImGui::TextUnformatted(info.scene.empty() ? "hmps" : info.scene.c_str());
    char line[96];
    std::snprintf(line, sizeof line, "t = %.4f s    step %lld    %.0f steps/s", info.time,
                  info.step, info.steps_per_second);
    ImGui::TextUnformatted(line);
    if (displacement_scale != 1.0) {
        std::snprintf(line, sizeof line, "displacements drawn x %g", displacement_scale);
        ImGui::TextUnformatted(line);
    }
    ImGui::Separator();

    if (ImGui::BeginTable("energies", 2, ImGuiTableFlags_SizingFixedFit)) {
        ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthFixed, 10.0f * t);
        ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthFixed, 6.0f * t);
        const Energies& e = info.energies;
        if (info.solid) {
            energy_row("Kinetic", e.kinetic());
            energy_row("Strain", e.strain());
        } else {
            energy_row("Kinetic, translation", e.kinetic_translational);
            energy_row("Kinetic, rotation", e.kinetic_rotational);
            energy_row("Membrane", e.membrane);
            energy_row("Shear", e.shear);
            energy_row("Bending", e.bending);
        }
        energy_row("Total", e.total());
        ImGui::EndTable();
    }
    std::snprintf(line, sizeof line, "Relative energy error  %.2e", info.energy_error);
    ImGui::TextUnformatted(line);
    ImGui::Separator();

    const float plot_width = 16.0f * t, plot_height = 3.0f * t;
    char label[96] = "First probe u_z";
    if (info.probe_history_time.size() >= 2)
        std::snprintf(label, sizeof label, "First probe u_z, t = %.3g .. %.3g s",
                      info.probe_history_time.front(), info.probe_history_time.back());
    const ShortText uz = info.probe_history_uz.empty()
                             ? ShortText{}
                             : format_quantity(info.probe_history_uz.back(), "m");
    plot("##probe", label, info.probe_history_uz, uz.c_str(), plot_width, plot_height);
    char error[32] = "";
    if (!info.energy_error_history.empty())
        std::snprintf(error, sizeof error, "%.2e", info.energy_error_history.back());
    plot("##energy error", "Relative energy error", info.energy_error_history, error, plot_width,
         plot_height);
    ImGui::End();
    return right;
}

} // namespace hmps::render
