// JPEG encoding of frames for the web page (libturbojpeg), and decoding for tests and
// benchmarks. 4:2:0 for the stream while something moves, 4:4:4 for a still frame: crisp
// ImGui text and no chroma bleeding on the colour bar (SERVE.md §3.1, §4.4).
#pragma once

#include "image.hpp"

#include <string>
#include <string_view>

namespace hmps::render {

enum class Chroma { subsampled_420, full_444 };

// quality 1..100. Throws RenderError for a quality outside it, an image whose pixel array does
// not match its size, or an encoder failure. Each thread keeps its own encoder and buffer.
std::string encode_jpeg(const Image& image, int quality, Chroma chroma);

// RGB, top row first. Throws RenderError when the bytes are not a JPEG it can decode.
Image decode_jpeg(std::string_view jpeg);

} // namespace hmps::render
