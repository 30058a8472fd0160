#include "serve_messages.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace hmps::serve {
namespace {

using nlohmann::json;

// JSON has no NaN or infinity: a non-finite figure goes out as null.
json number(double value) {
    return std::isfinite(value) ? json(value) : json(nullptr);
}

json rectangle(const render::WindowRect& rect) {
    return json::array({rect.x0, rect.y0, rect.x1, rect.y1});
}

} // namespace

std::string hello_message(const HelloFacts& facts) {
    json parameters = json::array();
    for (const ParameterInfo& parameter : facts.parameters)
        parameters.push_back({{"key", parameter.key},
                              {"label", parameter.label},
                              {"unit", parameter.unit},
                              {"min", number(parameter.min)},
                              {"max", number(parameter.max)},
                              {"value", number(parameter.value)},
                              {"effect", parameter.effect}});
    const json message = {{"type", "hello"},
                          {"protocol", 1},
                          {"role", facts.role},
                          {"scene", facts.scene},
                          {"masters", facts.masters},
                          {"dt", number(facts.dt)},
                          {"end_time", number(facts.end_time)},
                          {"width", facts.width},
                          {"height", facts.height},
                          {"max_in_flight", facts.max_in_flight},
                          {"limits", {{"message_bytes", 65536}, {"events", 256}}},
                          {"parameters", parameters}};
    return message.dump();
}

std::string status_message(const StatusFacts& facts) {
    json parameters = json::object();
    for (const auto& [key, value] : facts.parameters)
        parameters[key] = number(value);
    json message = {{"type", "status"},
                    {"frame", facts.frame},
                    {"time", number(facts.time)},
                    {"step", facts.step},
                    {"running", facts.running},
                    {"speed", number(facts.speed)},
                    {"achieved_speed", number(facts.achieved_speed)},
                    {"energy_error", number(facts.energy_error)},
                    {"failure", facts.failure},
                    {"recording",
                     {{"active", facts.recording},
                      {"frames", facts.recorded_frames},
                      {"seconds", number(facts.recorded_seconds)}}},
                    {"grab", {{"active", facts.grab}, {"masters", facts.grab_masters}}},
                    {"probe", {{"name", facts.probe_name}, {"uz", number(facts.probe_uz)}}},
                    {"camera",
                     {{"azimuth", number(facts.azimuth)},
                      {"elevation", number(facts.elevation)},
                      {"distance", number(facts.distance)}}},
                    {"parameters", parameters},
                    {"draw_ms", number(facts.draw_ms)},
                    {"encode_ms", number(facts.encode_ms)},
                    {"fps", number(facts.fps)},
                    {"input_latency_ms",
                     {{"median", number(facts.input_latency_ms.median)},
                      {"p95", number(facts.input_latency_ms.p95)},
                      {"count", facts.input_latency_ms.count}}}};
    if (facts.widgets) {
        json widgets = json::object();
        for (const auto& [name, rect] : *facts.widgets)
            widgets[name] = rectangle(rect);
        message["widgets"] = widgets;
    }
    if (facts.probe_pixel)
        message["probe_pixel"] =
            json::array({number(facts.probe_pixel->first), number(facts.probe_pixel->second)});
    return message.dump();
}

std::string outputs_message(const std::vector<OutputInfo>& files) {
    json list = json::array();
    for (const OutputInfo& file : files)
        list.push_back({{"name", file.name}, {"bytes", file.bytes}, {"kind", file.kind}});
    return json({{"type", "outputs"}, {"files", list}}).dump();
}

std::string recorded_message(const std::string& name) {
    return json({{"type", "recorded"}, {"name", name}}).dump();
}

std::string error_text(const std::string& message) {
    return json({{"type", "error"}, {"message", message}}).dump();
}

Percentiles percentiles(std::vector<double> samples) {
    Percentiles result;
    result.count = static_cast<int>(samples.size());
    if (samples.empty()) return result;
    std::sort(samples.begin(), samples.end());
    const auto rank = [&](double fraction) {
        const auto index = static_cast<std::size_t>(
            std::ceil(fraction * static_cast<double>(samples.size())) - 1.0);
        return samples[std::min(index, samples.size() - 1)];
    };
    result.median = rank(0.5);
    result.p95 = rank(0.95);
    return result;
}

} // namespace hmps::serve
