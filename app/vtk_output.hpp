// The shell for ParaView and other VTK readers: one VTK XML PolyData file (.vtp, ASCII) per
// frame, with a point per master at its current position, the surface triangles as polys and
// per-point director, displacement, membrane and bending energy density, von Mises stress and
// director angle; and a .pvd collection listing every file with its simulated time. A solid
// block is one VTK XML UnstructuredGrid file (.vtu, ASCII) per frame instead: a point per
// master, the lattice cells as hexahedra, per-point displacement and velocity.
#pragma once

#include "engine/model.hpp"
#include "engine/solid_step.hpp"
#include "engine/state.hpp"

#include "interrupt.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace hmps {

// The .vtp text of one state (call after compute_forces(), as every stepped state is).
std::string vtk_polydata(const Model& model, const State& state);

// The .vtu text of a solid's state: points at the current positions, cells VTK_HEXAHEDRON
// (12) with VTK's corner order (the bottom face counter-clockwise seen from +z, then the top
// face above it), point data displacement and velocity.
std::string vtk_unstructured_grid(const SolidModel& model, const SolidState& state);
inline constexpr const char* vtk_polydata_extension = ".vtp";
inline constexpr const char* vtk_unstructured_extension = ".vtu";

struct VtkFrame {
    double time = 0.0; // s
    std::string file;  // relative to the .pvd
};
// The .pvd text listing the frames in order.
std::string vtk_collection(const std::vector<VtkFrame>& frames);

// DIR/<name>_000000.vtp (or .vtu), ... and DIR/<name>.pvd. The .pvd is rewritten with every
// frame, so it always lists exactly the files written so far (a failed run leaves a usable
// series).
class VtkSeries {
  public:
    // The directory must exist (prepare_output_directory()). extension: of the frame files,
    // matching the text write() gets.
    VtkSeries(std::filesystem::path directory, std::string name,
              std::string extension = vtk_polydata_extension);

    // Writes the frame's file and the updated index, each atomically; InputError on failure.
    void write(double time, const std::string& text);
    // After the last frame (of a finished, failed or interrupted run): removes frame files of
    // this name numbered past the last one written, left by an earlier, longer run into the
    // same directory, so the directory holds exactly the files the .pvd lists.
    void finish();

    const std::filesystem::path& directory() const { return directory_; }
    std::size_t files() const { return frames_.size(); } // written so far
    std::string collection_file() const { return name_ + ".pvd"; }

  private:
    std::filesystem::path directory_;
    std::string name_, extension_;
    std::vector<VtkFrame> frames_;
    // An abort by a second signal removes an earlier series' files past the last one listed.
    std::unique_ptr<AbortSeriesCleanup> abort_cleanup_;
};

} // namespace hmps
