// Texture images: a PNG or JPEG file, or such a file's bytes in memory (a glTF data URI or a
// GLB buffer view), decoded into the RGBA8 texels a GL program hands to glTexImage2D.
//
// Contract: the format is found by signature, never by name (PNG: the 8-byte PNG signature;
// JPEG: FF D8 FF). Texels are 8-bit RGBA, level 0 only, bottom row first: the file's top row
// is the texture's last row, t = 1 (docs/scene-format.md, `texture`). Channels expand as GL's
// RGBA8 upload of the decoded image does: grey -> (L, L, L, 255), grey + alpha -> (L, L, L, A),
// RGB -> (R, G, B, 255), RGBA as it is, a palette through its colours and its tRNS alphas
// (a grey or RGB PNG's tRNS colour key becomes alpha 0, as PNG says). PNG (libpng, strict):
// bit depths 1, 2 and 4 expand exactly (v * 255 / (2^d - 1)); 16-bit channels are rounded
// to round(v * 255 / 65535), the value GL's own conversion of a normalised 16-bit channel
// gives; no gamma or colour-space conversion. JPEG (libjpeg-turbo): grey, YCbCr or RGB,
// baseline, progressive or arithmetic-coded, decoded with the accurate integer IDCT
// (JDCT_ISLOW, libjpeg's C code for every component), fancy upsampling and no block
// smoothing, whose bytes are the same on every CPU, for every file (docs/determinism.md
// says how that was checked).
//
// Refused with TextureFileError, whose message starts with the path or label: a missing,
// unreadable or directory path; data that is neither PNG nor JPEG (the message says what it
// looks like); truncated or corrupt data (a bad CRC in any chunk, missing or extra image
// data, a premature end of JPEG data or any other libjpeg warning: corrupt data is never
// filled with grey); a CMYK or YCCK JPEG; a JPEG with more than kMaxJpegScans scans (a
// progressive file can make every scan a pass over the whole image); a header larger than
// kMaxTextureSize in either dimension; and a texture whose full mip chain
// (textureBytesWithMipmaps) is more than `max_bytes`. Sizes are checked from the header,
// before the texels are allocated; libpng's own allocations are limited to the same
// budget and to kMaxTextureSize (png_set_chunk_malloc_max, png_set_user_limits), libjpeg's to
// the budget (max_memory_to_use), and a file larger than max_bytes is not read.
#ifndef FFRASTER_IO_TEXTURE_FILE_H
#define FFRASTER_IO_TEXTURE_FILE_H

#include <raster/texture_object.h>
#include <scene/mesh.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffraster {

inline constexpr int kMaxTextureSize = 16384;
// As libjpeg-turbo's TJFLAG_LIMITSCANS: real progressive files have about ten.
inline constexpr int kMaxJpegScans = 500;

struct TextureFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TextureImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, bottom row first
};

TextureImage decodeTextureFile(const std::string& path, std::uint64_t max_bytes);
// `label` names the image in messages ("model.glb: image 0").
TextureImage decodeTextureBytes(const std::uint8_t* data, std::size_t size, const std::string& label,
                                std::uint64_t max_bytes);
// A model's texture: its embedded bytes when it has them, otherwise its file.
TextureImage decodeFileTexture(const FileTexture& texture, std::uint64_t max_bytes);

// decodeFileTexture's image as a texture object with its mip chain: the scene/render.h
// TextureReader of the tool (max_bytes as there).
std::shared_ptr<const TextureObject> readTextureObject(const FileTexture& texture, std::uint64_t max_bytes);

// The bytes of a width x height RGBA8 texture with every mip level down to 1 x 1 (the
// levels of docs/scene-format.md: max(1, w / 2) x max(1, h / 2) each), about 4/3 of level 0.
std::uint64_t textureBytesWithMipmaps(int width, int height);

}  // namespace ffraster

#endif  // FFRASTER_IO_TEXTURE_FILE_H
