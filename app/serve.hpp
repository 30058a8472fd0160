// `hmps serve SCENE`: a live run steered from a web page. Three threads (docs/serve.md): the
// network thread of the WebServer (web_server.hpp), the simulation thread of the
// SimulationHost (simulation_host.hpp), and the frame thread, the one that calls serve(): it
// owns the off-screen GL context, applies the page's input (input_router.hpp, the ImGui
// controls of controls_panel.hpp), draws the newest snapshot when a client can take a frame,
// encodes it as JPEG and hands it to the network thread, and draws the movie frames of a
// recording started from the page.
#pragma once

#include "cli.hpp"
#include "commands.hpp"

#include <memory>
#include <string>

namespace hmps {

// Loads the scene (InputError before listening), prints the URL line, serves until SIGINT or
// SIGTERM, then writes the run's outputs. Returns 0, or 3 after a numerical failure.
int execute_serve(const CommandOptions& options, const Console& console);

namespace serve {

class LiveServer {
  public:
    // Loads the scene, prepares the output directory and starts listening (a browser that
    // connects now waits until serve() runs). Throws InputError.
    explicit LiveServer(const CommandOptions& options);
    ~LiveServer();
    LiveServer(const LiveServer&) = delete;
    LiveServer& operator=(const LiveServer&) = delete;

    int port() const;
    const std::string& token() const;
    // http://HOST:PORT/?token=TOKEN, the address to open.
    std::string url() const;
    const std::string& scene_name() const;
    std::string output_directory() const;

    // The frame loop, on the calling thread, until stop() or a signal; then the outputs are
    // written. Returns the exit code. Throws render::RenderError without a GL context.
    int serve();
    // From any thread: serve() returns after the frame it is drawing.
    void stop();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace serve
} // namespace hmps
