// An RGB image in memory and its PNG encoding (stb_image_write).
#pragma once

#include <cstdint>
#include <vector>

namespace hmps::render {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb; // width * height * 3, top row first
};

// PNG bytes; compression_level 0..9 (zlib). Lower levels are faster (see the benchmark), but
// stb's deflate treats every level below 5 as 5. Throws RenderError for a level outside 0..9 or
// an image whose pixel array does not match its size.
std::vector<std::uint8_t> encode_png(const Image& image, int compression_level);
// The same into bytes whose storage is reused from frame to frame (stb still allocates its own
// working buffers).
void encode_png(const Image& image, int compression_level, std::vector<std::uint8_t>& bytes);

// Decodes an 8-bit RGB or RGBA PNG produced by encode_png (for tests and golden images).
// Throws RenderError when the bytes are not such a PNG.
Image decode_png(const std::vector<std::uint8_t>& bytes);

} // namespace hmps::render
