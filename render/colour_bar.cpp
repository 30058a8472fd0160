#include "colour_bar.hpp"

#include "colour_map.hpp"
#include "quantity_text.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace hmps::render {

namespace {

ImU32 packed(Color c, float alpha = 1.0f) {
    return ImGui::GetColorU32(ImVec4(c.r, c.g, c.b, alpha));
}

} // namespace

float draw_colour_bar(const ColourBar& bar, int width, int height, float text_height,
                      bool light_background) {
    const FieldDescription field = describe(bar.field);
    const ScaledUnit unit = scaled_unit(std::max(std::fabs(bar.lo), std::fabs(bar.hi)));
    char title[96];
    std::snprintf(title, sizeof title, "%s [%s%s]", field.name, unit.prefix, field.unit);
    const bool constant = !(bar.hi > bar.lo);
    // Top to bottom; a constant field has one value, in the middle.
    const double range = (bar.hi - bar.lo) * unit.factor;
    const std::array<ShortText, 3> ticks{
        constant ? ShortText{} : format_in_range(bar.hi * unit.factor, range),
        constant ? format_number(bar.lo * unit.factor)
                 : format_in_range(0.5 * (bar.lo + bar.hi) * unit.factor, range),
        constant ? ShortText{} : format_in_range(bar.lo * unit.factor, range)};

    const float t = text_height;
    float label_width = 0;
    for (const ShortText& tick : ticks)
        label_width = std::max(label_width, ImGui::CalcTextSize(tick.c_str()).x);
    const float title_width = ImGui::CalcTextSize(title).x;
    const float bar_width = 0.9f * t, tick_length = 0.35f * t, gap = 0.3f * t;
    const float bar_height = std::min(0.45f * height, 14.0f * t);
    const float padding = 0.6f * t, margin = 0.8f * t;
    const float content_width = std::max(title_width, bar_width + tick_length + gap + label_width);
    const float panel_width = content_width + 2 * padding;
    // Title line, a line's room down to the bar (half of it for the top tick's text), the bar,
    // and half a line for the bottom tick's text.
    const float panel_height = 2 * padding + 2.5f * t + bar_height;
    const ImVec2 panel_lo(width - margin - panel_width, 0.5f * (height - panel_height));
    const ImVec2 panel_hi(panel_lo.x + panel_width, panel_lo.y + panel_height);

    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const Color panel = light_background ? Color{1.0f, 1.0f, 1.0f} : Color{0.08f, 0.08f, 0.1f};
    const Color ink = light_background ? Color{0.12f, 0.12f, 0.14f} : Color{0.92f, 0.92f, 0.94f};
    draw->AddRectFilled(panel_lo, panel_hi, packed(panel, 0.82f), 0.35f * t);
    draw->AddText(ImVec2(panel_hi.x - padding - title_width, panel_lo.y + padding), packed(ink),
                  title);

    const float bar_left = panel_lo.x + padding;
    const float bar_top = panel_lo.y + padding + 2 * t;
    const int segments = 64;
    for (int k = 0; k < segments; ++k) {
        // Segment k runs from value fraction 1 - k/segments (top) down.
        const float y0 = bar_top + bar_height * k / segments;
        const float y1 = bar_top + bar_height * (k + 1) / segments;
        const ImU32 upper = packed(colour_map(1.0 - double(k) / segments));
        const ImU32 lower = packed(colour_map(1.0 - double(k + 1) / segments));
        draw->AddRectFilledMultiColor(ImVec2(bar_left, y0), ImVec2(bar_left + bar_width, y1), upper,
                                      upper, lower, lower);
    }
    draw->AddRect(ImVec2(bar_left, bar_top), ImVec2(bar_left + bar_width, bar_top + bar_height),
                  packed(ink, 0.6f));
    for (int k = 0; k < 3; ++k) {
        if (!ticks[k].chars[0]) continue;
        const float y = bar_top + 0.5f * bar_height * k;
        const float x = bar_left + bar_width;
        draw->AddLine(ImVec2(x, y), ImVec2(x + tick_length, y), packed(ink), 1.0f);
        draw->AddText(ImVec2(x + tick_length + gap, y - 0.5f * t), packed(ink), ticks[k].c_str());
    }
    return panel_lo.x;
}

} // namespace hmps::render
