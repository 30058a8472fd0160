// The JSON texts `hmps serve` sends the page (the protocol is in app/serve_protocol.hpp and
// docs/serve.md): hello, status and outputs, built from plain values so that the frame loop
// only gathers them.
#pragma once

#include "render/drawn_view.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hmps::serve {

// One slider of the controls panel as the page sees it.
struct ParameterInfo {
    std::string key, label, unit;
    double min = 0.0, max = 0.0, value = 0.0;
    std::string effect;                // "display", "live", "rebuild-keep-state" or "restart"
    bool logarithmic = false;          // a slider over decades
    std::string value_format = "%.6g"; // printf of the value text a slider sets
};

struct HelloFacts {
    std::string role; // "controller" or "viewer"
    std::string scene;
    int masters = 0;
    double dt = 0.0, end_time = 0.0;
    int width = 0, height = 0;
    int max_in_flight = 2;
    std::vector<ParameterInfo> parameters;
};
std::string hello_message(const HelloFacts& facts);

struct Percentiles {
    double median = 0.0, p95 = 0.0;
    int count = 0;
};

struct StatusFacts {
    unsigned frame = 0;
    double time = 0.0;
    long long step = 0;
    bool running = false;
    double speed = 1.0, achieved_speed = 0.0, energy_error = 0.0;
    std::string failure;
    bool recording = false;
    long long recorded_frames = 0;
    double recorded_seconds = 0.0;
    bool grab = false;
    std::vector<int> grab_masters;
    std::string probe_name;
    double probe_uz = 0.0;
    double azimuth = 0.0, elevation = 0.0, distance = 0.0;
    std::map<std::string, double> parameters;
    double draw_ms = 0.0, encode_ms = 0.0, fps = 0.0;
    Percentiles input_latency_ms;
    // --test-hooks only: named widget rectangles and the first probe's pixel.
    std::optional<std::map<std::string, render::WindowRect>> widgets;
    std::optional<std::pair<double, double>> probe_pixel;
};
std::string status_message(const StatusFacts& facts);

struct OutputInfo {
    std::string name, kind;
    unsigned long long bytes = 0;
};
std::string outputs_message(const std::vector<OutputInfo>& files);
std::string recorded_message(const std::string& name);
std::string error_text(const std::string& message);

// Median and 95th percentile of the samples (by nearest rank); zero for none.
Percentiles percentiles(std::vector<double> samples);

} // namespace hmps::serve
