#include "usage.hpp"

#include "parameters.hpp"

namespace hmps {
namespace {

const char* const common_options =
    "  --set KEY=VALUE  override one scene key before validation, e.g.\n"
    "                   --set shell.spacing=0.5, --set model.rotations=finite,\n"
    "                   --set constraint[0].type=pin, --set probe[1].at=[5,5],\n"
    "                   --set render.field=von_mises, --set camera.azimuth=30.\n"
    "                   VALUE is a TOML value (a bare word counts as a string);\n"
    "                   index N == count appends an array entry. Repeatable.\n";

const char* const until_option =
    "  --until T        stop at simulated time T seconds (> 0) instead of\n"
    "                   scene.duration\n";

const char* const out_option =
    "  --out DIR        directory for timeseries.csv and summary.json, created if\n"
    "                   missing (default out/<scene name>)\n";

const char* const quiet_help_options = "  --quiet          no progress bar, no summary on stdout\n"
                                       "  --help           this text\n";

const char* const run_threads_option =
    "  --threads N      OpenMP threads (N >= 1; default: 1 below 10 000 masters, where a\n"
    "                   step is too small to split, else every core); results are\n"
    "                   bit-identical for any N\n";

const char* const drawing_threads_option =
    "  --threads N      OpenMP threads of the engine (N >= 1; default 1: drawing and\n"
    "                   encoding use the other cores); results are bit-identical for\n"
    "                   any N\n";

const char* const frame_options =
    "  --fps F          frames per second of movie time (render.fps, default 30)\n"
    "  --time-scale S   simulated seconds per movie second (render.time_scale,\n"
    "                   default 1): frames are taken every S/F simulated seconds\n"
    "  --size WxH       frame size in pixels, 16..8192 each (render.width and\n"
    "                   render.height, default 1280x720)\n"
    "  --vtk DIR        also write DIR/<scene name>_NNNNNN.vtp (.vtu for a [solid]\n"
    "                   block) per frame and the time index DIR/<scene name>.pvd\n"
    "                   (ParaView)\n";

const char* const frame_timing =
    "Frame k shows the first state at or after simulated time k * S / F, for\n"
    "k = 0, 1, ... up to the end time: the first frame is the initial state, and\n"
    "one second of movie shows S simulated seconds (1:1 by default;\n"
    "--time-scale 5 plays 10 s of simulation in 2 s). The engine takes as many\n"
    "steps as it needs between frames; the frames are encoded and written on a\n"
    "second thread while it steps on. Colours, camera and what is drawn come from\n"
    "the scene's [render] and [camera] tables (`hmps keys`).\n";

const char* const run_outputs =
    "  timeseries.csv   time, energies (kinetic_translational, kinetic_rotational,\n"
    "                   membrane, shear, bending, total), energy_rel_error (of the\n"
    "                   balance total - external_work + dissipated), linear and angular\n"
    "                   momentum, max_rotation, contact, external_work, dissipated, and\n"
    "                   <probe>_ux/_uy/_uz per probe, at t = 0 and every output.interval\n"
    "  changes.jsonl    the parameter changes of a steered run (Session::set), one\n"
    "                   JSON object per line with the step it was made at; empty\n"
    "                   for a run without changes\n"
    "  summary.json     status (\"ok\"/\"failed\"/\"interrupted\") and message, geometry,\n"
    "                   sizes, dt, rotary inertia scaling and why, cost, energy error, a\n"
    "                   static solve's convergence (\"static\"), and per probe its master,\n"
    "                   final displacement, first peak and half period\n"
    "A scene with scene.static = true is solved for static equilibrium: Newton's\n"
    "method on the exact forces by default (static.method = \"newton\"), or dynamic\n"
    "relaxation (static.method = \"relaxation\"), or the linear response\n"
    "(static.linear = true); exit 3 when it does not converge within\n"
    "static.max_iterations.\n";

const char* const checkpoint_options =
    "  --checkpoint-interval T  also save the whole run every T simulated seconds\n"
    "                   (> 0) and at the end, as DIR/checkpoints/NNNNNNNNN.ckpt and\n"
    "                   DIR/checkpoints/index.txt (docs/checkpoint.md)\n"
    "  --resume DIR     continue the checkpointed run in DIR from its last\n"
    "                   checkpoint, with its scene, overrides and interval (no SCENE,\n"
    "                   no --set): the same bits as the run uninterrupted, on any\n"
    "                   --threads; a changed scene file is refused. Outputs go to DIR\n"
    "                   unless --out; --until moves the end\n";

const char* const from_option =
    "  --from DIR       draw the checkpointed run in DIR (hmps run\n"
    "                   --checkpoint-interval) instead of simulating from t = 0: each\n"
    "                   time starts from the last checkpoint at or before it. The scene\n"
    "                   and overrides are the run's (SCENE may be left out); --set may\n"
    "                   change only render.* and camera.* keys\n";

const char* const exit_codes =
    "Exit codes: 0 ok, 2 bad input, 3 numerical failure (outputs up to it still\n"
    "written), 130 / 143 stopped by SIGINT (Ctrl-C) / SIGTERM at the end of the\n"
    "current step (outputs up to it written, status \"interrupted\"; a second signal\n"
    "aborts at once, removing the temporary files), 1 internal error. A progress bar\n"
    "is drawn on stderr when it is a terminal.\n";

std::string run_usage() {
    return std::string("Usage: hmps run SCENE [--set KEY=VALUE]... [--until T] [--out DIR] "
                       "[--threads N]\n"
                       "                  [--quiet] [--vtk DIR [--vtk-interval T]] "
                       "[--checkpoint-interval T]\n"
                       "       hmps run --resume DIR [--until T] [--out DIR] [--threads N] "
                       "[--quiet]\n"
                       "\n"
                       "Simulates the scene file SCENE and writes its results.\n"
                       "\n"
                       "Options:\n") +
           common_options + until_option + out_option +
           "  --vtk DIR        also write the shell as DIR/<scene name>_NNNNNN.vtp (VTK\n"
           "                   PolyData: masters, surface triangles, director, displacement,\n"
           "                   energy densities, von Mises stress, director angle) and the\n"
           "                   time index DIR/<scene name>.pvd (ParaView); a [solid] block\n"
           "                   as DIR/<scene name>_NNNNNN.vtu (VTK UnstructuredGrid:\n"
           "                   masters, lattice cells as hexahedra, displacement, velocity)\n"
           "  --vtk-interval T simulated seconds between VTK files (> 0; default the\n"
           "                   timeseries interval, output.interval)\n"
           "  --replay FILE    make the parameter changes of a changes.jsonl (written by an\n"
           "                   earlier, steered run) again at the same steps: the same run\n"
           "                   bit for bit\n" +
           checkpoint_options + run_threads_option + quiet_help_options +
           "\n"
           "Outputs in DIR (each written completely or not at all):\n" +
           run_outputs + "\n" + exit_codes;
}

std::string keys_usage() {
    return std::string(
               "Usage: hmps keys [PATTERN]\n"
               "\n"
               "Prints the scene keys as Markdown tables: type, unit, default, allowed values,\n"
               "when a change takes effect in a running session, and what the key does.\n"
               "Entries of arrays of tables are named by their array: load.acceleration is\n"
               "the acceleration of a [[load]] entry.\n"
               "\n"
               "  PATTERN          only the keys that contain it (damping), or that match it\n"
               "                   as a glob with * and ? (load.*, *.friction); exit 2 when\n"
               "                   none does\n"
               "  --help           this text\n"
               "\n"
               "Takes effect: display (the next frame), live (the next step, without a\n"
               "restart), rebuild-keep-state (a new model on the same lattice, the state\n"
               "carried over), restart (the run starts again at t = 0):\n"
               "\n") +
           keys_by_effect_markdown();
}

std::string render_usage() {
    return std::string("Usage: hmps render SCENE --frames DIR [--fps F] [--time-scale S] "
                       "[--until T]\n"
                       "                  [--size WxH] [--set KEY=VALUE]... [--out DIR] "
                       "[--vtk DIR]\n"
                       "                  [--threads N] [--quiet]\n"
                       "\n"
                       "Simulates the scene and writes one PNG per frame, DIR/frame_000000.png,\n"
                       "DIR/frame_000001.png, ... (each written to a temporary name and renamed;\n"
                       "frame files of an earlier, longer render into DIR are removed, also when\n"
                       "the render is interrupted), plus timeseries.csv and summary.json as\n"
                       "`hmps run` does. A second hmps writing the same DIR (or --out, --vtk) is\n"
                       "refused.\n"
                       "\n") +
           frame_timing +
           "\n"
           "Options:\n"
           "  --frames DIR     directory for the PNG frames, created if missing (required)\n" +
           frame_options + common_options + until_option + out_option + from_option +
           drawing_threads_option + quiet_help_options + "\n" + exit_codes;
}

std::string record_usage() {
    return std::string("Usage: hmps record SCENE -o FILE.mp4|FILE.gif [--fps F] [--time-scale S] "
                       "[--until T]\n"
                       "                  [--size WxH] [--set KEY=VALUE]... [--out DIR] "
                       "[--vtk DIR]\n"
                       "                  [--threads N] [--quiet]\n"
                       "\n"
                       "Simulates the scene and records a movie, piping raw frames to ffmpeg\n"
                       "(no frame is written to disk): .mp4 is H.264 (libx264, yuv420p BT.709,\n"
                       "crf 20, +faststart), needs an even width and height; .gif gets a palette\n"
                       "made from the whole movie, so ffmpeg holds every frame until the end\n"
                       "(W x H x 3 bytes a frame: 20 s at 1280x720 is 1.7 GB; keep GIFs small,\n"
                       "e.g. --size 480x270). The movie is written to FILE.<pid>.<n>.tmp and\n"
                       "renamed onto FILE when ffmpeg finished cleanly, so a failed recording\n"
                       "leaves an earlier movie untouched; after a numerical failure or an\n"
                       "interrupt the movie up to it is kept. Also writes timeseries.csv and\n"
                       "summary.json as `hmps run` does.\n"
                       "ffmpeg is looked up on PATH; the environment variable HMPS_FFMPEG names\n"
                       "another program.\n"
                       "\n") +
           frame_timing +
           "\n"
           "Options:\n"
           "  -o, --output FILE  the movie, .mp4 or .gif (required); its directory is\n"
           "                   created if missing\n" +
           frame_options + common_options + until_option + out_option + from_option +
           drawing_threads_option + quiet_help_options + "\n" + exit_codes;
}

std::string snapshot_usage() {
    return std::string(
               "Usage: hmps snapshot SCENE --time T -o FILE.png [--size WxH] "
               "[--set KEY=VALUE]...\n"
               "                  [--threads N] [--quiet]\n"
               "\n"
               "Simulates the scene to time T and writes one frame of that state as a\n"
               "PNG (written to a temporary name and renamed). The [render] and\n"
               "[camera] tables of the scene choose what is drawn and how. A static scene\n"
               "(scene.static = true) is solved instead: T = 0 draws its reference, any\n"
               "later T the solution.\n"
               "\n"
               "Options:\n"
               "  --time T         simulated time of the picture (>= 0, required): the\n"
               "                   first state at or after T\n"
               "  -o, --output FILE  the image, a .png (required)\n"
               "  --size WxH       image size in pixels, 16..8192 each (default 1280x720)\n") +
           common_options + from_option + drawing_threads_option + quiet_help_options + "\n" +
           "Exit codes: 0 ok, 2 bad input (also a time T past scene.duration), 3 numerical\n"
           "failure before T (no image), 130 / 143 stopped by SIGINT / SIGTERM before T (no\n"
           "image), 1 internal error.\n";
}

std::string serve_usage() {
    return std::string(
               "Usage: hmps serve SCENE [--port P] [--bind ADDR] [--size WxH] [--out DIR]\n"
               "                  [--set KEY=VALUE]... [--threads N] [--until T] [--time-scale S]\n"
               "                  [--fps-cap F] [--quality Q] [--test-hooks] [--quiet]\n"
               "\n"
               "Serves a live run to a web browser: open the printed URL (it carries a\n"
               "one-time token) and steer the run from the page. The frames are drawn here\n"
               "off-screen, as `hmps record` draws them, and sent as JPEG over one WebSocket;\n"
               "the controls panel (ImGui, in the picture) pauses, steps, resets, edits the\n"
               "material, thickness, damping and gravity, records movies and saves the\n"
               "outputs. Drag to orbit the camera (right or middle button: pan, wheel:\n"
               "dolly, double click: centre on a point), Shift + drag to grab the shell.\n"
               "The run starts paused. Listens on 127.0.0.1 only unless --bind says\n"
               "otherwise; for a remote machine use `ssh -L 8765:127.0.0.1:8765 HOST` and\n"
               "open the URL on your own machine (there is no TLS). SIGINT or SIGTERM stop\n"
               "the server and write timeseries.csv, summary.json and changes.jsonl to the\n"
               "output directory, as `hmps run` does; movies recorded from the page are\n"
               "recording-NNN.mp4 there.\n"
               "\n"
               "Options:\n"
               "  --port P         TCP port (default 8765; 0: any free port, printed)\n"
               "  --bind ADDR      address to listen on (default 127.0.0.1)\n"
               "  --size WxH       frame size in pixels, even, at most 1920x1080 (default the\n"
               "                   scene's render.width x render.height)\n"
               "  --time-scale S   simulated seconds per wall second while running\n"
               "  --fps-cap F      frames per second of frames that only show the run going\n"
               "                   on (1..120; default 30, 60 at 640x360 and smaller); frames\n"
               "                   that answer input are sent as soon as they are drawn\n"
               "  --quality Q      JPEG quality of moving frames, 50..95 (default 80); a still\n"
               "                   frame after 300 ms of quiet is quality 90, 4:4:4\n"
               "  --test-hooks     widget rectangles and the first probe's pixel in the\n"
               "                   status messages (for the browser test)\n") +
           common_options + until_option + out_option + drawing_threads_option +
           quiet_help_options + "\n" +
           "Exit codes: 0 stopped by SIGINT or SIGTERM with the outputs written, 2 bad input\n"
           "(before listening; also a port in use), 3 the run had a numerical failure, 1 no\n"
           "off-screen OpenGL context.\n";
}

} // namespace

std::string usage_text() {
    return "hmps - Reissner-Mindlin shells by the Hamiltonian MPS particle method\n"
           "\n"
           "Usage:\n"
           "  hmps run SCENE [options]       simulate a scene file: timeseries and summary\n"
           "  hmps render SCENE --frames DIR [options]\n"
           "                                 ... and write a PNG per frame\n"
           "  hmps record SCENE -o FILE.mp4 [options]\n"
           "                                 ... and record a movie (.mp4 or .gif, via ffmpeg)\n"
           "  hmps snapshot SCENE --time T -o FILE.png [options]\n"
           "                                 one picture of the state at time T\n"
           "  hmps serve SCENE [--port P]    steer a live run from a web browser\n"
           "  hmps keys [PATTERN]            print the scene keys as Markdown tables\n"
           "  hmps --help                    this text; `hmps COMMAND --help` for each command\n"
           "  hmps --version                 the version and the git commit it was built from\n"
           "\n"
           "run, render and record take --vtk DIR for VTK files (ParaView) of the shell\n"
           "or the solid block.\n"
           "\n"
           "Exit codes:\n"
           "  0  success\n"
           "  1  internal error (a bug, out of memory, or no off-screen OpenGL context)\n"
           "  2  bad input: scene file, --set override, command-line flag, output file or\n"
           "     directory (unwritable, full, a directory where a file goes, or being written\n"
           "     by another hmps), missing or failing ffmpeg\n"
           "  3  numerical failure detected during the run (outputs up to it are written)\n"
           "  130, 143  stopped by SIGINT (Ctrl-C) or SIGTERM: the run ends at the end of the\n"
           "     current step, its outputs written up to there (summary status \"interrupted\",\n"
           "     the movie closed, frame and VTK series complete); a second signal aborts at\n"
           "     once and removes the temporary files\n"
           "\n"
           "Scene files are TOML; scenes/README.md documents them.\n";
}

std::string command_usage_text(const std::string& command) {
    if (command == "keys") return keys_usage();
    if (command == "render") return render_usage();
    if (command == "record") return record_usage();
    if (command == "snapshot") return snapshot_usage();
    if (command == "serve") return serve_usage();
    return run_usage();
}

} // namespace hmps
