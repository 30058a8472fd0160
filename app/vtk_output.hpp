// The shell for ParaView and other VTK readers: one VTK XML PolyData file (.vtp, ASCII) per
// frame, with a point per master at its current position, the surface triangles as polys and
// per-point director, displacement, membrane and bending energy density, von Mises stress and
// director angle; and a .pvd collection listing every file with its simulated time.
#pragma once

#include "engine/model.hpp"
#include "engine/state.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hmps {

// The .vtp text of one state (call after compute_forces(), as every stepped state is).
std::string vtk_polydata(const Model& model, const State& state);

struct VtkFrame {
    double time = 0.0; // s
    std::string file;  // relative to the .pvd
};
// The .pvd text listing the frames in order.
std::string vtk_collection(const std::vector<VtkFrame>& frames);

// DIR/<name>_000000.vtp, ... and DIR/<name>.pvd. The .pvd is rewritten with every frame, so
// it always lists exactly the files written so far (a failed run leaves a usable series).
class VtkSeries {
  public:
    // The directory must exist (prepare_output_directory()).
    VtkSeries(std::filesystem::path directory, std::string name);

    // Writes the frame's file and the updated index, each atomically; InputError on failure.
    void write(double time, const std::string& polydata);

    const std::filesystem::path& directory() const { return directory_; }
    std::size_t files() const { return frames_.size(); } // written so far
    std::string collection_file() const { return name_ + ".pvd"; }

  private:
    std::filesystem::path directory_;
    std::string name_;
    std::vector<VtkFrame> frames_;
};

} // namespace hmps
