#include "jpeg.hpp"

#include "offscreen_context.hpp"

#include <turbojpeg.h>

#include <string>

namespace hmps::render {

namespace {

// One TurboJPEG handle per thread and direction, and the encoder's output buffer, reused from
// frame to frame.
struct Compressor {
    tjhandle handle = tjInitCompress();
    // tjBufSize() bytes, the worst case, so TurboJPEG never reallocates it (TJFLAG_NOREALLOC).
    unsigned char* buffer = nullptr;
    unsigned long capacity = 0;
    ~Compressor() {
        if (buffer) tjFree(buffer);
        if (handle) tjDestroy(handle);
    }
};

struct Decompressor {
    tjhandle handle = tjInitDecompress();
    ~Decompressor() {
        if (handle) tjDestroy(handle);
    }
};

std::string turbojpeg_error(tjhandle handle) {
    return handle ? tjGetErrorStr2(handle) : tjGetErrorStr2(nullptr);
}

} // namespace

std::string encode_jpeg(const Image& image, int quality, Chroma chroma) {
    if (quality < 1 || quality > 100)
        throw RenderError("JPEG quality " + std::to_string(quality) + " is outside 1..100");
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height)
        throw RenderError("cannot encode a " + std::to_string(image.width) + "x" +
                          std::to_string(image.height) + " image of " +
                          std::to_string(image.rgb.size()) + " bytes as JPEG");
    thread_local Compressor compressor;
    if (!compressor.handle)
        throw RenderError("TurboJPEG did not initialise: " + turbojpeg_error(nullptr));
    const int subsampling = chroma == Chroma::full_444 ? TJSAMP_444 : TJSAMP_420;
    const unsigned long worst_case = tjBufSize(image.width, image.height, subsampling);
    if (worst_case > compressor.capacity) {
        if (compressor.buffer) tjFree(compressor.buffer);
        compressor.buffer = tjAlloc(static_cast<int>(worst_case));
        compressor.capacity = compressor.buffer ? worst_case : 0;
        if (!compressor.buffer) throw RenderError("no memory for a JPEG buffer");
    }
    unsigned long bytes = compressor.capacity;
    // Top row first, as TurboJPEG expects by default (no TJFLAG_BOTTOMUP).
    if (tjCompress2(compressor.handle, image.rgb.data(), image.width, 3 * image.width, image.height,
                    TJPF_RGB, &compressor.buffer, &bytes, subsampling, quality,
                    TJFLAG_NOREALLOC) != 0)
        throw RenderError("JPEG encoding failed: " + turbojpeg_error(compressor.handle));
    return std::string(reinterpret_cast<const char*>(compressor.buffer), bytes);
}

Image decode_jpeg(std::string_view jpeg) {
    thread_local Decompressor decompressor;
    if (!decompressor.handle)
        throw RenderError("TurboJPEG did not initialise: " + turbojpeg_error(nullptr));
    const auto* bytes = reinterpret_cast<const unsigned char*>(jpeg.data());
    const unsigned long size = jpeg.size();
    int width = 0, height = 0, subsampling = 0, colourspace = 0;
    if (tjDecompressHeader3(decompressor.handle, bytes, size, &width, &height, &subsampling,
                            &colourspace) != 0)
        throw RenderError("not a JPEG: " + turbojpeg_error(decompressor.handle));
    Image image;
    image.width = width, image.height = height;
    image.rgb.resize(3 * static_cast<std::size_t>(width) * height);
    if (tjDecompress2(decompressor.handle, bytes, size, image.rgb.data(), width, 3 * width, height,
                      TJPF_RGB, 0) != 0)
        throw RenderError("JPEG decoding failed: " + turbojpeg_error(decompressor.handle));
    return image;
}

} // namespace hmps::render
