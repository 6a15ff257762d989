#pragma once
// PNG files for rendered images (8-bit RGB, libpng).
#include <string>

#include "render/renderer.hpp"

namespace tangle::render {

// Writes `img` (rows top-to-bottom) as an 8-bit RGB PNG, compressed for speed (libpng's
// PNG_IMAGE_FLAG_FAST: no row filters, zlib level 3; lossless like any PNG). Throws
// InputError(path, "", reason) if the image is malformed or the file cannot be written.
// Thread-safe (no shared state): RenderSink calls it from its writer thread.
void writePng(const std::string& path, const Image& img);

// Throws InputError(path, "", "cannot write PNG: <why>") if a PNG could certainly not be written
// at `path` (its folder is missing or not writable, or `path` is a folder), without creating it:
// commands check this before the seconds a GL context and a render take.
void requirePngWritable(const std::string& path);

// Reads any PNG as 8-bit RGB (alpha composited onto black, palettes expanded). Throws
// InputError(path, "", reason) on failure.
Image readPng(const std::string& path);

}  // namespace tangle::render
