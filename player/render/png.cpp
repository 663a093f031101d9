// Based on: the PNG specification (ISO/IEC 15948, W3C PNG 2nd ed.): signature,
// chunk = length(4, big-endian) + type(4) + data + CRC-32 over type+data;
// IHDR (width, height, bit depth 8, colour type 2/6, compression 0, filter 0,
// interlace 0); IDAT = zlib stream (RFC 1950, Adler-32 trailer) of scanlines,
// each prefixed with its filter type byte (Paeth predictor, spec 9.4); IEND.
#include "player/render/png.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <zlib.h>

#include "codec/atomic_file.h"

namespace fba::player {
namespace {

constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr int kMaxSide = 1 << 24;

void put_u32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24));
  out->push_back(static_cast<std::uint8_t>(v >> 16));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}

// Appends a chunk: length, type, data, CRC-32(type + data).
void put_chunk(std::vector<std::uint8_t>* out, const char type[4], const std::uint8_t* data,
               std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  if (size) out->insert(out->end(), data, data + size);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, out->data() + type_at, static_cast<uInt>(4));
  // crc32 takes uInt lengths: feed large data in pieces.
  std::size_t done = 0;
  while (done < size) {
    const std::size_t n = std::min<std::size_t>(size - done, 1u << 30);
    crc = crc32(crc, data + done, static_cast<uInt>(n));
    done += n;
  }
  put_u32(out, static_cast<std::uint32_t>(crc));
}

// Paeth predictor (PNG spec 9.4): the neighbour closest to a + b - c.
inline int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

struct PngEncoder::State {
  z_stream zs{};
  bool initialised = false;
  int level = -1, strategy = -1;
  std::vector<std::uint8_t> raw;     // filtered scanlines
  std::vector<std::uint8_t> packed;  // RGB rows when dropping alpha
  std::vector<std::uint8_t> file;    // write() output

  ~State() {
    if (initialised) deflateEnd(&zs);
  }
};

PngEncoder::PngEncoder() : state_(new State) {}
PngEncoder::~PngEncoder() { delete state_; }
PngEncoder::PngEncoder(PngEncoder&& o) noexcept : state_(o.state_) { o.state_ = nullptr; }
PngEncoder& PngEncoder::operator=(PngEncoder&& o) noexcept {
  if (this != &o) {
    delete state_;
    state_ = o.state_;
    o.state_ = nullptr;
  }
  return *this;
}

Status PngEncoder::encode(const fba::Image& image, const PngOptions& options,
                          std::vector<std::uint8_t>* out) {
  out->clear();
  if (!state_) state_ = new State;
  State& st = *state_;
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxSide || image.height > kMaxSide)
    return Status::error(Errc::kInvalidArgument,
                         "png: image size " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " is not 1..16777216 per side");
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  if (image.rgba.size() != w * h * 4)
    return Status::error(Errc::kInvalidArgument, "png: pixel buffer holds " +
                                                     std::to_string(image.rgba.size()) +
                                                     " bytes, expected width*height*4");
  if (options.compression_level < 0 || options.compression_level > 9)
    return Status::error(Errc::kInvalidArgument, "png: compression level must be 0..9");
  const std::size_t channels = options.color == PngColor::kRgba ? 4 : 3;
  const std::size_t row_bytes = w * channels;
  if ((row_bytes + 1) * h > std::numeric_limits<uInt>::max() / 2)
    return Status::error(Errc::kInvalidArgument, "png: image too large");

  // Source rows in the output layout (RGBA as is; RGB packed once).
  const std::uint8_t* pixels = image.rgba.data();
  if (channels == 3) {
    st.packed.resize(w * h * 3);
    for (std::size_t i = 0; i < w * h; ++i) {
      st.packed[i * 3 + 0] = image.rgba[i * 4 + 0];
      st.packed[i * 3 + 1] = image.rgba[i * 4 + 1];
      st.packed[i * 3 + 2] = image.rgba[i * 4 + 2];
    }
    pixels = st.packed.data();
  }

  // Paeth-filtered scanlines (type byte 4 + row). Rendered frames are smooth
  // in both directions, which Paeth predicts best among the fixed filters.
  st.raw.resize((row_bytes + 1) * h);
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* cur = pixels + y * row_bytes;
    const std::uint8_t* up = y ? cur - row_bytes : nullptr;
    std::uint8_t* dst = st.raw.data() + y * (row_bytes + 1);
    dst[0] = 4;
    ++dst;
    if (!up) {  // no row above: Paeth reduces to the left neighbour
      for (std::size_t i = 0; i < row_bytes; ++i)
        dst[i] = static_cast<std::uint8_t>(cur[i] - (i >= channels ? cur[i - channels] : 0));
      continue;
    }
    for (std::size_t i = 0; i < channels; ++i) dst[i] = static_cast<std::uint8_t>(cur[i] - up[i]);
    for (std::size_t i = channels; i < row_bytes; ++i)
      dst[i] = static_cast<std::uint8_t>(cur[i] - paeth(cur[i - channels], up[i], up[i - channels]));
  }

  // The deflate state is reused; re-created only when the parameters change.
  const int level = options.fast ? 1 : options.compression_level;
  const int strategy = options.fast ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (st.initialised && (st.level != level || st.strategy != strategy)) {
    deflateEnd(&st.zs);
    st.initialised = false;
  }
  if (!st.initialised) {
    st.zs = z_stream{};
    if (deflateInit2(&st.zs, level, Z_DEFLATED, 15, 8, strategy) != Z_OK)
      return Status::error(Errc::kIoError, "png: zlib initialisation failed");
    st.initialised = true;
    st.level = level;
    st.strategy = strategy;
  } else if (deflateReset(&st.zs) != Z_OK) {
    return Status::error(Errc::kIoError, "png: zlib reset failed");
  }

  std::uint8_t ihdr[13];
  const auto be32 = [](std::uint8_t* p, std::uint32_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 24);
    p[1] = static_cast<std::uint8_t>(v >> 16);
    p[2] = static_cast<std::uint8_t>(v >> 8);
    p[3] = static_cast<std::uint8_t>(v);
  };
  be32(ihdr, static_cast<std::uint32_t>(w));
  be32(ihdr + 4, static_cast<std::uint32_t>(h));
  ihdr[8] = 8;                      // bit depth
  ihdr[9] = channels == 4 ? 6 : 2;  // colour type: RGBA / RGB
  ihdr[10] = 0;                     // compression: deflate
  ihdr[11] = 0;                     // filter method 0 (per-row filter type byte)
  ihdr[12] = 0;                     // no interlace
  out->insert(out->end(), kSignature, kSignature + 8);
  put_chunk(out, "IHDR", ihdr, sizeof ihdr);

  // IDAT: deflate straight into the output after its length and type.
  const std::size_t idat_at = out->size();
  const uLong bound = deflateBound(&st.zs, static_cast<uLong>(st.raw.size()));
  out->resize(idat_at + 8 + bound);
  st.zs.next_in = st.raw.data();
  st.zs.avail_in = static_cast<uInt>(st.raw.size());
  st.zs.next_out = out->data() + idat_at + 8;
  st.zs.avail_out = static_cast<uInt>(bound);
  if (deflate(&st.zs, Z_FINISH) != Z_STREAM_END) {
    out->clear();
    return Status::error(Errc::kIoError, "png: zlib compression failed");
  }
  const std::size_t zsize = st.zs.total_out;
  out->resize(idat_at + 8 + zsize);
  be32(out->data() + idat_at, static_cast<std::uint32_t>(zsize));
  std::memcpy(out->data() + idat_at + 4, "IDAT", 4);
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), out->data() + idat_at + 4, static_cast<uInt>(zsize + 4));
  put_u32(out, static_cast<std::uint32_t>(crc));
  put_chunk(out, "IEND", nullptr, 0);
  return Status::success();
}

Status PngEncoder::write(const std::string& path, const fba::Image& image, const PngOptions& options) {
  if (!state_) state_ = new State;
  std::vector<std::uint8_t>& bytes = state_->file;
  Status s = encode(image, options, &bytes);
  if (!s) return Status::error(s.code, path + ": " + s.message);
  codec::AtomicFile file;
  s = file.open(path);
  if (!s) return s;
  file.write(bytes.data(), bytes.size());
  return file.commit();
}

Status encode_png(const fba::Image& image, const PngOptions& options,
                  std::vector<std::uint8_t>* out) {
  PngEncoder encoder;
  return encoder.encode(image, options, out);
}

std::vector<std::uint8_t> encode_png(const fba::Image& image) {
  std::vector<std::uint8_t> out;
  if (!encode_png(image, PngOptions{}, &out)) out.clear();
  return out;
}

Status write_png(const std::string& path, const fba::Image& image, const PngOptions& options) {
  PngEncoder encoder;
  return encoder.write(path, image, options);
}

}  // namespace fba::player
