#include "image.hpp"
#include "offscreen_context.hpp"

// stb's functions stay private to this file: Debian's libimgui pulls in libstb, which exports
// the same names.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <memory>
#include <mutex>
#include <string>

namespace hmps::render {

namespace {

std::mutex stb_settings;

void append(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* begin = static_cast<const std::uint8_t*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

} // namespace

void encode_png(const Image& image, int compression_level, std::vector<std::uint8_t>& bytes) {
    if (compression_level < 0 || compression_level > 9)
        throw RenderError("PNG compression level " + std::to_string(compression_level) +
                          " is outside 0..9");
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
        throw RenderError("image of " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + " pixels holds " +
                          std::to_string(image.rgb.size()) + " bytes, not 3 per pixel");
    // stb reads its settings from globals (this file's own copies, STB_IMAGE_WRITE_STATIC):
    // one encoding at a time.
    const std::lock_guard<std::mutex> lock(stb_settings);
    stbi_write_png_compression_level = compression_level;
    // Rows unfiltered: on rendered frames (flat colour, smooth gradients) stb's search for the
    // best filter per row took half the encoding time and gave files 7% larger (measured on
    // 1280x720 cantilever frames).
    stbi_write_force_png_filter = 0;
    bytes.clear();
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(),
                                image.width * 3))
        throw RenderError("PNG encoding failed");
}

std::vector<std::uint8_t> encode_png(const Image& image, int compression_level) {
    std::vector<std::uint8_t> bytes;
    encode_png(image, compression_level, bytes);
    return bytes;
}

Image decode_png(const std::vector<std::uint8_t>& bytes) {
    const int size = static_cast<int>(bytes.size());
    if (stbi_is_16_bit_from_memory(bytes.data(), size))
        throw RenderError("PNG has 16 bits per channel, not 8");
    int width = 0, height = 0, channels = 0;
    const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(bytes.data(), size, &width, &height, &channels, 3), stbi_image_free);
    if (!pixels) throw RenderError(std::string("not a PNG image: ") + stbi_failure_reason());
    if (channels != 3 && channels != 4)
        throw RenderError("PNG has " + std::to_string(channels) + " channels, not RGB or RGBA");
    Image image;
    image.width = width, image.height = height;
    image.rgb.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(width) * height * 3);
    return image;
}

} // namespace hmps::render
