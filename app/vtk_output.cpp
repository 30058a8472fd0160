#include "vtk_output.hpp"

#include "output.hpp"

#include "engine/fields.hpp"

#include <algorithm>
#include <cstdio>
#include <span>

namespace hmps {
namespace {

// Enough digits for a displacement of 1e-5 m on a 10 m shell, and a third of %.17g's size.
constexpr const char* number_format = "%.10g";

void append_number(std::string& text, double value) {
    char buffer[32];
    const int length = std::snprintf(buffer, sizeof buffer, number_format, value);
    text.append(buffer, static_cast<std::size_t>(length));
}

// A DataArray of Float64 tuples, one line per tuple.
void append_array(std::string& text, const char* name, int components,
                  std::span<const double> values) {
    text += "        <DataArray type=\"Float64\"";
    if (name) text += std::string(" Name=\"") + name + "\"";
    text += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < values.size(); ++i) {
        text += i % static_cast<std::size_t>(components) == 0 ? "          " : " ";
        append_number(text, values[i]);
        if ((i + 1) % static_cast<std::size_t>(components) == 0) text += '\n';
    }
    text += "        </DataArray>\n";
}

void append_integers(std::string& text, const char* name, const std::vector<int>& values,
                     int per_line) {
    text +=
        std::string("        <DataArray type=\"Int32\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < values.size(); ++i) {
        text += i % static_cast<std::size_t>(per_line) == 0 ? "          " : " ";
        text += std::to_string(values[i]);
        if ((i + 1) % static_cast<std::size_t>(per_line) == 0 || i + 1 == values.size())
            text += '\n';
    }
    text += "        </DataArray>\n";
}

} // namespace

std::string vtk_polydata(const Model& model, const State& state) {
    const std::size_t masters = static_cast<std::size_t>(model.masters);
    const std::size_t triangles = model.surface_triangles.size() / 3;
    std::string text;
    text.reserve(masters * 200 + triangles * 40);
    text += "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <PolyData>\n"
            "    <FieldData>\n"
            "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
            "format=\"ascii\">";
    append_number(text, state.time);
    text += "</DataArray>\n"
            "    </FieldData>\n"
            "    <Piece NumberOfPoints=\"" +
            std::to_string(masters) + "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" " +
            "NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(triangles) + "\">\n";

    text += "      <PointData Vectors=\"displacement\">\n";
    append_array(text, "director", 3, state.director);
    std::vector<double> values(3 * masters);
    for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = state.position[i] - model.reference_position[i];
    append_array(text, "displacement", 3, values);
    const std::pair<const char*, Field> fields[] = {
        {"membrane_energy_density", Field::membrane_energy_density},
        {"bending_energy_density", Field::bending_energy_density},
        {"von_mises", Field::von_mises},
        {"director_angle", Field::director_angle}};
    for (const auto& [name, field] : fields) {
        master_field(model, state, field, values);
        append_array(text, name, 1, values);
    }
    text += "      </PointData>\n";

    text += "      <Points>\n";
    append_array(text, nullptr, 3, state.position);
    text += "      </Points>\n";

    text += "      <Polys>\n";
    append_integers(text, "connectivity", model.surface_triangles, 3 * 4);
    std::vector<int> offsets(triangles);
    for (std::size_t t = 0; t < triangles; ++t)
        offsets[t] = static_cast<int>(3 * (t + 1));
    append_integers(text, "offsets", offsets, 12);
    text += "      </Polys>\n"
            "    </Piece>\n"
            "  </PolyData>\n"
            "</VTKFile>\n";
    return text;
}

std::string vtk_unstructured_grid(const SolidModel& model, const SolidState& state) {
    const std::size_t masters = static_cast<std::size_t>(model.masters);
    const int nx = model.counts[0], ny = model.counts[1], nz = model.counts[2];
    const std::size_t cells = static_cast<std::size_t>(std::max(nx - 1, 0)) *
                              static_cast<std::size_t>(std::max(ny - 1, 0)) *
                              static_cast<std::size_t>(std::max(nz - 1, 0));
    std::string text;
    text.reserve(masters * 150 + cells * 60);
    text += "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <UnstructuredGrid>\n"
            "    <FieldData>\n"
            "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
            "format=\"ascii\">";
    append_number(text, state.time);
    text += "</DataArray>\n"
            "    </FieldData>\n"
            "    <Piece NumberOfPoints=\"" +
            std::to_string(masters) + "\" NumberOfCells=\"" + std::to_string(cells) + "\">\n";

    text += "      <PointData Vectors=\"displacement\">\n";
    std::vector<double> displacement(3 * masters);
    for (std::size_t i = 0; i < displacement.size(); ++i)
        displacement[i] = state.position[i] - model.reference_position[i];
    append_array(text, "displacement", 3, displacement);
    append_array(text, "velocity", 3, state.velocity);
    text += "      </PointData>\n";

    text += "      <Points>\n";
    append_array(text, nullptr, 3, state.position);
    text += "      </Points>\n";

    std::vector<int> connectivity;
    connectivity.reserve(8 * cells);
    for (int k = 0; k + 1 < nz; ++k)
        for (int j = 0; j + 1 < ny; ++j)
            for (int i = 0; i + 1 < nx; ++i)
                for (const int c : {model.index(i, j, k), model.index(i + 1, j, k),
                                    model.index(i + 1, j + 1, k), model.index(i, j + 1, k),
                                    model.index(i, j, k + 1), model.index(i + 1, j, k + 1),
                                    model.index(i + 1, j + 1, k + 1), model.index(i, j + 1, k + 1)})
                    connectivity.push_back(c);
    std::vector<int> offsets(cells);
    for (std::size_t c = 0; c < cells; ++c)
        offsets[c] = static_cast<int>(8 * (c + 1));
    constexpr int vtk_hexahedron = 12;
    text += "      <Cells>\n";
    append_integers(text, "connectivity", connectivity, 8);
    append_integers(text, "offsets", offsets, 12);
    text += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < cells; ++c) {
        text += c % 24 == 0 ? "          " : " ";
        text += std::to_string(vtk_hexahedron);
        if ((c + 1) % 24 == 0 || c + 1 == cells) text += '\n';
    }
    text += "        </DataArray>\n"
            "      </Cells>\n"
            "    </Piece>\n"
            "  </UnstructuredGrid>\n"
            "</VTKFile>\n";
    return text;
}

std::string vtk_collection(const std::vector<VtkFrame>& frames) {
    std::string text = "<?xml version=\"1.0\"?>\n"
                       "<VTKFile type=\"Collection\" version=\"0.1\" "
                       "byte_order=\"LittleEndian\">\n"
                       "  <Collection>\n";
    for (const VtkFrame& frame : frames) {
        char time[32];
        // Full precision: frames closer than 1e-10 s apart must still have increasing times.
        std::snprintf(time, sizeof time, "%.17g", frame.time);
        text += std::string("    <DataSet timestep=\"") + time +
                "\" group=\"\" part=\"0\" file=\"" + frame.file + "\"/>\n";
    }
    text += "  </Collection>\n"
            "</VTKFile>\n";
    return text;
}

namespace {

// The number of a frame file "<prefix>000042<extension>", or -1.
long long series_number(const std::string& file, const std::string& prefix,
                        const std::string& extension) {
    if (file.size() < prefix.size() + 6 + extension.size() || !file.starts_with(prefix) ||
        !file.ends_with(extension))
        return -1;
    const std::string digits =
        file.substr(prefix.size(), file.size() - prefix.size() - extension.size());
    if (digits.size() > 18 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return -1;
    return std::stoll(digits);
}

// The series' files in the directory, with their numbers.
std::vector<std::pair<long long, std::filesystem::path>>
series_files(const std::filesystem::path& directory, const std::string& prefix,
             const std::string& extension) {
    std::vector<std::pair<long long, std::filesystem::path>> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
        const long long number = series_number(entry.path().filename().string(), prefix, extension);
        if (number >= 0) files.emplace_back(number, entry.path());
    }
    return files;
}

long long highest_number(const std::filesystem::path& directory, const std::string& prefix,
                         const std::string& extension) {
    long long highest = -1;
    for (const auto& [number, path] : series_files(directory, prefix, extension))
        highest = std::max(highest, number);
    return highest;
}

} // namespace

VtkSeries::VtkSeries(std::filesystem::path directory, std::string name, std::string extension)
    : directory_(std::move(directory)), name_(std::move(name)), extension_(std::move(extension)),
      abort_cleanup_(std::make_unique<AbortSeriesCleanup>(
          directory_, name_ + "_", extension_,
          highest_number(directory_, name_ + "_", extension_))) {}

void VtkSeries::write(double time, const std::string& text) {
    char file[64];
    std::snprintf(file, sizeof file, "_%06zu%s", frames_.size(), extension_.c_str());
    std::vector<VtkFrame> frames = frames_;
    frames.push_back({time, name_ + file});
    write_files(directory_,
                {{frames.back().file, text}, {collection_file(), vtk_collection(frames)}});
    frames_ = std::move(frames);
    abort_cleanup_->written(static_cast<long long>(frames_.size()));
}

void VtkSeries::finish() {
    std::error_code error;
    for (const auto& [number, path] : series_files(directory_, name_ + "_", extension_))
        if (number >= static_cast<long long>(frames_.size())) std::filesystem::remove(path, error);
}

} // namespace hmps
